"""Benchmark: how fast a full match simulates and logs (4 robots, all sensors).

Runs the scripted demo match (patrol opponents) into a ListSink and, when the
MCAP writer exists, into an MCAP file too; reports wall time and the real-time
factor, with the camera on (all sensors) and off (simulation and logging only).
"""
from __future__ import annotations

import collections
import os
import tempfile
import time
from dataclasses import replace
from typing import Any

from ..log.record import ListSink
from ..msgs.base import Event
from ..sim.config import CameraConfig, SimConfig
from ..sim.demo import run_demo_match


class _Tee:
    def __init__(self, *sinks: Any) -> None:
        self.sinks = sinks

    def write(self, event: Event, robot: str | None = None) -> None:
        for s in self.sinks:
            s.write(event, robot)


def _one(config: SimConfig, mcap_path: str | None) -> dict[str, Any]:
    listing = ListSink()
    t0 = time.perf_counter()
    if mcap_path is not None:
        from ..log.writer import LogWriter  # type: ignore[import-not-found]

        with LogWriter(mcap_path) as writer:
            scores = run_demo_match(config.seed, config.opponents, _Tee(listing, writer), config=config)
    else:
        scores = run_demo_match(config.seed, config.opponents, listing, config=config)
    wall_s = time.perf_counter() - t0
    topics = collections.Counter(r.topic for r in listing.records)
    out: dict[str, Any] = {
        "wall_s": round(wall_s, 3),
        "real_time_factor": round(config.match_duration_s / wall_s, 1),
        "events": len(listing.records),
        "events_per_topic": dict(sorted(topics.items())),
        "scores": scores,
    }
    if mcap_path is not None:
        out["mcap_bytes"] = os.path.getsize(mcap_path)
    return out


def run(quick: bool = False) -> dict[str, Any]:
    duration_s = 20.0 if quick else 100.0
    config = SimConfig(seed=0, opponents="patrol", match_duration_s=duration_s)
    try:
        from ..log import writer as _writer  # noqa: F401

        have_writer = hasattr(_writer, "LogWriter")
    except ImportError:
        have_writer = False
    with tempfile.TemporaryDirectory() as tmp:
        full = _one(config, os.path.join(tmp, "full.mcap") if have_writer else None)
        no_camera = _one(replace(config, camera=CameraConfig(enabled=False)),
                         os.path.join(tmp, "nocam.mcap") if have_writer else None)
    return {
        "all_sensors": full,
        "no_camera": no_camera,
        "mcap_written": have_writer,
        "goal_real_time_factor": 50.0,
        "config": {"match_duration_s": duration_s, "seed": 0, "opponents": "patrol", "driver": "demo",
                   "sim": config.to_dict()},
    }
