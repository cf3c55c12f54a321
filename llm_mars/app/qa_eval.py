"""QA accuracy: held-out question phrasings over recorded match logs, graded against the log's truth.

For each log, the QA context is folded at sampled times (for each robot and
the team); a question is drawn from a HELD-OUT paraphrase family (letters the
qa adapter never trained on, dataset.qa_samples.FAMILIES); the answerer answers
it the way ``ask`` does (it reads the question, the robot and time the question
names pick the context, the query is answered from the context's facts); the
grader (qa.grader.grade) compares the answer's facts with the truth computed from
the log for the question as it was meant, and flags invented facts.

``evaluate_qa(answerer, logs)`` returns the figures; ``write_report`` writes
report.md and summary.json. ``record_eval_logs`` records the default set of
seeded matches the CLI grades when it is given no logs.
"""
from __future__ import annotations

import json
import time
from collections import defaultdict
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from ..log.reader import LogReader
from ..msgs.base import NS_PER_S
from ..msgs.run import RunStarted
from ..qa.answering import Answerer, answer_read, answerer_name, read_question
from ..qa.context import context_topics, contexts_at
from ..qa.grader import grade, truth
from ..qa.questions import Query
from ..record import Record
from .ask import log_topics

STAGE_ID = 703  # the evaluation's own RNG stream (the dataset uses 702)
HELD_OUT = ("C", "D", "E", "F")  # qa_samples.SPLIT_OF_FAMILY: the letters of the test split
# C: fixed templates; D, E, F: written blind. C and D were looked at while the training wordings were
# extended, E's errors were published; F never was looked at: it is the final test.
FINAL_TEST = frozenset({"F"})  # never looked at: its wrong answers are not written to reports
FAMILY_ROLE = {"C": "held-out templates (development)", "D": "written blind (development)",
               "E": "written blind (development since its errors were published)",
               "F": "written blind, never looked at (final test)"}


@dataclass(frozen=True)
class QAEvalConfig:
    n_questions: int = 400
    seed: int = 0
    families: tuple[str, ...] = HELD_OUT
    points_per_log: int = 20
    p_time_phrase: float = 0.35


def read_match(path: str | Path) -> list[Record]:
    """The records a QA context is folded from, in log order; raises for a file that is not a match log."""
    from ..log.errors import NotALogError

    reader = LogReader(path)
    records = reader.records(topics=context_topics(log_topics(reader)))
    if not any(isinstance(r.event, RunStarted) for r in records):
        raise NotALogError(str(path), f"no RunStarted on {RunStarted.TOPIC}: not the log of an LLM-MARS match")
    return records


def _questions(matches: Sequence[tuple[str, list[Record]]], cfg: QAEvalConfig) -> list[tuple[dict[str, Any], dict]]:
    """(sample, that match's contexts) pairs: held-out wordings at sampled (robot or team, time) points."""
    from ..dataset.qa_samples import QAConfig, make_sample, sample_times

    rng = np.random.default_rng([cfg.seed, STAGE_ID])
    prepared = []
    for match_id, records in matches:
        times = sample_times(records, rng, QAConfig(points_per_match=cfg.points_per_log))
        prepared.append((match_id, contexts_at(records, times), times))
    out = []
    for i in range(cfg.n_questions):
        match_id, contexts, times = prepared[i % len(prepared)]
        family = cfg.families[int(rng.integers(len(cfg.families)))]
        out.append((make_sample(rng, contexts, times, match_id, cfg.p_time_phrase, family=family), contexts))
    return out


def _answer(answerer: Answerer, question: str, contexts: dict, t_ns: int) -> tuple[str, Query | None]:
    """What ``ask`` would answer at t_ns: the answerer's query, over the context it picks."""
    query, robot, _ = read_question(question, answerer=answerer)
    return answer_read(answerer, query, contexts[(robot, t_ns)], question), query


def evaluate_qa(answerer: Answerer, logs: Sequence[str | Path], cfg: QAEvalConfig = QAEvalConfig(),
                progress: Callable[[int, int], None] | None = None) -> dict[str, Any]:
    """Accuracy of an answerer on held-out questions about the logs (see module doc)."""
    if not logs:
        raise ValueError("evaluate_qa: no logs to ask about")
    matches = [(Path(p).stem, read_match(p)) for p in logs]
    items = _questions(matches, cfg)
    by_kind: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    by_family: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    correct = exact = invented = 0
    errors: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    for i, (s, contexts) in enumerate(items):
        t_ns = int(round(float(s["at_s"]) * NS_PER_S))
        # The context ask builds for the question as meant: a score or a comparison is about the team.
        gold_ctx = contexts[(_gold_robot(s), t_ns)]
        gold = truth(Query(str(s["kind"]), str(s["subject"]), _gold_robot(s), s["at_s"] if s["when_named"] else None,
                           s["param"]), gold_ctx)
        answer, query = _answer(answerer, str(s["question"]), contexts, t_ns)
        g = grade(answer, gold, gold_ctx)
        row = by_kind[str(s["kind"])]
        row[0] += 1
        row[1] += g.correct
        fam = by_family[str(s["family"])[-1]]
        fam[0] += 1
        fam[1] += g.correct
        if s["new_wording"]:
            novel = by_family[str(s["family"])[-1] + " new wordings only"]
            novel[0] += 1
            novel[1] += g.correct
        correct += g.correct
        exact += answer == s["answer"]
        invented += bool(g.invented_facts)
        if not g.correct and len(errors) < 40:
            errors.append({"question": s["question"], "family": s["family"], "expected": s["answer"],
                           "got": answer, "query": None if query is None else asdict(query),
                           "wrong": g.wrong_facts, "invented": g.invented_facts, "missing": g.missing_facts})
        if progress is not None:
            progress(i + 1, len(items))
    n = len(items)
    return {
        "answerer": answerer_name(answerer), "questions": n, "logs": [str(p) for p in logs],
        "families": list(cfg.families), "seed": cfg.seed, "accuracy": correct / n, "exact_sentence": exact / n,
        "answers_with_invented_facts": invented,
        "by_kind": {k: {"questions": r[0], "accuracy": r[1] / r[0]} for k, r in sorted(by_kind.items())},
        "by_family": {k: {"questions": r[0], "accuracy": r[1] / r[0]} for k, r in sorted(by_family.items())},
        "seconds_per_question": (time.perf_counter() - t0) / n, "errors": errors,
    }


