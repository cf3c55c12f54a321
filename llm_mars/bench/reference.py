"""Benchmark: the hand-written reference trees, graded on the real simulator.

The shipped benchmark's items that have a reference tree (``llm_mars/data/bench/reference_trees/``)
are evaluated with those trees in real, seeded 100 s matches and graded by both measures. The trees
were written to do exactly what their commands ask, so every task below 100% is a robot that did
not get there (or a grader that cannot see it): the runtime's figure, apart from the model's.
The fake simulator of the unit tests is never used here.
"""
from __future__ import annotations

import tempfile
from typing import Any

from ..app.eval_runner import check_reference_trees, reference_tree_ids
from ..batch.backend import LocalBackend, default_workers
from ..batch.eval_jobs import MatchSimulate

QUICK_ITEMS = 2


def run(quick: bool = False) -> dict[str, Any]:
    ids = reference_tree_ids()[:QUICK_ITEMS] if quick else reference_tree_ids()
    with tempfile.TemporaryDirectory(prefix="bench-reference-") as tmp, \
            LocalBackend(min(2, default_workers())) as backend:
        summary = check_reference_trees(tmp, simulate=MatchSimulate(), ids=ids, backend=backend)
    failed = [{"id": it["id"], "index": g["index"], "type": g["type"], "detail": g["detail"]}
              for it in summary["per_item"] for g in it["execution"] or [] if not g["passed"]]
    return {
        "items": summary["items"], "tasks": summary["tasks"],
        "structural_pct": summary["overall_pct"]["structural"],
        "execution_pct": summary["overall_pct"]["execution"],
        "precision_pct": summary["precision"]["pct"],
        "failed_tasks": failed,
        "goal_pct": 100.0,
        "config": {"items": ids, "simulator": "real (batch.eval_jobs.match_simulator), 100 s matches"},
    }
