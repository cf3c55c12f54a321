"""Benchmark: how fast a full match simulates and logs (4 robots, all sensors).

Runs the scripted demo match (patrol opponents) into an MCAP file, counting
events per topic on the way; reports wall and CPU time (this process and its
sensor worker: frames are drawn and scans computed in a worker process while the
match goes on, ``run_demo_match(render_ahead=True)``) and the real-time factor (on wall time),
with the camera on (all sensors) and off.

Each is run ``repeats`` times in this process (3; 1 with ``quick``) and the best
wall time is the figure, as ``timeit`` and the replay bench take it: the machine
is shared, and a slower run measures its neighbours, not the simulator. Every
run's wall time is listed with the best, and the first run also pays the
process's one-time costs (event models built, schemas generated, frames' caches).
"""
from __future__ import annotations

import collections
import os
import statistics
import tempfile
import time
from dataclasses import replace
from typing import Any

from ..msgs.base import Event
from ..sim.config import CameraConfig, SimConfig
from ..sim.demo import run_demo_match
from . import steps


class _TopicCounter:
    """Counts events per topic and passes them on (a counter, not a list: the bench keeps no frames)."""

    def __init__(self, sink: Any = None) -> None:
        self.sink = sink
        # Counted per (event class, robot), which fixes the topic (as in LogWriter): filling the topic
        # template for each of 27,000 events would cost more than the count.
        self._counts: collections.Counter[tuple[type[Event], str | None]] = collections.Counter()
        self._topic_of: dict[tuple[type[Event], str | None], str] = {}

    def write(self, event: Event, robot: str | None = None) -> None:
        key = (type(event), robot or getattr(event, "robot", None))
        if key not in self._topic_of:
            self._topic_of[key] = event.topic(robot)
        self._counts[key] += 1
        if self.sink is not None:
            self.sink.write(event, robot)

    @property
    def topics(self) -> collections.Counter[str]:
        topics: collections.Counter[str] = collections.Counter()
        for key, n in self._counts.items():
            topics[self._topic_of[key]] += n
        return topics


def _cpu_s() -> float:
    """CPU time of this process and of its children that have ended (the sensor worker)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def _one(config: SimConfig, mcap_path: str | None) -> dict[str, Any]:
    t0, c0 = time.perf_counter(), _cpu_s()
    if mcap_path is not None:
        from ..log.writer import LogWriter  # type: ignore[import-not-found]

        with LogWriter(mcap_path) as writer:
            counter = _TopicCounter(writer)
            scores = run_demo_match(config.seed, config.opponents, counter, config=config, render_ahead=True)
    else:
        counter = _TopicCounter()
        scores = run_demo_match(config.seed, config.opponents, counter, config=config, render_ahead=True)
    wall_s, cpu_s = time.perf_counter() - t0, _cpu_s() - c0
    out: dict[str, Any] = {
        "wall_s": round(wall_s, 3),
        "cpu_s": round(cpu_s, 3),
        "real_time_factor": round(config.match_duration_s / wall_s, 1),
        "real_time_factor_cpu": round(config.match_duration_s / cpu_s, 1),
        "events": sum(counter.topics.values()),
        "events_per_topic": dict(sorted(counter.topics.items())),
        "scores": scores,
    }
    if mcap_path is not None:
        out["mcap_bytes"] = os.path.getsize(mcap_path)
    return out


def _best_of(repeats: int, config: SimConfig, mcap_path: str | None) -> dict[str, Any]:
    """The figures of the run with the least wall time, with every run's wall time."""
    runs = [_one(config, mcap_path) for _ in steps(range(repeats), "simulated matches")]
    best = dict(min(runs, key=lambda r: r["wall_s"]))
    best["runs_wall_s"] = [r["wall_s"] for r in runs]
    best["median_wall_s"] = round(statistics.median(best["runs_wall_s"]), 3)
    best["median_real_time_factor"] = round(config.match_duration_s / best["median_wall_s"], 1)
    return best


def run(quick: bool = False) -> dict[str, Any]:
    duration_s = 20.0 if quick else 100.0
    repeats = 1 if quick else 3
    config = SimConfig(seed=0, opponents="patrol", match_duration_s=duration_s)
    try:
        from ..log import writer as _writer  # noqa: F401

        have_writer = hasattr(_writer, "LogWriter")
    except ImportError:
        have_writer = False
    with tempfile.TemporaryDirectory() as tmp:
        full = _best_of(repeats, config, os.path.join(tmp, "full.mcap") if have_writer else None)
        no_camera = _best_of(repeats, replace(config, camera=CameraConfig(enabled=False)),
                             os.path.join(tmp, "nocam.mcap") if have_writer else None)
    return {
        "all_sensors": full,
        "no_camera": no_camera,
        "mcap_written": have_writer,
        "goal_real_time_factor": 50.0,
        "meets_goal": full["real_time_factor"] >= 50.0,
        "config": {"match_duration_s": duration_s, "repeats": repeats, "seed": 0, "opponents": "patrol", "driver": "demo",
                   "camera_frames": "drawn ahead in a worker process, with the LiDAR scans",
                   "sim": config.to_dict()},
    }
