"""From an operator's command to the trees of a match, through the language model."""
from __future__ import annotations

from pathlib import Path
from typing import Any

from .runner import Generation

DEFAULT_COMMAND = ("Black Samurai, build two legendary cakes on plates 1 and 2; "
                   "Orange Shogun, fill the basket with cherries and be home before the end")


def default_command() -> str:
    return DEFAULT_COMMAND


def generate_for_match(command: str, team: str = "blue", base_model: str | None = None,
                       bt_adapter: str | None = None) -> tuple[dict[str, str], dict[str, Any]]:
    """Trees for both robots and the run_match keyword arguments that record their provenance."""
    from ..llm.generate import TreeGenerator, load_default_model

    if base_model is None and bt_adapter is None:
        generator = load_default_model()
    else:
        generator = TreeGenerator(base_path=Path(base_model) if base_model else None,
                                  bt_adapter=Path(bt_adapter) if bt_adapter else None)
    g = generator.generate(command, team=team)
    return dict(g.trees), {"command": command, **match_provenance(g)}


def match_provenance(g: Any) -> dict[str, Any]:
    """run_match's keyword arguments that record which model, adapter and decoding wrote the trees."""
    from ..msgs.run import ModelRef

    # The task program goes with the decoding record: what the model wrote, beside how it was decoded.
    decoding = {**dict(g.decoding), "program": g.program} if getattr(g, "program", None) else dict(g.decoding)
    prov = Generation(model_id=g.model_id, base_hash=g.base_hash, adapter_id=g.adapter_id,
                      adapter_hash=g.adapter_hash, decoding=decoding)
    return {"generation": {robot: prov for robot in g.trees},
            "base_model": ModelRef(id=g.model_id, hash=g.base_hash),
            "adapters": (ModelRef(id=g.adapter_id, hash=g.adapter_hash),)}
