"""Minimum-jerk timing along a planned polyline.

The path fixes *where*; this fixes *when*: the arc length follows the minimum-jerk quintic
``s(t) = L (10 tau^3 - 15 tau^4 + 6 tau^5)``, ``tau = t / T`` (zero speed and acceleration at both
ends), like the seed's robots. When a re-plan starts while the robot moves, the quintic also
matches the current speed ``v0`` along the new path:
``s(t) = L (10 tau^3 - 15 tau^4 + 6 tau^5) + v0 T (tau - 6 tau^3 + 8 tau^4 - 3 tau^5)``.
The duration T is the shortest that keeps speed and acceleration inside the robot's limits.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from llm_mars.navigation.grid import Point

# Peak |ds/dt| and |d2s/dt2| of the rest-to-rest quintic, as multiples of L/T and L/T^2.
_PEAK_SPEED = 1.875
_PEAK_ACCEL = 10.0 / math.sqrt(3.0)


class TrajectoryError(ValueError):
    """A path that cannot be timed (fewer than one point, or not finite)."""


@dataclass(frozen=True)
class TrajectoryConfig:
    max_speed_mps: float = 0.8  # field.json robot.max_speed_mps
    # Under the navigator's command bound (control.max_command_accel_mps2, 1.2) and the base's 1.5,
    # leaving room for the tracking loop's corrections: a profile braking at the base's limit left
    # the robot behind its reference, and it arrived at 0.38 m/s and ran 3.5 cm past its goal.
    max_accel_mps2: float = 0.9
    stretch_factor: float = 1.03  # duration growth per try when a moving start needs a longer T [-]


class Polyline:
    """A path with arc-length lookups."""

    def __init__(self, points: Sequence[Point]) -> None:
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(pts) == 0 or not np.all(np.isfinite(pts)):
            raise TrajectoryError(f"a path needs at least one finite point, got {points!r}")
        self.points = pts  # (N, 2)
        seg = np.hypot(*np.diff(pts, axis=0).T) if len(pts) > 1 else np.zeros(0)
        self.cum_s = np.concatenate([[0.0], np.cumsum(seg)])  # (N,)
        self.length_m = float(self.cum_s[-1])

    def _segment(self, s_m: float) -> tuple[int, float]:
        s = min(max(s_m, 0.0), self.length_m)
        k = int(np.searchsorted(self.cum_s, s, side="right") - 1)
        k = min(max(k, 0), max(len(self.points) - 2, 0))
        return k, s

    def point_at(self, s_m: float) -> np.ndarray:
        if len(self.points) == 1:
            return self.points[0].copy()
        k, s = self._segment(s_m)
        span = self.cum_s[k + 1] - self.cum_s[k]
        u = 0.0 if span <= 0 else (s - self.cum_s[k]) / span
        return self.points[k] + u * (self.points[k + 1] - self.points[k])

    def tangent_at(self, s_m: float) -> np.ndarray:
        """Unit direction of travel at arc length s (zero for a one-point path)."""
        if len(self.points) == 1 or self.length_m <= 0:
            return np.zeros(2)
        k, _ = self._segment(s_m)
        d = self.points[k + 1] - self.points[k]
        n = math.hypot(d[0], d[1])
        return d / n if n > 0 else np.zeros(2)

    def project(self, p: np.ndarray) -> float:
        """Arc length of the path point nearest to p."""
        if len(self.points) == 1:
            return 0.0
        a, b = self.points[:-1], self.points[1:]
        ab = b - a
        L2 = np.maximum(np.sum(ab * ab, axis=1), 1e-12)
        u = np.clip(np.sum((p - a) * ab, axis=1) / L2, 0.0, 1.0)
        d = np.hypot(*(a + u[:, None] * ab - p).T)
        k = int(np.argmin(d))
        return float(self.cum_s[k] + u[k] * math.sqrt(L2[k]))

    def sub_path(self, s0_m: float, s1_m: float) -> list[Point]:
        """The polyline between two arc lengths, end points included."""
        inner = [tuple(map(float, q)) for q, s in zip(self.points, self.cum_s) if s0_m < s < s1_m]
        return [tuple(map(float, self.point_at(s0_m)))] + inner + [tuple(map(float, self.point_at(s1_m)))]


@dataclass(frozen=True)
class MinJerkProfile:
    """Arc length, speed and acceleration along the path as functions of time."""

    length_m: float
    duration_s: float
    v0_mps: float = 0.0

    def _tau(self, t_s: float) -> float:
        return 1.0 if self.duration_s <= 0 else min(max(t_s / self.duration_s, 0.0), 1.0)

    def s(self, t_s: float) -> float:
        u, T = self._tau(t_s), self.duration_s
        rest = self.length_m * (10 * u**3 - 15 * u**4 + 6 * u**5)
        return rest + self.v0_mps * T * (u - 6 * u**3 + 8 * u**4 - 3 * u**5)

    def v(self, t_s: float) -> float:
        if self.duration_s <= 0:
            return 0.0
        u, T = self._tau(t_s), self.duration_s
        rest = self.length_m / T * (30 * u**2 - 60 * u**3 + 30 * u**4)
        return rest + self.v0_mps * (1 - 18 * u**2 + 32 * u**3 - 15 * u**4)

    def a(self, t_s: float) -> float:
        if self.duration_s <= 0:
            return 0.0
        u, T = self._tau(t_s), self.duration_s
        rest = self.length_m / T**2 * (60 * u - 180 * u**2 + 120 * u**3)
        return rest + self.v0_mps / T * (-36 * u + 96 * u**2 - 60 * u**3)


def rest_to_rest_duration(length_m: float, cfg: TrajectoryConfig) -> float:
    """Shortest T of the rest-to-rest quintic within the speed and acceleration limits."""
    if length_m <= 0:
        return 0.0
    by_speed = _PEAK_SPEED * length_m / cfg.max_speed_mps
    by_accel = math.sqrt(_PEAK_ACCEL * length_m / cfg.max_accel_mps2)
    return max(by_speed, by_accel)


def _fits(profile: MinJerkProfile, cfg: TrajectoryConfig) -> bool:
    ts = np.linspace(0.0, profile.duration_s, 65)
    v = np.array([profile.v(t) for t in ts])
    a = np.array([profile.a(t) for t in ts])
    tol = 1e-9
    speed_ok = v.min() >= -tol and v.max() <= cfg.max_speed_mps + tol
    return bool(speed_ok and np.abs(a).max() <= cfg.max_accel_mps2 + tol)


def min_jerk_profile(length_m: float, cfg: TrajectoryConfig = TrajectoryConfig(),
                     v0_mps: float = 0.0) -> MinJerkProfile:
    """The minimum-jerk profile over ``length_m``, stretched in time until it respects the limits.

    A start speed ``v0_mps`` (clipped to [0, max speed]) is matched when some duration allows it
    (not for a very short path entered fast: then the profile starts from rest and the robot's
    own limits absorb the difference).
    """
    if not math.isfinite(length_m) or length_m < 0:
        raise TrajectoryError(f"path length must be finite and >= 0, got {length_m}")
    v0 = min(max(v0_mps, 0.0), cfg.max_speed_mps)
    T0 = rest_to_rest_duration(length_m, cfg)
    if v0 <= 1e-6 or length_m <= 0:
        return MinJerkProfile(length_m, T0)
    # A moving start may allow a shorter T than rest-to-rest; try from a bit below and stretch.
    T = max(0.5 * T0, 1e-3)
    for _ in range(80):
        cand = MinJerkProfile(length_m, T, v0)
        if _fits(cand, cfg):
            return cand
        T *= cfg.stretch_factor
    return MinJerkProfile(length_m, T0)
