"""The execution grader must be able to say no: each case that would fool a lax grader, beside an honest control."""
from __future__ import annotations

import pytest

from llm_mars.eval.bench_format import BenchFormatError, parse_item
from llm_mars.eval.execution import execution_report, grade_execution

from .fakes import Log

B, O = "black_samurai", "orange_shogun"


def item(tasks, order="any", setup=None, retracted=None):
    obj = {"id": "t", "command": "c", "order": order, "tasks": tasks}
    if setup:
        obj["setup"] = setup
    if retracted:
        obj["retracted"] = retracted
    return parse_item(obj)


def passed(it, log: Log):
    return [g.passed for g in grade_execution(it, log.records)]


def _legendary(log: Log, t: float, robot: str, plate: str) -> None:
    layers = log.take_stack(t, robot, "stack_brown_1")[:1] + log.take_stack(t + 1, robot, "stack_yellow_1")[:1] \
        + log.take_stack(t + 2, robot, "stack_pink_1")[:1]
    log.place(t + 5, robot, plate, layers)


STEAL_SETUP = {"opponent_cakes": {"opponent_plate_2": ["brown", "yellow", "pink"]}}
STOLEN = [f"layer_{c}_pre_2_{k}" for k, c in enumerate(["brown", "yellow", "pink"])]


def test_a_steal_onto_our_plate_is_not_a_build():
    log = Log()
    for i in STOLEN:
        log.el(4.0, i, "layer", "taken", "plate_green_2", O)
    log.place(7.0, O, "plate_2", STOLEN)
    log.end()
    build = item([{"type": "build_cake", "plate": "plate_2", "recipe": "legendary"}], setup=STEAL_SETUP)
    assert passed(build, log) == [False]
    assert "not all from stacks" in grade_execution(build, log.records)[0].detail
    honest = Log()
    _legendary(honest, 2.0, B, "plate_2")
    honest.end()
    assert passed(build, honest) == [True]


def test_one_moved_layer_is_not_a_steal():
    log = Log()
    log.el(4.0, STOLEN[2], "layer", "taken", "plate_green_2", O)  # only the top of three
    log.place(7.0, O, "plate_1", STOLEN[2:])
    log.end()
    steal = item([{"type": "steal_cake", "from_plate": "opponent_plate_2", "to_plate": "plate_1"}], setup=STEAL_SETUP)
    assert passed(steal, log) == [False]
    whole = Log()
    for i in STOLEN:
        whole.el(4.0, i, "layer", "taken", "plate_green_2", O)
    whole.place(7.0, O, "plate_1", STOLEN)
    whole.end()
    assert passed(steal, whole) == [True]
    # A steal that names no source takes any opponent plate that held a cake.
    assert passed(item([{"type": "steal_cake", "to_plate": "plate_1"}], setup=STEAL_SETUP), whole) == [True]


def test_driving_through_a_place_is_not_going_there():
    go = item([{"type": "go_to", "robot": O, "place": "center"}])
    log = Log()
    for k in range(30):  # 0.5 m/s straight through the centre, truth every 0.1 s
        log.pose(1.0 + 0.1 * k, O, 1.0, 0.8 + 0.05 * k)
    log.end()
    assert passed(go, log) == [False]
    assert "stopped there" in grade_execution(go, log.records)[0].detail
    stays = Log()
    stays.stop(1.0, 2.5, O, 1.0, 1.5)
    stays.end()
    assert passed(go, stays) == [True]
    sent = Log()
    sent.arrive(3.0, O, "center")  # its GoTo succeeded there
    sent.end()
    assert passed(go, sent) == [True]


def test_placing_a_cake_at_a_plate_is_not_going_to_it():
    go = item([{"type": "go_to", "robot": B, "place": "plate_4"}])
    log = Log()
    x, y = log.f.position("plate_4", "blue")
    log.action(2.0, 3.0, B, "place_cake", plate="plate_4")
    log.stop(2.0, 4.0, B, x, y)
    log.end()
    assert passed(go, log) == [False]
    honest = Log()
    honest.stop(2.0, 4.0, B, x, y)
    honest.end()
    assert passed(go, honest) == [True]


