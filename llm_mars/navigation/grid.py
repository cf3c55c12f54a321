"""A 1 cm occupancy grid of the table, in configuration space (obstacles inflated by our radius).

Like the seed's robots: the field borders and the 4 cherry supports are static; other robots are
added as inflated circles, replaced each step. The static part is kept as a *clearance field*
(distance from each cell centre to the nearest obstacle surface, metres) rather than a bare bit
mask, for two reasons: one grid serves every inflation radius, and a robot that already sits
inside an inflated zone (pushed, or parked at a support's access point) can be allowed to move
*away* from the obstacle without being allowed to move closer (``escape`` in the segment checks).

Other robots are kept as exact circles instead of being rasterised every 10 ms step: checking a
few circles against the sampled points of a segment is both cheaper and exact, and
:meth:`OccupancyGrid.occupancy` rasterises them on demand for viewers and tests.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from llm_mars.field import Field

from . import kernels

Point = tuple[float, float]
OtherRobot = tuple[float, float, float]  # (x_m, y_m, radius_m) of a robot that is not us


class GridError(ValueError):
    """Bad input to the grid (a malformed robot or point)."""


@dataclass(frozen=True)
class GridConfig:
    resolution_m: float = 0.01  # cell side [m]; the seed used 1 x 1 cm
    robot_radius_m: float = 0.15  # our radius [m] (field.json robot.radius_m)
    # Extra clearance to borders and supports [m]: the tracking loop cuts a path's corners by ~1 cm
    # at speed and the pose estimate is off by up to ~1.5 cm, so a 1 cm margin let a robot graze a
    # support's corner. Goals may still lie in the margin band (goal_blocker, access points).
    static_margin_m: float = 0.03
    robot_margin_m: float = 0.08  # extra clearance to other robots [m]; above the controller's stop distance
    # A *goal* only needs the controller's stop distance (0.05 m) and a centimetre: robots at work
    # stand closer than the planning margin (a teammate restacking at stack_pink_3 is 0.375 m from
    # the basket's access point), and the planner reaches a goal inside a robot's inflation from
    # the goal's side without getting closer to it than the goal is.
    goal_robot_margin_m: float = 0.045

    @property
    def goal_robot_slack_m(self) -> float:
        """A goal is usable while every robot's slack (distance minus inflated radius) is at least this."""
        return self.goal_robot_margin_m - self.robot_margin_m

    @property
    def static_inflation_m(self) -> float:
        return self.robot_radius_m + self.static_margin_m


def _rect_distance(xs: np.ndarray, ys: np.ndarray, centre: Point, size: Point) -> np.ndarray:
    """Distance [m] from points to an axis-aligned rectangle (0 inside)."""
    dx = np.maximum(np.abs(xs - centre[0]) - size[0] / 2.0, 0.0)
    dy = np.maximum(np.abs(ys - centre[1]) - size[1] / 2.0, 0.0)
    return np.hypot(dx, dy)


