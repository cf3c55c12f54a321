"""The filter on the simulator's own sensors (a short demo match, patrol opponents)."""
from __future__ import annotations

import dataclasses

import pytest

sim_demo = pytest.importorskip("llm_mars.sim.demo")

from llm_mars.bench.loc import accuracy  # noqa: E402
from llm_mars.localization.consumer import LocalizationConfig  # noqa: E402
from llm_mars.log.record import ListSink  # noqa: E402
from llm_mars.sim.config import SimConfig  # noqa: E402


def test_filter_tracks_both_robots_in_a_simulated_match():
    cfg = SimConfig(seed=4, opponents="patrol", match_duration_s=8.0,
                    camera=dataclasses.replace(SimConfig().camera, enabled=False))
    sink = ListSink()
    sim_demo.run_demo_match(4, "patrol", sink, cfg)
    run, records = sink.records[0].event, sink.records[1:]
    tracked = accuracy(run, records, LocalizationConfig(use_camera=False))
    dead = accuracy(run, records, LocalizationConfig(use_camera=False, use_beacons=False))
    for robot in ("black_samurai", "orange_shogun"):
        assert tracked[robot]["estimates"] == 320
        assert tracked[robot]["pos_rmse_m"] < 0.01, tracked
        assert tracked[robot]["pos_max_m"] < 0.02, tracked
        assert tracked[robot]["yaw_rmse_deg"] < 1.0, tracked
    # Over 8 s dead reckoning already drifts; the filter must not.
    assert max(t["pos_max_m"] for t in tracked.values()) < max(d["pos_max_m"] for d in dead.values())
