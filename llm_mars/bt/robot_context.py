"""RobotContext bound to the simulation and a Navigator, and a match played by behaviour trees.

``SimRobotContext`` is what the robot nodes (bt/actions.py) see of one of our robots: the
navigator drives it (``drive()`` every 10 ms world step), mechanisms and queries go to the
Simulation, claims to the simulation's team claims. ``play_match`` is the example wiring:
one document with a tree per robot, ticked at 10 Hz on simulation time, transitions and
ticks logged as NodeTransitioned/TreeTicked.

Pose estimates come from a callable per robot; the example uses dead reckoning on the wheel
odometry (sim.demo.DeadReckoning) until the localization stage is wired in live. Obstacles
for the navigator: the teammate's estimate, and the opponents' true poses as a STAND-IN for
the camera detections (perception) -- replace ``others`` when those are available live.
"""
from __future__ import annotations

from typing import Any, Callable

import numpy as np

from ..log.record import EventSink
from ..msgs.base import Event
from ..msgs.sensors import WheelOdometry
from ..navigation.navigator import Navigator, NavigatorConfig
from ..sim.demo import END_ZONE_POINTS, DeadReckoning
from ..sim.simulation import Simulation
from .actions import ActionHandleLike, robot_factory
from .observe import EventEmitter
from .runtime import Tree

Pose = tuple[float, float, float]
NAV_STAGE_ID = 501  # this module's navigators: default_rng([seed, NAV_STAGE_ID, robot index])
TICK_PERIOD_NS = 100_000_000  # trees tick at 10 Hz


class SimRobotContext:
    def __init__(self, sim: Simulation, robot: str, navigator: Navigator, pose_fn: Callable[[], Pose],
                 others_fn: Callable[[], list[tuple[float, float, float]]]) -> None:
        self.sim = sim
        self.robot = robot
        self.team = sim.team
        self.field = sim.field
        self.navigator = navigator
        self._pose_fn = pose_fn
        self._others_fn = others_fn
        self._goal: tuple[float, float, float | None] | None = None
        self._nav: tuple[str, str | None] = ("running", None)

    # --- motion ---------------------------------------------------------------------------------
    def pose(self) -> Pose:
        return self._pose_fn()

    def navigate_to(self, x_m: float, y_m: float, yaw_rad: float | None) -> tuple[str, str | None]:
        goal = (x_m, y_m, yaw_rad)
        if goal != self._goal:
            self._goal = goal
            self.navigator.set_goal(x_m, y_m, yaw_rad, self.sim.now_ns)
            self._nav = ("running", None)
        return self._nav

    def drive(self) -> None:
        """One navigator step toward the current goal; call before every sim.step()."""
        if self._goal is None or self._nav[0] != "running":
            return
        cmd = self.navigator.step(self.pose(), self._others_fn(), self.sim.now_ns)
        self.sim.set_velocity(self.robot, cmd.vx_mps, cmd.vy_mps, cmd.wz_radps)
        self._nav = (cmd.status, cmd.reason)
        if cmd.status != "running":
            self.sim.set_velocity(self.robot, 0.0, 0.0, 0.0)

    def stop(self) -> None:
        self.navigator.cancel()
        self._goal = None
        self._nav = ("running", None)
        self.sim.set_velocity(self.robot, 0.0, 0.0, 0.0)

    # --- mechanisms -----------------------------------------------------------------------------
    def start_action(self, name: str, params: dict[str, Any]) -> ActionHandleLike:
        if name == "announce_score" and int(params.get("estimate", -1)) < 0:
            # The robot's own estimate: points earned so far plus the end zone it is about to score.
            params = {"estimate": self.sim.score_estimate(self.team) + END_ZONE_POINTS}
        return self.sim.start_action(self.robot, name, **params)

    def halt_action(self) -> None:
        self.sim.halt_action(self.robot)

    # --- queries --------------------------------------------------------------------------------
    def held_layers(self) -> list[list[str]]:
        return self.sim.held_layers(self.robot)

    def held_cherries(self) -> int:
        return self.sim.held_cherries(self.robot)

    def time_left_s(self) -> float:
        return self.sim.time_left_s()

    def stack_remaining(self, stack: str) -> int:
        return self.sim.stack_remaining(stack)

    def support_remaining(self, support: str) -> int:
        return self.sim.support_remaining(support)

    def available_stacks(self, color: str) -> list[str]:
        return self.sim.available_stacks(color)

    def plate_cakes(self, plate: str) -> list[tuple[str, tuple[str, ...], bool]]:
        return self.sim.plate_cakes(plate, self.team)

    def claim(self, element: str) -> bool:
        return self.sim.claim(self.robot, element)

    def release(self, element: str | None = None) -> None:
        self.sim.release(self.robot, element)

    def claimed_by(self, element: str) -> str | None:
        return self.sim.claimed_by(element)


class _OdometryTap:
    """Passes every event on and feeds our robots' wheel odometry to their dead reckoning."""

    def __init__(self, sink: EventSink, estimators: dict[str, DeadReckoning]) -> None:
        self.sink, self.estimators = sink, estimators

    def write(self, event: Event, robot: str | None = None) -> None:
        self.sink.write(event, robot)
        if isinstance(event, WheelOdometry) and event.robot in self.estimators:
            self.estimators[event.robot].update(event)


def play_match(sim_factory: Callable[[EventSink], Simulation], document_xml: str, sink: EventSink,
               seed: int, nav_config: NavigatorConfig = NavigatorConfig()) -> tuple[dict[str, int], dict[str, Tree]]:
    """Play a match: each of our robots runs the tree of its name in ``document_xml``.

    ``sim_factory(sink)`` builds the Simulation writing into the given sink (so odometry can be
    tapped). Returns (team -> final score, robot -> tree). The match ends at time up, or when
    every tree completed ("all_trees_done").
    """
    estimators: dict[str, DeadReckoning] = {}
    sim = sim_factory(_OdometryTap(sink, estimators))
    ours = list(sim.our_robots)
    contexts: dict[str, SimRobotContext] = {}
    trees: dict[str, Tree] = {}
    for i, name in enumerate(ours):
        estimators[name] = DeadReckoning(*sim.truth_pose(name))  # the known start pose, nothing later
        mates = [m for m in ours if m != name]
        radius = float(sim.field.robot["radius_m"])

        def others(mates: list[str] = mates) -> list[tuple[float, float, float]]:
            near = [(estimators[m].x_m, estimators[m].y_m, radius) for m in mates]
            near += [(*sim.truth_pose(o)[:2], radius) for o in sim.robots if o not in ours]  # STAND-IN
            return near

        nav = Navigator(nav_config, np.random.default_rng([seed, NAV_STAGE_ID, i]), sim.field)
        ctx = SimRobotContext(sim, name, nav, (lambda e=estimators[name]: e.pose), others)
        contexts[name] = ctx
        factory = robot_factory(ctx)
        factory.register_tree_from_text(document_xml)
        tree = factory.create_tree(name, clock=lambda: sim.now_ns)
        tree.add_observer(EventEmitter(sink, name))
        trees[name] = tree
    status = {name: "RUNNING" for name in ours}
    next_tick_ns = 0
    while not sim.finished:
        if sim.now_ns >= next_tick_ns:
            next_tick_ns += TICK_PERIOD_NS
            for name, tree in trees.items():
                if status[name] == "RUNNING":
                    status[name] = tree.tick_once()
            if "RUNNING" not in status.values():
                break
        for ctx in contexts.values():
            ctx.drive()
        sim.step()
    return sim.end("all_trees_done"), trees  # after time up: the final totals already written
