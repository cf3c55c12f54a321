"""`llm-mars bench sim --quick`: a short demo match logged with all sensors and without the camera."""
from __future__ import annotations

import pytest

from llm_mars.bench import sim


def test_quick_sim_bench_logs_every_sensor_and_reports_the_best_run() -> None:
    result = sim.run(quick=True)
    full, no_camera = result["all_sensors"], result["no_camera"]
    assert result["mcap_written"] and result["config"]["repeats"] == 1
    # 20 s of match: the camera at 5 Hz, scans at 10 Hz and odometry at 40 Hz per robot of ours.
    assert full["events_per_topic"]["/camera/image/compressed"] == 100
    assert full["events_per_topic"]["/black_samurai/scan"] == 200
    assert full["events_per_topic"]["/orange_shogun/odom"] == 800
    assert "/camera/image/compressed" not in no_camera["events_per_topic"]
    assert full["mcap_bytes"] > no_camera["mcap_bytes"] > 0
    for figures in (full, no_camera):
        assert figures["runs_wall_s"] == [figures["wall_s"]] == [figures["median_wall_s"]]
        assert figures["real_time_factor"] == pytest.approx(20.0 / figures["wall_s"], rel=0.01)  # wall_s is rounded
    assert result["meets_goal"] == (full["real_time_factor"] >= result["goal_real_time_factor"])
    # The camera changes what is seen, not what happens: the same match either way.
    assert full["scores"] == no_camera["scores"]
