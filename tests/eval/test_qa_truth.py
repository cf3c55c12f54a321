"""The QA grader's ground truth (llm_mars.eval.qa_truth) on small hand-built matches: each quantity's
value, and ``check`` saying yes to an answer that states it and no to one that does not."""
from __future__ import annotations

import pytest

from llm_mars.app.eval_files import read_truth_records
from llm_mars.eval.qa_truth import KINDS, QUANTITIES, Truth, check, truth
from llm_mars.log.writer import LogWriter
from llm_mars.record import Record
from tests.match_builder import Match

B, O, OPP1 = "black_samurai", "orange_shogun", "opponent_1"


def tiny_match() -> list[Record]:
    """A short match that makes every quantity non-trivial somewhere.

    Black Samurai takes a brown stack, fails a placement (the cake slipped), places it on plate 3 and
    announces 30; Orange Shogun's cherry trip first fails (no path), then it collects 5 cherries, puts 3
    in the basket (1 drops), puts 1 on the plate 3 cake, bumps into Black Samurai and the border, and goes
    home. Opponent 1 takes a pink stack, hits the border, builds on its own plate 4."""
    m = Match()
    m.score(0, "blue", basket=5).score(0, "green", basket=5)
    m.pose(0, B, 0.225, 2.775).pose(0, O, 0.225, 1.125).pose(0, OPP1, 1.775, 2.775)
    m.tree(0, B).tree(0, O)
    m.node(0, B, "0", "Sequence", "IDLE", "RUNNING").node(0, B, "0/0", "TakeStack", "IDLE", "RUNNING")
    m.node(0, O, "0", "Sequence", "IDLE", "RUNNING").node(0, O, "0/0", "CollectCherries", "IDLE", "RUNNING")
    m.pose(1, B, 0.6, 2.0)
    m.action(2, B, "take_stack", "started", stack="stack_brown_1")
    m.action(3, OPP1, "take_stack", "started", stack="stack_pink_1")
    for k in range(3):
        m.element(3.5, f"layer_brown_1_{k}", "taken", "stack_brown_1", B, B)
    m.action(3.5, B, "take_stack", "succeeded", stack="stack_brown_1")
    m.node(3.5, B, "0/0", "TakeStack", "RUNNING", "SUCCESS")
    m.node(3.5, B, "0/1", "PlaceCake", "IDLE", "RUNNING")
    m.node(4, O, "0/0", "CollectCherries", "RUNNING", "FAILURE", "no path to (0.80, 2.83)")
    m.node(4, O, "0/0", "CollectCherries", "FAILURE", "IDLE")
    m.node(4, O, "0/0", "CollectCherries", "IDLE", "RUNNING")
    m.action(5, O, "collect_cherries", "started", support="support_north", count=5)
    for k in range(3):
        m.element(5, f"layer_pink_1_{k}", "taken", "stack_pink_1", OPP1, OPP1)
    m.action(5, OPP1, "take_stack", "succeeded", stack="stack_pink_1")
    for k in range(5):
        m.element(6, f"cherry_north_{k}", "taken", "support_north", O, O)
    m.action(6, O, "collect_cherries", "succeeded", "5 of 5 collected", support="support_north", count=5)
    m.collision(6, OPP1, "border")
    m.node(6, O, "0/0", "CollectCherries", "RUNNING", "SUCCESS")
    m.node(6, O, "0/1", "FillBasket", "IDLE", "RUNNING")
    m.action(7, O, "fill_basket", "started", count=0)
    for k in range(3):
        m.element(8, f"cherry_north_{k}", "in_basket", "basket_blue", None, O)
    m.element(8, "cherry_north_3", "dropped", None, None, O)
    m.action(8, O, "fill_basket", "succeeded", "3 of 4 in the basket", count=0)
    m.score(8, "blue", basket=8)
    m.node(8, O, "0/1", "FillBasket", "RUNNING", "SUCCESS").node(8, O, "0/2", "DropCherry", "IDLE", "RUNNING")
    m.action(8, B, "place_cake", "started", plate="plate_3")
    m.action(9, B, "place_cake", "failed", "the cake slipped in the gripper", plate="plate_3")
    m.node(9, B, "0/1", "PlaceCake", "RUNNING", "FAILURE", "the cake slipped in the gripper")
    m.node(9, B, "0/1", "PlaceCake", "FAILURE", "IDLE").node(9, B, "0/1", "PlaceCake", "IDLE", "RUNNING")
    m.action(9, B, "place_cake", "started", plate="plate_3")
    m.action(9, OPP1, "place_cake", "succeeded", "cake_1", plate="plate_green_4")
    for k in range(3):
        m.element(9, f"layer_pink_1_{k}", "placed", "plate_green_4", None, OPP1, 0.225, 1.875)
    m.score(9, "green", basket=5, cake_layers=3)
    for k in range(3):
        m.element(10, f"layer_brown_1_{k}", "placed", "plate_blue_3", None, B, 0.3, 1.1)
    m.action(10, B, "place_cake", "succeeded", "cake_2", plate="plate_3")
    m.score(10, "blue", basket=8, cake_layers=3)
    m.node(10, B, "0/1", "PlaceCake", "RUNNING", "SUCCESS")
    m.node(10, B, "0/2", "AnnounceScore", "IDLE", "RUNNING")
    m.action(10, B, "announce_score", "started", estimate=-1)
    m.action(10.5, B, "announce_score", "succeeded", "announced 30", estimate=-1)
    m.node(10.5, B, "0/2", "AnnounceScore", "RUNNING", "SUCCESS")
    m.node(10.5, B, "0", "Sequence", "RUNNING", "SUCCESS")
    m.node(10.5, B, "0", "Sequence", "SUCCESS", "IDLE")
    m.collision(12, O, B).collision(12, B, O).collision(13, O, "border")
    m.action(14, O, "drop_cherry", "started", plate="plate_3")
    m.element(15, "cherry_north_4", "on_cake", "plate_blue_3", None, O, 0.3, 1.1)
    m.action(15, O, "drop_cherry", "succeeded", "cake_2", plate="plate_3")
    m.score(15, "blue", basket=8, cake_layers=3, cake_cherries=3)
    m.node(15, O, "0/2", "DropCherry", "RUNNING", "SUCCESS")
    m.node(15, O, "0/3", "ReturnHome", "IDLE", "RUNNING")
    m.pose(20, O, 0.3, 2.7)
    m.node(20, O, "0/3", "ReturnHome", "RUNNING", "SUCCESS")
    m.node(20, O, "0", "Sequence", "RUNNING", "SUCCESS")
    m.node(20, O, "0", "Sequence", "SUCCESS", "IDLE")
    m.action(30, B, "make_way", "started", "clearing the way for orange_shogun")
    m.action(34, B, "make_way", "succeeded", "back where it stood")
    m.score(100, "blue", basket=8, cake_layers=3, cake_cherries=3, estimate=4)
    m.end(100, {"basket": 8, "cake_layers": 3, "cake_cherries": 3, "estimate": 4},
          {"basket": 5, "cake_layers": 3})
    return m.records


