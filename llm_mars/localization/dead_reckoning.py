"""Dead reckoning: the odometry-only pose estimate, as a consumer of the log.

It integrates ``/{robot}/odom`` from each robot's start pose and publishes
``/{robot}/pose_estimate`` at every reading. It is the baseline localization
must beat (it drifts without bound), and a small, exact consumer for replay
tests and benchmarks: no randomness, a few lines of arithmetic per record.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..field import load_field
from ..msgs.base import OUR_ROBOTS, Event
from ..msgs.foxglove import Pose, PoseEstimated, Timestamp
from ..msgs.run import RunStarted, Team
from ..msgs.sensors import WheelOdometry
from ..record import Record

Pose2 = tuple[float, float, float]  # x_m, y_m, yaw_rad in the field frame


def start_pose(robot: str, team: Team) -> Pose2:
    """Centre of the robot's start plate and its start heading (given for blue, mirrored about x = 1 for green)."""
    field_ = load_field()
    spec = field_.raw["robots"].get(robot)
    if spec is None:
        raise ValueError(f"robot {robot!r} is not in field.json 'robots' (known: {sorted(field_.raw['robots'])})")
    x, y = field_.position(f"plate_{int(spec['start_plate'])}", team)
    yaw = float(spec["start_yaw_rad"])
    if team == "green":
        yaw = math.pi - yaw
    return x, y, math.atan2(math.sin(yaw), math.cos(yaw))


def integrate(pose: Pose2, dx_m: float, dy_m: float, dyaw_rad: float) -> Pose2:
    """Compose a body-frame displacement onto a field pose (displacement taken at the mid heading)."""
    x, y, yaw = pose
    mid = yaw + 0.5 * dyaw_rad
    c, s = math.cos(mid), math.sin(mid)
    new_yaw = yaw + dyaw_rad
    return x + c * dx_m - s * dy_m, y + s * dx_m + c * dy_m, math.atan2(math.sin(new_yaw), math.cos(new_yaw))


@dataclass(frozen=True)
class DeadReckoningConfig:
    gain: float = 1.0  # scale applied to the odometry's translation (1.0: trust the encoders)
    robots: tuple[str, ...] = OUR_ROBOTS


class DeadReckoningConsumer:
    """Consumer (consumers.Consumer): state is {robot: (x_m, y_m, yaw_rad)}, replaced, never mutated."""

    name = "dead_reckoning"
    derived_topics: tuple[str, ...] = (PoseEstimated.TOPIC,)
    input_topics: tuple[str, ...] = (WheelOdometry.TOPIC,)  # optional: lets a replay decode only these

    def __init__(self, config: DeadReckoningConfig | None = None) -> None:
        self.config = config or DeadReckoningConfig()

    def initial(self, run: RunStarted) -> dict[str, Pose2]:
        return {robot: start_pose(robot, run.team) for robot in self.config.robots}

    def step(self, state: dict[str, Pose2], record: Record) -> tuple[dict[str, Pose2], list[tuple[Event, str | None]]]:
        odom = record.event
        if not isinstance(odom, WheelOdometry) or odom.robot not in state:
            return state, []
        g = self.config.gain
        pose = integrate(state[odom.robot], g * odom.dx_m, g * odom.dy_m, odom.dyaw_rad)
        new_state = dict(state)
        new_state[odom.robot] = pose
        estimate = PoseEstimated(timestamp=Timestamp.from_ns(odom.t_ns), frame_id="field", pose=Pose.planar(*pose))
        return new_state, [(estimate, odom.robot)]
