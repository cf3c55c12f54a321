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

import numpy as np

from . import kernels

Pose2 = tuple[float, float, float]  # (x_m, y_m, yaw_rad)


def compose(a: Pose2, b: Pose2) -> Pose2:
    """``a (+) b``: the pose b, given in frame a, expressed in a's parent frame."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def inverse(a: Pose2) -> Pose2:
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-(c * a[0] + s * a[1]), s * a[0] - c * a[1], -a[2])


class OdometryHistory:
    """The increments of the last ``horizon_ns``; the newest one ends at ``t_last_ns``.

    Kept in arrays (oldest first, the live ones at ``[first, end)``), which the compiled
    ``kernels.poses_at`` walks: each scan asks where the robot was at each of its beacon beams."""

    def __init__(self, horizon_ns: int, capacity: int = 64) -> None:
        if horizon_ns <= 0:
            raise ValueError(f"OdometryHistory horizon must be positive, got {horizon_ns} ns")
        self.horizon_ns = horizon_ns
        self._t_start = np.empty(capacity, dtype=np.int64)
        self._t_end = np.empty(capacity, dtype=np.int64)
        self._delta = np.empty((capacity, 3))  # body-frame motion over the increment, in its start frame
        self._first = self._end = 0

    def __len__(self) -> int:
        return self._end - self._first

    @property
    def t_last_ns(self) -> int | None:
        return int(self._t_end[self._end - 1]) if self._end > self._first else None

    def append(self, t_start_ns: int, t_end_ns: int, delta: Pose2) -> None:
        if t_end_ns <= t_start_ns:
            raise ValueError(f"odometry increment must span positive time, got {t_start_ns}..{t_end_ns} ns")
        if self._end == self._t_end.shape[0]:
            self._make_room()
        i = self._end
        self._t_start[i], self._t_end[i], self._delta[i] = t_start_ns, t_end_ns, delta
        self._end = i + 1
        oldest_kept = t_end_ns - self.horizon_ns
        while self._t_end[self._first] < oldest_kept:
            self._first += 1

    def _make_room(self) -> None:
        """Move the live increments to the front; grow the arrays if they are mostly live."""
        n = self._end - self._first
        cap = self._t_end.shape[0]
        if n > cap // 2:
            cap *= 2
        live = slice(self._first, self._end)
        t_start, t_end, delta = self._t_start[live].copy(), self._t_end[live].copy(), self._delta[live].copy()
        self._t_start = np.empty(cap, dtype=np.int64)
        self._t_end = np.empty(cap, dtype=np.int64)
        self._delta = np.empty((cap, 3))
        self._t_start[:n], self._t_end[:n], self._delta[:n] = t_start, t_end, delta
        self._first, self._end = 0, n

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, int]:
        """(t_start, t_end, delta, first, end): the live increments are ``[first, end)`` (compiled callers)."""
        return self._t_start, self._t_end, self._delta, self._first, self._end

    def pose_at(self, t_ns: int) -> Pose2 | None:
        """The body's pose at ``t_ns`` in the body frame at ``t_last_ns``; None if older than the memory.

        A time after the newest reading is extrapolated at the newest increment's rate."""
        x, y, yaw = self.poses_at(np.array([t_ns], dtype=np.int64))[0]
        return None if math.isnan(x) else (float(x), float(y), float(yaw))

    def poses_at(self, t_ns: np.ndarray) -> np.ndarray:
        """``pose_at`` for many times at once, ``(K, 3)``; rows older than the memory are NaN.

        Walks back only as far as the oldest time asked for (a scan needs ~4 increments)."""
        return kernels.poses_at(np.asarray(t_ns, dtype=np.int64), *self.arrays())