class OccupancyGrid:
    """Static clearance field of the table plus the other robots of the current step.

    Cell ``(i, j)`` covers ``x in [i*res, (i+1)*res)``, ``y in [j*res, (j+1)*res)``; arrays are
    indexed ``[i, j]`` (shape ``(nx, ny)`` = (200, 300) at 1 cm on the 2 x 3 m table).
    """

    def __init__(self, field: Field, config: GridConfig = GridConfig()) -> None:
        self.config = config
        self.width_m = field.width_m
        self.length_m = field.length_m
        res = config.resolution_m
        self.nx = int(round(self.width_m / res))
        self.ny = int(round(self.length_m / res))
        xs = (np.arange(self.nx) + 0.5) * res
        ys = (np.arange(self.ny) + 0.5) * res
        gx, gy = np.meshgrid(xs, ys, indexing="ij")  # (nx, ny)

        # One distance layer per static obstacle; the nearest one names what occupies a cell.
        self.obstacle_names: list[str] = ["border"]
        layers = [np.minimum(np.minimum(gx, self.width_m - gx), np.minimum(gy, self.length_m - gy))]
        for name, support in field.supports.items():
            self.obstacle_names.append(name)
            cx, cy = support["xy"]
            sx, sy = support["size_m"]
            layers.append(_rect_distance(gx, gy, (float(cx), float(cy)), (float(sx), float(sy))))
        stack = np.stack(layers)  # (n_obstacles, nx, ny)
        self.clearance_m = stack.min(axis=0)  # (nx, ny); float64 so every comparison rounds alike
        self.nearest_obstacle = stack.argmin(axis=0).astype(np.int8)  # (nx, ny)
        self.static_occupied = self.clearance_m < config.static_inflation_m  # (nx, ny)
        self._flat_clearance = self.clearance_m.ravel()
        self.robots = np.zeros((0, 3))  # (R, 3): x, y, inflated radius [m]
        self._robot_list: list[tuple[float, float, float]] = []
        self._fractions: dict[int, np.ndarray] = {}  # (n,) sample fractions along a segment, by count

    # ---- dynamic obstacles ----------------------------------------------------------------------
    def set_robots(self, others: Sequence[OtherRobot]) -> None:
        """Replace the other robots (centre and *their* radius); inflation is added here."""
        arr = np.asarray(list(others), dtype=float).reshape(-1, 3) if len(others) else np.zeros((0, 3))
        if not np.all(np.isfinite(arr)) or np.any(arr[:, 2] < 0):
            raise GridError(f"other robots must be finite (x_m, y_m, radius_m >= 0), got {others!r}")
        arr = arr.copy()
        arr[:, 2] += self.config.robot_radius_m + self.config.robot_margin_m
        self.robots = arr
        self._robot_list = [(float(x), float(y), float(r)) for x, y, r in arr]

    # ---- lookups ----------------------------------------------------------------------------------
    def _cells(self, pts: np.ndarray) -> np.ndarray:
        """Flat cell index of points (..., 2); points off the table clamp to the edge cell (occupied)."""
        res = self.config.resolution_m
        i = (pts[..., 0] / res).astype(np.intp)
        j = (pts[..., 1] / res).astype(np.intp)
        # plain ufuncs: np.clip's wrapper cost more than the lookup itself
        return np.minimum(np.maximum(i, 0), self.nx - 1) * self.ny + np.minimum(np.maximum(j, 0), self.ny - 1)

    def static_clearance(self, pts: np.ndarray) -> np.ndarray:
        """Clearance [m] of points (..., 2) to borders and supports, read from the grid."""
        return self._flat_clearance[self._cells(pts)]

    def robot_slack(self, pts: np.ndarray) -> np.ndarray:
        """Per point (..., 2) and robot: distance to centre minus inflated radius [m]; shape (..., R)."""
        d = np.hypot(pts[..., None, 0] - self.robots[:, 0], pts[..., None, 1] - self.robots[:, 1])
        return d - self.robots[:, 2]

    def point_free(self, x_m: float, y_m: float) -> bool:
        """Whether a robot centre at (x, y) is free; plain floats, as the planner asks once per sample."""
        if not (0.0 <= x_m < self.width_m and 0.0 <= y_m < self.length_m):
            return False
        res = self.config.resolution_m
        i, j = min(int(x_m / res), self.nx - 1), min(int(y_m / res), self.ny - 1)
        if self.clearance_m[i, j] < self.config.static_inflation_m:
            return False
        return all(math.hypot(x_m - rx, y_m - ry) >= rr for rx, ry, rr in self._robot_list)

    def occupant(self, x_m: float, y_m: float) -> str | None:
        """What a robot centre at (x, y) would hit: "border", a support, "robot at (x, y)"; None if free."""
        p = np.array([x_m, y_m], dtype=float)
        if not np.all(np.isfinite(p)):
            raise GridError(f"point must be finite, got ({x_m}, {y_m})")
        inside = 0.0 <= x_m < self.width_m and 0.0 <= y_m < self.length_m
        cell = int(self._cells(p))
        if not inside:
            return "the outside of the field"
        if self._flat_clearance[cell] < self.config.static_inflation_m:
            return self.obstacle_names[int(self.nearest_obstacle.ravel()[cell])]
        if len(self.robots):
            slack = self.robot_slack(p)
            k = int(np.argmin(slack))
            if slack[k] < 0.0:
                return f"robot at ({self.robots[k, 0]:.2f}, {self.robots[k, 1]:.2f})"
        return None

    def _static_occupant(self, x_m: float, y_m: float) -> str | None:
        cell = int(self._cells(np.array([x_m, y_m], dtype=float)))
        if self._flat_clearance[cell] < self.config.static_inflation_m:
            return self.obstacle_names[int(self.nearest_obstacle.ravel()[cell])]
        return None

    def nearest_goal_point(self, x_m: float, y_m: float, max_shift_m: float) -> Point | None:
        """The cell centre nearest to (x, y), within ``max_shift_m``, that :meth:`goal_blocker` accepts."""
        pts, dist = self._cells_around(x_m, y_m, max_shift_m)
        res = self.config.resolution_m
        ok = (dist <= max_shift_m) & (self.static_clearance(pts) >= self.config.robot_radius_m + res / 2.0)
        if len(self.robots):
            ok &= np.all(self.robot_slack(pts) >= self.config.goal_robot_slack_m, axis=1)
        return _closest(pts, dist, ok)

    def goal_blocker(self, x_m: float, y_m: float) -> str | None:
        """What makes (x, y) unusable as a goal, or None.

        Softer than :meth:`occupant`: a goal inside the static margin band (the robot touches, but
        does not cut into, a border or support) is allowed, since actions drive against the border
        to reach some supports; and a robot blocks a goal only within its radius, ours and
        ``goal_robot_margin_m`` (not the planning margin): robots at work stand that close.
        """
        what = self.occupant(x_m, y_m)
        if what is None or what == "the outside of the field":
            return what
        p = np.array([x_m, y_m], dtype=float)
        static = self._static_occupant(x_m, y_m)
        # Cell-centre clearances are up to half a cell off the exact value: allow that much.
        if static is not None and float(self.static_clearance(p)) < self.config.robot_radius_m - self.config.resolution_m / 2.0:
            return static
        if len(self.robots):
            slack = self.robot_slack(p)
            k = int(np.argmin(slack))
            if slack[k] < self.config.goal_robot_slack_m:
                return f"robot at ({self.robots[k, 0]:.2f}, {self.robots[k, 1]:.2f})"
        return None

    def nearest_free_point(self, x_m: float, y_m: float, max_shift_m: float) -> Point | None:
        """The free cell centre (static obstacles and robots) nearest to (x, y) within ``max_shift_m``."""
        pts, dist = self._cells_around(x_m, y_m, max_shift_m)
        ok = (dist <= max_shift_m) & (self.static_clearance(pts) >= self.config.static_inflation_m)
        if len(self.robots):
            ok &= np.all(self.robot_slack(pts) >= 0.0, axis=1)
        return _closest(pts, dist, ok)

    def _cells_around(self, x_m: float, y_m: float, max_shift_m: float) -> tuple[np.ndarray, np.ndarray]:
        """The centres of the grid's cells in the square of half-side ``max_shift_m`` about (x, y), (M, 2),
        and their distances to (x, y), (M,): the candidates of the nearest-point searches."""
        res = self.config.resolution_m
        k = int(np.ceil(max_shift_m / res))
        i0, j0 = int(x_m / res), int(y_m / res)
        di, dj = np.meshgrid(np.arange(-k, k + 1), np.arange(-k, k + 1), indexing="ij")
        i, j = (i0 + di).ravel(), (j0 + dj).ravel()
        keep = (i >= 0) & (i < self.nx) & (j >= 0) & (j < self.ny)
        pts = np.stack([(i[keep] + 0.5) * res, (j[keep] + 0.5) * res], axis=1)  # (M, 2)
        return pts, np.hypot(pts[:, 0] - x_m, pts[:, 1] - y_m)

    # ---- segments ---------------------------------------------------------------------------------
    def segments_free(self, starts: np.ndarray, ends: np.ndarray, escape: bool = False,
                      static: bool = True) -> np.ndarray:
        """Which straight moves ``starts[k] -> ends[k]`` (K, 2) stay collision-free; bool (K,).

        Each segment is sampled at <= 1 cell spacing (all share the sample count of the longest).
        With ``escape`` a segment that starts inside an inflated zone passes as long as it never
        gets closer to that obstacle than its start is: how a robot leaves a spot it was pushed into.
        ``static=False`` checks the robots only (a planned path is already clear of the static part,
        and re-sampling it at other points could flip cells on the inflation boundary).
        """
        starts = np.ascontiguousarray(starts, dtype=float).reshape(-1, 2)
        ends = np.ascontiguousarray(ends, dtype=float).reshape(-1, 2)
        if len(starts) == 0:
            return np.zeros(0, dtype=bool)
        return kernels.segments_free(starts, ends, self._flat_clearance, self.nx, self.ny,
                                     self.config.resolution_m, self.config.static_inflation_m, self.robots,
                                     escape, static)

    def _sample_fractions(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """Sample fractions along the segments (n,): <= 1 cell spacing on the longest (the numpy reference's;
        the kernel's are ``kernels.sample_fractions``)."""
        d = ends - starts
        longest = math.sqrt(float(np.max(np.einsum("ki,ki->k", d, d))))
        n = max(2, int(math.ceil(longest / self.config.resolution_m)) + 1)
        t = self._fractions.get(n)
        if t is None:
            t = self._fractions[n] = np.linspace(0.0, 1.0, n)
        return t

    def _segments_free_numpy(self, starts: np.ndarray, ends: np.ndarray, escape: bool = False,
                             static: bool = True) -> np.ndarray:
        """``segments_free`` as one numpy expression over every sample: the reference the compiled
        kernel (``kernels.segments_free``) is held to."""
        starts = np.asarray(starts, dtype=float).reshape(-1, 2)
        ends = np.asarray(ends, dtype=float).reshape(-1, 2)
        if len(starts) == 0:
            return np.zeros(0, dtype=bool)
        d = ends - starts
        t = self._sample_fractions(starts, ends)[None, :, None]  # (1, n, 1)
        pts = starts[:, None, :] + t * d[:, None, :]  # (K, n, 2)
        ok = np.ones(len(starts), dtype=bool)
        if static:
            # Points off the table read an edge cell, which the border inflation always occupies.
            clear = self.static_clearance(pts)  # (K, n)
            if escape:
                need = np.minimum(self.config.static_inflation_m, clear[:, :1])  # (K, 1)
                ok &= np.all(clear >= need, axis=1)
            else:
                ok &= np.all(clear >= self.config.static_inflation_m, axis=1)
        if len(self.robots):
            slack = self.robot_slack(pts)  # (K, n, R)
            need_r = np.minimum(slack[:, 0, :], 0.0) if escape else np.zeros((len(starts), len(self.robots)))
            ok &= np.all(slack >= need_r[:, None, :] - 1e-12, axis=(1, 2))
        return ok

    def segment_free(self, a: Point, b: Point, escape: bool = False, escape_end: bool = False) -> bool:
        """One segment; ``escape_end`` also lets the end lie inside inflation, reached without getting
        closer than the end point itself (the segment is checked as two halves, each from its end)."""
        if not escape_end:
            return bool(self.segments_free(np.array([a]), np.array([b]), escape=escape)[0])
        mid = ((a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0)
        first = self.segments_free(np.array([a]), np.array([mid]), escape=escape)[0]
        return bool(first and self.segments_free(np.array([b]), np.array([mid]), escape=True)[0])

    def path_free(self, path: Sequence[Point], escape_first: bool = True, static: bool = True,
                  escape_last: bool = False) -> bool:
        """Whether every leg of a polyline is free (the first leg may escape, see segments_free;
        with ``escape_last`` the end may lie inside inflation, as a goal may: see segment_free)."""
        if len(path) < 2:
            return len(path) == 1 and self.point_free(*path[0])
        pts = np.asarray(path, dtype=float)
        if escape_last:
            a, b = pts[-2], pts[-1]
            mid = (a + b) / 2.0
            tail = bool(self.segments_free(pts[-1:], mid[None, :], escape=True, static=static)[0])
            head = [tuple(map(float, p)) for p in pts[:-1]] + [(float(mid[0]), float(mid[1]))]
            return tail and self.path_free(head, escape_first=escape_first, static=static)
        first = self.segments_free(pts[:1], pts[1:2], escape=escape_first, static=static)
        rest = self.segments_free(pts[1:-1], pts[2:], static=static) if len(pts) > 2 else np.ones(0, bool)
        return bool(first.all() and rest.all())

    # ---- viewers ------------------------------------------------------------------------------------
    def occupancy(self) -> np.ndarray:
        """The 1 cm bit grid (nx, ny) with static obstacles and the current robots, all inflated."""
        occ = self.static_occupied.copy()
        res = self.config.resolution_m
        for x, y, r in self.robots:
            i0, i1 = max(0, int((x - r) / res)), min(self.nx, int((x + r) / res) + 1)
            j0, j1 = max(0, int((y - r) / res)), min(self.ny, int((y + r) / res) + 1)
            if i0 >= i1 or j0 >= j1:
                continue
            cx = (np.arange(i0, i1) + 0.5) * res
            cy = (np.arange(j0, j1) + 0.5) * res
            occ[i0:i1, j0:j1] |= np.hypot(cx[:, None] - x, cy[None, :] - y) < r
        return occ


def _closest(pts: np.ndarray, dist: np.ndarray, ok: np.ndarray) -> Point | None:
    """The nearest of the candidate points ``pts`` (M, 2) that ``ok`` (M,) accepts, or None."""
    if not ok.any():
        return None
    best = int(np.argmin(np.where(ok, dist, np.inf)))
    return float(pts[best, 0]), float(pts[best, 1])
