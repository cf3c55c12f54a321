"""RRT* on the occupancy grid, then shortcutting.

Reads like PythonRobotics' ``rrt_star.py`` (sample, nearest, steer, choose parent, rewire) with
the tree kept in numpy arrays so nearest / near searches are one vectorised expression each.
Determinism: every random draw comes from the generator passed in, and the planner is bounded by
iterations, never by the wall clock, so the same seed and inputs give the same path on any machine.

Order of work, cheapest first: the straight line; else RRT* until the goal is reached and a
bounded number of refinement iterations has passed (or ``max_iterations``); then greedy
shortcutting, which removes most of the sampling zig-zag.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from llm_mars.navigation.grid import OccupancyGrid, Point


@dataclass(frozen=True)
class RRTStarConfig:
    max_iterations: int = 1500  # hard bound on samples [-]; no wall-clock bound (determinism)
    # Samples kept on after the first path reaches the goal [-]: a few per cent longer paths than a
    # refinement to max_iterations (bench nav compares them), for a plan that fits a control loop's replans.
    refine_iterations: int = 150
    step_m: float = 0.5  # steer distance [m]
    goal_bias: float = 0.15  # probability of sampling the goal itself [-]
    gamma_m: float = 3.0  # RRT* near-radius constant: r = gamma * sqrt(log n / n) [m]
    max_near_radius_m: float = 0.6  # cap on the rewiring radius [m]
    goal_tolerance_m: float = 1e-6  # the goal is added as an exact node [m]


@dataclass
class Plan:
    """A planner answer. ``path`` is empty when no path was found."""

    path: list[Point]
    iterations: int  # samples drawn (0 for a straight line)
    nodes: int  # tree size
    straight: bool  # True when the straight line was free
    cost_m: float = math.inf  # path length [m]
    raw_path: list[Point] = field(default_factory=list)  # before shortcutting

    @property
    def found(self) -> bool:
        return bool(self.path)


def path_length(path: list[Point] | np.ndarray) -> float:
    pts = np.asarray(path, dtype=float).reshape(-1, 2)
    return float(np.sum(np.hypot(*np.diff(pts, axis=0).T))) if len(pts) > 1 else 0.0


class _Tree:
    """Nodes in preallocated arrays; children lists let a rewire push the cost change down."""

    def __init__(self, root: np.ndarray, capacity: int) -> None:
        self.xy = np.zeros((capacity, 2))
        self.cost = np.zeros(capacity)
        self.parent = np.full(capacity, -1, dtype=np.int64)
        self.children: list[list[int]] = [[]]  # per node, grown as nodes are added (most plans use few)
        self.xy[0] = root
        self.n = 1

    def add(self, p: np.ndarray, parent: int, cost: float) -> int:
        k = self.n
        self.xy[k], self.parent[k], self.cost[k] = p, parent, cost
        self.children.append([])
        self.children[parent].append(k)
        self.n += 1
        return k

    def reparent(self, k: int, new_parent: int, new_cost: float) -> None:
        self.children[int(self.parent[k])].remove(k)
        self.children[new_parent].append(k)
        self.parent[k] = new_parent
        delta = new_cost - self.cost[k]
        stack = [k]
        while stack:  # propagate the cost change to the whole subtree
            m = stack.pop()
            self.cost[m] += delta
            stack.extend(self.children[m])

    def branch(self, k: int) -> list[Point]:
        out: list[Point] = []
        while k >= 0:
            out.append((float(self.xy[k, 0]), float(self.xy[k, 1])))
            k = int(self.parent[k])
        return out[::-1]


def sample(rng: np.random.Generator, grid: OccupancyGrid, goal: np.ndarray, cfg: RRTStarConfig) -> np.ndarray:
    """A random point of the free bounding box, or the goal with probability ``goal_bias``."""
    if rng.random() < cfg.goal_bias:
        return goal
    m = grid.config.static_inflation_m
    return np.array([rng.uniform(m, grid.width_m - m), rng.uniform(m, grid.length_m - m)])


def steer(from_xy: np.ndarray, to_xy: np.ndarray, step_m: float) -> np.ndarray:
    d = to_xy - from_xy
    dist = math.hypot(d[0], d[1])
    return to_xy if dist <= step_m else from_xy + d * (step_m / dist)


def _edges_free(grid: OccupancyGrid, tree: _Tree, parents: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Free edges parents[k] -> p; edges leaving the root may escape an inflated start."""
    starts = tree.xy[parents]
    ok = grid.segments_free(starts, np.broadcast_to(p, starts.shape))
    root = parents == 0
    if root.any() and not ok[root].all():
        ok[root] = grid.segments_free(starts[root], np.broadcast_to(p, starts[root].shape), escape=True)
    return ok


def choose_parent(grid: OccupancyGrid, tree: _Tree, p: np.ndarray, near: np.ndarray,
                  dist: np.ndarray) -> tuple[int, float]:
    """Cheapest collision-free parent among the near nodes; (-1, inf) if none.

    Candidates are checked cheapest first in small batches: the cheapest is usually free, and
    checking every near edge at once was most of the planner's time.
    """
    total = tree.cost[near] + dist
    order = np.argsort(total, kind="stable")
    batch = 4
    for lo in range(0, len(order), batch):
        idx = order[lo:lo + batch]
        ok = _edges_free(grid, tree, near[idx], p)
        if ok.any():
            best = int(idx[int(np.argmax(ok))])
            return int(near[best]), float(total[best])
        batch *= 2
    return -1, math.inf


