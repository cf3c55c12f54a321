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
    p = s.get("precision") or {}
    lines += [
        "",
        f"Valid trees: {_fmt(s['valid_tree_rate_pct'])}. Generation latency (model loading excluded"
        + (f"; it took {s['model_load_s']} s once" if s.get("model_load_s") is not None else "") + "): "
        + (f"mean {lat['mean']} s, median {lat['median']} s, max {lat['max']} s over {lat['n']} commands."
           if lat["n"] else "not measured (trees given)."),
    ]
    if p.get("pct") is not None:
        lines += ["", f"Precision (execution): {_fmt(p['pct'])}: {p['tasks_done']} asked tasks done, "
                  f"{p['extra_tasks']} done that nobody asked for, {p['retracted_done']} done after the operator "
                  f"took them back ({p['items_with_extra_work']} commands with such work)."]
    if s.get("test_set"):
        return "\n".join(lines + ["", _failure_counts(s)]) + "\n"
    lines += ["", "## Tasks that failed", ""]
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


def _failure_counts(summary: dict[str, Any]) -> str:
    """A test set's failures as counts by measure and task type: its items are never read one by one."""
    counts: dict[tuple[str, str], int] = {}
    invalid = 0
    for it in summary["per_item"]:
        invalid += not it["valid"]
        for m in ("structural", "execution"):
            for g in it[m] or []:
                if not g["passed"]:
                    counts[(m, g["type"])] = counts.get((m, g["type"]), 0) + 1
    rows = ["## Failures (counts: a test set's items are not listed)", "", f"Invalid trees: {invalid}.", "",
            "| measure | task type | failed |", "|---|---|---|"]
    rows += [f"| {m} | {t} | {n} |" for (m, t), n in sorted(counts.items())]
    return "\n".join(rows)


# Each measure a little to one side of its task count, in its own marker and line: where both are equal
# (often: 100% at small counts) both still show.
_MEASURE_STYLE = {"structural": {"dx": -0.07, "marker": "o", "linestyle": "-", "fillstyle": "full"},
                  "execution": {"dx": 0.07, "marker": "s", "linestyle": "--", "fillstyle": "none"}}


def accuracy_figure(summary: dict[str, Any]) -> Any:
    """Both measures by task count with the seed's average as a horizontal line, each task count's
    number of commands (n) under it: a matplotlib Figure."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.2), dpi=110)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    xs = list(TASK_COUNTS)
    for m, style in _MEASURE_STYLE.items():
        ys = [summary["by_task_count"][str(n)][m] for n in xs]
        if any(y is not None for y in ys):
            pts = [(x + style["dx"], y) for x, y in zip(xs, ys) if y is not None]
            avg = summary["average_1_6_pct"][m]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=style["marker"],
                    linestyle=style["linestyle"], fillstyle=style["fillstyle"], markersize=7,
                    label=f"{m} (avg {avg:.1f}%)")
    ax.axhline(SEED_AVERAGE_PCT, color="grey", linestyle=":", label=f"seed LLM-MARS avg {SEED_AVERAGE_PCT}%")
    ax.set_xticks(xs)
    ax.set_xticklabels([f"{n}\nn={summary['by_task_count'][str(n)].get('items', 0)}" for n in xs])
    ax.set_xlim(xs[0] - 0.5, xs[-1] + 0.5)
    ax.set_xlabel("tasks in the command (n: commands with that many tasks)")
    ax.set_ylabel("tasks integrated [%]")
    ax.set_ylim(0, 105)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left")
    ax.set_title("Task integration accuracy by command length")
    fig.tight_layout()
    return fig


def plot(summary: dict[str, Any], path: Path) -> None:
    """accuracy_figure as a PNG."""
    accuracy_figure(summary).savefig(path)


def write_report(summary: dict[str, Any], out_dir: Path) -> dict[str, Path]:
    """summary.json, report.md and accuracy.png in out_dir."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {"json": out_dir / "summary.json", "markdown": out_dir / "report.md", "plot": out_dir / "accuracy.png"}
    paths["json"].write_text(json.dumps(summary, indent=1) + "\n")
    paths["markdown"].write_text(markdown(summary))
    plot(summary, paths["plot"])
    return paths
