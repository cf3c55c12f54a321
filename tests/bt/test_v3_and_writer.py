"""v3 input converted to v4; TreeNodesModel export; strict v4 documents written."""
from __future__ import annotations

from llm_mars.bt.library import robot_library
from llm_mars.bt.spec import Library, NodeSpec, PortSpec
from llm_mars.bt.validate import load_document, validate_document
from llm_mars.bt.writer import tree_nodes_model_xml, write_document
from llm_mars.bt.xml import parse_document

from .helpers import make_tree

LIB = robot_library()


def test_v3_sequence_star_and_parallel_thresholds_become_v4():
    text = ('<root BTCPP_format="3" main_tree_to_execute="main"><BehaviorTree ID="main">'
            '<Parallel success_threshold="2" failure_threshold="1"><SequenceStar><AlwaysSuccess/></SequenceStar>'
            '<Control ID="SequenceStar"><AlwaysSuccess/></Control><RetryUntilSuccesful num_attempts="2">'
            '<AlwaysSuccess/></RetryUntilSuccesful></Parallel></BehaviorTree></root>')
    d = load_document(text)
    root = d.trees["main"].root
    assert d.format == "3" and d.warnings == ["BTCPP_format 3: converted to 4"]
    assert root.attrs == {"success_count": "2", "failure_count": "1"}
    assert [c.type_name for c in root.children] == ["SequenceWithMemory", "SequenceWithMemory", "RetryUntilSuccessful"]


def test_v3_subtree_remapping_becomes_braced_and_shared_blackboard_becomes_autoremap():
    text = ('<root BTCPP_format="3" main_tree_to_execute="main"><BehaviorTree ID="main"><Sequence>'
            '<SubTree ID="sub" goal="move_goal"/><SubTree ID="sub" __shared_blackboard="true"/>'
            '<SubTreePlus ID="sub" goal="{g}" __autoremap="1"/></Sequence></BehaviorTree>'
            '<BehaviorTree ID="sub"><AlwaysSuccess/></BehaviorTree></root>')
    d = load_document(text)
    a, b, c = d.trees["main"].root.children
    assert (a.subtree_id, a.attrs) == ("sub", {"goal": "{move_goal}"})
    assert b.attrs == {"_autoremap": "true"}
    assert (c.type_name, c.attrs) == ("SubTree", {"goal": "{g}", "_autoremap": "1"})
    assert d.warnings[0].startswith("BTCPP_format 3")


def test_a_file_without_a_version_is_read_as_format_4_with_a_warning():
    # As BehaviorTree.CPP 4.10 does: a literal SubTree port stays a literal, not a remap.
    text = ('<root main_tree_to_execute="main"><BehaviorTree ID="main">'
            '<SubTree ID="sub" first="stack_pink_3"/></BehaviorTree>'
            '<BehaviorTree ID="sub"><AlwaysSuccess/></BehaviorTree></root>')
    d = load_document(text)
    assert d.trees["main"].root.attrs == {"first": "stack_pink_3"}
    assert d.warnings[0].startswith("no BTCPP_format attribute: read as format 4")


def test_converted_v3_tree_runs_with_v4_semantics():
    text = ('<root BTCPP_format="3"><BehaviorTree ID="T"><SequenceStar><Count/><Count/></SequenceStar>'
            '</BehaviorTree></root>')
    tree, _ = make_tree(text)
    assert tree.tick_exactly_once() == "RUNNING"  # SequenceWithMemory's wake-up yield
    assert tree.tick_exactly_once() == "SUCCESS"


def test_tree_nodes_model_export_lists_ports_types_and_defaults():
    lib = Library({"MoveTo": NodeSpec("MoveTo", "Action", (
        PortSpec("goal", description="where"), PortSpec("speed", "double", required=False, default="0.5"),
        PortSpec("result", "int", direction="output", required=False)))})
    xml = tree_nodes_model_xml(lib, indent="")
    assert xml == ('<TreeNodesModel>\n  <Action ID="MoveTo">\n'
                   '    <input_port name="goal" type="std::string">where</input_port>\n'
                   '    <input_port name="speed" type="double" default="0.5"/>\n'
                   '    <output_port name="result" type="int"/>\n  </Action>\n</TreeNodesModel>')


def test_write_document_is_strict_v4_and_validates_against_its_own_model():
    text = write_document({"black_samurai": '<Sequence><TakeStack stack="stack_brown_1"/>'
                                            '<PlaceCake plate="plate_1"/></Sequence>',
                           "orange_shogun": '<BehaviorTree ID="orange_shogun"><SequenceStar><ReturnHome/>'
                                            '</SequenceStar></BehaviorTree>'}, LIB)
    d = parse_document(text)
    assert d.format == "4" and not d.warnings and list(d.trees) == ["black_samurai", "orange_shogun"]
    assert d.trees["orange_shogun"].root.type_name == "SequenceWithMemory"
    assert d.model is not None and set(d.model.nodes) == set(LIB.nodes)
    assert validate_document(d, d.model) == []
    assert validate_document(d, LIB) == []


def test_write_document_escapes_scripts():
    text = write_document({"t": '<ScriptCondition code="a &lt; 2 &amp;&amp; b == \'x\'"/>'}, Library({}))
    assert 'code="a &lt; 2 &amp;&amp; b == \'x\'"' in text
    assert parse_document(text).trees["t"].root.attrs["code"] == "a < 2 && b == 'x'"
