"""Consumer replay throughput: simulated seconds replayed per wall second (goal: >= 100x real time).

A synthetic 100 s match (odometry at 40 Hz for 2 robots, true poses at 40 Hz
for 4, ticks, transitions, scores): dead reckoning replayed and verified
against the log, and localization where it is in the tree. The peer is the
plain way: ``LogReader.records()`` (every record decoded) folded through
``consumers.fold``.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

from ..consumers import fold
from ..log.reader import LogReader
from ..replay.consumers import replay_consumers
from ..replay.dead_reckoning import DeadReckoningConsumer
from ..replay.registry import available_consumers
from ..replay.synthetic import SyntheticMatchConfig, write_synthetic_match

GOAL_REALTIME_FACTOR = 100.0


def _best_of(n: int, fn) -> tuple[float, Any]:
    best, out = float("inf"), None
    for _ in range(n):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def run(quick: bool = False) -> dict[str, Any]:
    config = SyntheticMatchConfig(duration_s=100.0, seed=3)
    repeats = 1 if quick else 3
    result: dict[str, Any] = {"config": {"match_s": config.duration_s, "odom_hz": config.odom_hz,
                                         "truth_hz": config.truth_hz, "robots_with_odometry": 2, "repeats": repeats},
                              "goal_realtime_factor": GOAL_REALTIME_FACTOR}
    with tempfile.TemporaryDirectory() as d:
        log = write_synthetic_match(Path(d) / "match.mcap", config)
        result["log_messages"] = sum(1 for _ in LogReader(log).raw_messages())
        wall, res = _best_of(repeats, lambda: replay_consumers(log, ["dead_reckoning"]))
        result["dead_reckoning"] = {"wall_s": wall, "realtime_factor": res.sim_span_s / wall,
                                    "records_in": res.records_in, "derived": sum(res.derived_counts.values())}
        wall_v, res_v = _best_of(repeats, lambda: replay_consumers(log, ["dead_reckoning"], verify=True))
        result["dead_reckoning_verify"] = {"wall_s": wall_v, "realtime_factor": res_v.sim_span_s / wall_v,
                                           "ok": res_v.ok}
        consumer = DeadReckoningConsumer()

        def plain() -> int:
            reader = LogReader(log)
            return len(fold(consumer, reader.run(), reader.records()))

        wall_p, n = _best_of(repeats, plain)
        result["peer_plain_fold"] = {"wall_s": wall_p, "realtime_factor": config.duration_s / wall_p, "derived": n,
                                     "what": "LogReader.records() (all decoded) + consumers.fold"}
        result["meets_goal"] = result["dead_reckoning"]["realtime_factor"] >= GOAL_REALTIME_FACTOR
        if available_consumers().get("localization") is None:
            end_s = 20.0 if quick else None
            t = time.perf_counter()
            loc = replay_consumers(log, ["localization"], end_s=end_s)
            wall_l = time.perf_counter() - t
            result["localization"] = {"wall_s": wall_l, "match_s": loc.sim_span_s,
                                      "realtime_factor": loc.sim_span_s / wall_l, "records_in": loc.records_in,
                                      "derived": sum(loc.derived_counts.values()),
                                      "note": "no scans or camera in this synthetic log: odometry-driven only"}
        else:
            result["localization"] = {"skipped": available_consumers()["localization"]}
    return result