@pytest.fixture(scope="module")
def match() -> list[Record]:
    return tiny_match()


def value(spec: dict, records: list[Record]):
    return truth(spec, records).value


# ---------------------------------------------------------------- every quantity runs
ONE_SPEC_PER_Q = {
    "score": {"side": "theirs"}, "score_part": {"part": "basket"}, "winner": {}, "margin": {},
    "cherries_collected": {"robot": O}, "cherries_in_basket": {"at": 40}, "cherries_held": {"robot": O},
    "layers_held": {"robot": B, "color": "brown"}, "cakes_placed": {"robot": "team"}, "plates_with_cake": {},
    "cake_on_plate": {"plate": 3}, "cherry_on_plate": {"plate": 3}, "stacks_taken": {"robot": "opponents"},
    "collisions": {}, "collided": {"robot": B}, "failures": {}, "failure_reason": {"robot": B},
    "first_time": {"event": "points"}, "home_at_end": {}, "tree_status": {"robot": O},
    "doing": {"robot": B, "at": 5},
    "estimate": {}, "estimate_error": {}, "match_end": {}, "unanswerable": {},
}


def test_every_quantity_of_the_spec_has_a_truth(match):
    assert set(ONE_SPEC_PER_Q) == set(QUANTITIES)
    for q, params in ONE_SPEC_PER_Q.items():
        t = truth({"q": q, **params}, match)
        assert t.q == q and t.kind in KINDS