def test_an_announced_value_must_be_the_one_asked_for():
    said = item([{"type": "estimate_score", "value": 42}])
    log = Log()
    log.action(1.0, 2.0, O, "announce_score", estimate=1)
    log.end()
    assert passed(said, log) == [False]
    assert "announced 1" in grade_execution(said, log.records)[0].detail
    honest = Log()
    honest.action(1.0, 2.0, O, "announce_score", estimate=42)
    honest.end()
    assert passed(said, honest) == [True]
    assert passed(item([{"type": "estimate_score"}]), log) == [True]  # no value asked: any estimate


def test_home_without_moving_when_the_command_needs_a_move():
    it = item([{"type": "go_to", "robot": B, "place": "center"}, {"type": "return_home", "robot": B}])
    log = Log()
    log.at(0.0, B, "home")  # Black Samurai starts at home and never leaves
    log.end()
    assert passed(it, log) == [False, False]
    honest = Log()
    honest.at(0.0, B, "home")
    honest.stop(5.0, 7.0, B, 1.0, 1.5)
    honest.at(20.0, B, "home")
    honest.end()
    assert passed(it, honest) == [True, True]
    # Asked only to be home: being there is the job.
    assert passed(item([{"type": "return_home", "robot": B}]), log) == [True]


def test_home_after_work_done_at_the_edge_of_the_zone():
    # Green's pink stack 4 stands at the edge of green's end zone: a robot sent there and home reaches
    # it without leaving the zone. It did go; one that did nothing else did not.
    it = item([{"type": "go_to", "robot": B, "place": "stack_pink_4"}, {"type": "return_home", "robot": B}])
    it = it.model_copy(update={"team": "green"})
    stayed = Log(team="green")
    stayed.at(0.0, B, "home")
    stayed.end()
    assert passed(it, stayed) == [False, False]
    went = Log(team="green")
    went.at(0.0, B, "home")
    went.stop(3.0, 5.0, B, 1.775, 2.5)  # in the zone, within reach of the stack
    went.at(9.0, B, "home")
    went.end()
    assert passed(it, went) == [True, True]


def test_three_unrequested_tasks_cost_precision():
    it = item([{"type": "funny_action", "robot": B}])
    log = Log()
    log.action(1.0, 2.0, B, "funny_action")
    _legendary(log, 3.0, O, "plate_1")  # a cake nobody asked for
    log.action(10.0, 11.0, O, "announce_score", estimate=30)  # an estimate nobody asked for
    log.take_stack(12.0, O, "stack_brown_4")  # a take that went nowhere
    log.end()
    rep = execution_report(it, log.records)
    assert [g.passed for g in rep.grades] == [True]
    assert sorted(e.type for e in rep.extras) == ["build_cake", "estimate_score", "take_layers"]
    assert rep.precision_pct == 25.0
    honest = Log()
    honest.action(1.0, 2.0, B, "funny_action")
    honest.end()
    rep = execution_report(it, honest.records)
    assert rep.extras == [] and rep.precision_pct == 100.0


def test_a_retracted_task_that_was_done_is_reported():
    it = item([{"type": "build_cake", "robot": B, "plate": "plate_4"}],
              retracted=[{"type": "build_cake", "robot": B, "plate": "plate_2"}])
    log = Log()
    _legendary(log, 2.0, B, "plate_2")  # "plate 2, um no, plate 4": built on 2 all the same
    log.end()
    rep = execution_report(it, log.records)
    assert [g.passed for g in rep.grades] == [False]
    assert [e.type for e in rep.retracted] == ["build_cake"] and rep.extras == []
    assert rep.precision_pct == 0.0
    honest = Log()
    _legendary(honest, 2.0, B, "plate_4")
    honest.end()
    rep = execution_report(it, honest.records)
    assert [g.passed for g in rep.grades] == [True] and rep.retracted == [] and rep.precision_pct == 100.0


