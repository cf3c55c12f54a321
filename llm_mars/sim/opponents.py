"""The other team's robots: none, static, patrol or contest (seeded behaviours).

Opponents drive through the same velocity API as ours and act through the same
mechanisms (so their takes are ElementChanged events like ours). Unlike our
robots they may read the truth: they are part of the world, not of our stack.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..names import OPPONENTS
from .world import RobotState

if TYPE_CHECKING:
    from .simulation import Simulation

ARRIVE_M = 0.03
STUCK_S = 3.0


def drive_toward(r: RobotState, gx: float, gy: float, speed_mps: float, gain: float = 2.0) -> tuple[float, float, float]:
    """Body-frame command straight at a goal (P on the distance, capped), not turning."""
    ex, ey = gx - r.x_m, gy - r.y_m
    d = math.hypot(ex, ey)
    if d < ARRIVE_M:
        return 0.0, 0.0, 0.0
    v = min(speed_mps, gain * d)
    wx, wy = ex / d * v, ey / d * v
    c, s = math.cos(r.yaw_rad), math.sin(r.yaw_rad)
    return c * wx + s * wy, -s * wx + c * wy, 0.0


# Opponents avoid the other robots (real Eurobot robots must: a robot that rams another is
# disqualified). They see the truth, so a simple velocity filter is enough: near a robot, the part of
# the command that heads toward it is cut in proportion to the gap left, to nothing at STOP_GAP_M.
# The band is long enough to brake at the base's 1.5 m/s^2 from 0.5 m/s (gap shrinks at most
# exponentially with rate v_max / band).
SLOW_GAP_M = 0.45
STOP_GAP_M = 0.04
BLOCKED_S = 2.0  # a patrol held this long by a robot in its way turns to its next waypoint


def avoid_robots(sim: Simulation, r: RobotState, cmd: tuple[float, float, float]) -> tuple[float, float, float]:
    """The body-frame command with its motion toward nearby robots cut (truth poses)."""
    vx_b, vy_b, wz = cmd
    c, s = math.cos(r.yaw_rad), math.sin(r.yaw_rad)
    wx, wy = c * vx_b - s * vy_b, s * vx_b + c * vy_b
    limits: list[tuple[float, float, float]] = []  # (ux, uy, allowed speed toward that robot)
    for other in sim.world.robots.values():
        if other is r:
            continue
        dx, dy = other.x_m - r.x_m, other.y_m - r.y_m
        dist = math.hypot(dx, dy)
        gap = dist - r.limits.radius_m - other.limits.radius_m
        if gap >= SLOW_GAP_M or dist < 1e-9:
            continue
        allowed = r.limits.max_speed_mps * min(max((gap - STOP_GAP_M) / (SLOW_GAP_M - STOP_GAP_M), 0.0), 1.0)
        limits.append((dx / dist, dy / dist, allowed))
    # Cutting the motion toward one robot can turn it toward another (squeezed between two): project
    # onto each limit in turn until all hold; standing still always does.
    for _ in range(8):
        worst = 0.0
        for ux, uy, allowed in limits:
            toward = wx * ux + wy * uy
            if toward > allowed + 1e-9:
                worst = max(worst, toward - allowed)
                wx -= (toward - allowed) * ux
                wy -= (toward - allowed) * uy
        if worst == 0.0:
            break
    else:
        if any(wx * ux + wy * uy > allowed + 1e-6 for ux, uy, allowed in limits):
            wx = wy = 0.0
    return c * wx + s * wy, -s * wx + c * wy, wz


def _mirror(points: list[tuple[float, float]], team: str) -> list[tuple[float, float]]:
    """Points are written for a green opponent (x > 1); mirror them for a blue one."""
    return points if team == "green" else [(2.0 - x, y) for x, y in points]


@dataclass
class Opponent:
    robot: str
    rng: np.random.Generator

    def step(self, sim: Simulation) -> None:
        raise NotImplementedError


@dataclass
class StaticOpponent(Opponent):
    def step(self, sim: Simulation) -> None:
        sim.set_velocity(self.robot, 0.0, 0.0, 0.0)


@dataclass
class PatrolOpponent(Opponent):
    """Back and forth between a waypoint on its half and one near the middle, with seeded pauses."""

    waypoints: list[tuple[float, float]] = field(default_factory=list)
    index: int = 0
    wait_until_ns: int = 0
    held_since_ns: int | None = None  # since when a robot in the way holds this patrol back

    def step(self, sim: Simulation) -> None:
        r = sim.world.robots[self.robot]
        if sim.now_ns < self.wait_until_ns:
            sim.set_velocity(self.robot, 0.0, 0.0, 0.0)
            return
        gx, gy = self.waypoints[self.index]
        if math.hypot(gx - r.x_m, gy - r.y_m) < ARRIVE_M:
            self._next(sim, pause=True)
            return
        want = drive_toward(r, gx, gy, r.limits.max_speed_mps)
        cmd = avoid_robots(sim, r, want)
        if math.hypot(cmd[0], cmd[1]) < 0.2 * math.hypot(want[0], want[1]):
            if self.held_since_ns is None:
                self.held_since_ns = sim.now_ns
            elif sim.now_ns - self.held_since_ns > BLOCKED_S * 1e9:
                self._next(sim, pause=False)  # someone stands on the way: patrol the other leg
                return
        else:
            self.held_since_ns = None
        sim.set_velocity(self.robot, *cmd)

    def _next(self, sim: Simulation, pause: bool) -> None:
        self.index = (self.index + 1) % len(self.waypoints)
        self.held_since_ns = None
        if pause:
            self.wait_until_ns = sim.now_ns + int(self.rng.uniform(0.5, 2.0) * 1e9)
        sim.set_velocity(self.robot, 0.0, 0.0, 0.0)


@dataclass
class ContestOpponent(Opponent):
    """Goes for our elements: takes stacks (and cherries) on our side, puts cakes on its own plates."""

    taken: set[str] = field(default_factory=set)  # shared between the two opponents
    route: list[tuple[float, float]] = field(default_factory=list)
    then: tuple[str, dict] | None = None
    progress: tuple[int, float] = (0, math.inf)  # (time, best distance) to notice being stuck
    want_cherries: bool = False

    def _our_side(self, sim: Simulation, x: float) -> bool:
        return (x < 1.0) == (sim.team == "blue")

    def _plan(self, sim: Simulation) -> None:
        r = sim.world.robots[self.robot]
        f = sim.field
        if any(g.layers for g in r.grippers):
            plates = [p for p in f.plates if p.startswith(f"plate_{r.team}_")]
            plate = min(plates, key=lambda p: math.hypot(f.plates[p][0] - r.x_m, f.plates[p][1] - r.y_m))
            self._go(sim, f.plates[plate], ("place_cake", {"plate": plate}))
            return
        if self.want_cherries:
            self.want_cherries = False
            supports = [s for s in f.supports if self._our_side(sim, f.position(s, r.team)[0])
                        and sim.support_remaining(s) > 0 and s not in self.taken]
            if supports:
                s = supports[int(self.rng.integers(len(supports)))]
                self.taken.add(s)
                self._go(sim, f.position(s, r.team), ("collect_cherries", {"support": s}))
                return
        stacks = [s for s in f.stacks if self._our_side(sim, f.stacks[s]["xy"][0])
                  and sim.stack_remaining(s) > 0 and s not in self.taken]
        if not stacks:
            self.route, self.then = [], None
            return
        s = stacks[int(self.rng.integers(len(stacks)))]
        self.taken.add(s)
        self._go(sim, f.position(s, r.team), ("take_stack", {"stack": s}))

    def _go(self, sim: Simulation, goal: tuple[float, float], then: tuple[str, dict]) -> None:
        r = sim.world.robots[self.robot]
        route = [goal]
        if (r.x_m - 1.0) * (goal[0] - 1.0) < 0:  # crossing the middle: pass between the centre supports
            route.insert(0, (1.0, min(max((r.y_m + goal[1]) / 2.0, 0.6), 2.4)))
        self.route, self.then = route, then
        self.progress = (sim.now_ns, math.inf)

    def step(self, sim: Simulation) -> None:
        r = sim.world.robots[self.robot]
        handle = sim.action(self.robot)
        if handle is not None and not handle.done:
            return
        if not self.route:
            self._plan(sim)
            if not self.route:
                sim.set_velocity(self.robot, 0.0, 0.0, 0.0)
                return
        gx, gy = self.route[0]
        d = math.hypot(gx - r.x_m, gy - r.y_m)
        if d < ARRIVE_M:
            self.route.pop(0)
            sim.set_velocity(self.robot, 0.0, 0.0, 0.0)
            if not self.route and self.then is not None:
                name, params = self.then
                sim.start_action(self.robot, name, **params)
                self.then = None
            return
        t0, best = self.progress
        if d < best - 0.05:
            self.progress = (sim.now_ns, d)
        elif sim.now_ns - t0 > STUCK_S * 1e9:  # blocked: give this target up
            self.route, self.then = [], None
            sim.set_velocity(self.robot, 0.0, 0.0, 0.0)
            return
        sim.set_velocity(self.robot, *avoid_robots(sim, r, drive_toward(r, gx, gy, r.limits.max_speed_mps)))


def make_opponents(mode: str, team: str, rng: np.random.Generator) -> list[Opponent]:
    """The policies of opponent_1 and opponent_2 ("none": no opponents on the field)."""
    if mode == "none":
        return []
    if mode == "static":
        return [StaticOpponent(name, rng) for name in OPPONENTS]
    them = "green" if team == "blue" else "blue"
    if mode == "patrol":
        routes = {"opponent_1": [(1.5, 2.25), (1.15, 1.9)], "opponent_2": [(1.5, 0.75), (1.15, 1.1)]}
        return [PatrolOpponent(name, rng, _mirror(routes[name], them)) for name in OPPONENTS]
    if mode == "contest":
        shared: set[str] = set()
        return [ContestOpponent("opponent_1", rng, shared),
                ContestOpponent("opponent_2", rng, shared, want_cherries=True)]
    raise ValueError(f"unknown opponent mode {mode!r}")
