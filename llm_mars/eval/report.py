"""Summaries of an evaluation: JSON, a markdown report and a plot by task count.

Accuracies are percentages of tasks passed. Per task count they are over the
items with that many tasks; "average_1_6" is the mean of the six per-count
figures, the way the seed reports its 79.28%.
"""
from __future__ import annotations

import json
import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from .grades import TaskGrade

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

    def to_json(self) -> dict[str, Any]:
        return {
            "id": self.id, "command": self.command, "n_tasks": self.n_tasks, "task_types": self.task_types,
            "valid": self.valid, "problems": self.problems, "latency_s": self.latency_s,
            "structural_pct": _pct(self.structural),
            "execution_pct": _pct(self.execution) if self.execution is not None else None,
            "structural": [g.to_json() for g in self.structural],
            "execution": [g.to_json() for g in self.execution] if self.execution is not None else None,
            "log": self.log,
        }


def _pct(grades: Sequence[TaskGrade] | None) -> float | None:
    if not grades:
        return None
    return round(100.0 * sum(g.passed for g in grades) / len(grades), 2)


def _mean(xs: Sequence[float]) -> float | None:
    return round(sum(xs) / len(xs), 2) if xs else None


def summarize(results: Sequence[ItemResult], bench: str = "", source: str = "") -> dict[str, Any]:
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
    return {
        "bench": bench,
        "source": source,
        "items": len(results),
        "tasks": sum(r.n_tasks for r in results),
        "valid_tree_rate_pct": round(100.0 * sum(r.valid for r in results) / len(results), 2) if results else None,
        "latency_s": {"n": len(lat), "mean": _mean(lat), "median": round(statistics.median(lat), 3) if lat else None,
                      "max": round(max(lat), 3) if lat else None},
        "by_task_count": by_count,
        "average_1_6_pct": avg,
        "overall_pct": overall,
        "seed_average_pct": SEED_AVERAGE_PCT,
        "per_item": [r.to_json() for r in results],
    }


def _fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.1f}%"


def markdown(summary: dict[str, Any]) -> str:
    s = summary
    lines = [
        "# Task integration accuracy",
        "",
        f"Benchmark: `{s['bench']}` ({s['items']} commands, {s['tasks']} tasks); trees from: {s['source'] or '-'}.",
        "",
        "Structural: the robot's tree holds a part that does the task (static analysis). "
        "Execution: the task's postcondition holds in the match log.",
        "",
        "| tasks per command | commands | structural | execution | seed (by hand) |",
        "|---|---|---|---|---|",
    ]
    for n in TASK_COUNTS:
        e = s["by_task_count"][str(n)]
        lines.append(f"| {n} | {e['items']} | {_fmt(e['structural'])} | {_fmt(e['execution'])} | |")
    a = s["average_1_6_pct"]
    lines.append(f"| **average 1..6** | | **{_fmt(a['structural'])}** | **{_fmt(a['execution'])}** "
                 f"| {s['seed_average_pct']:.2f}% |")
    lat = s["latency_s"]
    lines += [
        "",
        f"Valid trees: {_fmt(s['valid_tree_rate_pct'])}. Generation latency: "
        + (f"mean {lat['mean']} s, median {lat['median']} s, max {lat['max']} s over {lat['n']} commands."
           if lat["n"] else "not measured (trees given)."),
        "",
        "## Tasks that failed",
        "",
    ]
    failed = 0
    for it in s["per_item"]:
        rows = []
        if not it["valid"]:
            rows.append(f"- invalid tree: {'; '.join(it['problems'][:3])}")
        for m in ("structural", "execution"):
            for g in it[m] or []:
                if not g["passed"]:
                    rows.append(f"- {m} task {g['index']} ({g['type']}): {g['detail']}")
        if rows:
            failed += 1
            lines.append(f"**{it['id']}** ({it['n_tasks']} tasks): {it['command']}")
            lines.extend(rows)
            lines.append("")
    if not failed:
        lines.append("None.")
    return "\n".join(lines) + "\n"


def plot(summary: dict[str, Any], path: Path) -> None:
    """Both measures by task count with the seed's average as a horizontal line (PNG)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.0), dpi=110)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    xs = list(TASK_COUNTS)
    for m, style in (("structural", "o-"), ("execution", "s-")):
        ys = [summary["by_task_count"][str(n)][m] for n in xs]
        if any(y is not None for y in ys):
            pts = [(x, y) for x, y in zip(xs, ys) if y is not None]
            avg = summary["average_1_6_pct"][m]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, label=f"{m} (avg {avg:.1f}%)")
    ax.axhline(SEED_AVERAGE_PCT, color="grey", linestyle="--", label=f"seed LLM-MARS avg {SEED_AVERAGE_PCT}%")
    ax.set_xticks(xs)
    ax.set_xlabel("tasks in the command")
    ax.set_ylabel("tasks integrated [%]")
    ax.set_ylim(0, 105)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left")
    ax.set_title("Task integration accuracy by command length")
    fig.tight_layout()
    fig.savefig(path)


def write_report(summary: dict[str, Any], out_dir: Path) -> dict[str, Path]:
    """summary.json, report.md and accuracy.png in out_dir."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {"json": out_dir / "summary.json", "markdown": out_dir / "report.md", "plot": out_dir / "accuracy.png"}
    paths["json"].write_text(json.dumps(summary, indent=1) + "\n")
    paths["markdown"].write_text(markdown(summary))
    plot(summary, paths["plot"])
    return paths