# ---------------------------------------------------------------- scores
def test_score_ours_theirs_and_as_of_a_time(match):
    assert value({"q": "score"}, match) == 18
    assert value({"q": "score", "side": "theirs"}, match) == 8
    assert value({"q": "score", "at": 9.5}, match) == 8
    assert value({"q": "score", "at": 10}, match) == 11  # "at" is inclusive


def test_score_check_skips_times_and_names():
    t = Truth("score", 27, "number")
    assert check("At 30 s we had 27 points.", t)
    assert check("As of t=30 our score was 27.", t)
    assert not check("At 27 s our score was 20.", t)  # 27 is the time, not the score
    assert not check("Our score at 30.0 s was 31.", t)
    assert not check("I can't answer that; maybe 27.", t)


def test_score_part(match):
    assert value({"q": "score_part", "part": "basket"}, match) == 8
    assert value({"q": "score_part", "part": "estimate"}, match) == 4
    assert value({"q": "score_part", "part": "cake_cherries", "at": 14}, match) == 0
    t = truth({"q": "score_part", "part": "basket"}, match)
    assert check("The basket gave us 8 points.", t)
    assert not check("The basket gave us 18 points.", t)


def test_winner_and_margin(match):
    w = truth({"q": "winner"}, match)
    assert w == Truth("winner", "ours", "winner")
    assert check("We won, 18 to 8.", w) and check("Our team won.", w)
    assert not check("They won.", w) and not check("We lost 8 to 18.", w) and not check("It was a tie.", w)
    assert not check("I cannot answer that.", w)
    margin = truth({"q": "margin"}, match)
    assert margin.value == 10
    assert check("We won by 10 points.", margin) and check("18 to 8, a margin of 10 points.", margin)
    assert not check("We won 18 to 8.", margin)


def test_tie_and_loss():
    m = Match("green")
    m.score(0, "green", basket=5).score(0, "blue", basket=5).end(100, {"basket": 5}, {"basket": 5})
    tie = truth({"q": "winner"}, m.records)
    assert tie.value == "tie" and check("It was a draw.", tie) and not check("We won.", tie)
    m = Match("green")
    m.end(100, {"basket": 5}, {"basket": 9})
    assert value({"q": "winner"}, m.records) == "theirs"
    assert value({"q": "score", "side": "theirs"}, m.records) == 9  # the other colour is theirs


# ---------------------------------------------------------------- cherries
def test_cherries_collected(match):
    assert value({"q": "cherries_collected"}, match) == 5
    assert value({"q": "cherries_collected", "robot": B}, match) == 0
    assert value({"q": "cherries_collected", "robot": O, "at": 5.5}, match) == 0


def test_count_check_ignores_times_and_robot_names():
    t = Truth("cherries_collected", 2, "number")
    assert check("Black Samurai collected 2 cherries by 40.0 s.", t)
    assert not check("Black Samurai collected 10 cherries by 40.0 s.", t)
    assert not check("By 2.0 s Black Samurai had collected 10 cherries.", t)
    assert not check("Opponent 2 collected 10 cherries.", t)
    assert not check("opponent_2 collected 10 cherries.", t)


