from __future__ import annotations

import xml.etree.ElementTree as ET

from llm_mars.bt.library import robot_library
from llm_mars.bt.validate import load_document
from llm_mars.dataset.bt_samples import DatasetConfig, generate_samples
from llm_mars.eval.bench_format import parse_item
from llm_mars.eval.structural import grade_structural
from llm_mars.llm.expand import expand_program
from llm_mars.llm.program import parse_program

BUILTINS = {"Sequence", "Fallback", "ForceSuccess", "ForceFailure", "RetryUntilSuccessful", "AlwaysSuccess", "Sleep",
            "Script", "ScriptCondition"}
BOOKKEEPING = {"Sleep", "Script", "ScriptCondition"}  # pauses between attempts, the failed-task count


def test_expansion_is_valid_bt_cpp_v4_over_the_library() -> None:
    lib = robot_library()
    for s in generate_samples(DatasetConfig(n_samples=120, seed=11)):
        exp = expand_program(parse_program(str(s["program"])), team=str(s["team"]))  # type: ignore[arg-type]
        for robot, doc in exp.trees.items():
            parsed = load_document(doc, lib)  # raises on unknown nodes, bad ports, wrong child counts
            assert list(parsed.trees) == [robot]
            root = ET.fromstring(doc)
            assert root.get("BTCPP_format") == "4" and root.find("TreeNodesModel") is not None
            tags = {el.tag for el in root.find("BehaviorTree").iter()}  # type: ignore[union-attr]
            assert tags - {"BehaviorTree"} <= set(lib.nodes) | BUILTINS
        assert set(load_document(exp.document, lib).trees) == {"black_samurai", "orange_shogun"}


def test_expanded_trees_pass_the_structural_grader_on_their_own_tasks() -> None:
    for s in generate_samples(DatasetConfig(n_samples=150, seed=12)):
        prog = parse_program(str(s["program"]))
        exp = expand_program(prog, team=str(s["team"]))  # type: ignore[arg-type]
        item = parse_item({"id": "x", "command": s["command"], "team": s["team"],
                           "tasks": [t.as_eval() for t in prog.tasks()]})
        assert all(g.passed for g in grade_structural(item, exp.trees)), s["program"]


def test_legendary_cake_takes_missing_colours_then_restacks() -> None:
    exp = expand_program(parse_program("black_samurai take_layers stack yellow 2 ; black_samurai build_cake plate 3 legendary"))
    leaves = [el.tag for el in ET.fromstring(exp.trees["black_samurai"]).find("BehaviorTree").iter()
              if len(el) == 0 and el.tag not in BOOKKEEPING]
    assert leaves == ["TakeStack", "TakeLayers", "TakeLayers", "Restack", "PlaceCake"]


def test_wrappers_expand_to_retry_fallback_and_time_guard() -> None:
    exp = expand_program(parse_program(
        "orange_shogun retry 3 ( go_to center ) ; orange_shogun fallback ( take_layers pink ; take_layers brown ) ; "
        "orange_shogun if_time_left 20 ( funny_action )"))
    tree = ET.fromstring(exp.trees["orange_shogun"]).find("BehaviorTree")
    assert tree.find(".//RetryUntilSuccessful").get("num_attempts") == "3"  # type: ignore[union-attr]
    alternatives = list(tree.find(".//Fallback"))  # type: ignore[arg-type]
    assert [c.tag for c in alternatives] == ["RetryUntilSuccessful", "RetryUntilSuccessful"]
    assert [c[0][0].get("color") for c in alternatives] == ["pink", "brown"]  # each mechanism retried on a slip
    assert tree.find(".//TimeLeft").get("seconds") == "20"  # type: ignore[union-attr]


def test_a_second_legendary_cake_is_placed_from_the_same_restack() -> None:
    """Brown + yellow + pink re-stacked give three legendary cakes: the plan takes no more stacks."""
    exp = expand_program(parse_program("black_samurai build_cake plate 1 legendary ; "
                                       "black_samurai build_cake plate 2 legendary ; "
                                       "black_samurai build_cake plate 4 legendary ; "
                                       "black_samurai build_cake plate 5 legendary"))
    leaves = [el for el in ET.fromstring(exp.trees["black_samurai"]).find("BehaviorTree").iter()
              if len(el) == 0 and el.tag not in BOOKKEEPING]
    names = [(el.tag, el.get("plate") or el.get("color")) for el in leaves]
    assert names == [("TakeLayers", "brown"), ("TakeLayers", "yellow"), ("TakeLayers", "pink"), ("Restack", None),
                     ("PlaceCake", "plate_1"), ("PlaceCake", "plate_2"), ("PlaceCake", "plate_4"),
                     ("TakeLayers", "brown"), ("TakeLayers", "yellow"), ("TakeLayers", "pink"), ("Restack", None),
                     ("PlaceCake", "plate_5")]


def test_mechanism_actions_are_retried_and_driving_is_not() -> None:
    exp = expand_program(parse_program("black_samurai go_to center ; black_samurai funny_action"))
    tree = ET.fromstring(exp.trees["black_samurai"]).find("BehaviorTree")
    parents = {c: p for p in tree.iter() for c in p}  # type: ignore[union-attr]
    goto, funny = tree.find(".//GoTo"), tree.find(".//FunnyAction")  # type: ignore[union-attr]
    assert parents[goto].tag == "ForceSuccess"
    retry = parents[parents[funny]]
    assert retry.tag == "RetryUntilSuccessful" and retry.get("num_attempts") == "3"
    # between two attempts a pause in simulation time: the next attempt is not in the same tick
    pause = parents[funny].find("ForceFailure/Sleep")
    assert parents[funny].tag == "Fallback" and pause is not None and int(pause.get("msec")) >= 500


