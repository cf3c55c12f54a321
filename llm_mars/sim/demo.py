"""A scripted demo match: both robots run a fixed plan until trees drive them.

The robots do not read the truth: each integrates its own wheel odometry from its
known start pose (dead reckoning) and a straight-line go-to controller, a
STAND-IN for the navigation stage (no planning, no obstacle avoidance), drives
it. Drift shows: late tasks may fail with "not at <place>", as they would.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

from ..msgs.base import Event
from ..msgs.run import RunStarted
from ..msgs.sensors import WheelOdometry
from ..record import EventSink
from .config import SimConfig
from .mechanisms import ActionHandle
from .simulation import Simulation

Step = tuple  # ("go", place) | ("go_xy", x, y) | ("act", name, params)

PLANS: dict[str, list[Step]] = {
    "black_samurai": [
        ("go", "stack_pink_3"), ("act", "take_stack", {"stack": "stack_pink_3"}),
        ("go", "stack_yellow_3"), ("act", "take_stack", {"stack": "stack_yellow_3"}),
        ("go", "stack_brown_3"), ("act", "take_stack", {"stack": "stack_brown_3"}),
        ("act", "restack", {}),
        ("go", "plate_5"), ("act", "place_cake", {"plate": "plate_5"}),
        ("act", "place_cake", {"plate": "plate_5"}), ("act", "place_cake", {"plate": "plate_5"}),
        ("go", "support_north"), ("act", "collect_cherries", {"support": "support_north", "count": 10}),
        ("go", "plate_5"), ("act", "drop_cherry", {"plate": "plate_5"}),
        ("act", "drop_cherry", {"plate": "plate_5"}), ("act", "drop_cherry", {"plate": "plate_5"}),
        ("go", "basket"), ("act", "fill_basket", {}),
        ("act", "funny_action", {}), ("announce",),
    ],
    "orange_shogun": [
        ("go", "stack_yellow_1"), ("act", "take_stack", {"stack": "stack_yellow_1"}),
        ("go", "stack_pink_1"), ("act", "take_stack", {"stack": "stack_pink_1"}),
        ("go", "stack_brown_1"), ("act", "take_stack", {"stack": "stack_brown_1"}),
        ("act", "restack", {}),
        ("go", "plate_3"), ("act", "place_cake", {"plate": "plate_3"}),
        ("act", "place_cake", {"plate": "plate_3"}), ("act", "place_cake", {"plate": "plate_3"}),
        ("go", "support_blue"), ("act", "collect_cherries", {"support": "support_blue", "count": 4}),
        ("go", "plate_3"), ("act", "drop_cherry", {"plate": "plate_3"}),
        ("act", "drop_cherry", {"plate": "plate_3"}), ("act", "drop_cherry", {"plate": "plate_3"}),
        ("go_xy", 0.5, 2.45),  # into the home zone, beside black_samurai
    ],
}
END_ZONE_POINTS = 15  # what the robots expect to earn by being home at the end


@dataclass
class DeadReckoning:
    """Integrates WheelOdometry (body frame at the previous reading) from a known start pose."""

    x_m: float
    y_m: float
    yaw_rad: float

    def update(self, odom: WheelOdometry) -> None:
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        self.x_m += c * odom.dx_m - s * odom.dy_m
        self.y_m += s * odom.dx_m + c * odom.dy_m
        self.yaw_rad = math.atan2(math.sin(self.yaw_rad + odom.dyaw_rad), math.cos(self.yaw_rad + odom.dyaw_rad))

    @property
    def pose(self) -> tuple[float, float, float]:
        return self.x_m, self.y_m, self.yaw_rad


@dataclass(frozen=True)
class StraightLineController:
    """STAND-IN for the navigation stage: drive straight at the goal, slow down before it."""

    max_speed_mps: float = 0.6
    max_decel_mps2: float = 1.2
    arrive_m: float = 0.01

    def command(self, est: tuple[float, float, float], goal: tuple[float, float]) -> tuple[float, float, float, bool]:
        ex, ey = goal[0] - est[0], goal[1] - est[1]
        d = math.hypot(ex, ey)
        if d < self.arrive_m:
            return 0.0, 0.0, 0.0, True
        v = min(self.max_speed_mps, math.sqrt(2.0 * self.max_decel_mps2 * d), 3.0 * d)
        wx, wy = ex / d * v, ey / d * v
        c, s = math.cos(est[2]), math.sin(est[2])
        return c * wx + s * wy, -s * wx + c * wy, 0.0, False


class _OdometryTap:
    """Passes every event on, and feeds our robots' odometry to their dead reckoning."""

    def __init__(self, sink: EventSink, estimators: dict[str, DeadReckoning]) -> None:
        self.sink, self.estimators = sink, estimators
        write_shot = getattr(sink, "write_shot", None)
        if write_shot is not None:  # frames and scans steer nothing here: they may go on to be made later
            self.write_shot = write_shot

    def write(self, event: Event, robot: str | None = None) -> None:
        self.sink.write(event, robot)
        if isinstance(event, WheelOdometry) and event.robot in self.estimators:
            self.estimators[event.robot].update(event)


