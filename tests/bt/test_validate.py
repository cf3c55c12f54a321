"""Parsing and validation: typed errors with line, tree, node path and a suggestion."""
from __future__ import annotations

import pytest

from llm_mars.bt.errors import ChildCountError, DocumentError, MissingPortError, ModelMismatchError, \
    PortValueError, ScriptSyntaxError, SubTreeError, UnknownNodeError, UnknownPortError, UnsafeXMLError, \
    XMLSyntaxError
from llm_mars.bt.library import robot_library
from llm_mars.bt.validate import load_document, validate_document
from llm_mars.bt.xml import parse_document

LIB = robot_library()


def doc(body: str, extra: str = "") -> str:
    return f'<root BTCPP_format="4">\n<BehaviorTree ID="main">\n{body}\n</BehaviorTree>{extra}\n</root>'


def test_unknown_node_reports_line_and_suggestion():
    text = doc('<Sequence>\n  <GoTo place="center"/>\n  <TakeStak stack="stack_brown_1"/>\n</Sequence>')
    with pytest.raises(UnknownNodeError) as e:
        load_document(text, LIB)
    assert str(e.value).startswith("unknown node 'TakeStak' at line 5, did you mean 'TakeStack'?")
    assert (e.value.line, e.value.tree, e.value.path, e.value.suggestion) == (5, "main", "0/1", "TakeStack")


def test_v3_name_in_a_v4_document_suggests_its_v4_name():
    with pytest.raises(UnknownNodeError, match="did you mean 'SequenceWithMemory'"):
        load_document(doc('<SequenceStar><AlwaysSuccess/></SequenceStar>'))


@pytest.mark.parametrize("body,message", [
    ('<Inverter><AlwaysSuccess/><AlwaysSuccess/></Inverter>', "decorator 'Inverter' takes exactly 1 child, it has 2"),
    ('<Sequence/>', "control 'Sequence' takes at least 1 child, it has 0"),
    ('<ReturnHome><AlwaysSuccess/></ReturnHome>', "action 'ReturnHome' takes no children, it has 1"),
    ('<IfThenElse><AlwaysSuccess/></IfThenElse>', "control 'IfThenElse' takes 2 to 3 children, it has 1"),
])
def test_wrong_child_counts(body, message):
    with pytest.raises(ChildCountError, match=message):
        load_document(doc(body), LIB)


def test_unknown_port_with_suggestion():
    with pytest.raises(UnknownPortError) as e:
        load_document(doc('<TakeStack stak="stack_brown_1"/>'), LIB)
    assert e.value.suggestion == "stack" and e.value.line == 3


def test_bad_port_literal_types():
    with pytest.raises(PortValueError, match=r"port 'count' of 'FillBasket' \(int\): 'lots' is not an integer"):
        load_document(doc('<FillBasket count="lots"/>'), LIB)
    with pytest.raises(PortValueError, match="is not a number"):
        load_document(doc('<GoToPoint x="1.0" y="abc"/>'), LIB)
    with pytest.raises(PortValueError, match="is not a boolean"):
        load_document(doc('<RunOnce then_skip="maybe"><AlwaysSuccess/></RunOnce>'))


def test_port_choices_with_suggestion():
    with pytest.raises(PortValueError) as e:
        load_document(doc('<PlaceCake plate="plate_22"/>'), LIB)
    assert "not one of the choices" in e.value.message and e.value.suggestion == "plate_2"


def test_blackboard_pointers_skip_literal_checks():
    load_document(doc('<Sequence><SetBlackboard value="plate_3" output_key="p"/><PlaceCake plate="{p}"/></Sequence>'),
                  LIB)


def test_missing_required_port():
    with pytest.raises(MissingPortError, match="'TakeStack' is missing its required port 'stack'"):
        load_document(doc('<TakeStack/>'), LIB)
    load_document(doc('<CollectCherries support="support_north"/>'), LIB)  # count has a default


def test_missing_subtree_with_suggestion():
    text = ('<root BTCPP_format="4"><BehaviorTree ID="main"><SubTree ID="colect"/></BehaviorTree>'
            '<BehaviorTree ID="collect"><AlwaysSuccess/></BehaviorTree></root>')
    with pytest.raises(SubTreeError) as e:
        load_document(text)
    assert e.value.suggestion == "collect" and "missing tree 'colect'" in str(e.value)


def test_recursive_subtree_is_an_error():
    text = ('<root BTCPP_format="4"><BehaviorTree ID="a"><SubTree ID="b"/></BehaviorTree>'
            '<BehaviorTree ID="b"><Sequence><SubTree ID="a"/></Sequence></BehaviorTree></root>')
    with pytest.raises(SubTreeError, match="recursive SubTree: a -> b -> a"):
        load_document(text)


