"""The evaluation's tree source when a model writes the trees (``llm-mars eval`` without --trees)."""
from __future__ import annotations

from typing import Any, Callable

from ..match import Generation as TreeProvenance
from ..msgs.run import ModelRef
from .bench_format import BenchItem


def model_generator(base_model: str | None = None, bt_adapter: str | None = None
                    ) -> tuple[Callable[[str, str], dict[str, str]], Callable[[BenchItem], dict[str, Any]]]:
    """(generate, provenance): generate(command, team) -> trees, and the provenance of the last
    generation for that command, recorded in the match's TreeGenerated events."""
    from ..llm.generate import TreeGenerator, load_default_model

    generator = load_default_model() if base_model is None and bt_adapter is None else \
        TreeGenerator(base_path=base_model, bt_adapter=bt_adapter)
    last: dict[tuple[str, str], Any] = {}

    def generate(command: str, team: str) -> dict[str, str]:
        g = generator.generate(command, team=team)
        last[(command, team)] = g
        return dict(g.trees)

    def provenance(item: BenchItem) -> dict[str, Any]:
        g = last.get((item.command, item.team))
        if g is None:
            return {}
        prov = TreeProvenance(model_id=g.model_id, base_hash=g.base_hash, adapter_id=g.adapter_id,
                              adapter_hash=g.adapter_hash, decoding=dict(g.decoding))
        return {"generation": {robot: prov for robot in g.trees},
                "base_model": ModelRef(id=g.model_id, hash=g.base_hash),
                "adapters": (ModelRef(id=g.adapter_id, hash=g.adapter_hash),)}

    return generate, provenance