def test_cherries_in_basket_and_held(match):
    assert value({"q": "cherries_in_basket"}, match) == 3
    assert value({"q": "cherries_in_basket", "at": 7.5}, match) == 0
    assert value({"q": "cherries_held", "robot": O, "at": 6.5}, match) == 5
    assert value({"q": "cherries_held", "robot": O, "at": 8.5}, match) == 1  # 3 in the basket, 1 dropped
    assert value({"q": "cherries_held", "robot": O}, match) == 0  # the last one went on the cake


def test_zero_count_check():
    t = Truth("cherries_held", 0, "number")
    assert check("Orange Shogun holds no cherries.", t)
    assert check("It holds 0 cherries at 40.0 s.", t)
    assert check("It isn't holding any cherries.", t)
    assert not check("Orange Shogun holds 1 cherry.", t)
    assert not check("I can't answer: it holds none.", t)


def test_a_count_after_a_plural_subject_is_a_count_not_a_name():
    t = Truth("stacks_taken", 2, "number")
    assert check("The opponents: 2 stacks taken.", t)
    assert check("Opponent 1 took 2 stacks.", t)
    assert not check("The opponents: 1 stack taken.", t)
    assert not check("Opponent 2 took 1 stack.", t)


# ---------------------------------------------------------------- layers and cakes
def test_layers_held(match):
    assert value({"q": "layers_held", "robot": B, "at": 5}, match) == 3
    assert value({"q": "layers_held", "robot": B, "color": "brown", "at": 5}, match) == 3
    assert value({"q": "layers_held", "robot": B, "color": "pink", "at": 5}, match) == 0
    assert value({"q": "layers_held", "robot": B}, match) == 0
    t = truth({"q": "layers_held", "robot": B, "at": 5}, match)
    assert check("At 5 s Black Samurai carries 3 layers.", t)
    assert not check("At 3 s Black Samurai carries 5 layers.", t)


def test_cakes_placed_counts_successful_placements(match):
    assert value({"q": "cakes_placed"}, match) == 1  # the slipped attempt is not a cake
    assert value({"q": "cakes_placed", "robot": "opponents"}, match) == 1
    assert value({"q": "cakes_placed", "at": 9.5}, match) == 0
    t = truth({"q": "cakes_placed"}, match)
    assert check("Our team placed 1 cake, on plate 3.", t)
    assert not check("Our team placed 2 cakes.", t)
    assert not check("Cakes went on plate 3: 3 layers.", t)  # 3 is the plate, then the layer count


def test_plates_with_cake(match):
    assert value({"q": "plates_with_cake"}, match) == (3,)
    assert value({"q": "plates_with_cake", "at": 9.5}, match) == ()
    t = Truth("plates_with_cake", (1, 4), "plates")
    assert check("Plates 1 and 4 hold a cake.", t)
    assert check("At 40 s, plates 1 and 4 hold cakes (3 layers each).", t)
    assert not check("Plates 1, 2 and 4 hold a cake.", t)
    assert not check("Only plate 1.", t)
    assert not check("None of our plates holds a cake.", t)
    empty = Truth("plates_with_cake", (), "plates")
    assert check("None of our plates holds a cake at 9.5 s.", empty)
    assert not check("Plate 3 holds a cake.", empty)


def test_cake_on_plate_bottom_to_top(match):
    assert value({"q": "cake_on_plate", "plate": 3}, match) == (("brown", "brown", "brown"),)
    assert value({"q": "cake_on_plate", "plate": 1}, match) == ()
    legendary = Truth("cake_on_plate", (("brown", "yellow", "pink"),), "layers")
    assert check("Plate 1 holds a legendary cake: brown, yellow, pink from the bottom.", legendary)
    assert not check("Plate 1 holds pink, yellow and brown.", legendary)
    assert not check("Plate 1 is empty.", legendary)
    three = truth({"q": "cake_on_plate", "plate": 3}, match)
    assert check("Plate 3 has 3 brown layers.", three) and check("brown, brown, brown", three)
    assert not check("Plate 3 has a brown layer.", three)
    empty = truth({"q": "cake_on_plate", "plate": 1}, match)
    assert check("There is no cake on plate 1.", empty)
    assert not check("Plate 1 has a brown cake.", empty)


