"""The blind QA evaluation's files: the logs of the matches its questions are asked of, and its report.

The questions, the matches they are asked of and the grading are eval/qa_blind.py's.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..eval.qa_blind import BLIND_MATCHES
from .qa_eval import record_eval_logs


def write_blind_report(result: dict[str, Any], out_dir: str | Path, test_set: bool, source: str) -> Path:
    """report.md and summary.json; a test set's wrong answers are counted by quantity, never listed."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    summary = {k: v for k, v in result.items() if k != "wrong"}
    summary.update(source=source, test_set=test_set, wrong=len(result["wrong"]))
    (out / "summary.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")

    def pct(v: float | None) -> str:
        return "n/a" if v is None else f"{100 * v:.1f}%"

    lines = [f"# QA on blind-written questions ({source}{', test set' if test_set else ', development set'})", "",
             f"{result['questions']} questions x {len(result['logs'])} matches; answerable graded: {result['graded']}. "
             f"Made by `llm-mars eval --qa --bench llm_mars/data/bench/{source}{' --test-set' if test_set else ''}`.", "",
             f"- right: **{pct(result['accuracy'])}** (answerable questions, graded by the value each asks)",
             f"- adversarial declined: {pct(result['adversarial_declined'])}",
             f"- exact query (typed reading equal to the spec's): {pct(result['exact_query'])}", "",
             "| style | graded | right |", "|---|---|---|"]
    lines += [f"| {s} | {c['n']} | {pct(c['accuracy'])} |" for s, c in result["by_style"].items()]
    lines += ["", "| quantity | graded | wrong |", "|---|---|---|"]
    lines += [f"| {q} | {c['n']} | {c['n'] - c['right']} |" for q, c in result["by_q"].items()]
    if not test_set and result["wrong"]:
        lines += ["", "## Wrong answers", ""]
        lines += [f"- `{w['id']}` {w['log']}: **{w['question']}** spec {json.dumps(w['spec'])} truth {w['truth']} "
                  f"got: {w['answer']}" for w in result["wrong"]]
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def record_blind_logs(out_dir: str | Path) -> list[Path]:
    """Record (or reuse) the logs of the matches the blind questions are asked of."""
    return record_eval_logs(out_dir, BLIND_MATCHES)
