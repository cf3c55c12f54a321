"""The weights shipped in llm_mars/data/model load and turn a simple command into the right tree."""
from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from llm_mars.bt.library import robot_library
from llm_mars.bt.validate import load_document
from llm_mars.llm.generate import default_model_dir, load_default_model

pytestmark = pytest.mark.skipif(not (default_model_dir() / "base" / "config.json").exists(),
                                reason="no shipped weights in llm_mars/data/model (run llm_mars.training)")


def test_shipped_weights_fit_the_size_budget() -> None:
    total = sum(p.stat().st_size for p in default_model_dir().rglob("*") if p.is_file())
    assert total <= 30 * 1024 * 1024


def test_shipped_model_writes_the_tree_of_a_simple_command() -> None:
    gen = load_default_model()
    out = gen.generate("Black Samurai, take stack pink 2, then go home.")
    doc = out.trees["black_samurai"]
    load_document(doc, robot_library())
    leaves = [(el.tag, {k: v for k, v in el.attrib.items() if k != "_onFailure"})
              for el in ET.fromstring(doc).find("BehaviorTree").iter()
              if len(el) == 0 and el.tag not in ("Script", "ScriptCondition", "Sleep")]
    assert leaves == [("TakeStack", {"stack": "stack_pink_2"}), ("ReturnHome", {})]
    assert out.adapter_id == "bt" and len(out.base_hash) == 16
