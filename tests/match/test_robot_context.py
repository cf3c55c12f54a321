"""SimRobotContext on the real Simulation (with a stub navigator): actions, queries, claims, estimate."""
from __future__ import annotations

from llm_mars.bt.actions import robot_factory
from llm_mars.match.robot_context import SimRobotContext
from llm_mars.msgs.world import ActionOutcome
from llm_mars.record import ListSink
from llm_mars.sim.config import SimConfig
from llm_mars.sim.demo import END_ZONE_POINTS
from llm_mars.sim.simulation import Simulation


class StubNavigator:
    """Arrives after a few steps (the real navigator is tested by its stage)."""

    def __init__(self) -> None:
        self.goals: list[tuple[float, float, float | None]] = []
        self.left = 0

    def set_goal(self, x_m: float, y_m: float, yaw_rad: float | None, t_ns: int) -> None:
        self.goals.append((x_m, y_m, yaw_rad))
        self.left = 3

    def step(self, est_pose, others, t_ns):
        from llm_mars.navigation.navigator import NavCommand
        self.left -= 1
        return NavCommand(0.0, 0.0, 0.0, "running" if self.left > 0 else "arrived")

    def cancel(self) -> None:
        self.goals.append(None)  # type: ignore[arg-type]


def _setup():
    sink = ListSink()
    sim = Simulation(SimConfig(seed=3, team="blue", opponents="none"), sink)
    nav = StubNavigator()
    ctx = SimRobotContext(sim, "black_samurai", nav, lambda: sim.truth_pose("black_samurai"), lambda: [])  # type: ignore[arg-type]
    return sim, sink, nav, ctx


def _play(sim, ctx, tree, steps: int = 2000) -> str:
    status = "RUNNING"
    for i in range(steps):
        if i % 10 == 0:
            status = tree.tick_once()
            if status != "RUNNING":
                return status
        ctx.drive()
        sim.step()
    return status


def test_actions_reach_the_simulation_and_the_estimate_includes_the_end_zone():
    sim, sink, nav, ctx = _setup()
    f = robot_factory(ctx)
    tree = f.create_tree_from_text('<root BTCPP_format="4"><BehaviorTree ID="t"><Sequence><FunnyAction/>'
                                   '<AnnounceScore/></Sequence></BehaviorTree></root>', clock=lambda: sim.now_ns)
    assert _play(sim, ctx, tree) == "SUCCESS"
    done = [(e.action, e.phase) for e in sink.events(ActionOutcome)]
    assert done == [("funny_action", "started"), ("funny_action", "succeeded"),
                    ("announce_score", "started"), ("announce_score", "succeeded")]
    earned = sim.score_estimate("blue")
    assert earned == 10  # basket present + funny action
    assert sim.world.announced["blue"] == earned + END_ZONE_POINTS  # plus the end zone it expects


def test_a_drive_goes_through_the_navigator_and_a_mechanism_failure_is_the_reason():
    sim, sink, nav, ctx = _setup()
    f = robot_factory(ctx)
    tree = f.create_tree_from_text('<root BTCPP_format="4"><BehaviorTree ID="t"><TakeStack stack="stack_brown_1"/>'
                                   '</BehaviorTree></root>', clock=lambda: sim.now_ns)
    assert _play(sim, ctx, tree) == "FAILURE"  # the stub "arrives" without moving the robot
    assert nav.goals == [(0.725, 1.125, None)]
    failed = [e for e in sink.events(ActionOutcome) if e.phase == "failed"]
    assert failed[0].reason == "not at stack_brown_1"
    assert sim.claimed_by("stack_brown_1") is None  # released after the failure


def test_queries_and_claims_are_the_simulations():
    sim, sink, nav, ctx = _setup()
    assert ctx.time_left_s() == sim.time_left_s() == 100.0
    assert ctx.held_layers() == [[], [], []] and ctx.held_cherries() == 0
    assert ctx.stack_remaining("stack_pink_3") == 3 and ctx.support_remaining("support_blue") == 10
    assert ctx.claim("stack_pink_3") and sim.claimed_by("stack_pink_3") == "black_samurai"
    assert not sim.claim("orange_shogun", "stack_pink_3")
    ctx.release()
    assert sim.claimed_by("stack_pink_3") is None
