"""Navigation benchmark: RRT* planning time and path quality across the table.

Start/goal pairs are drawn (seeded) from the free space of the grid, in two scenes: the bare table
(borders and cherry supports) and the table with two parked robots at random places. For each scene
it reports the pairs whose straight line is blocked (where the planner really works) and all
pairs (most of which the straight-line check answers at once). Times are wall-clock of this
machine, measured here only; nothing timed goes into a log. The process-time figures are
reported too, since the machine is shared and wall time swings with its load.
"""
from __future__ import annotations

import math
import os
import platform
import time
from dataclasses import asdict, replace

import numpy as np

from llm_mars.field import load_field
from llm_mars.navigation.grid import GridConfig, OccupancyGrid
from llm_mars.navigation.rrt_star import RRTStarConfig, path_length, plan

SEED = 2023
PAIRS = 50
QUICK_PAIRS = 10
PARKED_ROBOTS = 2
ROBOT_RADIUS_M = 0.15


def _free_point(rng: np.random.Generator, grid: OccupancyGrid) -> tuple[float, float]:
    m = grid.config.static_inflation_m
    while True:
        p = (float(rng.uniform(m, grid.width_m - m)), float(rng.uniform(m, grid.length_m - m)))
        if grid.point_free(*p):
            return p


def _scene(rng: np.random.Generator, grid: OccupancyGrid, robots: int, blocked: bool):
    """One (start, goal, others) draw; with ``blocked`` only pairs whose straight line is blocked."""
    while True:
        others: list[tuple[float, float, float]] = []
        grid.set_robots([])
        for _ in range(robots):
            x, y = _free_point(rng, grid)
            others.append((x, y, ROBOT_RADIUS_M))
        grid.set_robots(others)
        start, goal = _free_point(rng, grid), _free_point(rng, grid)
        if math.dist(start, goal) < 0.3:
            continue
        if blocked and grid.segment_free(start, goal):
            continue
        return start, goal, others


def _measure(grid: OccupancyGrid, cfg: RRTStarConfig, robots: int, blocked: bool, pairs: int,
             stream: int) -> dict:
    scene_rng = np.random.default_rng([SEED, stream])
    times_ms, cpu_ms, ratios, iters, found = [], [], [], [], 0
    for k in range(pairs):
        start, goal, others = _scene(scene_rng, grid, robots, blocked)
        grid.set_robots(others)
        planner_rng = np.random.default_rng([SEED, stream, k])
        t0, c0 = time.perf_counter(), time.process_time()
        result = plan(grid, start, goal, planner_rng, cfg)
        times_ms.append((time.perf_counter() - t0) * 1e3)
        cpu_ms.append((time.process_time() - c0) * 1e3)
        iters.append(result.iterations)
        if result.found:
            found += 1
            ratios.append(path_length(result.path) / math.dist(start, goal))
    t = np.array(times_ms)
    return {
        "pairs": pairs,
        "found": found,
        "median_ms": round(float(np.median(t)), 2),
        "p90_ms": round(float(np.percentile(t, 90)), 2),
        "max_ms": round(float(t.max()), 2),
        "cpu_median_ms": round(float(np.median(cpu_ms)), 2),  # process time: less hurt by a busy machine
        "cpu_p90_ms": round(float(np.percentile(cpu_ms, 90)), 2),
        "median_iterations": float(np.median(iters)),
        "median_length_ratio": round(float(np.median(ratios)), 3) if ratios else None,
        "p90_length_ratio": round(float(np.percentile(ratios, 90)), 3) if ratios else None,
    }


def _optimality_gap(grid: OccupancyGrid, cfg: RRTStarConfig, robots: int, pairs: int, stream: int) -> dict:
    """Path length with ``cfg`` over the length after a 10x longer refinement, on blocked pairs."""
    long_cfg = replace(cfg, max_iterations=4000, refine_iterations=1500)
    scene_rng = np.random.default_rng([SEED, stream])
    gaps = []
    for k in range(pairs):
        start, goal, others = _scene(scene_rng, grid, robots, True)
        grid.set_robots(others)
        ours = plan(grid, start, goal, np.random.default_rng([SEED, stream, k]), cfg)
        best = plan(grid, start, goal, np.random.default_rng([SEED, stream, k, 1]), long_cfg)
        if ours.found and best.found:
            gaps.append(ours.cost_m / best.cost_m)
    return {"pairs": pairs, "reference": "same planner, max_iterations 4000, refine_iterations 1500",
            "median": round(float(np.median(gaps)), 3), "p90": round(float(np.percentile(gaps, 90)), 3)}


def run(quick: bool = False) -> dict:
    """Planning time (median, p90) and path length / straight-line distance, per scene; without
    ``quick`` also the length over that of a much longer refinement (how far from converged)."""
    grid_cfg, planner_cfg = GridConfig(), RRTStarConfig()
    grid = OccupancyGrid(load_field(), grid_cfg)
    pairs = QUICK_PAIRS if quick else PAIRS
    scenes = {}
    for name, robots, stream in (("table", 0, 0), ("table_with_2_parked_robots", PARKED_ROBOTS, 10)):
        scenes[name] = {
            "blocked_straight_line": _measure(grid, planner_cfg, robots, True, pairs, stream),
            "all_pairs": _measure(grid, planner_cfg, robots, False, pairs, stream + 1),
        }
        if not quick:
            scenes[name]["length_over_long_refinement"] = _optimality_gap(grid, planner_cfg, robots, 20, stream + 2)
    blocked_medians = [s["blocked_straight_line"]["median_ms"] for s in scenes.values()]
    return {
        "bench": "nav",
        "goal": {"median_planning_ms_max": 50.0},
        "meets_goal": bool(max(blocked_medians) <= 50.0),
        "scenes": scenes,
        "config": {"grid": asdict(grid_cfg), "planner": asdict(planner_cfg), "seed": SEED,
                   "pairs_per_set": pairs, "parked_robot_radius_m": ROBOT_RADIUS_M},
        "machine": {"python": platform.python_version(), "machine": platform.machine(),
                    "cpus": os.cpu_count(), "load_avg_1min": round(os.getloadavg()[0], 2)},
        # The paper (Lykov et al. 2023) reports no planning times or path lengths to compare with.
        "peer": None,
    }


if __name__ == "__main__":
    import json

    print(json.dumps(run(), indent=1))
