"""The evaluation's tree sources and simulators, picklable for ``evaluate(..., backend=...)``.

``match_simulator`` plays a benchmark item's trees in a real match, into its log; it returns a closure:
right for one process, but it cannot be sent to a worker. ``ModelTrees`` and ``MatchSimulate`` are the
picklable tree source and simulator: a task carries only the model's paths, and each worker loads the
model once (``batch.worker.worker_cache``).
The trees, the provenance recorded in TreeGenerated and the match are the same
as the closures give, so a parallel evaluation logs what a serial one logs.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Mapping

from ..eval.bench_format import BenchItem
from .worker import worker_cache

if TYPE_CHECKING:
    from ..match import MatchSpec

# (model key, command, team) -> the Generation last made for it in this process: generation and match
# of an item run in the same task, hence the same process, so the match can record its provenance.
_LAST: dict[tuple[Any, str, str], Any] = {}


def spec_for(item: BenchItem, until_done: bool = False) -> MatchSpec:
    """The MatchSpec of a benchmark item (its seed, team, opponents and the cakes its setup places)."""
    from ..match import MatchSpec

    cakes = dict(item.setup.opponent_cakes) if item.setup is not None else {}
    own = dict(item.setup.own_cakes) if item.setup is not None else {}
    return MatchSpec(seed=item.seed, team=item.team, opponents=item.opponents,
                     opponent_cakes={k: tuple(v) for k, v in cakes.items()},
                     own_cakes={k: tuple(v) for k, v in own.items()}, end_when_done=until_done)


def match_simulator(provenance: Callable[[BenchItem], dict[str, Any]] | None = None, until_done: bool = False):
    """A Simulate callable; ``provenance(item)`` gives run_match's model keyword arguments (or none)."""

    def simulate(item: BenchItem, trees: Mapping[str, str], log_path: Path) -> None:
        from ..match import play_to_log

        extra = provenance(item) if provenance is not None else {}
        play_to_log(spec_for(item, until_done), dict(trees), out=log_path, command=item.command,
                    benchmark_item=item.model_dump(mode="json"), **extra)
        return None  # the runner reads the log back: what is graded is what was recorded

    return simulate


@dataclass(frozen=True)
class ModelTrees:
    """generate(command, team) -> trees by a model; the shipped one when no path is given."""

    base_model: str | None = None
    bt_adapter: str | None = None

    @property
    def key(self) -> tuple[str, str | None, str | None]:
        return ("tree_generator", self.base_model, self.bt_adapter)

    def model(self) -> Any:
        def load() -> Any:
            from ..llm.generate import TreeGenerator, load_default_model

            if self.base_model is None and self.bt_adapter is None:
                return load_default_model()
            return TreeGenerator(base_path=self.base_model, bt_adapter=self.bt_adapter)

        return worker_cache(self.key, load)

    def warm_up(self) -> bool:
        """Load the model in this process if it is not loaded yet; True when this call loaded it."""
        from .worker import worker_cached

        if worker_cached(self.key):
            return False
        self.model()
        return True

    def __call__(self, command: str, team: str) -> dict[str, str]:
        g = self.model().generate(command, team=team)
        _LAST[(self.key, command, team)] = g
        return dict(g.trees)

    def would_ask(self, command: str, team: str) -> str | None:
        """What kind of question ``generate`` would ask back about the command (clarify.py), or None."""
        asked = self.model().clarification(command, team)
        return None if asked is None else str(asked.kind)

    def last_program(self, command: str, team: str) -> str | None:
        g = _LAST.get((self.key, command, team))
        return None if g is None else g.program

    def provenance(self, item: BenchItem) -> dict[str, Any]:
        """run_match's model keyword arguments for the trees last generated for the item's command."""
        from ..match.commanding import match_provenance

        g = _LAST.get((self.key, item.command, item.team))
        return {} if g is None else match_provenance(g)


@dataclass(frozen=True)
class MatchSimulate:
    """simulate(item, trees, log_path): the real match (``match_simulator``), provenance from ``trees_from``."""

    trees_from: ModelTrees | None = None
    until_done: bool = False  # without opponents, end once the trees are done (default: the full 100 s)

    def __call__(self, item: BenchItem, trees: Mapping[str, str], log_path: Path) -> None:
        provenance = self.trees_from.provenance if self.trees_from is not None else None
        return match_simulator(provenance, self.until_done)(item, trees, log_path)
