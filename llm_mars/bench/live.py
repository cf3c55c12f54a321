"""Benchmark of the live pipeline as an operator runs it: a whole match, and a fresh ``generate``.

``fresh``: README's main command, ``llm-mars match --seed 0 --opponents patrol``, as a new process
(Python, the imports, the model's load and generation, the 100 s match with live perception and
localization, the log), median wall time of ``runs`` after one that writes the bytecode and the
compiled kernels' caches; the real-time factor is the match's 100 s over that wall time.
``in_process``: the same match (the same trees, generated once) played in this process, where the
imports and the model are paid already, with the camera child (``match/camera_ahead.py``) and with
every frame made in line; the four logs are compared byte for byte (the child must change nothing).
``generate_fresh``: ``llm-mars generate`` as a new process (``bench llm``'s figure, here beside the
match that follows it). Wall-clock time is read here only; nothing measured goes into a log.
"""
from __future__ import annotations

import hashlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from . import steps

SEED, OPPONENTS = 0, "patrol"  # README's main command
MATCH_S = 100.0
GOAL_REAL_TIME_FACTOR = 20.0
GOAL_GENERATE_S = 1.5


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _cpu_children_s() -> float:
    t = os.times()
    return t.children_user + t.children_system


def fresh_match(tmp: Path, runs: int) -> dict[str, Any]:
    """README's main command as a new process, ``runs`` times after a warm-up; the log of the last."""
    from .llm import _fresh_env

    env = _fresh_env(str(tmp))
    out = tmp / "fresh.mcap"
    command = [sys.executable, "-m", "llm_mars.cli", "match", "--seed", str(SEED), "--opponents", OPPONENTS,
               "--out", str(out), "--force", "--json"]

    def once() -> tuple[float, float, dict[str, Any]]:
        t0, c0 = time.perf_counter(), _cpu_children_s()
        done = subprocess.run(command, check=True, capture_output=True, text=True, env=env)
        return time.perf_counter() - t0, _cpu_children_s() - c0, json.loads(done.stdout)

    once()  # writes the bytecode and the kernels' caches, as an install would
    measured = [once() for _ in steps(range(runs), "fresh matches")]
    walls = [m[0] for m in measured]
    median = statistics.median(walls)
    return {"command": "llm-mars match --seed 0 --opponents patrol", "wall_s_median": round(median, 3),
            "wall_s_runs": [round(w, 3) for w in walls], "cpu_s_median": round(statistics.median(m[1] for m in measured), 3),
            "real_time_factor": round(MATCH_S / median, 1), "runs": runs,
            "scores": measured[-1][2]["scores"], "log": out}


def in_process_match(tmp: Path, runs: int, match_s: float = MATCH_S) -> dict[str, Any]:
    """The same match played in this process (trees generated once), with the camera child and in line
    (``match_s``: shorter for a test; the bench plays the rules' 100 s, as the command does)."""
    from ..match import MatchSpec, play_to_log
    from ..match.commanding import default_command, generate_for_match

    t0 = time.perf_counter()
    trees, kwargs = generate_for_match(default_command())
    generate_s = time.perf_counter() - t0
    spec = MatchSpec(seed=SEED, opponents=OPPONENTS, end_when_done=False, duration_s=match_s)
    out: dict[str, Any] = {"generate_resident_s": round(generate_s, 3)}
    for name, ahead in (("camera_child", True), ("in_line", False)):
        walls, cpus = [], []
        path = tmp / f"{name}.mcap"
        for _ in steps(range(runs), f"in-process matches ({name})"):
            t0, c0 = time.perf_counter(), time.process_time() + _cpu_children_s()
            play_to_log(spec, trees, out=path, camera_ahead=ahead, **kwargs)
            walls.append(time.perf_counter() - t0)
            cpus.append(time.process_time() + _cpu_children_s() - c0)
        median = statistics.median(walls)
        out[name] = {"wall_s_median": round(median, 3), "wall_s_runs": [round(w, 3) for w in walls],
                     "cpu_s_median": round(statistics.median(cpus), 3),
                     "real_time_factor": round(match_s / median, 1), "log": path}
    return out


