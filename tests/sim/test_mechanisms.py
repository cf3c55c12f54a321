from __future__ import annotations

import pytest

from llm_mars.msgs.world import ActionOutcome, ElementChanged
from llm_mars.sim.config import MechanismConfig
from llm_mars.sim.mechanisms import UnknownActionError

from .simkit import finish, make_sim, teleport

R = "black_samurai"


def _at(sim, place: str, robot: str = R) -> None:
    x, y = sim.field.position(place, sim.team)
    teleport(sim, robot, x, y)


def test_take_stack_needs_the_robot_at_the_stack():
    sim, sink = make_sim()
    h = finish(sim, R, "take_stack", stack="stack_brown_1")
    assert (h.status, h.reason) == ("failed", "not at stack_brown_1")
    phases = [e.phase for e in sink.events(ActionOutcome)]
    assert phases == ["started", "failed"]


def test_take_restack_place_makes_legendary_cakes_on_our_plate():
    sim, sink = make_sim()
    for stack in ("stack_pink_3", "stack_yellow_3", "stack_brown_3"):
        _at(sim, stack)
        assert finish(sim, R, "take_stack", stack=stack).status == "succeeded"
    assert sim.stack_remaining("stack_brown_3") == 0
    h = finish(sim, R, "take_stack", stack="stack_brown_3")
    assert h.reason == "stack_brown_3 is empty"
    assert finish(sim, R, "restack").status == "succeeded"
    assert sim.held_layers(R) == [["brown", "yellow", "pink"]] * 3
    _at(sim, "plate_5")
    for _ in range(3):
        assert finish(sim, R, "place_cake", plate="plate_5").status == "succeeded"
    assert finish(sim, R, "place_cake", plate="plate_5").reason == "no cake held"
    assert [c[1] for c in sim.plate_cakes("plate_5")] == [("brown", "yellow", "pink")] * 3
    assert sim.scores()["blue"]["legendary"] == 12
    taken = [e for e in sink.events(ElementChanged) if e.change == "taken"]
    assert len(taken) == 9 and all(e.holder == R for e in taken)


def test_place_cake_refuses_an_opponent_plate():
    sim, _ = make_sim()
    _at(sim, "stack_brown_1")
    finish(sim, R, "take_stack", stack="stack_brown_1")
    _at(sim, "opponent_plate_1")
    assert finish(sim, R, "place_cake", plate="opponent_plate_1").reason == "opponent_plate_1 is not our plate"


def test_grippers_full_after_three_stacks():
    sim, _ = make_sim()
    for stack in ("stack_brown_1", "stack_brown_2", "stack_brown_3"):
        _at(sim, stack)
        finish(sim, R, "take_stack", stack=stack)
    _at(sim, "stack_brown_4")
    assert finish(sim, R, "take_stack", stack="stack_brown_4").reason == "grippers full"
    assert finish(sim, R, "restack").reason == "no legendary cake possible: missing yellow, pink"


def test_cherries_collect_drop_and_basket_counter():
    sim, _ = make_sim()
    _at(sim, "support_blue")
    assert finish(sim, R, "collect_cherries", support="support_blue", count=10).status == "succeeded"
    assert sim.held_cherries(R) == 10 and sim.support_remaining("support_blue") == 0
    assert finish(sim, R, "collect_cherries", support="support_blue").reason == "support_blue is empty"
    _at(sim, "plate_3")
    assert finish(sim, R, "drop_cherry", plate="plate_3").reason == "no cake on plate_blue_3"
    _at(sim, "basket")
    assert finish(sim, R, "fill_basket", count=4).status == "succeeded"
    assert sim.held_cherries(R) == 6
    assert sim.scores()["blue"]["basket"] == 5 + 4 + 5


def test_steal_cake_from_preplaced_opponent_cake():
    sim, sink = make_sim(opponent_cakes={"opponent_plate_2": ("brown", "yellow", "pink")})
    assert sim.scores()["green"]["legendary"] == 4
    _at(sim, "plate_1")
    assert finish(sim, R, "steal_cake", from_plate="plate_1").reason == "plate_1 is not an opponent plate"
    _at(sim, "opponent_plate_2")
    assert finish(sim, R, "steal_cake", from_plate="opponent_plate_2").status == "succeeded"
    assert finish(sim, R, "steal_cake", from_plate="opponent_plate_2").reason == "nothing to steal on plate_green_2"
    _at(sim, "plate_1")
    assert finish(sim, R, "place_cake", plate="plate_1").status == "succeeded"
    s = sim.scores()
    assert s["green"]["legendary"] == 0 and s["blue"]["legendary"] == 4


def test_actions_take_simulated_time_and_robot_holds_still():
    sim, _ = make_sim()
    sim.set_velocity(R, 0.5, 0.0, 0.0)
    h = sim.start_action(R, "wait", seconds=0.5)
    x0 = sim.truth_pose(R)
    for _ in range(49):
        sim.step()
    assert h.status == "running" and sim.truth_pose(R) == x0
    sim.step()
    assert h.status == "succeeded" and sim.now_ns == 500_000_000
    assert sim.start_action(R, "wait", seconds=1.0).status == "running"
    assert sim.start_action(R, "funny_action").reason == "busy with wait"
    sim.halt_action(R)
    assert sim.action(R).status == "halted"  # a refused start does not replace the running action


def test_unknown_action_is_a_clear_error():
    sim, _ = make_sim()
    with pytest.raises(UnknownActionError, match="take_cake"):
        sim.start_action(R, "take_cake")


def _failures(seed: int) -> list[tuple[str, str | None]]:
    mech = MechanismConfig(p_layer_slip=0.5)
    sim, _ = make_sim(mechanisms=mech, seed=seed)
    out = []
    for stack in ("stack_brown_1", "stack_brown_3", "stack_yellow_1", "stack_pink_1"):
        _at(sim, stack)
        h = finish(sim, R, "take_stack", stack=stack)
        out.append((h.status, h.reason))
    return out


def test_actuator_failures_reproducible_by_seed():
    a, b = _failures(3), _failures(3)
    assert a == b
    assert ("failed", "a layer slipped") in a + _failures(4) + _failures(5)
    assert any(_failures(s) != a for s in (4, 5, 6))


def test_restack_to_a_recipe_sorts_every_gripper_into_that_cake_and_refuses_a_missing_colour():
    sim, _ = make_sim()
    for stack in ("stack_pink_3", "stack_brown_3"):
        _at(sim, stack)
        assert finish(sim, R, "take_stack", stack=stack).status == "succeeded"
    missing = finish(sim, R, "restack", recipe="yellow;pink")
    assert (missing.status, missing.reason) == ("failed", "no yellow/pink cake possible: missing yellow")
    assert finish(sim, R, "restack", recipe="brown;pink").status == "succeeded"
    assert sim.held_layers(R) == [["brown", "pink"]] * 3
    _at(sim, "plate_5")
    assert finish(sim, R, "place_cake", plate="plate_5").status == "succeeded"
    assert [c[1] for c in sim.plate_cakes("plate_5")] == [("brown", "pink")]
    assert finish(sim, R, "restack", recipe="brown;blue").reason == "unknown recipe 'brown;blue'"
