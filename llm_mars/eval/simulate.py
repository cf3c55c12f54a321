"""The evaluation's ``simulate``: play a benchmark item's trees in a real match, into its log."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Mapping

from ..match import MatchSpec, play_to_log
from .bench_format import BenchItem


def spec_for(item: BenchItem, until_done: bool = False) -> MatchSpec:
    cakes = dict(item.setup.opponent_cakes) if item.setup is not None else {}
    own = dict(item.setup.own_cakes) if item.setup is not None else {}
    return MatchSpec(seed=item.seed, team=item.team, opponents=item.opponents,
                     opponent_cakes={k: tuple(v) for k, v in cakes.items()},
                     own_cakes={k: tuple(v) for k, v in own.items()}, end_when_done=until_done)


def match_simulator(provenance: Callable[[BenchItem], dict[str, Any]] | None = None, until_done: bool = False):
    """A Simulate callable; ``provenance(item)`` gives run_match's model keyword arguments (or none)."""

    def simulate(item: BenchItem, trees: Mapping[str, str], log_path: Path) -> None:
        extra = provenance(item) if provenance is not None else {}
        play_to_log(spec_for(item, until_done), dict(trees), out=log_path, command=item.command,
                    benchmark_item=item.model_dump(mode="json"), **extra)
        return None  # the runner reads the log back: what is graded is what was recorded

    return simulate
