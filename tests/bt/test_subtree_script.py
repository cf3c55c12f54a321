"""SubTree port remapping, _autoremap, {=}, @root keys; the scripting language; the factory API."""
from __future__ import annotations

import re

import pytest

from llm_mars.bt import BehaviorTreeFactory, Blackboard, ManualClock, NodeStatus, StatefulActionNode
from llm_mars.bt.errors import BlackboardError, BTError, BTRuntimeError, ScriptSyntaxError
from llm_mars.bt.script import compile_script
from llm_mars.bt.spec import PortSpec

from .helpers import make_tree


def two_trees(main: str, sub: str) -> str:
    return (f'<root BTCPP_format="4" main_tree_to_execute="T"><BehaviorTree ID="T">{main}</BehaviorTree>'
            f'<BehaviorTree ID="S">{sub}</BehaviorTree></root>')


def test_subtree_ports_remap_to_the_parent_and_literals_stay_private():
    tree, _ = make_tree(two_trees('<Sequence><Script code="goal := 4"/><SubTree ID="S" target="{goal}" '
                                  'scale="2" out="{result}"/></Sequence>',
                                  '<Script code="out := target * scale; local := 1"/>'))
    assert tree.tick_once() == "SUCCESS"
    assert tree.blackboard.as_dict() == {"goal": 4, "result": 8}  # 'local' stays in the subtree
    sub_bb = tree.node("0/1/0").bb
    assert sub_bb.as_dict() == {"scale": 2, "local": 1}  # the literal is numeric, as in BT.CPP


def test_autoremap_shares_same_named_keys_but_not_private_ones():
    tree, _ = make_tree(two_trees('<Sequence><Script code="x := 1"/><SubTree ID="S" _autoremap="true"/></Sequence>',
                                  '<Script code="y := x + 1; _tmp := 5"/>'))
    tree.tick_once()
    assert tree.blackboard.as_dict() == {"x": 1, "y": 2}
    assert tree.node("0/1/0").bb.as_dict() == {"_tmp": 5}


def test_equals_shorthand_and_root_keys():
    tree, _ = make_tree(two_trees('<Sequence><Script code="n := 3"/><SubTree ID="S" n="{=}"/></Sequence>',
                                  '<Script code="@seen := n; n = n + 1"/>'))
    tree.tick_once()
    assert tree.blackboard.as_dict() == {"n": 4, "seen": 3}


def test_subtree_without_remapping_cannot_read_the_parent():
    tree, _ = make_tree(two_trees('<Sequence><Script code="x := 1"/><SubTree ID="S"/></Sequence>',
                                  '<ScriptCondition code="x == 1"/>'))
    with pytest.raises(BlackboardError, match="'x' does not exist"):
        tree.tick_once()


def test_blackboard_remap_chain():
    root = Blackboard()
    child = Blackboard(root, remap={"a": "b"})
    child.set("a", 5)
    assert root.get("b") == 5 and child.get("a") == 5 and child.has("a") and not root.has("a")


@pytest.mark.parametrize("code,value", [
    ("1 + 2 * 3", 7), ("(1 + 2) * 3", 9), ("7 / 2", 3.5), ("-2 + 5", 3), ("1 < 2 && 2 < 3", True),
    ("1 < 2 < 1", False), ("'a' .. 1", "a1"), ("true ? 'y' : 'n'", "y"), ("!(1 == 1) || 0", False),
    ("3 & 1 | 4", 5), ("'5' == 5", True), ("0.1 + 0.2 == 0.3", True), ("a := 2; a += 3; a * 2", 10),
])
def test_script_expressions(code, value):
    env = Blackboard()
    assert compile_script(code)(env) == value


@pytest.mark.parametrize("code,where", [("a := ", "column 6"), ("1 +* 2", "column 4"), ("(1", "end of script"),
                                        ("a = 1 2", "expected ';'"), ("x $ 1", "unexpected character '$'")])
def test_script_syntax_errors_say_where(code, where):
    with pytest.raises(ScriptSyntaxError, match=re.escape(where)):
        compile_script(code)


class MoveTo(StatefulActionNode):
    PORTS = (PortSpec("goal", "double"), PortSpec("reached", direction="output", required=False))

    def on_start(self) -> str:
        self.target = self.get_input("goal")
        return NodeStatus.RUNNING

    def on_running(self) -> str:
        if self.now_ns() >= 1_000_000_000:
            self.set_output("reached", self.target)
            return NodeStatus.SUCCESS
        return NodeStatus.RUNNING


def test_factory_api_with_a_stateful_action_typed_ports_and_outputs():
    factory = BehaviorTreeFactory()
    factory.register_action("MoveTo", MoveTo)
    factory.register_condition("IsFar", lambda node: node.get_input("d") > 1.0, ports=[PortSpec("d", "double")])
    factory.register_tree_from_text('<root BTCPP_format="4"><BehaviorTree ID="go"><Sequence><IsFar d="{dist}"/>'
                                    '<MoveTo goal="{dist}" reached="{at}"/></Sequence></BehaviorTree></root>')
    clock = ManualClock()
    bb = Blackboard()
    bb["dist"] = "2.5"  # a string entry is converted to the port's type
    tree = factory.create_tree("go", blackboard=bb, clock=clock)
    assert tree.tick_once() == "RUNNING"
    clock.advance(1_000_000_000)
    assert tree.tick_once() == "SUCCESS"
    assert bb["at"] == 2.5
    assert factory.registered_behavior_trees() == ["go"]
    with pytest.raises(BTError, match="already registered"):
        factory.register_action("MoveTo", MoveTo)


def test_factory_refuses_a_tree_using_an_unregistered_node_at_registration():
    factory = BehaviorTreeFactory()
    with pytest.raises(BTError, match="unknown node 'MoveTo'"):
        factory.register_tree_from_text('<root BTCPP_format="4"><BehaviorTree ID="t"><MoveTo goal="1"/>'
                                        '</BehaviorTree></root>')


def test_sync_action_returning_running_is_an_error():
    factory = BehaviorTreeFactory()
    factory.register_action("Bad", lambda node: "RUNNING")
    tree = factory.create_tree_from_text('<root BTCPP_format="4"><BehaviorTree ID="t"><Bad/></BehaviorTree></root>')
    with pytest.raises(BTRuntimeError, match="must not return RUNNING"):
        tree.tick_once()
