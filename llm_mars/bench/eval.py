"""Matches per second of a batch evaluation: the local pool with 1 and 2 workers, and Ray on this machine.

N short benchmark items (hand-written GoTo/FunnyAction trees, opponents "none": a
match ends when its tree does, a few seconds of match each) are evaluated on
each backend after a warm-up (workers started, modules imported), so the
figures are steady-state throughput; start-up costs are reported apart. Ray's
overhead per match is its time per match minus the 2-worker pool's, both at two
CPUs; its per-task round trip is also measured on a task that does nothing.
On a shared machine wall-clock figures follow the scheduler (Linux autogroups
share CPU by session: pool workers share the driver's session, Ray's workers
have their own), so the CPU seconds per match are reported too: that figure,
not the shared machine's wall clock, is what scales with cores and machines.
The run also checks that every backend wrote the same logs and reports.
"""
from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from ..app.eval_runner import evaluate
from ..batch.backend import Backend, LocalBackend, default_workers
from ..batch.eval_jobs import MatchSimulate
from ..batch.ray_backend import RayBackend, ray_available
from ..names import OUR_ROBOTS

_PLACES = ("wp_1", "wp_2", "wp_3", "wp_4", "center")
_SEQ = '<root BTCPP_format="4"><BehaviorTree ID="{robot}"><Sequence>{body}</Sequence></BehaviorTree></root>'


def noop(x: int) -> int:
    return x


def write_bench(folder: Path, n: int) -> tuple[Path, Path]:
    """n short items and their trees: go to a waypoint (and do the funny action every other item)."""
    lines, trees = [], folder / "trees"
    trees.mkdir(parents=True, exist_ok=True)
    for i in range(n):
        robot = OUR_ROBOTS[i % 2]
        place = _PLACES[i % len(_PLACES)]
        tasks: list[dict[str, Any]] = [{"type": "go_to", "robot": robot, "place": place}]
        body = f'<GoTo place="{place}"/>'
        if i % 2 == 0:
            tasks.append({"type": "funny_action", "robot": robot})
            body += "<FunnyAction/>"
        lines.append(json.dumps({"id": f"m{i:03d}", "command": f"{robot} to {place}", "team": "blue",
                                 "opponents": "none", "seed": i, "order": "sequence", "tasks": tasks}))
        (trees / f"m{i:03d}.xml").write_text(_SEQ.format(robot=robot, body=body))
    bench = folder / "bench.jsonl"
    bench.write_text("\n".join(lines) + "\n")
    return bench, trees


def _timed_eval(backend: Backend, bench: Path, trees: Path, out: Path, warm: Path, repeats: int) -> float:
    """The best of ``repeats`` timed runs after a warm-up: the machine may be shared, the minimum is
    the run least disturbed by others."""
    evaluate(warm, out.with_name(out.name + "_warm"), trees_dir=trees,
             simulate=MatchSimulate(until_done=True),
             backend=backend)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        evaluate(bench, out, trees_dir=trees, simulate=MatchSimulate(until_done=True), backend=backend)
        best = min(best, time.perf_counter() - t0)
    return best


def _noop_ms(backend: Backend, n: int) -> float:
    backend.map(noop, range(8))
    t0 = time.perf_counter()
    backend.map(noop, range(n))
    return round(1000 * (time.perf_counter() - t0) / n, 3)


def _differences(a: Path, b: Path) -> list[str]:
    """The output files of two evaluations that differ (logs byte for byte, summary, report)."""
    names = sorted({p.name for d in (a, b) for p in (d / "logs").glob("*.mcap")})
    files = [f"logs/{n}" for n in names] + ["summary.json", "report.md"]
    return [f for f in files if not ((a / f).exists() and (b / f).exists() and
                                      (a / f).read_bytes() == (b / f).read_bytes())]


def run(quick: bool = False) -> dict[str, Any]:
    n = 4 if quick else 16
    n_noop = 50 if quick else 300
    repeats = 1 if quick else 2
    out: dict[str, Any] = {"config": {"matches": n, "warmup_matches": 2, "noop_tasks": n_noop,
                                      "best_of": repeats,
                                      "items": "GoTo waypoint (+ FunnyAction), opponents none, seeds 0..n-1",
                                      "cpus": default_workers(), "ray_num_cpus": 2}}
    with tempfile.TemporaryDirectory(prefix="bench-eval-") as tmp:
        root = Path(tmp)
        bench, trees = write_bench(root / "in", n)
        warm, _ = write_bench(root / "warm", 2)
        runs: dict[str, Path] = {}
        for workers in (1, 2):
            name = f"local_{workers}"
            t0 = time.perf_counter()
            with LocalBackend(workers) as backend:
                backend.map(noop, range(workers))
                start_s = time.perf_counter() - t0
                cpu0 = time.process_time()
                wall = _timed_eval(backend, bench, trees, root / name, warm, repeats)
                cpu_s = time.process_time() - cpu0
                out[name] = {"workers": workers, "wall_s": round(wall, 3),
                             "matches_per_s": round(n / wall, 3), "start_s": round(start_s, 3)}
                if workers == 1:  # in this process: its CPU time is the matches' (warm-up, repeats included)
                    per_match = cpu_s / (2 + repeats * n)
                    out[name]["cpu_s_per_match"] = round(per_match, 3)
                    # What one core does when nobody else wants it: the figure to scale by cores and machines.
                    out["matches_per_s_per_idle_core"] = round(1 / per_match, 2)
                if workers > 1:
                    out[name]["noop_task_ms"] = _noop_ms(backend, n_noop)
            runs[name] = root / name
        if ray_available():
            t0 = time.perf_counter()
            with RayBackend(num_cpus=2) as backend:
                backend.map(noop, range(2))
                init_s = time.perf_counter() - t0
                wall = _timed_eval(backend, bench, trees, root / "ray", warm, repeats)
                out["ray"] = {"num_cpus": 2, "wall_s": round(wall, 3), "matches_per_s": round(n / wall, 3),
                              "start_s": round(init_s, 3), "noop_task_ms": _noop_ms(backend, n_noop)}
            runs["ray"] = root / "ray"
            # Per match, at the same two CPUs: scheduling, pickling and the log's bytes sent back (noisy when
            # the machine is shared: compare with the no-op round trip, which is the scheduling part alone).
            ray_s, pool_s = out["ray"]["wall_s"], out["local_2"]["wall_s"]
            out["ray_overhead_per_match_ms"] = round(1000 * (ray_s - pool_s) / n, 1)
            noop_ray, noop_pool = out["ray"]["noop_task_ms"], out["local_2"]["noop_task_ms"]
            out["ray_task_overhead_ms"] = round(noop_ray - noop_pool, 3)
        else:
            out["ray"] = {"status": "ray not installed (pip install 'llm-mars[ray]')"}
        base = out["local_1"]["matches_per_s"]
        out["speedup_vs_local_1"] = {k: round(out[k]["matches_per_s"] / base, 2)
                                     for k in ("local_2", "ray") if "matches_per_s" in out[k]}
        out["load_average_1min"] = round(os.getloadavg()[0], 2)  # > cpus: others shared the machine
        diffs = {name: _differences(runs["local_1"], p) for name, p in runs.items() if name != "local_1"}
        out["identical_logs_and_reports"] = not any(diffs.values())
        if not out["identical_logs_and_reports"]:
            out["differences_from_local_1"] = diffs
    return out
