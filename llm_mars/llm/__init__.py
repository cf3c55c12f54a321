"""The language model: command -> compact task program -> BT.CPP trees; QA answers (its training:
llm_mars/training.py, above this package and the training data).

Public API (imported lazily: torch loads only when a model is used):
    default_model_dir(), default_model_available()  the shipped weights' folder, and whether it holds any
    load_default_model() -> TreeGenerator         the shipped base + bt + qa adapters
    TreeGenerator(base_path=None, bt_adapter=None, qa_adapter=None)
        .generate(command, team="blue") -> Generation   raises CommandRefused
        .answer(context, question) -> str
        .set_adapter(name) -> seconds
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

from .._lazy import lazy_exports

_EXPORTS = {
    "load_default_model": "generate", "TreeGenerator": "generate", "Generation": "generate",
    "CommandRefused": "generate", "DecodingConfig": "generate",
    "parse_program": "program", "format_program": "program", "Program": "program", "Task": "program",
    "expand_program": "expand",
}


def default_model_dir() -> Path:
    """Where the shipped weights live (llm_mars/data/model): base/, bt/, qa/, qa.onnx and bt.onnx."""
    return Path(str(resources.files("llm_mars.data").joinpath("model")))


def default_model_available() -> bool:
    """Whether weights are installed there (told without importing torch)."""
    return (default_model_dir() / "base" / "config.json").is_file()


__all__ = sorted(_EXPORTS) + ["default_model_available", "default_model_dir"]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