def rewire(grid: OccupancyGrid, tree: _Tree, k: int, near: np.ndarray, dist: np.ndarray) -> None:
    """Route near nodes through the new node k when that is shorter and free."""
    better = tree.cost[k] + dist < tree.cost[near] - 1e-9
    better &= near != 0
    cand = near[better]
    if len(cand) == 0:
        return
    # Edge k -> cand is the same segment as cand -> k; check it from the new node.
    ok = grid.segments_free(np.broadcast_to(tree.xy[k], (len(cand), 2)), tree.xy[cand])
    for m, d in zip(cand[ok], dist[better][ok]):
        if tree.cost[k] + d < tree.cost[m] - 1e-9 and not _is_ancestor(tree, int(m), k):
            tree.reparent(int(m), k, float(tree.cost[k] + d))


def _is_ancestor(tree: _Tree, a: int, k: int) -> bool:
    while k >= 0:
        if k == a:
            return True
        k = int(tree.parent[k])
    return False


def shortcut(grid: OccupancyGrid, path: list[Point]) -> list[Point]:
    """Greedy string pulling: from each kept vertex jump to the farthest vertex in line of sight.

    The first vertex may lie inside inflation (escape) and so may the goal (checked from the goal).
    """
    if len(path) <= 2:
        return list(path)
    pts = np.asarray(path, dtype=float)
    out = [path[0]]
    i = 0
    while i < len(pts) - 1:
        later = np.arange(i + 1, len(pts))
        ok = grid.segments_free(np.broadcast_to(pts[i], (len(later), 2)), pts[later], escape=(i == 0))
        ok[-1] = grid.segment_free(path[i], path[-1], escape=(i == 0), escape_end=True)
        ok[0] = True  # the planner's own edge stays usable even if rounding disagrees
        i = int(later[np.nonzero(ok)[0][-1]])
        out.append(path[i])
    return out


def plan(grid: OccupancyGrid, start: Point, goal: Point, rng: np.random.Generator,
         cfg: RRTStarConfig = RRTStarConfig()) -> Plan:
    """Plan a collision-free polyline from start to goal on ``grid`` (with its current robots).

    The start may lie inside an inflated zone (edges from it may only move away); the goal must be
    free, else no path is returned (the navigator reports *what* occupies it before calling this).
    """
    s, g = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    if grid.goal_blocker(*goal) is not None:
        return Plan(path=[], iterations=0, nodes=1, straight=False)
    if grid.segment_free(start, goal, escape=True, escape_end=True):
        line = [tuple(map(float, start)), tuple(map(float, goal))]
        return Plan(path=line, iterations=0, nodes=2, straight=True, cost_m=path_length(line), raw_path=line)

    tree = _Tree(s, 2 * cfg.max_iterations + 1)  # each sample adds a node and at most one goal node
    goal_nodes: list[int] = []
    best_cost = math.inf
    found_at = -1
    it = 0
    for it in range(1, cfg.max_iterations + 1):
        if found_at >= 0 and it - found_at > cfg.refine_iterations:
            break
        q = sample(rng, grid, g, cfg)
        d_all = np.hypot(*(tree.xy[: tree.n] - q).T)
        nearest = int(np.argmin(d_all))
        p = steer(tree.xy[nearest], q, cfg.step_m)
        if not grid.point_free(float(p[0]), float(p[1])):
            continue
        n = tree.n
        shrinking = cfg.gamma_m * math.sqrt(math.log(n + 1) / (n + 1))  # RRT*'s asymptotic radius
        radius = min(cfg.max_near_radius_m, max(cfg.step_m, shrinking))
        d_new = np.hypot(*(tree.xy[:n] - p).T)
        near = np.nonzero(d_new <= radius)[0]
        if nearest not in near:
            near = np.append(near, nearest)
        parent, cost = choose_parent(grid, tree, p, near, d_new[near])
        if parent < 0:
            continue
        k = tree.add(p, parent, cost)
        rewire(grid, tree, k, near, d_new[near])
        # Try the goal from every new node that could still improve the best path.
        to_goal = float(np.hypot(*(g - p)))
        if to_goal <= cfg.goal_tolerance_m:
            goal_nodes.append(k)
        elif tree.cost[k] + to_goal < best_cost:
            # Checked from the goal's side: a goal in the margin band (touching a wall) can be reached.
            if grid.segment_free(goal, (float(p[0]), float(p[1])), escape=True):
                goal_nodes.append(tree.add(g.copy(), k, float(tree.cost[k] + to_goal)))
        if goal_nodes:
            found_at = it if found_at < 0 else found_at
            best_cost = float(tree.cost[goal_nodes].min())  # rewiring may have shortened any of them

    if not goal_nodes:
        return Plan(path=[], iterations=it, nodes=tree.n, straight=False)
    raw = tree.branch(goal_nodes[int(np.argmin(tree.cost[goal_nodes]))])
    short = shortcut(grid, raw)
    return Plan(path=short, iterations=it, nodes=tree.n, straight=False, cost_m=path_length(short),
                raw_path=raw)