def test_going_home_comes_after_the_tasks_that_drive_elsewhere() -> None:
    from llm_mars.llm.expand import home_last

    prog = parse_program("black_samurai return_home ; black_samurai go_to center ; black_samurai funny_action")
    items = prog.robot_items("black_samurai")
    assert [t.type for t in home_last(items)] == ["go_to", "return_home", "funny_action"]
    kept = parse_program("black_samurai go_to center ; black_samurai return_home ; black_samurai funny_action")
    assert home_last(kept.robot_items("black_samurai")) == kept.robot_items("black_samurai")


def test_a_failed_task_fails_the_tree_and_the_next_task_still_runs() -> None:
    from llm_mars.bt.runtime import ManualClock
    from tests.bt.helpers import FakeRobot, robot_factory

    exp = expand_program(parse_program("black_samurai funny_action ; black_samurai go_to center"))

    def run(ctx: FakeRobot) -> str:
        clock = ManualClock()
        tree = robot_factory(ctx).create_tree_from_text(exp.trees["black_samurai"], clock=clock)  # type: ignore[arg-type]
        for _ in range(2000):
            status = tree.tick_once()
            if status != "RUNNING":
                return status
            ctx.step()
            clock.advance(100_000_000)  # a tick of the match: the pause between attempts passes
        return status

    failing = FakeRobot(fail_actions={"funny_action": "the disguise jammed"})
    assert run(failing) == "FAILURE"  # three attempts failed: the tree says so
    assert [e for e in failing.log if e == ("start", "funny_action")] == [("start", "funny_action")] * 3
    assert ("goal", (1.0, 1.5)) in failing.log  # and the next task was still done
    assert run(FakeRobot()) == "SUCCESS"  # the control


def test_the_combined_document_names_a_main_tree_as_bt_cpp_requires() -> None:
    # BehaviorTree.CPP 4.10 refuses a file of several trees without main_tree_to_execute.
    exp = expand_program(parse_program("black_samurai return_home ; orange_shogun funny_action"))
    root = ET.fromstring(exp.document)
    assert root.get("main_tree_to_execute") == "black_samurai"
    assert [t.get("ID") for t in root.findall("BehaviorTree")] == ["black_samurai", "orange_shogun"]
    single = ET.fromstring(exp.trees["orange_shogun"])
    assert single.get("main_tree_to_execute") is None  # one tree: nothing to choose


def test_a_basket_said_without_a_count_gets_what_the_plan_collected_so_misses_are_made_up():
    def fill_count(program: str) -> str:
        root = ET.fromstring(expand_program(parse_program(program)).trees["black_samurai"])
        return next(n.get("count") for n in root.iter("FillBasket"))

    assert fill_count("black_samurai collect_cherries support blue 10 ; black_samurai fill_basket") == "10"
    assert fill_count("black_samurai collect_cherries support blue 6 ; black_samurai fill_basket 4") == "4"
    assert fill_count("black_samurai fill_basket") == "10"  # nothing held: ten collected for it


def test_a_collect_without_a_count_leaves_room_for_a_later_collect_that_says_one() -> None:
    # "get some cherries, then six from the north rack": a full collector would take none at the north rack.
    import re

    from llm_mars.llm.expand import expand_program
    from llm_mars.llm.program import parse_program

    tree = expand_program(parse_program("orange_shogun collect_cherries ; orange_shogun collect_cherries support "
                                        "north 6 ; orange_shogun fill_basket")).trees["orange_shogun"]
    assert re.findall(r'<CollectCherries support="(\w+)" count="(\d+)"', tree) == [("support_blue", "4"),
                                                                                  ("support_north", "6")]
    assert '<FillBasket count="10"' in tree  # every cherry collected goes in
    alone = expand_program(parse_program("orange_shogun collect_cherries")).trees["orange_shogun"]
    assert 'count="10"' in alone  # nothing after it: a full collector


def test_a_cherry_fetched_for_a_cake_comes_from_a_support_no_task_empties() -> None:
    import re

    def supports(program: str, robot: str) -> list[str]:
        return re.findall(r'<CollectCherries support="(\w+)"', expand_program(parse_program(program)).trees[robot])

    # Alone, the cherry for plate 3 comes from the support nearest the plate: ours (the next nearest is
    # tried when the robot finds it empty).
    assert supports("orange_shogun cherry_on_cake plate 3", "orange_shogun") == ["support_blue", "support_south"]
    # The samurai takes all ten of ours: the shogun's cherry comes from the next nearest one.
    prog = "black_samurai collect_cherries support blue 10 ; orange_shogun cherry_on_cake plate 3"
    assert supports(prog, "orange_shogun") == ["support_south", "support_green"]
    assert "support_blue" not in supports("any collect_cherries ; orange_shogun cherry_on_cake plate 3", "orange_shogun")
    # A part of a support leaves the rest of it.
    prog = "black_samurai collect_cherries support blue 4 ; orange_shogun cherry_on_cake plate 3"
    assert supports(prog, "orange_shogun")[0] == "support_blue"
    # Ten cherries for the basket come from the support nearest it and empty it: the teammate's cherry for
    # the cake at home comes from another one, and the basket's own cherries still from the nearest.
    prog = "black_samurai build_cake plate 5 legendary ; black_samurai cherry_on_cake plate 5 ; orange_shogun fill_basket 10"
    assert supports(prog, "orange_shogun")[0] == "support_north"
    assert "support_north" not in supports(prog, "black_samurai") and supports(prog, "black_samurai")
    # A basket fed by the robot's own collect before it takes nothing more from the support by the basket.
    prog = ("black_samurai cherry_on_cake plate 5 ; orange_shogun collect_cherries support green 10 ; "
            "orange_shogun fill_basket 10")
    assert supports(prog, "black_samurai")[0] == "support_north"