def _gold_robot(s: dict[str, Any]) -> str | None:
    return s["robot"] if s["kind"] not in ("score", "compare") and s["subject"] != "opponent" else None


SEED_PAPER_QA = 0.728  # the seed's QA accuracy (expert-graded)


def write_report(result: dict[str, Any], out_dir: str | Path) -> Path:
    """report.md (table by kind, the failures) and summary.json; returns the report's path.

    The final test's wrong answers (FINAL_TEST) are counted but not written out, so that it stays
    blind: whoever tunes the training wordings next cannot fit them to its questions."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    hidden = [e for e in result["errors"] if str(e["family"])[-1] in FINAL_TEST]
    result = {**result, "errors": [e for e in result["errors"] if e not in hidden],
              "final_test_errors_not_listed": len(hidden)}
    (out / "summary.json").write_text(json.dumps(result, indent=1, sort_keys=True, default=str) + "\n")
    lines = ["# QA accuracy on held-out question phrasings", "",
             f"Answerer: {result['answerer']}. {result['questions']} questions from families "
             f"{', '.join(result['families'])} (never trained on) about {len(result['logs'])} logs: "
             + ", ".join(f"`{Path(p).name}`" for p in result["logs"]) + ".", "",
             "Graded by `llm_mars.qa.grader.grade` against the truth folded from each log: every required fact "
             "stated, none contradicted, none invented.", "",
             "| kind | questions | accuracy |", "|---|---|---|"]
    lines += [f"| {k} | {v['questions']} | {100 * v['accuracy']:.1f}% |" for k, v in result["by_kind"].items()]
    lines += [f"| **all** | {result['questions']} | **{100 * result['accuracy']:.1f}%** |", "",
              "| held-out family | questions | accuracy |", "|---|---|---|"]
    lines += [f"| {k}: {FAMILY_ROLE.get(k, 'its questions whose wording no training family has')} | "
              f"{v['questions']} | {100 * v['accuracy']:.1f}% |" for k, v in result["by_family"].items()]
    lines += ["",
              f"Seed paper (expert-graded): {100 * SEED_PAPER_QA:.1f}%. Exact canonical sentence: "
              f"{100 * result['exact_sentence']:.1f}%. Answers with an invented fact: "
              f"{result['answers_with_invented_facts']}. {1000 * result['seconds_per_question']:.1f} ms per "
              "question (context already folded).", ""]
    if hidden:
        lines += [f"Wrong answers of the final test ({', '.join(sorted(FINAL_TEST))}) are not listed: "
                  f"{len(hidden)}, kept blind.", ""]
    if result["errors"]:
        lines += ["## Wrong answers (first 40)", ""]
        for e in result["errors"]:
            lines.append(f"- **{e['question']}** ({e['family']}) expected: {e['expected']} got: {e['got']}")
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path


# The matches the CLI grades by default: seeded, with the default command and benchmark commands
# written by the shipped model, against patrolling and contesting opponents.
EVAL_MATCHES: tuple[tuple[int, str, str | None], ...] = (
    (101, "patrol", None),
    (102, "contest", "Orange Shogun, take brown stack 1, yellow stack 1 and pink stack 1 and build a legendary "
                     "cake on plate 3; Black Samurai, collect cherries from the north support and fill the basket."),
    (103, "patrol", "Black Samurai goes to waypoint 3 and does the funny action; Orange Shogun steals the cake on "
                    "their plate 2 onto our plate 4 and then comes home."),
    (104, "contest", "Black Samurai, take at least six cherries from the blue support and put a cherry on the "
                     "cake on plate 1; Orange Shogun, take pink stack 2, wait two seconds and announce the score."),
)


def record_eval_logs(out_dir: str | Path, matches: Sequence[tuple[int, str, str | None]] = EVAL_MATCHES) -> list[Path]:
    """Record (or reuse, when already there) the logs of the default evaluation matches."""
    from ..match.commanding import default_command, generate_for_match
    from ..match import MatchSpec, play_to_log

    out = Path(out_dir)
    paths = []
    for seed, opponents, command in matches:
        path = out / f"qa-eval-{seed}-{opponents}.mcap"
        if not path.exists():
            trees, kwargs = generate_for_match(command or default_command())
            play_to_log(MatchSpec(seed=seed, opponents=opponents), trees, out=path, **kwargs)
        paths.append(path)
    return paths
