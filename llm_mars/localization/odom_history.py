"""A short memory of wheel-odometry increments, to move observations taken in the past to the present.

Two sensors see the world at a time other than the filter's: a LiDAR beam is
taken up to one turn (0.1 s) before the scan's stamp, and a camera detection is
about 100 ms old when it arrives. The filter's particles are at the time of the
latest odometry reading; ``pose_at(t)`` says where the robot's body was at time
``t`` in the body frame of that latest reading, so an observation made at ``t``
can be re-expressed as if made now.
"""
from __future__ import annotations

import math
from collections import deque
from typing import NamedTuple

import numpy as np

Pose2 = tuple[float, float, float]  # (x_m, y_m, yaw_rad)

IDENTITY: Pose2 = (0.0, 0.0, 0.0)


def compose(a: Pose2, b: Pose2) -> Pose2:
    """``a (+) b``: the pose b, given in frame a, expressed in a's parent frame."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def inverse(a: Pose2) -> Pose2:
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-(c * a[0] + s * a[1]), s * a[0] - c * a[1], -a[2])


def scaled(d: Pose2, f: float) -> Pose2:
    """A fraction of an increment (linear: increments are a few millimetres)."""
    return (d[0] * f, d[1] * f, d[2] * f)


class Increment(NamedTuple):
    t_start_ns: int
    t_end_ns: int
    delta: Pose2  # body-frame motion from t_start to t_end, in the body frame at t_start


class OdometryHistory:
    """The increments of the last ``horizon_ns``; the newest one ends at ``t_last_ns``."""

    def __init__(self, horizon_ns: int) -> None:
        if horizon_ns <= 0:
            raise ValueError(f"OdometryHistory horizon must be positive, got {horizon_ns} ns")
        self.horizon_ns = horizon_ns
        self._items: deque[Increment] = deque()

    @property
    def t_last_ns(self) -> int | None:
        return self._items[-1].t_end_ns if self._items else None

    def append(self, t_start_ns: int, t_end_ns: int, delta: Pose2) -> None:
        if t_end_ns <= t_start_ns:
            raise ValueError(f"odometry increment must span positive time, got {t_start_ns}..{t_end_ns} ns")
        self._items.append(Increment(t_start_ns, t_end_ns, delta))
        while self._items and self._items[0].t_end_ns < t_end_ns - self.horizon_ns:
            self._items.popleft()

    def pose_at(self, t_ns: int) -> Pose2 | None:
        """The body's pose at ``t_ns`` in the body frame at ``t_last_ns``; None if older than the memory.

        A time after the newest reading is extrapolated at the newest increment's rate."""
        if not self._items:
            return None
        last = self._items[-1]
        if t_ns >= last.t_end_ns:
            f = (t_ns - last.t_end_ns) / (last.t_end_ns - last.t_start_ns)
            return scaled(last.delta, f)
        pose = IDENTITY  # body at the end of the increment being walked, in the newest body frame
        for inc in reversed(self._items):
            start = compose(pose, inverse(inc.delta))  # body at inc.t_start_ns
            if t_ns >= inc.t_start_ns:
                f = (t_ns - inc.t_start_ns) / (inc.t_end_ns - inc.t_start_ns)
                return compose(start, scaled(inc.delta, f))
            pose = start
        return None

    def poses_at(self, t_ns: np.ndarray) -> np.ndarray:
        """``pose_at`` for many times at once, ``(K, 3)``; rows older than the memory are NaN.

        Walks back only as far as the oldest time asked for (a scan needs ~4 increments)."""
        out = np.full((t_ns.shape[0], 3), np.nan)
        if not self._items or t_ns.size == 0:
            return out
        last = self._items[-1]
        ahead = t_ns >= last.t_end_ns
        if ahead.any():
            f = (t_ns[ahead] - last.t_end_ns) / (last.t_end_ns - last.t_start_ns)
            out[ahead] = f[:, None] * np.asarray(last.delta)
        oldest = int(t_ns.min())
        pose = IDENTITY
        starts_t: list[int] = []
        ends_t: list[int] = []
        starts: list[Pose2] = []
        deltas: list[Pose2] = []
        for inc in reversed(self._items):
            start = compose(pose, inverse(inc.delta))
            starts_t.append(inc.t_start_ns)
            ends_t.append(inc.t_end_ns)
            starts.append(start)
            deltas.append(inc.delta)
            pose = start
            if inc.t_start_ns <= oldest:
                break
        # Knots run newest to oldest; flip so that searchsorted sees ascending start times.
        t0 = np.asarray(starts_t[::-1], dtype=np.int64)
        t1 = np.asarray(ends_t[::-1], dtype=np.int64)
        p0 = np.asarray(starts[::-1])
        dd = np.asarray(deltas[::-1])
        inside = ~ahead & (t_ns >= t0[0])
        if inside.any():
            tq = t_ns[inside]
            k = np.searchsorted(t0, tq, side="right") - 1
            f = ((tq - t0[k]) / (t1[k] - t0[k]))[:, None]
            part = dd[k] * f  # (K, 3) fraction of the increment
            c, s = np.cos(p0[k, 2]), np.sin(p0[k, 2])
            out_inside = np.empty((tq.shape[0], 3))
            out_inside[:, 0] = p0[k, 0] + c * part[:, 0] - s * part[:, 1]
            out_inside[:, 1] = p0[k, 1] + s * part[:, 0] + c * part[:, 1]
            out_inside[:, 2] = p0[k, 2] + part[:, 2]
            out[inside] = out_inside
        return out
