"""The navigator driving a robot of the real simulator (llm_mars.sim.simulation).

Two pose sources: the dead-reckoned pose (the simulator's noisy WheelOdometry events integrated,
no localization filter) and the simulator's truth as a stand-in for a good localization. The
other robots' positions always come from the truth (a stand-in for the camera).
"""
from __future__ import annotations

import math

import numpy as np

from llm_mars.msgs.sensors import WheelOdometry
from llm_mars.msgs.world import CollisionDetected
from llm_mars.navigation.navigator import NavCommand, Navigator, NavigatorConfig
from llm_mars.record import ListSink
from llm_mars.sim.config import CameraConfig, SimConfig
from llm_mars.sim.simulation import Simulation

ME = "black_samurai"


class DeadReckoning:
    """Integrates our robot's odometry readings (displacements in the previous reading's body frame)."""

    def __init__(self, pose: tuple[float, float, float]) -> None:
        self.x, self.y, self.yaw = pose
        self.seen = 0

    def update(self, sink: ListSink) -> tuple[float, float, float]:
        for record in sink.records[self.seen:]:
            e = record.event
            if isinstance(e, WheelOdometry) and e.robot == ME:
                c, s = math.cos(self.yaw), math.sin(self.yaw)
                self.x, self.y = self.x + c * e.dx_m - s * e.dy_m, self.y + s * e.dx_m + c * e.dy_m
                self.yaw = math.atan2(math.sin(self.yaw + e.dyaw_rad), math.cos(self.yaw + e.dyaw_rad))
        self.seen = len(sink.records)
        return self.x, self.y, self.yaw


def _drive(sim: Simulation, sink: ListSink, navigator: Navigator, goal: tuple[float, float, float | None],
           pose_of) -> NavCommand:
    navigator.set_goal(goal[0], goal[1], goal[2], sim.now_ns)
    while True:
        others = [(*sim.truth_pose(n)[:2], 0.15) for n in sim.robots if n != ME]
        cmd = navigator.step(pose_of(), others, sim.now_ns)
        sim.set_velocity(ME, cmd.vx_mps, cmd.vy_mps, cmd.wz_radps)
        if cmd.status != "running":
            return cmd
        sim.step()


def _sim(seed: int) -> tuple[Simulation, ListSink]:
    sink = ListSink()
    config = SimConfig(seed=seed, opponents="static", camera=CameraConfig(enabled=False))
    return Simulation(config, sink), sink


def test_navigator_drives_a_simulated_robot_on_truth_pose_precisely() -> None:
    sim, sink = _sim(1)
    navigator = Navigator(NavigatorConfig(), np.random.default_rng([1, 5]))
    # stack_brown_3, wp_2 facing -x (past the parked opponent_2's side), then home facing -y
    for gx, gy, gyaw in [(0.725, 1.875, None), (1.5, 0.75, math.pi), (0.225, 2.775, -math.pi / 2)]:
        cmd = _drive(sim, sink, navigator, (gx, gy, gyaw), lambda: sim.truth_pose(ME))
        assert cmd.status == "arrived", (gx, gy, cmd.reason)
        x, y, yaw = sim.truth_pose(ME)
        assert math.hypot(x - gx, y - gy) <= 0.02
        if gyaw is not None:
            assert abs(math.atan2(math.sin(yaw - gyaw), math.cos(yaw - gyaw))) <= 0.05
    assert sim.now_ns / 1e9 < 20.0
    assert [e for e in sink.events(CollisionDetected) if e.robot == ME] == []


def test_navigator_drives_a_simulated_robot_on_dead_reckoning() -> None:
    sim, sink = _sim(1)
    odometry = DeadReckoning(sim.truth_pose(ME))  # the start pose is known (the start plate)
    navigator = Navigator(NavigatorConfig(), np.random.default_rng([1, 5]))
    for gx, gy in [(0.725, 1.875), (0.5, 0.75)]:  # stack_brown_3, then wp_1 past the parked teammate
        cmd = _drive(sim, sink, navigator, (gx, gy, None), lambda: odometry.update(sink))
        assert cmd.status == "arrived", (gx, gy, cmd.reason)
        assert math.hypot(odometry.x - gx, odometry.y - gy) <= 0.02  # where it believes it is
        x, y, _ = sim.truth_pose(ME)
        # where it is: odometry alone drifts (~12 cm after these 3 m here); the localization filter's job
        assert math.hypot(x - gx, y - gy) <= 0.2
    assert [e for e in sink.events(CollisionDetected) if e.robot == ME] == []
