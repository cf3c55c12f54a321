"""Two PID loops (path tracking and heading) and the speed limit near other robots.

The trajectory gives a reference point moving along the path and its velocity (feed-forward);
the tracking loop corrects the position error split into cross-track (PID: it is what a
systematic drift, e.g. odometry bias, builds up) and along-track (PD) parts. The heading loop
turns the omni-wheel base toward the goal's yaw independently of translation.

The speed limit only cuts the velocity component *toward* each nearby robot, so the robot can still
back off or slide past a robot it is close to instead of freezing next to it. The speed allowed
toward a robot is what can still be braked away in half the clearance left above
``stop_clearance_m`` (the other robot may be driving toward us and brake too): sqrt(a * gap) at the
approach deceleration ``approach_decel_mps2``. A limit proportional to the gap instead asks for a
deceleration proportional to the closing speed, more than the command's slew allows when two robots
drive at each other, and they touch.
Sliding past a robot must not turn the robot into a wall: near a border or a support, the cut may
not add motion toward it (``wall``: the direction of the nearest static obstacle and the speed
toward it the path itself asked for).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from llm_mars.navigation.grid import OtherRobot


@dataclass(frozen=True)
class PidGains:
    kp: float  # [1/s] for position loops, [1/s] for heading
    ki: float = 0.0  # [1/s^2]
    kd: float = 0.0  # [-]
    integral_limit: float = 0.05  # bound on the integrated error [m] or [rad s], anti wind-up


@dataclass(frozen=True)
class ControlConfig:
    cross_track: PidGains = PidGains(kp=4.0, ki=1.0, kd=0.05)
    along_track: PidGains = PidGains(kp=3.0, ki=0.0, kd=0.05)
    heading: PidGains = PidGains(kp=4.0, ki=0.0, kd=0.05, integral_limit=0.1)
    max_speed_mps: float = 0.8  # field.json robot.max_speed_mps
    max_yaw_rate_radps: float = 3.0  # field.json robot.max_yaw_rate_radps
    robot_radius_m: float = 0.15  # ours, for clearances to other robots [m]
    # The command's own acceleration bound, under the base's 1.5 m/s^2: commanding the limit makes
    # the wheels slip (the simulator models it), and a pose estimate that updates in steps (40 Hz
    # odometry, 10 ms control) would otherwise turn into command jitter at the limit.
    max_command_accel_mps2: float = 1.2
    # At or below this clearance, no motion toward it [m]; under the grid's goal margin for robots
    # (0.045 m), so a goal beside a robot can be reached.
    stop_clearance_m: float = 0.035
    # The braking the speed limit near a robot plans with: under the command's acceleration bound, so
    # the slewed command can follow the limit while the teammate's pose (updated at the odometry rate)
    # or an opponent's sighting lags the truth [m/s^2].
    approach_decel_mps2: float = 0.9

    def speed_toward(self, gap_m: float) -> float:
        """The speed allowed toward a robot this far away (disc to disc) [m/s]: stopping from it at
        ``approach_decel_mps2`` takes at most half the clearance left above the stop clearance."""
        left = gap_m - self.stop_clearance_m
        return 0.0 if left <= 0.0 else min(self.max_speed_mps, math.sqrt(self.approach_decel_mps2 * left))

    @property
    def slow_clearance_m(self) -> float:
        """The clearance to a robot under which the speed toward it is limited [m]."""
        return self.stop_clearance_m + self.max_speed_mps ** 2 / self.approach_decel_mps2


class Pid:
    """One PID loop; the derivative uses the error change (no derivative kick on a new goal: reset())."""

    def __init__(self, gains: PidGains) -> None:
        self.gains = gains
        self.reset()

    def reset(self) -> None:
        self.integral = 0.0
        self.prev_error: float | None = None

    def step(self, error: float, dt_s: float) -> float:
        g = self.gains
        derivative = 0.0
        if dt_s > 0:
            lim = g.integral_limit
            self.integral = min(max(self.integral + error * dt_s, -lim), lim)
            if self.prev_error is not None:
                derivative = (error - self.prev_error) / dt_s
        self.prev_error = error
        return g.kp * error + g.ki * self.integral + g.kd * derivative


def wrap_angle(a_rad: float) -> float:
    return (a_rad + math.pi) % (2.0 * math.pi) - math.pi


def world_to_body(vx_mps: float, vy_mps: float, yaw_rad: float) -> tuple[float, float]:
    """Rotate a field-frame velocity into the robot frame (x forward, y left)."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return c * vx_mps + s * vy_mps, -s * vx_mps + c * vy_mps


