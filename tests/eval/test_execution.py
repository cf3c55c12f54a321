from __future__ import annotations

from llm_mars.consumers import fold
from llm_mars.eval.bench_format import parse_item
from llm_mars.eval.execution import ExecutionGrader, grade_execution

from .fakes import Log, run_started

B, O = "black_samurai", "orange_shogun"


def item(tasks, order="any", team="blue", setup=None):
    obj = {"id": "t", "command": "c", "order": order, "team": team, "tasks": tasks}
    if setup:
        obj["setup"] = setup
    return parse_item(obj)


def passed(it, log: Log):
    return [g.passed for g in grade_execution(it, log.records)]


def test_take_that_happened_passes_and_one_that_did_not_fails():
    log = Log()
    log.take_stack(3.0, B, "stack_brown_3")
    log.end()
    it = item([{"type": "take_layers", "robot": B, "color": "brown"},
               {"type": "take_layers", "robot": B, "stack": "stack_pink_3"}])
    grades = grade_execution(it, log.records)
    assert [g.passed for g in grades] == [True, False]
    assert grades[0].order == 3_000_000_000 and grades[0].robot == B
    assert "took no layers" in grades[1].detail


def test_task_done_by_the_wrong_robot_fails():
    log = Log()
    log.take_stack(3.0, O, "stack_brown_1")
    log.end()
    assert passed(item([{"type": "take_layers", "robot": B, "color": "brown"}]), log) == [False]
    assert passed(item([{"type": "take_layers", "robot": "any", "color": "brown"}]), log) == [True]


def test_wrong_order_fails_under_sequence_only():
    log = Log()
    log.action(2.0, 3.0, B, "funny_action")
    log.take_stack(5.0, B, "stack_brown_3")
    log.end()
    tasks = [{"type": "take_layers", "robot": B, "color": "brown"}, {"type": "funny_action", "robot": B}]
    assert passed(item(tasks, "any"), log) == [True, True]
    assert sum(passed(item(tasks, "sequence"), log)) == 1


def test_sequence_is_per_robot():
    log = Log()
    log.action(1.0, 2.0, O, "announce_score")
    log.take_stack(5.0, B, "stack_brown_3")
    log.end()
    tasks = [{"type": "take_layers", "robot": B}, {"type": "estimate_score", "robot": O}]
    assert passed(item(tasks, "sequence"), log) == [True, True]


def _legendary(log, t, robot, plate, slot=(0.0, 0.0)):
    ids = log.take_stack(t, robot, "stack_brown_3")[:1] + log.take_stack(t + 1, robot, "stack_yellow_3")[:1] \
        + log.take_stack(t + 2, robot, "stack_pink_3")[:1]
    log.place(t + 5, robot, plate, ids, slot)


def test_legendary_cake_on_the_plate_at_the_end():
    log = Log()
    _legendary(log, 1.0, B, "plate_4")
    log.end()
    it = item([{"type": "build_cake", "robot": B, "plate": "plate_4", "recipe": "legendary"},
               {"type": "build_cake", "robot": O, "plate": "plate_4"},
               {"type": "build_cake", "robot": B, "plate": "plate_1"}])
    assert passed(it, log) == [True, False, False]


def test_layers_in_the_wrong_order_are_a_cake_but_not_legendary():
    log = Log()
    ids = log.take_stack(1.0, O, "stack_pink_1")[:1] + log.take_stack(2.0, O, "stack_brown_1")[:1] \
        + log.take_stack(3.0, O, "stack_yellow_1")[:1]
    log.place(6.0, O, "plate_3", ids)
    log.end()
    it = item([{"type": "build_cake", "plate": "plate_3", "recipe": "legendary"},
               {"type": "build_cake", "plate": "plate_3", "layers": 3}])
    assert passed(it, log) == [False, True]


def test_a_cake_taken_away_before_the_end_does_not_count():
    log = Log()
    _legendary(log, 1.0, B, "plate_4")
    for k, c in enumerate(["brown", "yellow", "pink"]):
        log.el(20.0, f"layer_{c}_{3}_0", "layer", "taken", "plate_blue_4", "opponent_1")
    log.end()
    assert passed(item([{"type": "build_cake", "plate": "plate_4"}]), log) == [False]


def test_cherry_on_cake_needs_a_cake_under_it():
    log = Log()
    c = log.collect(1.0, B, "support_north", 3)
    _legendary(log, 2.0, B, "plate_4")
    log.cherry_on(10.0, B, "plate_4", c[0])
    log.cherry_on(11.0, B, "plate_1", c[1])  # no cake on plate 1
    log.end()
    it = item([{"type": "cherry_on_cake", "plate": "plate_4"}, {"type": "cherry_on_cake", "plate": "plate_1"},
               {"type": "collect_cherries", "robot": B, "support": "support_north", "count": 3},
               {"type": "collect_cherries", "robot": B, "support": "support_north", "count": 4}])
    assert passed(it, log) == [True, False, True, False]