def camera_floor(frames: int = 60) -> dict[str, Any]:
    """CPU per camera frame of what the camera child does (draw, JPEG, decode, markers, cakes), on frames
    of README's match setup, and what it puts under a match of 500 frames on two cores."""
    import numpy as np

    from ..perception.detect import PerceptionConsumer
    from ..record import ListSink, make_record
    from ..sim.config import SimConfig
    from ..sim.sensors import camera_image, camera_shot
    from ..sim.simulation import Simulation

    sim = Simulation(SimConfig(seed=SEED, opponents=OPPONENTS), ListSink())
    rng = np.random.default_rng([SEED, 0])  # the frames' noise; the figure does not depend on it
    shots = []
    for k in range(frames):
        sim.run_until((k + 1) * 200_000_000)
        shots.append(camera_shot(sim.now_ns, sim.world, rng))
    perception = PerceptionConsumer()

    def make(shot: Any) -> None:
        perception.step(None, make_record(camera_image(shot.t_ns, shot.develop())))

    make(shots[0])  # the kernels' caches loaded
    best = float("inf")
    for _ in range(3):
        c0 = time.process_time()
        for shot in shots:
            make(shot)
        best = min(best, (time.process_time() - c0) / frames)
    return {"frame_ms": round(best * 1e3, 2), "frames_per_match": int(MATCH_S * 5),
            "per_match_s": round(best * MATCH_S * 5, 2)}


def run(quick: bool = False) -> dict[str, Any]:
    from ..llm.generate import load_default_model
    from .llm import fresh_generate

    runs = 1 if quick else 3
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        fresh = fresh_match(tmp, runs)
        inside = in_process_match(tmp, runs)
        logs = [fresh.pop("log"), inside["camera_child"].pop("log"), inside["in_line"].pop("log")]
        same = len({_sha256(p) for p in logs}) == 1
        generate = fresh_generate(load_default_model(), runs=3 if quick else 5)
    camera = camera_floor(20 if quick else 60)
    # The match's CPU in line is the camera's frames and the rest; with the camera on one core and the
    # rest on the other, a match takes at least the larger of the camera's share and half of the whole.
    total_s = inside["in_line"]["cpu_s_median"]
    floor_s = max(camera["per_match_s"], total_s / 2.0)
    floor = {"camera": camera, "in_line_cpu_s": total_s, "wall_s": round(floor_s, 2),
             "real_time_factor": round(MATCH_S / floor_s, 1),
             "note": "a lower bound of the in-process match's wall time on two cores: the camera child's "
                     "frames (drawn and read one after another) or half of all the match's CPU, whichever "
                     "is more; the fresh command adds the imports, the model and the trees"}
    return {
        "fresh": fresh,
        "in_process": inside,
        "floor": floor,
        "same_log_fresh_child_in_line": same,
        "generate_fresh": generate,
        "goal": {"real_time_factor": GOAL_REAL_TIME_FACTOR, "generate_s": GOAL_GENERATE_S},
        "meets_goal": {"match": fresh["real_time_factor"] >= GOAL_REAL_TIME_FACTOR,
                       "generate": generate["fresh_command_median_s"] <= GOAL_GENERATE_S},
        "config": {"quick": quick, "runs": runs, "seed": SEED, "opponents": OPPONENTS, "match_s": MATCH_S,
                   "cpus": os.cpu_count(),
                   "note": "fresh: the command as a new process, bytecode and kernel caches written by a "
                           "warm-up run; in_process: the same trees' match in this process (imports and model "
                           "paid), camera_child: frames drawn and read in a child process, in_line: in this "
                           "one; cpu_s counts the children (the camera child, the sensor worker)"},
    }
