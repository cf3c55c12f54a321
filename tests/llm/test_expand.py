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
    assert [c.tag for c in tree.find(".//Fallback")] == ["TakeLayers", "TakeLayers"]  # type: ignore[union-attr]
    assert tree.find(".//TimeLeft").get("seconds") == "20"  # type: ignore[union-attr]


def test_robot_without_tasks_gets_an_idle_tree() -> None:
    exp = expand_program(parse_program("black_samurai return_home"))
    tree = ET.fromstring(exp.trees["orange_shogun"]).find("BehaviorTree")
    assert [c.tag for c in tree] == ["AlwaysSuccess"]  # type: ignore[union-attr]