def test_basket_counts_cherries_in_it_at_the_end_by_robot():
    log = Log()
    got = log.collect(1.0, O, "support_blue", 6)
    log.basket(8.0, O, got[:5])
    log.el(9.0, got[5], "cherry", "dropped", None, O)
    log.end()
    it = item([{"type": "fill_basket", "count": 5}, {"type": "fill_basket", "robot": O, "count": 6},
               {"type": "fill_basket", "robot": B}])
    grades = grade_execution(it, log.records)
    assert [g.passed for g in grades] == [True, False, False]
    assert grades[0].order == 8_000_000_000


def test_steal_moves_a_preplaced_opponent_cake_onto_our_plate():
    log = Log()
    ids = [f"layer_{c}_pre_2_{k}" for k, c in enumerate(["brown", "yellow", "pink"])]
    for i in ids:
        log.el(4.0, i, "layer", "taken", "plate_green_2", O)
    log.place(7.0, O, "plate_1", ids)
    log.end()
    setup = {"opponent_cakes": {"opponent_plate_2": ["brown", "yellow", "pink"]}}
    it = item([{"type": "steal_cake", "robot": O, "from_plate": "opponent_plate_2", "to_plate": "plate_1"},
               {"type": "steal_cake", "from_plate": "opponent_plate_4"},
               {"type": "steal_cake", "robot": B},
               {"type": "build_cake", "plate": "plate_1", "recipe": "legendary"}], setup=setup)
    # The stolen cake is legendary, but nobody built it: a steal is not a build.
    assert passed(it, log) == [True, False, False, False]


def test_go_to_uses_the_true_pose_within_tolerance_and_home_is_checked_at_the_end():
    log = Log()
    log.stop(1.0, 2.5, O, 1.0, 1.45)  # stood 5 cm from the centre for 1.5 s
    log.stop(3.0, 4.5, O, 0.5, 0.9)  # 15 cm from wp_1: not there
    log.at(5.0, O, "home")
    log.at(6.0, B, "wp_3")  # black left home
    log.end()
    it = item([{"type": "go_to", "robot": O, "place": "center"}, {"type": "go_to", "robot": O, "place": "wp_1"},
               {"type": "return_home", "robot": O}, {"type": "return_home", "robot": B}])
    assert passed(it, log) == [True, False, True, False]


def test_green_home_and_plates_are_team_relative():
    log = Log("green")
    log.at(3.0, O, "home")  # green home: plate_green_5
    _legendary(log, 4.0, B, "plate_2")
    log.end()
    it = item([{"type": "return_home", "robot": O},
               {"type": "build_cake", "robot": B, "plate": "plate_2", "recipe": "legendary"}], team="green")
    assert passed(it, log) == [True, True]
    assert log.abs("plate_2") == "plate_green_2"


def test_actions_must_succeed_and_waits_must_last():
    log = Log()
    log.action(1.0, 2.0, B, "funny_action", ok=False)
    log.action(3.0, 3.5, O, "announce_score")
    log.action(4.0, 6.0, O, "wait", seconds=2.0)
    log.end()
    it = item([{"type": "funny_action"}, {"type": "estimate_score", "robot": O},
               {"type": "wait", "robot": O, "seconds": 2}, {"type": "wait", "robot": O, "seconds": 3}])
    assert passed(it, log) == [False, True, True, False]


def test_what_happens_after_the_match_ended_is_ignored():
    log = Log()
    log.end(100.0)
    log.take_stack(101.0, B, "stack_brown_3")
    assert passed(item([{"type": "take_layers", "robot": B}]), log) == [False]


def test_the_grader_is_a_consumer_folded_over_records():
    it = item([{"type": "take_layers", "robot": B}])
    log = Log()
    log.take_stack(2.0, B, "stack_brown_3")
    log.end()
    grader = ExecutionGrader(it)
    assert fold(grader, run_started(it), log.records) == []
    state = grader.initial(run_started(it))
    for r in log.records:
        state, out = grader.step(state, r)
    assert [g.passed for g in grader.result(state)] == [True]


def test_every_task_type_has_both_checks_and_fails_on_an_empty_match():
    from llm_mars.eval.bench_format import TASK_TYPES
    from llm_mars.eval.structural import grade_structural

    tasks = [{"type": t, **({"place": "center"} if t == "go_to" else {})} for t in TASK_TYPES]
    it = item(tasks)
    log = Log()
    log.end()
    assert passed(it, log) == [False] * len(TASK_TYPES)
    empty = '<root BTCPP_format="4"><BehaviorTree ID="black_samurai"><AlwaysSuccess/></BehaviorTree></root>'
    assert [g.passed for g in grade_structural(it, {"black_samurai": empty})] == [False] * len(TASK_TYPES)
