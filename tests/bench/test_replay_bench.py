"""`llm-mars bench replay --quick`: a short real match, every consumer alone and the sets a user runs."""
from __future__ import annotations

import json

from llm_mars.bench import replay


def test_quick_replay_bench_measures_each_consumer_and_the_sets_on_a_real_log() -> None:
    result = replay.run(quick=True)
    json.dumps(result)  # JSON-able, as `llm-mars bench replay --json` prints it
    assert result["log"]["camera_frames"] > 0 and result["log"]["scans"] > 0  # a real log, every sensor
    assert {"dead_reckoning", "perception", "localization"} <= set(result["consumers"])
    for figures in [*result["consumers"].values(), *result["sets"].values()]:
        assert figures["wall_s"] > 0 and figures["realtime_factor"] > 0 and figures["records_in"] > 0
    assert result["consumers"]["perception"]["records_in"] == result["log"]["camera_frames"] + 1  # frames + run
    assert result["sets"]["perception,localization"]["verify_ok"] is True
    worst = min([f["realtime_factor"] for f in result["consumers"].values()]
                + [f["realtime_factor"] for f in result["sets"].values()])
    assert result["worst"]["realtime_factor"] == worst
    assert result["meets_goal"] == (worst >= replay.GOAL_REALTIME_FACTOR)
    floor = result["perception_floor"]
    assert floor["frames"] == result["log"]["camera_frames"]
    assert floor["jpeg_decode_ms"] > 0 and floor["aruco_ms"] > 0 and floor["max_realtime_factor"] > 0
