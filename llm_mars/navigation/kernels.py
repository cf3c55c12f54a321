"""The grid's segment check, compiled with numba.

``OccupancyGrid.segments_free`` is the planner's inner question (RRT*'s parent choice and rewiring,
shortcutting, the navigator's "is my path still free"): tens of thousands of calls a match, each on a
few segments of up to a few hundred samples, where numpy's per-call cost was most of the time and
every sample was checked even after the first one that blocks. This kernel answers the same
question segment by segment and stops at the first blocking sample. It computes exactly what the
numpy expression (``OccupancyGrid._segments_free_numpy``, kept as the reference) computes: the same
sample count and fractions (numpy's linspace), the same sample points (start + t * (end - start)),
the same float64 operations in the same order (no fastmath), the same cell lookup (truncation, then clamping to the table), the same comparisons; a
test holds the two to the same answers. ``cache=True``: compiled once per install, loaded afterwards.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def sample_fractions(starts: np.ndarray, ends: np.ndarray, resolution_m: float) -> np.ndarray:
    """(n,): ``np.linspace(0, 1, n)`` for n samples at <= 1 cell spacing on the longest move (at least 2):
    i * (1 / (n - 1)), and 1 exactly at the end, as numpy computes it."""
    longest2 = 0.0
    for k in range(starts.shape[0]):
        dx, dy = ends[k, 0] - starts[k, 0], ends[k, 1] - starts[k, 1]
        d2 = dx * dx + dy * dy
        if d2 > longest2:
            longest2 = d2
    n = max(2, int(math.ceil(math.sqrt(longest2) / resolution_m)) + 1)
    step = 1.0 / (n - 1)
    t = np.empty(n)
    for i in range(n - 1):
        t[i] = i * step
    t[n - 1] = 1.0
    return t


@njit(cache=True)
def segments_free(starts: np.ndarray, ends: np.ndarray, flat_clearance: np.ndarray, nx: int, ny: int,
                  resolution_m: float, inflation_m: float, robots: np.ndarray, escape: bool,
                  static: bool) -> np.ndarray:
    """bool (K,): whether each move ``starts[k] -> ends[k]`` ((K, 2) each) is free at its samples
    (``sample_fractions``), against the static clearance (flat (nx * ny,), metres) and the robots ((R, 3):
    x, y and inflated radius), as ``OccupancyGrid.segments_free`` defines it."""
    t = sample_fractions(starts, ends, resolution_m)
    k_count, n, r_count = starts.shape[0], t.shape[0], robots.shape[0]
    out = np.ones(k_count, np.bool_)
    for k in range(k_count):
        sx, sy = starts[k, 0], starts[k, 1]
        dx, dy = ends[k, 0] - sx, ends[k, 1] - sy
        free = True
        if static:
            need = inflation_m
            for s in range(n):
                px, py = sx + t[s] * dx, sy + t[s] * dy
                i = min(max(int(px / resolution_m), 0), nx - 1)
                j = min(max(int(py / resolution_m), 0), ny - 1)
                clear = flat_clearance[i * ny + j]
                if s == 0 and escape and clear < need:
                    need = clear  # leaving an inflated zone: never closer than the start
                if clear < need:
                    free = False
                    break
        if free:
            for r in range(r_count):
                rx, ry, rr = robots[r, 0], robots[r, 1], robots[r, 2]
                need = 0.0 - 1e-12
                for s in range(n):
                    px, py = sx + t[s] * dx, sy + t[s] * dy
                    slack = math.hypot(px - rx, py - ry) - rr
                    if s == 0 and escape and slack < 0.0:
                        need = slack - 1e-12
                    if slack < need:
                        free = False
                        break
                if not free:
                    break
        out[k] = free
    return out
