"""Accuracy of a TreeGenerator: on generated held-out samples and on a benchmark file.

Held-out samples: exact match of the program, and per-task accuracy (a gold
task counts when the generated program has the same robot, type and values;
each generated task serves one gold task), by number of tasks in the command.
Benchmark (seed60): the evaluation's own structural grader on the generated
trees (task integration), and tree validity through the BT loader.
"""
from __future__ import annotations

from collections import Counter, defaultdict
from pathlib import Path
from typing import Iterable, Sequence

from ..bt.library import robot_library
from ..bt.validate import validate_document
from ..bt.xml import parse_document
from .generate import CommandRefused, TreeGenerator
from .program import parse_program


def _task_key(t: dict[str, object]) -> tuple[object, ...]:
    return (t["robot"], t["type"], tuple(sorted(dict(t["params"]).items())))  # type: ignore[arg-type]


def task_matches(gold: Sequence[dict[str, object]], got: Sequence[dict[str, object]]) -> int:
    """How many gold tasks the generated list holds (multiset intersection)."""
    g, o = Counter(_task_key(t) for t in gold), Counter(_task_key(t) for t in got)
    return sum(min(n, o[k]) for k, n in g.items())


def _valid(doc: str) -> bool:
    try:
        return not validate_document(parse_document(doc), robot_library())
    except Exception:  # noqa: BLE001 - any failure to load is an invalid tree
        return False


def evaluate_samples(gen: TreeGenerator, samples: Iterable[dict[str, object]]) -> dict[str, object]:
    by_n: dict[int, list[float]] = defaultdict(lambda: [0, 0, 0, 0])  # commands, exact, tasks, matched
    valid = total = 0
    latencies: list[float] = []
    errors: list[dict[str, object]] = []
    for s in samples:
        n = int(s["n_tasks"])  # type: ignore[arg-type]
        row = by_n[n]
        row[0] += 1
        total += 1
        try:
            out = gen.generate(str(s["command"]), team=str(s.get("team", "blue")))  # type: ignore[arg-type]
        except CommandRefused:
            row[2] += n
            continue
        latencies.append(out.latency_s)
        valid += all(_valid(d) for d in out.trees.values())
        exact = out.program == s["program"]
        row[1] += exact
        gold = [t for t in s["tasks"]]  # type: ignore[union-attr]
        got = [t.as_dict() for t in parse_program(out.program).tasks()]
        row[2] += n
        row[3] += task_matches(gold, got)  # type: ignore[arg-type]
        if not exact and len(errors) < 30:
            errors.append({"command": s["command"], "gold": s["program"], "got": out.program})
    table = {n: {"commands": int(r[0]), "exact": r[1] / max(1, r[0]), "per_task": r[3] / max(1, r[2])}
             for n, r in sorted(by_n.items())}
    n_cmd = sum(r[0] for r in by_n.values())
    latencies.sort()
    return {
        "commands": n_cmd, "valid_rate": valid / max(1, total),
        "exact": sum(r[1] for r in by_n.values()) / max(1, n_cmd),
        "per_task": sum(r[3] for r in by_n.values()) / max(1, sum(r[2] for r in by_n.values())),
        "per_task_mean_over_n": sum(v["per_task"] for v in table.values()) / max(1, len(table)),
        "by_n_tasks": table, "median_latency_s": latencies[len(latencies) // 2] if latencies else None,
        "errors": errors,
    }


def evaluate_bench(gen: TreeGenerator, path: str | Path | None = None) -> dict[str, object]:
    """Structural task integration on a benchmark file (default: the shipped seed60)."""
    from ..eval.bench_format import parse_bench, shipped_bench_path
    from ..eval.structural import grade_structural

    bench = Path(path or shipped_bench_path("seed60"))
    items = parse_bench(bench.read_text(encoding="utf-8"), str(bench))
    by_n: dict[int, list[int]] = defaultdict(lambda: [0, 0, 0])  # commands, tasks, passed
    valid = 0
    rows: list[dict[str, object]] = []
    for item in items:
        row = by_n[item.n_tasks]
        row[0] += 1
        row[1] += item.n_tasks
        try:
            out = gen.generate(item.command, team=item.team)
        except CommandRefused as e:
            rows.append({"id": item.id, "refused": e.reason})
            continue
        valid += all(_valid(d) for d in out.trees.values())
        grades = grade_structural(item, out.trees)
        passed = sum(g.passed for g in grades)
        row[2] += passed
        rows.append({"id": item.id, "command": item.command, "program": out.program, "passed": passed,
                     "n_tasks": item.n_tasks, "failed": [g.detail for g in grades if not g.passed]})
    table = {n: {"commands": r[0], "integration": r[2] / max(1, r[1])} for n, r in sorted(by_n.items())}
    return {
        "items": len(items), "valid_rate": valid / max(1, len(items)),
        "integration_mean_over_n": sum(v["integration"] for v in table.values()) / max(1, len(table)),
        "integration_all": sum(r[2] for r in by_n.values()) / max(1, sum(r[1] for r in by_n.values())),
        "by_n_tasks": table, "rows": rows,
    }
