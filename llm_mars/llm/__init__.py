"""The language model: command -> compact task program -> BT.CPP trees; QA answers.

Public API (imported lazily: torch loads only when a model is used):
    load_default_model() -> TreeGenerator         the shipped base + bt + qa adapters
    TreeGenerator(base_path=None, bt_adapter=None, qa_adapter=None)
        .generate(command, team="blue") -> Generation   raises CommandRefused
        .answer(context, question) -> str
        .set_adapter(name) -> seconds
    train.build_dataset / train_base / train_bt / train_qa    fixed-budget training
"""
from __future__ import annotations

from typing import Any

_EXPORTS = {
    "load_default_model": "generate", "TreeGenerator": "generate", "Generation": "generate",
    "CommandRefused": "generate", "DecodingConfig": "generate",
    "parse_program": "program", "format_program": "program", "Program": "program", "Task": "program",
    "expand_program": "expand",
}


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        import importlib

        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'llm_mars.llm' has no attribute {name!r}")


__all__ = sorted(_EXPORTS)