def test_cake_layers_follow_our_colour():
    m = Match("green")
    for k, color in enumerate(("brown", "yellow", "pink")):
        m.element(5, f"layer_{color}_1_{k}", "placed", "plate_green_2", None, B, 1.0, 0.2)
    m.element(6, "layer_pink_2_0", "placed", "plate_blue_2", None, OPP1, 1.7, 0.2)
    assert value({"q": "cake_on_plate", "plate": 2}, m.records) == (("brown", "yellow", "pink"),)
    assert value({"q": "plates_with_cake"}, m.records) == (2,)


def test_stolen_layers_leave_the_plate():
    m = Match()
    for k in range(3):
        m.element(5, f"layer_brown_1_{k}", "placed", "plate_blue_1", None, B, 0.7, 0.2)
    m.element(6, "cherry_south_0", "on_cake", "plate_blue_1", None, B, 0.7, 0.2)
    for k in range(3):
        m.element(20, f"layer_brown_1_{k}", "taken", "plate_blue_1", OPP1, OPP1)
    m.element(20, "cherry_south_0", "taken", "plate_blue_1", OPP1, OPP1)
    assert value({"q": "cherry_on_plate", "plate": 1, "at": 10}, m.records) is True
    assert value({"q": "cherry_on_plate", "plate": 1}, m.records) is False
    assert value({"q": "plates_with_cake"}, m.records) == ()
    assert value({"q": "cherries_collected", "robot": "opponents"}, m.records) == 0  # stolen, not collected


def test_cherry_on_plate(match):
    t = truth({"q": "cherry_on_plate", "plate": 3}, match)
    assert t == Truth("cherry_on_plate", True, "yesno")
    assert check("Yes, the cake on plate 3 has a cherry.", t)
    assert not check("No, there is no cherry on plate 3.", t)
    before = truth({"q": "cherry_on_plate", "plate": 3, "at": 12}, match)
    assert before.value is False and check("No.", before) and not check("Yes, one cherry.", before)


def test_stacks_taken(match):
    assert value({"q": "stacks_taken"}, match) == 1
    assert value({"q": "stacks_taken", "robot": OPP1}, match) == 1
    assert value({"q": "stacks_taken", "robot": O}, match) == 0


# ---------------------------------------------------------------- collisions and failures
def test_collisions_between_teammates_count_once(match):
    assert value({"q": "collisions"}, match) == 2  # O<->B once, O with the border
    assert value({"q": "collisions", "robot": B}, match) == 1
    assert value({"q": "collisions", "robot": O}, match) == 2
    assert value({"q": "collisions", "robot": "opponents"}, match) == 1
    t = truth({"q": "collisions"}, match)
    assert check("Our robots collided 2 times.", t)
    assert not check("Our robots collided 3 times.", t)


def test_collided(match):
    t = truth({"q": "collided", "robot": B}, match)
    assert t.value is True and check("Yes, with Orange Shogun.", t) and not check("No, it did not.", t)
    assert value({"q": "collided", "robot": B, "at": 11}, match) is False


def test_failures_count_tree_actions_once(match):
    # B: the slipped placement (its node and its mechanism action are one failure); O: no path.
    assert value({"q": "failures"}, match) == 2
    assert value({"q": "failures", "robot": B}, match) == 1
    assert value({"q": "failures", "robot": "opponents"}, match) == 0


def test_failures_of_a_robot_without_a_tree():
    m = Match()
    m.action(3, OPP1, "take_stack", "started")
    m.action(3, OPP1, "take_stack", "failed", "stack_pink_1 is empty")
    assert value({"q": "failures", "robot": OPP1}, m.records) == 1
    assert value({"q": "failure_reason", "robot": OPP1}, m.records) == "stack_pink_1 is empty"


