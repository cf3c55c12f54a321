"""What the synthetic generators share: the order their events are logged in, and the events more than
one of them writes.

A generator adds events in the order it makes them; ``Timeline`` gives them back in log-time order.
Events at the same instant come by rank (a generator's fixed order of topics at one instant, 0 when it
has none), then in the order they were added.

Not shared, on purpose: each generator starts its robots at the start pose of the consumer it feeds
(localization.consumer, qa.context, localization.dead_reckoning), and these mirror green's heading in
different float steps, so they differ in the last bit; and the odometry increment of sensors.py is
taken in the robot's frame at the start of a reading (the particle filter's motion model), that of
match_log.py at the mid heading (what dead reckoning integrates).
"""
from __future__ import annotations

import math

from ..msgs.base import Event
from ..msgs.foxglove import LaserScan, Pose, Timestamp, TruthPose
from ..msgs.run import RunStarted, Team
from ..msgs.sensors import WheelOdometry
from ..record import Record, make_record


class Timeline:
    """An event sink that sorts: events added in any order, read back in log-time order."""

    def __init__(self) -> None:
        self._entries: list[tuple[int, int, int, Event, str | None]] = []  # (t_ns, rank, order added, ...)

    def add(self, event: Event, robot: str | None = None, rank: int = 0) -> None:
        self._entries.append((event.stamp_ns(), rank, len(self._entries), event, robot))

    def write(self, event: Event, robot: str | None = None) -> None:
        """``record.EventSink``: rank 0."""
        self.add(event, robot)

    def events(self) -> list[tuple[Event, str | None]]:
        """(event, the robot it was added with) in log-time order."""
        return [(event, robot) for *_, event, robot in sorted(self._entries, key=lambda e: e[:3])]

    def records(self) -> list[Record]:
        return [make_record(event, robot) for event, robot in self.events()]


def run_started(seed: int, team: Team, opponents: str, duration_s: float,
                run_id: str | None = None) -> RunStarted:
    """A synthetic run's first event, marked synthetic in its config and package version."""
    return RunStarted(t_ns=0, run_id=run_id or f"synthetic-{seed}", seed=seed, team=team, opponents=opponents,
                      config={"synthetic": True, "duration_s": duration_s}, package_version="synthetic")


def truth_pose(t_ns: int, pose: tuple[float, float, float]) -> TruthPose:
    """Where a robot really is, (x_m, y_m, yaw_rad) in the field frame."""
    return TruthPose(timestamp=Timestamp.from_ns(t_ns), frame_id="field", pose=Pose.planar(*pose))


def wheel_odometry(t_ns: int, robot: str, dx_m: float, dy_m: float, dyaw_rad: float,
                   period_s: float) -> WheelOdometry:
    """One odometry reading: a body-frame increment over ``period_s``, and its mean velocities."""
    return WheelOdometry(t_ns=t_ns, robot=robot, dx_m=dx_m, dy_m=dy_m, dyaw_rad=dyaw_rad,
                         vx_mps=dx_m / period_s, vy_mps=dy_m / period_s, wz_radps=dyaw_rad / period_s)


def laser_scan(t_ns: int, robot: str, ranges: list[float], intensities: list[float]) -> LaserScan:
    """A full turn of the robot's LiDAR, stamped at its end: beam i at 2 pi i / n in the laser frame."""
    n = len(ranges)
    return LaserScan(timestamp=Timestamp.from_ns(t_ns), frame_id=f"{robot}/laser",
                     pose=Pose.planar(0.0, 0.0, 0.0), start_angle=0.0, end_angle=2.0 * math.pi * (n - 1) / n,
                     ranges=ranges, intensities=intensities)
