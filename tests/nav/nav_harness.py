"""A perfect holonomic robot with the real robot's limits, for driving the navigator in tests.

Integrates body-frame commands at 10 ms steps, clamping speed (0.8 m/s), acceleration
(1.5 m/s^2) and yaw rate (3 rad/s) like the simulated base would; other robots move by a
function of time. It records what tests assert on: the final command, the trajectory, and the
smallest clearance to the supports and to the other robots.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from llm_mars.field import load_field
from llm_mars.navigation.control import body_to_world
from llm_mars.navigation.navigator import NavCommand, Navigator

DT_NS = 10_000_000
RADIUS_M = 0.15
OthersFn = Callable[[float], Sequence[tuple[float, float, float]]]


@dataclass
class Run:
    final: NavCommand
    t_s: float
    poses: list[tuple[float, float, float]] = field(default_factory=list)
    min_support_gap_m: float = math.inf
    min_robot_gap_m: float = math.inf
    max_speed_mps: float = 0.0
    plans: int = 0


def support_gap(x: float, y: float) -> float:
    """Gap between our disc and the nearest support rectangle [m]."""
    best = math.inf
    for s in load_field().supports.values():
        (cx, cy), (sx, sy) = s["xy"], s["size_m"]
        dx = max(abs(x - cx) - sx / 2, 0.0)
        dy = max(abs(y - cy) - sy / 2, 0.0)
        best = min(best, math.hypot(dx, dy) - RADIUS_M)
    return best


def drive(nav: Navigator, start: tuple[float, float, float], goal: tuple[float, float, float | None],
          others: OthersFn = lambda t: [], max_s: float = 15.0, t0_ns: int = 0) -> Run:
    x, y, yaw = start
    v = np.zeros(2)
    nav.set_goal(goal[0], goal[1], goal[2], t0_ns)
    t_ns = t0_ns
    run = Run(final=NavCommand(0.0, 0.0, 0.0, "running"), t_s=0.0)
    while (t_ns - t0_ns) / 1e9 <= max_s:
        t_s = (t_ns - t0_ns) / 1e9
        now = list(others(t_s))
        cmd = nav.step((x, y, yaw), now, t_ns)
        run.final = cmd
        if cmd.status != "running":
            break
        want = np.array(body_to_world(cmd.vx_mps, cmd.vy_mps, yaw))
        speed = float(np.hypot(*want))
        if speed > 0.8:
            want *= 0.8 / speed
        dv = want - v
        max_dv = 1.5 * DT_NS / 1e9
        n = float(np.hypot(*dv))
        v = v + (dv * (max_dv / n) if n > max_dv else dv)
        wz = max(-3.0, min(3.0, cmd.wz_radps))
        x, y = x + v[0] * DT_NS / 1e9, y + v[1] * DT_NS / 1e9
        yaw = (yaw + wz * DT_NS / 1e9 + math.pi) % (2 * math.pi) - math.pi
        t_ns += DT_NS
        run.poses.append((x, y, yaw))
        run.max_speed_mps = max(run.max_speed_mps, float(np.hypot(*v)))
        run.min_support_gap_m = min(run.min_support_gap_m, support_gap(x, y))
        for ox, oy, orad in now:
            run.min_robot_gap_m = min(run.min_robot_gap_m, math.hypot(x - ox, y - oy) - orad - RADIUS_M)
    run.t_s = (t_ns - t0_ns) / 1e9
    run.plans = nav.plans_made
    return run