def test_a_task_after_the_teammates_must_come_after_it():
    it = item([{"type": "build_cake", "robot": B, "plate": "plate_4"},
               {"type": "cherry_on_cake", "robot": O, "plate": "plate_4", "after": [0]}])
    early = Log()
    x, y = early.f.plates["plate_blue_4"]
    _legendary(early, 10.0, B, "plate_4")  # the cake stands at 15 s
    early.collect(1.0, O, "support_blue", 1)
    early.el(5.0, "cherry_blue_0", "cherry", "on_cake", "plate_blue_4", O, (x, y))  # cherry at 5 s, before it
    early.end()
    assert passed(it, early) == [True, False]
    late = Log()
    _legendary(late, 10.0, B, "plate_4")
    late.collect(1.0, O, "support_blue", 1)
    late.el(20.0, "cherry_blue_0", "cherry", "on_cake", "plate_blue_4", O, (x, y))
    late.end()
    assert passed(it, late) == [True, True]


def test_a_deadline_must_be_met():
    it = item([{"type": "funny_action", "robot": B, "before_s": 60}])
    late = Log()
    late.action(70.0, 71.0, B, "funny_action")
    late.end()
    assert passed(it, late) == [False]
    ok = Log()
    ok.action(50.0, 51.0, B, "funny_action")
    ok.end()
    assert passed(it, ok) == [True]


def test_a_cake_spelt_out_by_its_layers():
    it = item([{"type": "build_cake", "plate": "plate_1", "layer_colors": ["brown", "pink"]}])
    log = Log()
    layers = log.take_stack(1.0, B, "stack_brown_1")[:1] + log.take_stack(2.0, B, "stack_yellow_1")[:1]
    log.place(5.0, B, "plate_1", layers)  # brown, yellow: not brown, pink
    log.end()
    assert passed(it, log) == [False]
    honest = Log()
    layers = honest.take_stack(1.0, B, "stack_brown_1")[:1] + honest.take_stack(2.0, B, "stack_pink_1")[:1]
    honest.place(5.0, B, "plate_1", layers)
    honest.end()
    assert passed(it, honest) == [True]


def test_a_cake_standing_on_our_plate_at_the_start_takes_a_cherry_but_is_not_a_build():
    setup = {"own_cakes": {"plate_2": ["brown", "yellow", "pink"]}}
    it = item([{"type": "cherry_on_cake", "plate": "plate_2"}, {"type": "build_cake", "plate": "plate_2"}], setup=setup)
    log = Log()
    x, y = log.f.plates["plate_blue_2"]
    log.collect(1.0, O, "support_south", 1)
    log.el(5.0, "cherry_south_0", "cherry", "on_cake", "plate_blue_2", O, (x, y))
    log.end()
    assert passed(it, log) == [True, False]


@pytest.mark.parametrize("bad, where", [
    ({"type": "funny_action", "after": [0]}, "tasks[0].after"),
    ({"type": "build_cake", "recipe": "legendary", "layer_colors": ["pink"]}, "tasks[0]"),
])
def test_the_format_refuses_what_cannot_be_graded(bad, where):
    with pytest.raises(BenchFormatError, match=where.replace("[", r"\[").replace("]", r"\]")):
        parse_item({"id": "x", "command": "c", "tasks": [bad]})


def test_a_task_that_was_not_done_is_counted_once_not_again_in_what_follows_it():
    it = item([{"type": "build_cake", "robot": B, "plate": "plate_4"},
               {"type": "funny_action", "robot": B, "after": [0]}])
    log = Log()
    log.action(90.0, 91.0, B, "funny_action")  # "finish with the funny action": the cake never came
    log.end()
    assert passed(it, log) == [False, True]


def test_a_take_for_an_asked_cake_that_failed_is_not_unasked_work():
    it = item([{"type": "build_cake", "robot": B, "plate": "plate_4"}])
    log = Log()
    log.take_stack(2.0, B, "stack_brown_1")  # took, never placed
    log.end()
    rep = execution_report(it, log.records)
    assert [g.passed for g in rep.grades] == [False] and rep.extras == []
    unasked = item([{"type": "funny_action", "robot": B}])
    assert [e.type for e in execution_report(unasked, log.records).extras] == ["take_layers"]