def body_to_world(vx_mps: float, vy_mps: float, yaw_rad: float) -> tuple[float, float]:
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return c * vx_mps - s * vy_mps, s * vx_mps + c * vy_mps


class PathTracker:
    """Position loop around a moving reference point, plus the heading loop."""

    def __init__(self, cfg: ControlConfig) -> None:
        self.cfg = cfg
        self.cross = Pid(cfg.cross_track)
        self.along = Pid(cfg.along_track)
        self.heading = Pid(cfg.heading)

    def reset(self) -> None:
        self.cross.reset()
        self.along.reset()
        self.heading.reset()

    def velocity(self, pos: np.ndarray, ref: np.ndarray, ref_vel: np.ndarray, tangent: np.ndarray,
                 dt_s: float) -> np.ndarray:
        """Field-frame velocity [m/s]: feed-forward plus corrections, capped at max speed."""
        err = ref - pos
        t = tangent if np.hypot(*tangent) > 0 else (err / max(np.hypot(*err), 1e-9))
        normal = np.array([-t[1], t[0]])
        e_along, e_cross = float(err @ t), float(err @ normal)
        v = ref_vel + self.along.step(e_along, dt_s) * t + self.cross.step(e_cross, dt_s) * normal
        speed = float(np.hypot(*v))
        return v * (self.cfg.max_speed_mps / speed) if speed > self.cfg.max_speed_mps else v

    def yaw_rate(self, yaw_rad: float, target_yaw_rad: float, dt_s: float) -> float:
        w = self.heading.step(wrap_angle(target_yaw_rad - yaw_rad), dt_s)
        return min(max(w, -self.cfg.max_yaw_rate_radps), self.cfg.max_yaw_rate_radps)


def clearance_to(pos: np.ndarray, other: OtherRobot, robot_radius_m: float) -> float:
    """Gap [m] between our disc and another robot's disc."""
    return float(math.hypot(other[0] - pos[0], other[1] - pos[1]) - other[2] - robot_radius_m)


def limit_near_robots(v: np.ndarray, pos: np.ndarray, others: Sequence[OtherRobot],
                      cfg: ControlConfig,
                      wall: Callable[[], tuple[np.ndarray, float] | None] | None = None) -> np.ndarray:
    """Cap the velocity component toward each robot by the clearance left to it (and, where some robot
    is that near, toward the nearest static obstacle too: ``wall()`` gives the unit vector toward it and
    the speed allowed toward it, or None away from every obstacle)."""
    out = np.array(v, dtype=float)
    slow = cfg.slow_clearance_m
    limits: list[tuple[np.ndarray, float]] = []
    for other in others:
        gap = clearance_to(pos, other, cfg.robot_radius_m)
        if gap >= slow:
            continue
        d = np.array([other[0] - pos[0], other[1] - pos[1]])
        n = float(np.hypot(*d))
        if n <= 1e-9:
            continue
        limits.append((d / n, cfg.speed_toward(gap)))
    if not limits:
        return out
    near_wall = wall() if wall is not None else None
    if near_wall is not None:
        limits.append(near_wall)
    # Cutting the motion toward one robot can turn it toward another (between two robots): project
    # onto each limit in turn until all hold; standing still always does.
    for _ in range(8):
        worst = 0.0
        for u, allowed in limits:
            toward = float(out @ u)
            if toward > allowed + 1e-9:
                worst = max(worst, toward - allowed)
                out -= (toward - allowed) * u
        if worst == 0.0:
            return out
    if any(float(out @ u) > allowed + 1e-6 for u, allowed in limits):
        out[:] = 0.0
    return out


def slew_limit(v: np.ndarray, previous: np.ndarray, max_accel_mps2: float, dt_s: float) -> np.ndarray:
    """Move from the previous command toward v by at most max_accel * dt."""
    dv = np.asarray(v, dtype=float) - previous
    n = float(np.hypot(*dv))
    max_dv = max_accel_mps2 * dt_s
    return previous + dv * (max_dv / n) if n > max_dv else previous + dv
