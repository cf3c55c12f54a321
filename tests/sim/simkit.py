"""Helpers for the simulator tests."""
from __future__ import annotations

from llm_mars.record import ListSink
from llm_mars.sim.config import CameraConfig, MechanismConfig, SimConfig
from llm_mars.sim.simulation import Simulation

NO_FAIL = MechanismConfig(p_layer_slip=0.0, p_restack_jam=0.0, p_cherry_miss=0.0)


def make_sim(opponents: str = "none", camera: bool = False, mechanisms: MechanismConfig = NO_FAIL,
             **kw: object) -> tuple[Simulation, ListSink]:
    sink = ListSink()
    cfg = SimConfig(opponents=opponents, camera=CameraConfig(enabled=camera), mechanisms=mechanisms, **kw)  # type: ignore[arg-type]
    return Simulation(cfg, sink), sink


def teleport(sim: Simulation, robot: str, x: float, y: float, yaw: float | None = None) -> None:
    """Tests only: put a robot somewhere (the truth), then let mechanisms act there."""
    sim.place_robot(robot, x, y, yaw)


def finish(sim: Simulation, robot: str, name: str, **params: object):
    handle = sim.start_action(robot, name, **params)
    while not handle.done:
        sim.step()
    return handle

