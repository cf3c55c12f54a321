"""Safety of a match: which of our robots' collisions were our robot's doing.

Every CollisionDetected of one of our robots is judged from the ground truth just before the
contact (the simulator stops a robot on contact, so the truth *at* the contact says nothing): our
robot's true velocity over the last ``window_ns`` before the contact, projected on the direction
from its centre to the obstacle (the other robot's centre, the nearest point of a support, the
border's outward normal). Moving toward the obstacle faster than ``approach_mps`` means our robot
drove into it; slower (standing, sliding along, backing off) means it was hit or brushed.

A pure fold over the log's records (TruthPose and CollisionDetected): no clock, no I/O.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Iterable

from ..field import Field, load_field
from ..msgs.foxglove import TruthPose
from ..msgs.world import CollisionDetected
from ..names import OUR_ROBOTS
from ..record import Record



@dataclass(frozen=True)
class SafetyConfig:
    window_ns: int = 100_000_000  # truth samples this long before the contact give the velocity
    approach_mps: float = 0.05  # speed toward the obstacle above which our robot drove into it


@dataclass(frozen=True)
class Collision:
    t_ns: int
    robot: str
    other: str  # another robot, "border" or a support
    x_m: float
    y_m: float
    approach_mps: float  # our robot's speed toward the obstacle just before the contact
    ours_at_fault: bool
    # The blame could not be told (too few truth samples before the contact, or no direction to the
    # obstacle): reported as such, never counted as "not ours".
    undecided: bool = False


def _direction(field: Field, x: float, y: float, other: str,
               truth: dict[str, deque[tuple[int, float, float]]]) -> tuple[float, float] | None:
    """Unit vector from (x, y) toward the obstacle, or None if it cannot be told."""
    if other == "border":
        gaps = [(x, (-1.0, 0.0)), (field.width_m - x, (1.0, 0.0)), (y, (0.0, -1.0)), (field.length_m - y, (0.0, 1.0))]
        return min(gaps, key=lambda g: g[0])[1]
    if other in field.supports:
        spec = field.supports[other]
        cx, cy = (float(v) for v in spec["xy"])
        hx, hy = (float(v) / 2.0 for v in spec["size_m"])
        qx, qy = min(max(x, cx - hx), cx + hx), min(max(y, cy - hy), cy + hy)
    elif truth.get(other):
        _, qx, qy = truth[other][-1]
    else:
        return None
    dx, dy = qx - x, qy - y
    n = math.hypot(dx, dy)
    return (dx / n, dy / n) if n > 1e-9 else None


def judge_collisions(records: Iterable[Record], field: Field | None = None, ours: tuple[str, ...] = OUR_ROBOTS,
                     config: SafetyConfig = SafetyConfig()) -> list[Collision]:
    """Our robots' collisions in a match's records, each judged (see the module docstring)."""
    f = field if field is not None else load_field()
    keep_ns = 2 * config.window_ns
    truth: dict[str, deque[tuple[int, float, float]]] = {}
    out: list[Collision] = []
    for record in records:
        event = record.event
        if isinstance(event, TruthPose) and record.robot is not None:
            t = event.stamp_ns()
            x, y, _ = event.xy_yaw()
            hist = truth.setdefault(record.robot, deque())
            hist.append((t, x, y))
            while hist and hist[0][0] < t - keep_ns:
                hist.popleft()
        elif isinstance(event, CollisionDetected) and event.robot in ours:
            t = event.t_ns
            before = [s for s in truth.get(event.robot, ()) if s[0] < t]
            # the contact step may already be in the last sample: use the samples before it
            window = [s for s in before if s[0] >= t - config.window_ns - 1]
            approach = 0.0
            undecided = True
            if len(window) >= 2:
                (t0, x0, y0), (t1, x1, y1) = window[0], window[-1]
                u = _direction(f, x1, y1, event.other, truth)
                if u is not None and t1 > t0:
                    dt = (t1 - t0) / 1e9
                    approach = ((x1 - x0) * u[0] + (y1 - y0) * u[1]) / dt
                    undecided = False
            out.append(Collision(t, event.robot, event.other, event.x_m, event.y_m, approach,
                                 not undecided and approach > config.approach_mps, undecided))
    return out
