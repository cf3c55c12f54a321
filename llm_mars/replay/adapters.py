"""Replay a recorded match through another adapter and compare.

``--bt-adapter``: the commands recorded in the log get new trees from the new
adapter, the match is simulated again from the recorded seed and initial state
into a new log, and the two runs are compared side by side (trees, tasks done
when the log carries a benchmark item, score, when each point was scored).
``--qa-adapter``: the recorded questions are answered again, old and new shown.
"""
from __future__ import annotations

import difflib
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..log.reader import LogReader
from ..msgs.base import NS_PER_S
from ..msgs.bt import TreeGenerated
from ..msgs.operator import AnswerGiven, CommandReceived, QuestionAsked
from ..msgs.run import MatchEnded, RunStarted, ScoreChanged
from ..record import Record


class AdapterReplayError(ValueError):
    pass


@dataclass
class RunSummary:
    log: str
    trees: dict[str, str]
    scores: dict[str, int]
    scoring_times_s: list[tuple[float, int]]  # (time, our total) whenever our total changed
    tasks: list[dict[str, Any]] | None  # execution grades when the log carries a benchmark item


@dataclass
class AdapterReplayReport:
    old: RunSummary
    new: RunSummary | None
    tree_diffs: dict[str, str] = field(default_factory=dict)
    answers: list[dict[str, Any]] = field(default_factory=list)  # question, old answer, new answer

    def to_json(self) -> dict[str, Any]:
        def run(r: RunSummary | None) -> Any:
            return None if r is None else {k: v for k, v in r.__dict__.items() if k != "trees"}

        return {"old": run(self.old), "new": run(self.new), "tree_diffs": self.tree_diffs, "answers": self.answers}

    def text(self) -> str:
        lines: list[str] = []
        if self.new is not None:
            lines.append(f"{'':24}{'recorded':>24}  {'replayed':>24}")
            lines.append(f"{'log':24}{Path(self.old.log).name:>24}  {Path(self.new.log).name:>24}")
            for team in sorted(self.old.scores):
                lines.append(f"{'score ' + team:24}{self.old.scores[team]:>24}  {self.new.scores.get(team, 0):>24}")
            if self.old.tasks is not None and self.new.tasks is not None:
                for a, b in zip(self.old.tasks, self.new.tasks):
                    mark = lambda t: "done" if t["passed"] else "not done"  # noqa: E731
                    lines.append(f"{'task ' + str(a['index']) + ' ' + a['type']:24}{mark(a):>24}  {mark(b):>24}")
            fmt = lambda s: " ".join(f"{t:.1f}s:{p}" for t, p in s) or "-"  # noqa: E731
            lines.append(f"scoring (recorded): {fmt(self.old.scoring_times_s)}")
            lines.append(f"scoring (replayed): {fmt(self.new.scoring_times_s)}")
            for robot, diff in self.tree_diffs.items():
                lines.append(f"--- tree diff {robot} ---")
                lines.append(diff if diff else "(identical)")
        for a in self.answers:
            lines.append(f"Q: {a['question']}")
            lines.append(f"  recorded: {a['old']}")
            lines.append(f"  replayed: {a['new']}")
        return "\n".join(lines)


def _summary(path: str, records: list[Record], team: str) -> RunSummary:
    trees: dict[str, str] = {}
    scores: dict[str, int] = {}
    times: list[tuple[float, int]] = []
    item = None
    for r in records:
        e = r.event
        if isinstance(e, TreeGenerated):
            trees[e.robot] = e.xml
        elif isinstance(e, ScoreChanged) and e.team == team:
            if not times or times[-1][1] != e.total:
                times.append((r.log_time_ns / NS_PER_S, e.total))
        elif isinstance(e, MatchEnded):
            scores = dict(e.scores)
        elif isinstance(e, CommandReceived) and e.benchmark_item is not None:
            item = e.benchmark_item
    tasks = None
    if item is not None:
        from ..eval.bench_format import parse_item
        from ..eval.execution import grade_execution

        tasks = [g.to_json() for g in grade_execution(parse_item(item, path=path), records)]
    return RunSummary(log=path, trees=trees, scores=scores, scoring_times_s=times, tasks=tasks)


def replay_with_adapters(
    log_path: str | os.PathLike[str],
    bt_adapter: str | None = None,
    qa_adapter: str | None = None,
    base_model: str | None = None,
    out: str | os.PathLike[str] | None = None,
    generator: Any | None = None,
) -> AdapterReplayReport:
    """``generator``: an already loaded TreeGenerator of these adapters (batch replays load it once per worker)."""
    from ..llm.generate import TreeGenerator

    reader = LogReader(log_path)
    run = reader.run()
    if run is None:
        raise AdapterReplayError(f"{log_path}: no RunStarted in the log; nothing to replay from")
    records = reader.records()
    old = _summary(str(log_path), records, run.team)
    report = AdapterReplayReport(old=old, new=None)
    if generator is None:
        generator = TreeGenerator(base_path=base_model, bt_adapter=bt_adapter, qa_adapter=qa_adapter)
    if bt_adapter is not None:
        commands = [r.event for r in records if isinstance(r.event, CommandReceived)]
        if not commands:
            raise AdapterReplayError(f"{log_path}: no operator command recorded; trees were given by hand")
        report.new = _resimulate(run, commands[-1], generator, out or Path(log_path).with_suffix(".replay.mcap"))
        for robot in sorted(set(old.trees) | set(report.new.trees)):
            diff = difflib.unified_diff(old.trees.get(robot, "").splitlines(), report.new.trees.get(robot, "").splitlines(),
                                        "recorded", "replayed", lineterm="", n=1)
            report.tree_diffs[robot] = "\n".join(diff)
    if qa_adapter is not None:
        report.answers = _reanswer(records, generator)
    return report


def _resimulate(run: RunStarted, command: CommandReceived, generator: Any, out: str | os.PathLike[str]) -> RunSummary:
    from ..match.commanding import match_provenance
    from ..match import MatchSpec, play_to_log

    sim = run.config.get("sim", {})
    spec = MatchSpec(seed=run.seed, team=run.team, opponents=run.opponents,
                     opponent_cakes={k: tuple(v) for k, v in sim.get("opponent_cakes", {}).items()},
                     own_cakes={k: tuple(v) for k, v in sim.get("own_cakes", {}).items()},
                     duration_s=float(sim.get("match_duration_s", 100.0)), run_id=f"{run.run_id}-replay")
    g = generator.generate(command.text, team=run.team)
    _, path = play_to_log(spec, dict(g.trees), out=out, command=command.text,
                          benchmark_item=command.benchmark_item, **match_provenance(g))
    new_records = LogReader(path).records()
    return _summary(str(path), new_records, run.team)


def _reanswer(records: list[Record], generator: Any) -> list[dict[str, Any]]:
    from ..qa.context import build_context

    old = {r.event.question_id: r.event.text for r in records if isinstance(r.event, AnswerGiven)}
    out = []
    for r in records:
        q = r.event
        if not isinstance(q, QuestionAsked):
            continue
        before = [x for x in records if x.log_time_ns <= q.at_ns and not isinstance(x.event, (QuestionAsked, AnswerGiven))]
        ctx = build_context(before, q.robot, q.at_ns).to_xml()
        out.append({"question_id": q.question_id, "question": q.text, "old": old.get(q.question_id),
                    "new": generator.answer(ctx, q.text)})
    return out
