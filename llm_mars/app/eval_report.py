"""An evaluation's report files: summary.json, report.md and the accuracy plot by task count.

The summary is eval.report.summarize's; ``markdown`` writes it out for a reader, ``accuracy_figure``
draws both measures by task count against the seed's average.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..eval.report import SEED_AVERAGE_PCT, TASK_COUNTS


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
    asked = s.get("clarification")
    if asked:
        kinds = ", ".join(f"{k} {n}" for k, n in asked["by_kind"].items())
        lines += ["", f"Clarification: `generate` would ask back before reading {asked['would_ask']} of "
                  f"{asked['commands']} commands ({_fmt(asked['would_ask_pct'])}" + (f": {kinds}" if kinds else "")
                  + "); evaluation reads every command as written."]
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
        # the tree has the task, the match did not do it: the runtime's share, apart from the reading's
        for st, ex in zip(it["structural"] or [], it["execution"] or []):
            if st["passed"] and not ex["passed"]:
                counts[("execution only", ex["type"])] = counts.get(("execution only", ex["type"]), 0) + 1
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