@dataclass
class ScriptedRobot:
    robot: str
    plan: list[Step]
    estimate: DeadReckoning
    controller: StraightLineController = field(default_factory=StraightLineController)
    index: int = 0
    retried: bool = False
    started: ActionHandle | None = None

    def tick(self, sim: Simulation) -> None:
        if self.index >= len(self.plan):
            sim.set_velocity(self.robot, 0.0, 0.0, 0.0)
            return
        step = self.plan[self.index]
        if step[0] in ("go", "go_xy"):
            goal = sim.field.position(step[1], sim.team) if step[0] == "go" else (step[1], step[2])
            vx, vy, wz, arrived = self.controller.command(self.estimate.pose, goal)
            sim.set_velocity(self.robot, vx, vy, wz)
            if arrived:
                self.index += 1
            return
        handle = sim.action(self.robot)
        if handle is not None and handle.status == "running":
            return
        if handle is not None and self.started is handle:
            # retry once when a seeded slip made it fail, then move on
            if handle.status == "failed" and not self.retried:
                self.retried = True
            else:
                self.index += 1
                self.retried = False
                self.started = None
                return self.tick(sim)
        if step[0] == "announce":
            params = {"estimate": sim.score_estimate(sim.team) + END_ZONE_POINTS}
            self.started = sim.start_action(self.robot, "announce_score", **params)
        else:
            self.started = sim.start_action(self.robot, step[1], **step[2])


def run_demo_match(seed: int, opponents: str, sink: EventSink, config: SimConfig | None = None,
                   run_id: str | None = None, render_ahead: bool = False) -> dict[str, int]:
    """Play a full scripted match into ``sink`` (RunStarted first); returns team -> final score.

    ``render_ahead``: camera frames are drawn and LiDAR scans computed in a worker process while
    the match goes on (``SensorPipeline``), for a sink that steers nothing (a log): the same events
    in the same order, all written by the time this returns. The robots read their odometry as it
    comes either way.
    """
    cfg = config or SimConfig(seed=seed, opponents=opponents)  # type: ignore[arg-type]
    if config is not None and (config.seed != seed or config.opponents != opponents):
        raise ValueError("run_demo_match: config.seed/opponents disagree with the seed/opponents arguments")
    if render_ahead and os.name == "posix":  # the worker's pipes are polled with select
        from .sensor_pipeline import SensorPipeline

        with SensorPipeline(sink) as ahead:
            return _play_demo_match(seed, opponents, ahead, cfg, run_id)
    return _play_demo_match(seed, opponents, sink, cfg, run_id)


def _play_demo_match(seed: int, opponents: str, sink: EventSink, cfg: SimConfig, run_id: str | None) -> dict[str, int]:
    import importlib.metadata as md

    try:
        version = md.version("llm-mars")
    except md.PackageNotFoundError:
        version = "0+unknown"
    sink.write(RunStarted(t_ns=0, run_id=run_id or f"demo-{seed}-{opponents}", seed=seed, team=cfg.team,
                          opponents=opponents, config={"driver": "demo", "sim": cfg.to_dict()},
                          package_version=version))
    estimators: dict[str, DeadReckoning] = {}
    sim = Simulation(cfg, _OdometryTap(sink, estimators))
    drivers = []
    for name, plan in PLANS.items():
        estimators[name] = DeadReckoning(*sim.truth_pose(name))  # the known start pose, nothing later
        drivers.append(ScriptedRobot(name, plan, estimators[name]))
    while not sim.finished:
        for d in drivers:
            d.tick(sim)
        sim.step()
    return sim.end()
