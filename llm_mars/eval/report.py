"""One item's grades (ItemResult) and an evaluation's summary: per item, per task count, the seed's average.

Accuracies are percentages of tasks passed. Per task count they are over the
items with that many tasks; "average_1_6" is the mean of the six per-count
figures, the way the seed reports its 79.28%.
"""
from __future__ import annotations

import statistics
from dataclasses import dataclass, field
from typing import Any, Sequence

from .grades import TaskGrade, precision_pct

SEED_AVERAGE_PCT = 79.28  # LLM-MARS (Lykov et al. 2023): task integration over 60 commands, by hand
TASK_COUNTS = (1, 2, 3, 4, 5, 6)


@dataclass
class ItemResult:
    id: str
    command: str
    n_tasks: int
    task_types: list[str]
    valid: bool
    problems: list[str] = field(default_factory=list)
    latency_s: float | None = None
    structural: list[TaskGrade] = field(default_factory=list)
    execution: list[TaskGrade] | None = None  # None: not simulated
    log: str | None = None
    program: str | None = None  # the task program the model wrote (None: trees given by hand)
    extras: list[Any] = field(default_factory=list)  # execution.Extra: done, not asked for
    retracted: list[Any] = field(default_factory=list)  # execution.Extra: asked, taken back, done
    tags: list[str] = field(default_factory=list)

    @property
    def precision_pct(self) -> float | None:
        """Asked tasks done over everything done (asked, unasked, retracted), by execution."""
        if self.execution is None:
            return None
        return precision_pct(sum(g.passed for g in self.execution), len(self.extras) + len(self.retracted))

    def to_json(self) -> dict[str, Any]:
        return {
            "id": self.id, "command": self.command, "n_tasks": self.n_tasks, "task_types": self.task_types,
            "valid": self.valid, "problems": self.problems, "latency_s": self.latency_s,
            "structural_pct": _pct(self.structural),
            "execution_pct": _pct(self.execution) if self.execution is not None else None,
            "structural": [g.to_json() for g in self.structural],
            "execution": [g.to_json() for g in self.execution] if self.execution is not None else None,
            "tasks_done": [g.index for g in self.execution if g.passed] if self.execution is not None else None,
            "extra_tasks": [e.to_json() for e in self.extras],
            "retracted_done": [e.to_json() for e in self.retracted],
            "precision_pct": self.precision_pct,
            "program": self.program,
            "tags": self.tags,
            "log": self.log,
        }


def _pct(grades: Sequence[TaskGrade] | None) -> float | None:
    if not grades:
        return None
    return round(100.0 * sum(g.passed for g in grades) / len(grades), 2)


def _mean(xs: Sequence[float]) -> float | None:
    return round(sum(xs) / len(xs), 2) if xs else None


def summarize(results: Sequence[ItemResult], bench: str = "", source: str = "",
              test_set: bool = False) -> dict[str, Any]:
    """The JSON summary: per item, per task count, average over 1..6, valid-tree rate, latency."""
    by_count: dict[str, Any] = {}
    measures = ("structural", "execution")
    for n in sorted({r.n_tasks for r in results} | set(TASK_COUNTS)):
        rs = [r for r in results if r.n_tasks == n]
        entry: dict[str, Any] = {"items": len(rs), "tasks": sum(r.n_tasks for r in rs)}
        for m in measures:
            grades = [g for r in rs for g in (getattr(r, m) or [])]
            simulated = all(getattr(r, m) is not None for r in rs)
            entry[m] = _pct(grades) if rs and simulated else None
        by_count[str(n)] = entry
    avg = {m: _mean([by_count[str(n)][m] for n in TASK_COUNTS if by_count[str(n)][m] is not None]) for m in measures}
    overall = {}
    for m in measures:
        grades = [g for r in results for g in (getattr(r, m) or [])]
        overall[m] = _pct(grades) if all(getattr(r, m) is not None for r in results) else None
    lat = [r.latency_s for r in results if r.latency_s is not None]
    simulated = [r for r in results if r.execution is not None]
    done = sum(g.passed for r in simulated for g in r.execution or [])
    extra = sum(len(r.extras) for r in simulated)
    retracted = sum(len(r.retracted) for r in simulated)
    precision = {
        "pct": precision_pct(done, extra + retracted) if simulated else None,
        "tasks_done": done, "extra_tasks": extra, "retracted_done": retracted,
        "items_with_extra_work": sum(1 for r in simulated if r.extras or r.retracted),
    }
    return {
        "bench": bench,
        "source": source,
        "test_set": test_set,
        "items": len(results),
        "tasks": sum(r.n_tasks for r in results),
        "valid_tree_rate_pct": round(100.0 * sum(r.valid for r in results) / len(results), 2) if results else None,
        "latency_s": {"n": len(lat), "mean": _mean(lat), "median": round(statistics.median(lat), 3) if lat else None,
                      "max": round(max(lat), 3) if lat else None},
        "by_task_count": by_count,
        "average_1_6_pct": avg,
        "overall_pct": overall,
        "precision": precision,
        "seed_average_pct": SEED_AVERAGE_PCT,
        "per_item": [r.to_json() for r in results],
    }
