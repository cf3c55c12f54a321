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
