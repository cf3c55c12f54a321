"""Consumer replay throughput on a real match log: simulated seconds replayed per wall second (goal: >= 100x).

The log is recorded here, once, by the match runner (``bench.match_log``): the
shipped strategy for both robots against patrol opponents, with every sensor a
match logs (camera JPEGs at 5 Hz, LiDAR scans at 10 Hz per robot, odometry at
40 Hz, true poses, the live consumers' detections and estimates) and a
benchmark item, so that the execution grader has something to grade. Recording
is not part of any figure.

Each registry consumer is replayed alone, then the sets a user runs:
``perception,localization`` (``llm-mars replay``'s default, what a match runs
live) and every consumer together. Per replay: the best wall time of the
repeats, its CPU time (this process's and its children's: OpenCV's threads,
perception's workers and localization's forked parts count too, which is why
CPU can exceed wall), the real-time factors of both, and the records fed. The
set is verified against the log once (outside the timing). ``meets_goal`` is the
worst wall-clock factor over these real-log replays.

The peer is the plain way for the cheapest consumer: ``LogReader.records()``
(every record decoded) folded through ``consumers.fold``.
"""
from __future__ import annotations

import resource
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

from ..consumers import fold
from ..log.bulk import scan_messages
from ..log.reader import LogReader
from ..replay.consumers import ReplayResult, replay_consumers
from ..localization.dead_reckoning import DeadReckoningConsumer
from ..replay.registry import CONSUMERS, available_consumers
from .match_log import BENCH_ITEM, record_match
from . import steps

GOAL_REALTIME_FACTOR = 100.0
MATCH_S, QUICK_MATCH_S = 100.0, 6.0
SEED = 1
LIVE_SET = ("perception", "localization")


def _cpu_s() -> float:
    """CPU time of this process and of its children that have ended (a replay's workers and forked parts)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _timed(repeats: int, fn: Callable[[], Any]) -> tuple[float, float, Any]:
    """(best wall s, CPU s of that run, result) over the repeats."""
    best: tuple[float, float, Any] = (float("inf"), 0.0, None)
    for _ in range(repeats):
        t, c = time.perf_counter(), _cpu_s()
        out = fn()
        wall, cpu = time.perf_counter() - t, _cpu_s() - c
        if wall < best[0]:
            best = (wall, cpu, out)
    return best


def _replay_figures(log: Path, names: tuple[str, ...], repeats: int) -> dict[str, Any]:
    wall, cpu, res = _timed(repeats, lambda: replay_consumers(log, list(names)))
    assert isinstance(res, ReplayResult)
    return {"wall_s": round(wall, 4), "cpu_s": round(cpu, 4),
            "realtime_factor": round(res.sim_span_s / wall, 1), "cpu_realtime_factor": round(res.sim_span_s / cpu, 1),
            "records_in": res.records_in, "derived": sum(res.derived_counts.values())}


def _perception_floor(log: Path, span_s: float, repeats: int) -> dict[str, Any]:
    """What perception cannot go below here: OpenCV's JPEG decoding and ArUco marker detection of every
    frame (the detector's own settings and threads), before any cake is looked for."""
    import base64

    import cv2

    from ..perception.detect import decode_jpeg, default_detector

    jpegs = [base64.b64decode(r.event.data) for r in LogReader(log).records(topics=["/camera/image/compressed"])]
    aruco = default_detector()._aruco

    def one_pass() -> tuple[float, float]:
        # Frame by frame, as the consumer does (decoding them all first would time page faults instead).
        decode_s = aruco_s = 0.0
        for j in jpegs:
            t0 = time.perf_counter()
            frame = decode_jpeg(j)
            t1 = time.perf_counter()
            aruco.detectMarkers(cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY))
            decode_s, aruco_s = decode_s + t1 - t0, aruco_s + time.perf_counter() - t1
        return decode_s, aruco_s

    decode_s, aruco_s = min((one_pass() for _ in range(repeats)), key=sum)
    n = max(len(jpegs), 1)
    return {"frames": len(jpegs), "jpeg_decode_ms": round(decode_s / n * 1e3, 3),
            "aruco_ms": round(aruco_s / n * 1e3, 3), "bytes_per_frame": sum(map(len, jpegs)) // n,
            "max_realtime_factor": round(span_s / (decode_s + aruco_s), 1),
            "what": "decoding and marker detection alone, frame by frame (no cakes, no log): "
                    "perception in line is slower"}


def run(quick: bool = False) -> dict[str, Any]:
    match_s = QUICK_MATCH_S if quick else MATCH_S
    repeats = 1 if quick else 3
    available = available_consumers()
    names = tuple(n for n in CONSUMERS if available[n] is None)
    result: dict[str, Any] = {
        "config": {"match_s": match_s, "seed": SEED, "opponents": "patrol", "strategy": "legendary_team.xml",
                   "benchmark_item": BENCH_ITEM, "repeats": repeats},
        "goal_realtime_factor": GOAL_REALTIME_FACTOR,
        "unavailable": {n: why for n, why in available.items() if why is not None},
    }
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        log = record_match(Path(d) / "match.mcap", match_s, SEED)
        result["recording_wall_s"] = round(time.perf_counter() - t, 2)  # not part of any figure
        batch = scan_messages(log)
        result["log"] = {"mb": round(log.stat().st_size / 1e6, 2), "messages": len(batch.topics),
                         "camera_frames": batch.topics.count("/camera/image/compressed"),
                         "scans": sum(1 for t in batch.topics if t.endswith("/scan"))}
        result["consumers"] = {n: _replay_figures(log, (n,), repeats) for n in steps(names, "replaying consumers")}
        live_set = tuple(n for n in LIVE_SET if n in names)
        sets = {",".join(live_set): live_set, "all": names}
        result["sets"] = {label: _replay_figures(log, s, repeats)
                          for label, s in steps(sets.items(), "replaying sets", total=len(sets))}
        check = replay_consumers(log, list(live_set), verify=True)
        result["sets"][",".join(live_set)]["verify_ok"] = check.ok

        consumer = DeadReckoningConsumer()

        def plain() -> int:
            reader = LogReader(log)
            run_started = reader.run()
            assert run_started is not None
            return len(fold(consumer, run_started, reader.records()))

        wall, cpu, _ = _timed(repeats, plain)
        span = check.sim_span_s
        result["peer_plain_fold_dead_reckoning"] = {
            "wall_s": round(wall, 4), "realtime_factor": round(span / wall, 1),
            "what": "LogReader.records() (all decoded) + consumers.fold"}
        if "perception" in names:
            result["perception_floor"] = _perception_floor(log, check.sim_span_s, repeats)
    factors = {**{n: f["realtime_factor"] for n, f in result["consumers"].items()},
               **{s: f["realtime_factor"] for s, f in result["sets"].items()}}
    worst = min(factors, key=factors.__getitem__)
    result["worst"] = {"replay": worst, "realtime_factor": factors[worst]}
    result["meets_goal"] = factors[worst] >= GOAL_REALTIME_FACTOR
    return result