def test_explicit_syntax_and_kind_mismatch():
    d = load_document(doc('<Control ID="Sequence"><Action ID="TakeStack" stack="stack_pink_1"/></Control>'), LIB)
    n = d.trees["main"].root
    assert (n.type_name, n.children[0].type_name, n.children[0].attrs) == \
        ("Sequence", "TakeStack", {"stack": "stack_pink_1"})
    with pytest.raises(DocumentError, match="'HoldingLayers' is a Condition, written as <Action>"):
        load_document(doc('<Action ID="HoldingLayers"/>'), LIB)


def test_script_syntax_errors_are_reported_with_the_node():
    with pytest.raises(ScriptSyntaxError) as e:
        load_document(doc('<Script code="a := (1 + "/>'))
    assert e.value.path == "0" and "code of 'Script'" in e.value.message


def test_validate_document_lists_every_problem():
    text = doc('<Sequence>\n<GoTo plac="center"/>\n<Fallbak><AlwaysSuccess/></Fallbak>\n<Inverter/>\n</Sequence>')
    errors = validate_document(parse_document(text), LIB)
    kinds = sorted(type(e).__name__ for e in errors)
    assert kinds == ["ChildCountError", "MissingPortError", "UnknownNodeError", "UnknownPortError"]
    assert {e.line for e in errors} == {4, 5, 6}


def test_stable_node_paths():
    d = parse_document(doc('<Sequence><Fallback><AlwaysFailure/><AlwaysSuccess/></Fallback><Wait seconds="1"/>'
                           '</Sequence>'))
    assert [n.path for n in d.trees["main"].root.walk()] == ["0", "0/0", "0/0/0", "0/0/1", "0/1"]


def test_document_structure_errors():
    with pytest.raises(DocumentError, match="must be <root>"):
        parse_document('<tree/>')
    with pytest.raises(DocumentError, match="every tree needs an ID"):
        parse_document('<root BTCPP_format="4"><BehaviorTree><AlwaysSuccess/></BehaviorTree>'
                       '<BehaviorTree ID="b"><AlwaysSuccess/></BehaviorTree></root>')
    with pytest.raises(DocumentError, match="exactly one child, it has 2"):
        parse_document(doc('<AlwaysSuccess/><AlwaysSuccess/>'))
    with pytest.raises(DocumentError, match="main_tree_to_execute 'x' is not a tree"):
        parse_document('<root BTCPP_format="4" main_tree_to_execute="x"><BehaviorTree ID="a"><AlwaysSuccess/>'
                       '</BehaviorTree></root>')
    with pytest.raises(DocumentError, match="clashes with a node name"):
        load_document('<root BTCPP_format="4"><BehaviorTree ID="GoTo"><AlwaysSuccess/></BehaviorTree></root>', LIB)


def test_malformed_xml_has_a_line():
    with pytest.raises(XMLSyntaxError) as e:
        parse_document('<root BTCPP_format="4">\n<BehaviorTree ID="a">\n<Sequence>\n</BehaviorTree></root>')
    assert e.value.line == 4


def test_doctype_and_entities_are_refused():
    bomb = ('<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;">]>'
            '<root BTCPP_format="4"><BehaviorTree ID="a"><Script code="&lol2;"/></BehaviorTree></root>')
    with pytest.raises(UnsafeXMLError, match="DOCTYPE"):
        parse_document(bomb)


def test_huge_or_deep_input_is_refused():
    with pytest.raises(UnsafeXMLError, match="exceeds the limit"):
        parse_document("<root>" + " " * 3_000_000 + "</root>")
    deep = "<Inverter>" * 200 + "<AlwaysSuccess/>" + "</Inverter>" * 200
    with pytest.raises(UnsafeXMLError, match="nested deeper"):
        parse_document(doc(deep))


MODEL = ('\n<TreeNodesModel>\n  <Action ID="TakeStack"><input_port name="stack" type="std::string"/></Action>\n'
         '  <Action ID="Fly"><input_port name="to"/></Action>\n'
         '  <Condition ID="TimeLeft"><input_port name="seconds" type="int"/></Condition>\n</TreeNodesModel>')


def test_tree_nodes_model_is_checked_against_the_library():
    errors = validate_document(parse_document(doc('<TakeStack stack="stack_pink_2"/>', MODEL)), LIB)
    assert all(isinstance(e, ModelMismatchError) for e in errors)
    messages = sorted(e.message for e in errors)
    assert messages == ["<TreeNodesModel> declares 'Fly', unknown to the library",
                        "<TreeNodesModel> of 'TimeLeft': port 'seconds' is int, the library says double"]
    assert {e.line for e in errors} == {7, 8}
