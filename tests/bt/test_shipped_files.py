"""Every tree file the project ships is one BehaviorTree.CPP 4.10 loads as it is: format 4 said, a
TreeNodesModel for the robots' nodes, and a main tree named when the file holds several."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import llm_mars
from llm_mars.bt.library import robot_library
from llm_mars.bt.validate import load_document

DATA = Path(llm_mars.__file__).parent / "data"
FILES = sorted((DATA / "strategies").glob("*.xml")) + sorted((DATA / "bench" / "reference_trees").glob("*.xml"))


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_a_shipped_tree_file_loads_as_bt_cpp_requires(path: Path) -> None:
    root = ET.fromstring(path.read_text())
    assert root.get("BTCPP_format") == "4"
    model = root.find("TreeNodesModel")
    assert model is not None
    declared = {el.get("ID") for el in model}
    used = {el.tag for tree in root.findall("BehaviorTree") for el in tree.iter()} & set(robot_library().nodes)
    assert used <= declared, used - declared  # "Node not recognized" otherwise
    if len(root.findall("BehaviorTree")) > 1:
        assert root.get("main_tree_to_execute") in {t.get("ID") for t in root.findall("BehaviorTree")}
    assert load_document(path.read_text(), robot_library()).warnings == []