def test_failure_reason(match):
    t = truth({"q": "failure_reason", "robot": B}, match)
    assert t == Truth("failure_reason", "the cake slipped in the gripper", "reason")
    assert check("Its last failed action failed because the cake slipped in the gripper.", t)
    assert check("The cake slipped.", t)
    assert not check("The sorter jammed.", t)
    assert not check("Nothing failed.", t)
    assert not check("I can't answer that.", t)
    nav = truth({"q": "failure_reason", "robot": O}, match)
    assert check("It found no path to the support.", nav) and not check("The goal was occupied.", nav)


def test_failure_reason_when_nothing_failed(match):
    t = truth({"q": "failure_reason", "robot": B, "at": 3}, match)
    assert t == Truth("failure_reason", None, "never")
    assert check("None of its actions failed.", t) and check("Nothing failed so far.", t)
    assert not check("The cake slipped in the gripper.", t)


# ---------------------------------------------------------------- first times
@pytest.mark.parametrize("event,robot,seconds", [
    ("points", "team", 8.0), ("cake_placed", "team", 10.0), ("stack_taken", "team", 3.5),
    ("cherries_collected", "team", 6.0), ("cherry_in_basket", "team", 8.0), ("home", "team", 20.0),
    ("failure", "team", 4.0), ("collision", "team", 12.0), ("collision", "opponents", 6.0),
    ("points", "opponents", 9.0), ("stack_taken", "opponent_1", 5.0),
])
def test_first_time(match, event, robot, seconds):
    spec = {"q": "first_time", "event": event, "robot": robot}
    assert truth(spec, match) == Truth("first_time", seconds, "time")


def test_first_time_check_reads_the_time():
    t = Truth("first_time", 31.4, "time")
    assert check("Black Samurai placed its first cake at 31.4 s.", t)
    assert check("At 32 s.", t) and check("after 31.0 seconds", t)
    assert not check("At 35.9 s.", t)
    assert not check("It never placed a cake.", t)
    assert not check("I can't answer that.", t)


def test_first_time_never(match):
    # Black Samurai starts in its home zone and never comes back: starting there is not arriving.
    t = truth({"q": "first_time", "event": "home", "robot": B}, match)
    assert t == Truth("first_time", None, "never")
    assert check("It never arrived home.", t)
    assert check("Black Samurai did not get home during the 100.0 s.", t)
    assert not check("It arrived home at 20.0 s.", t)


# ---------------------------------------------------------------- home, trees, actions
def test_home_at_end(match):
    assert value({"q": "home_at_end", "robot": O}, match) is True
    assert value({"q": "home_at_end", "robot": B}, match) is False
    t = truth({"q": "home_at_end"}, match)
    assert t.value is False and check("No, Black Samurai is not home.", t) and not check("Yes, both.", t)


def test_tree_status(match):
    assert value({"q": "tree_status", "robot": B, "at": 5}, match) == "running"
    t = truth({"q": "tree_status", "robot": B}, match)
    assert t == Truth("tree_status", "succeeded", "status")
    assert check("Its tree succeeded.", t) and check("SUCCESS", t)
    assert not check("Its tree is still running.", t) and not check("It failed.", t)


def test_tree_status_of_a_new_tree():
    m = Match()
    m.tree(0, B)
    m.node(0, B, "0", "Sequence", "IDLE", "RUNNING").node(0, B, "0", "Sequence", "RUNNING", "FAILURE")
    assert value({"q": "tree_status", "robot": B, "at": 10}, m.records) == "failed"
    m.tree(50, B)
    t = truth({"q": "tree_status", "robot": B}, m.records)
    assert t.value == "not started" and check("It has not started yet.", t) and not check("It failed.", t)


