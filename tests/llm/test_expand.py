from __future__ import annotations

import xml.etree.ElementTree as ET

from llm_mars.bt.library import robot_library
from llm_mars.bt.validate import load_document
from llm_mars.dataset.bt_samples import DatasetConfig, generate_samples
from llm_mars.eval.bench_format import parse_item
from llm_mars.eval.structural import grade_structural
from llm_mars.llm.expand import expand_program
from llm_mars.llm.program import parse_program

BUILTINS = {"Sequence", "Fallback", "ForceSuccess", "RetryUntilSuccessful", "AlwaysSuccess"}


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
              if len(el) == 0]
    assert leaves == ["TakeStack", "TakeLayers", "TakeLayers", "Restack", "PlaceCake"]


def test_wrappers_expand_to_retry_fallback_and_time_guard() -> None:
    exp = expand_program(parse_program(
        "orange_shogun retry 3 ( go_to center ) ; orange_shogun fallback ( take_layers pink ; take_layers brown ) ; "
        "orange_shogun if_time_left 20 ( funny_action )"))
    tree = ET.fromstring(exp.trees["orange_shogun"]).find("BehaviorTree")
    assert tree.find(".//RetryUntilSuccessful").get("num_attempts") == "3"  # type: ignore[union-attr]
    alternatives = list(tree.find(".//Fallback"))  # type: ignore[arg-type]
    assert [c.tag for c in alternatives] == ["RetryUntilSuccessful", "RetryUntilSuccessful"]
    assert [c[0].get("color") for c in alternatives] == ["pink", "brown"]  # each mechanism retried on a slip
    assert tree.find(".//TimeLeft").get("seconds") == "20"  # type: ignore[union-attr]


def test_a_second_legendary_cake_is_placed_from_the_same_restack() -> None:
    """Brown + yellow + pink re-stacked give three legendary cakes: the plan takes no more stacks."""
    exp = expand_program(parse_program("black_samurai build_cake plate 1 legendary ; "
                                       "black_samurai build_cake plate 2 legendary ; "
                                       "black_samurai build_cake plate 4 legendary ; "
                                       "black_samurai build_cake plate 5 legendary"))
    leaves = [el for el in ET.fromstring(exp.trees["black_samurai"]).find("BehaviorTree").iter() if len(el) == 0]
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
    assert parents[funny].tag == "RetryUntilSuccessful" and parents[funny].get("num_attempts") == "3"


def test_robot_without_tasks_gets_an_idle_tree() -> None:
    exp = expand_program(parse_program("black_samurai return_home"))
    tree = ET.fromstring(exp.trees["orange_shogun"]).find("BehaviorTree")
    assert [c.tag for c in tree] == ["AlwaysSuccess"]  # type: ignore[union-attr]
