"""The qa adapter's ONNX export reads questions as the torch model does, and is used only for its own weights."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

pytest.importorskip("onnxruntime")

from llm_mars.app import ask as ask_module  # noqa: E402
from llm_mars.llm.generate import TreeGenerator  # noqa: E402
from llm_mars.llm.onnx_qa import OnnxQueryReader, export_qa_onnx  # noqa: E402

QUESTIONS = ("How many cherries does Orange Shogun hold?", "Where was opponent 2 at 40 s?",
             "Who collected more cherries, Black Samurai or Orange Shogun?", "why did the samurai stop",
             "What's our score now?", "What will the shogun do next at t=12?", "Is Black Samurai home?")


@pytest.fixture(scope="module")
def exported(tiny_model: dict[str, Path], tmp_path_factory: pytest.TempPathFactory) -> tuple[TreeGenerator, Path]:
    gen = TreeGenerator(tiny_model["base"], tiny_model["bt"], tiny_model["qa"])
    return gen, export_qa_onnx(gen, tmp_path_factory.mktemp("onnx") / "qa.onnx")


def test_the_export_reads_every_question_as_the_torch_model(exported):
    gen, path = exported
    reader = OnnxQueryReader(path, gen.base_path / "tokenizer.json")
    assert reader.meta == {"base_hash": gen.base_hash, "qa_adapter_hash": gen.adapters["qa"][1],
                           "format": "qa-query-v1"}
    for q in QUESTIONS:
        assert reader(q) == gen.read_query(q), q


def test_ask_uses_the_export_only_for_the_weights_it_came_from(exported, tmp_path):
    gen, path = exported
    root = tmp_path / "model"
    for name in ("base", "qa"):
        shutil.copytree(gen.adapters["qa"][0] if name == "qa" else gen.base_path, root / name)
    shutil.copyfile(path, root / "qa.onnx")
    answerer = ask_module._onnx_answerer(root)
    assert answerer is not None and answerer.name == "qa" and answerer.adapter_hash == gen.adapters["qa"][1]
    (root / "qa" / "adapter_config.json").write_text((root / "qa" / "adapter_config.json").read_text() + " ")
    assert ask_module._onnx_answerer(root) is None  # another adapter: the torch path reads the folders