def test_doing(match):
    assert value({"q": "doing", "robot": B, "at": 2.5}, match) == ("take_stack",)
    assert value({"q": "doing", "robot": B, "at": 5}, match) == ("place_cake",)  # driving to the plate
    assert value({"q": "doing", "robot": B, "at": 9.5}, match) == ("place_cake",)
    assert value({"q": "doing", "robot": B, "at": 32}, match) == ("make_way",)  # outside its tree
    assert value({"q": "doing", "robot": B, "at": 50}, match) == ()
    t = truth({"q": "doing", "robot": B, "at": 9.5}, match)
    assert check("It was placing a cake on plate 3.", t)
    assert check("It was driving to plate 3 to put its cake down.", t)
    assert not check("It was taking a stack.", t)
    assert not check("It was dropping a cherry on plate 3.", t)
    assert not check("Nothing.", t)
    idle = truth({"q": "doing", "robot": B, "at": 50}, match)
    assert check("It was idle.", idle) and not check("It was returning home.", idle)


def test_doing_go_to_and_take():
    go, take = Truth("doing", ("go_to",), "action"), Truth("doing", ("take_stack",), "action")
    assert check("It was driving to waypoint 2.", go) and not check("It was waiting.", go)
    assert check("It was heading to the yellow stack to take it.", take)
    assert not check("It was heading to plate 2.", take)


# ---------------------------------------------------------------- the estimate and the end
def test_estimate(match):
    assert truth({"q": "estimate"}, match) == Truth("estimate", 30, "number")
    t = truth({"q": "estimate_error"}, match)
    assert t.value == 12  # |30 - 18|
    assert check("The estimate was off by 12 points.", t)
    assert check("They announced 30 and we scored 18: off by 12.", t)
    assert not check("They announced 30 and we scored 18.", t)


def test_no_estimate():
    m = Match()
    m.end(100, {"basket": 5}, {"basket": 5})
    t = truth({"q": "estimate"}, m.records)
    assert t == Truth("estimate", None, "never")
    assert check("No estimate was announced.", t)
    assert not check("The robots announced 35.", t)
    assert truth({"q": "estimate_error"}, m.records).kind == "never"


def test_match_end(match):
    t = truth({"q": "match_end"}, match)
    assert t == Truth("match_end", 100.0, "time")
    assert check("The match ended at 100.0 s.", t) and check("It lasted 100 seconds.", t)
    assert not check("It ended at 49.3 s.", t)


def test_unanswerable_only_a_declined_answer():
    t = truth({"q": "unanswerable"}, [])
    assert t == Truth("unanswerable", None, "abstain")
    assert check("I can't answer that from the match log.", t) and check("I cannot answer that.", t)
    assert not check("42", t) and not check("The weather was sunny.", t)


# ---------------------------------------------------------------- bad specs
@pytest.mark.parametrize("spec,field", [
    ({"q": "temperature"}, "q"), ({"robot": B}, "q"), ({"q": "score", "robot": "purple"}, "robot"),
    ({"q": "score", "at": -1}, "at"), ({"q": "score", "at": "40"}, "at"),
    ({"q": "cake_on_plate", "plate": 9}, "plate"),
    ({"q": "cake_on_plate"}, "plate"), ({"q": "layers_held", "color": "red"}, "color"),
    ({"q": "score_part", "part": "bonus"}, "part"), ({"q": "first_time", "event": "dance"}, "event"),
    ({"q": "score", "side": "mine"}, "side"), ({"q": "doing", "robot": B}, "at"),
    ({"q": "doing", "at": 5}, "robot"),
    ({"q": "tree_status", "robot": "team"}, "robot"), ({"q": "tree_status", "robot": OPP1}, "robot"),
    ({"q": "score", "plate_no": 3}, "plate_no"),
])
def test_bad_spec_names_its_field(match, spec, field):
    with pytest.raises(ValueError, match=repr(field)):
        truth(spec, match)


def test_a_log_without_a_run_start_is_refused():
    with pytest.raises(ValueError, match="run/started"):
        truth({"q": "score"}, tiny_match()[1:])


def test_read_records_round_trip(tmp_path, match):
    path = tmp_path / "tiny.mcap"
    with LogWriter(path) as log:
        for r in match:
            log.write(r.event, r.robot)
    back = read_truth_records(path)
    for q, params in ONE_SPEC_PER_Q.items():
        spec = {"q": q, **params}
        assert truth(spec, back) == truth(spec, match), spec
