"""QA on questions written blind: each question asked of every evaluation match, graded by the value.

A question file holds one item per line: the question, its style (plain, noisy, adversarial) and a
spec in the grader's vocabulary (qa_truth.py): the quantity the question asks and its parameters.
For each (question, match) the answer is graded against the value computed from that match's log
by qa_truth, code that shares nothing with the answering code. Adversarial items are right only when
the answer declines. Beside the grade, the exact-query rate says how often the typed reader read
the question as its spec means (``expected_query``): a right answer from a wrong reading is luck.

``evaluate_blind(items, logs, answer)`` returns the figures; ``BLIND_MATCHES`` are the matches the
questions are asked of (seeded, with commands of every kind of task), recorded by app/qa_blind_eval.py,
which writes the report too.
"""
from __future__ import annotations

import json
from collections import Counter, defaultdict
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from ..qa.queries import Query
from .qa_truth import Truth, check, truth

# The matches every blind question is asked of: (seed, opponents, command).
BLIND_MATCHES: tuple[tuple[int, str, str], ...] = (
    (211, "contest", "Black Samurai, build two legendary cakes on plates 1 and 2 and then go home; Orange Shogun, "
                     "fill the basket with cherries and be home before the end."),
    (212, "patrol", "Black Samurai, take the brown stack 1 and put it on plate 3, then put a cherry on it; Orange "
                    "Shogun, steal a cake from their plate 1 onto our plate 5 and do the funny action."),
    (213, "none", "Black Samurai, collect cherries from the south support and fill the basket, then announce the "
                  "score; Orange Shogun, build a legendary cake on plate 4 and return home."),
    (214, "contest", "Black Samurai goes to waypoint 2, waits 5 seconds and builds a cake on plate 2; Orange Shogun "
                     "takes the pink stack 1 and the yellow stack 2, builds a cake on plate 1 and comes home."),
)
STYLES: tuple[str, ...] = ("plain", "noisy", "adversarial")

_FIRST_EVENT = {"points": "points", "cake_placed": "cakes_placed", "stack_taken": "stacks_taken",
                "cherries_collected": "cherries_collected", "cherry_in_basket": "cherries_in_basket",
                "home": "home", "failure": "failures", "collision": "collisions"}
_COUNTS = ("cherries_collected", "cherries_in_basket", "cakes_placed", "stacks_taken", "collisions", "failures",
           "cherries_held", "layers_held")


@dataclass(frozen=True)
class AnswerOut:
    text: str
    query: Query | None = None  # the typed reading (None: declined, or an answerer without one)


def parse_items(text: str, source: str) -> list[dict[str, Any]]:
    """The items of a question file's text; raises ValueError naming the line of a bad one (``source``:
    the file's name). Reading the file is the application's (``app.eval_files.load_items``)."""
    items = []
    for i, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            item = json.loads(line)
        except ValueError as e:
            raise ValueError(f"{source}:{i}: not JSON ({e})") from None
        if not isinstance(item, dict) or not {"question", "spec", "style"} <= set(item):
            raise ValueError(f"{source}:{i}: an item needs question, style and spec")
        if item["style"] not in STYLES:
            raise ValueError(f"{source}:{i}: style {item['style']!r} is none of {', '.join(STYLES)}")
        items.append(item)
    return items


def expected_query(spec: dict[str, Any]) -> Query | None:
    """The typed query a spec means (None for an unanswerable question)."""
    q, robot = spec["q"], spec.get("robot", "team")
    at = None if spec.get("at") is None else float(spec["at"])
    if q == "unanswerable":
        return None
    if q == "score":
        return Query("value", "score", "opponents" if spec.get("side") == "theirs" else "team", at)
    if q == "score_part":
        return Query("value", "score_part", "team", at, spec["part"])
    if q == "winner":
        return Query("winner", "score", "team", None)
    if q in ("margin", "estimate", "estimate_error", "match_end"):
        return Query("value", q, "team", None)
    if q in _COUNTS:
        return Query("count", q, "team" if q == "cherries_in_basket" else robot, at,
                     spec.get("color") if q == "layers_held" else None)
    if q == "plates_with_cake":
        return Query("list", "plates_with_cake", "team", at)
    if q in ("cake_on_plate", "cherry_on_plate"):
        return Query("value", "plate_cake" if q == "cake_on_plate" else "plate_cherry", "team", at, str(spec["plate"]))
    if q == "collided":
        return Query("yesno", "collisions", robot, at)
    if q == "failure_reason":
        return Query("why", "failures", robot, None)
    if q == "first_time":
        return Query("first", _FIRST_EVENT[spec["event"]], robot, None)
    if q == "home_at_end":
        return Query("value", "home_at_end", robot, None)
    if q == "tree_status":
        return Query("status", "tree", robot, at)
    if q == "doing":
        return Query("doing", "action", robot, at)
    raise ValueError(f"spec q {q!r} has no typed query")


def evaluate_blind(items: Sequence[dict[str, Any]], logs: Sequence[tuple[str, Sequence[Any]]],
                   answer: Callable[[str, str], AnswerOut],
                   progress: Callable[[int, int], None] | None = None) -> dict[str, Any]:
    """Grade ``answer(log_name, question)`` on every item over every log ((name, records) pairs)."""
    by_style: dict[str, Counter] = defaultdict(Counter)
    by_q: dict[str, Counter] = defaultdict(Counter)
    exact = Counter()
    reads = False  # whether the answerer says what it read (the typed one does)
    wrong: list[dict[str, Any]] = []
    total = len(items) * len(logs)
    done = 0
    for name, records in logs:
        truths: dict[str, Truth] = {}
        for item in items:
            key = json.dumps(item["spec"], sort_keys=True)
            if key not in truths:
                truths[key] = truth(item["spec"], records)
            t = truths[key]
            out = answer(name, item["question"])
            right = check(out.text, t)
            style, q = item["style"], item["spec"]["q"]
            by_style[style]["n"] += 1
            by_style[style]["right"] += right
            by_q[q]["n"] += 1
            by_q[q]["right"] += right
            reads = reads or out.query is not None
            if out.query is not None or q == "unanswerable":
                exact["n"] += 1
                exact["right"] += out.query == expected_query(item["spec"])
            if not right:
                wrong.append({"id": item.get("id"), "log": name, "question": item["question"][:200],
                              "spec": item["spec"], "truth": repr(t.value), "answer": out.text[:300]})
            done += 1
            if progress:
                progress(done, total)
    answerable = [s for s in by_style if s != "adversarial"]
    n = sum(by_style[s]["n"] for s in answerable)
    right = sum(by_style[s]["right"] for s in answerable)
    adv = by_style.get("adversarial", Counter())
    return {
        "questions": len(items), "logs": [name for name, _ in logs], "graded": n,
        "accuracy": right / n if n else None,
        "by_style": {s: {"n": c["n"], "right": c["right"], "accuracy": c["right"] / c["n"] if c["n"] else None}
                     for s, c in sorted(by_style.items())},
        "adversarial_declined": (adv["right"] / adv["n"]) if adv["n"] else None,
        "by_q": {q: {"n": c["n"], "right": c["right"]} for q, c in sorted(by_q.items())},
        "exact_query": exact["right"] / exact["n"] if exact["n"] and reads else None,
        "wrong": wrong,
    }
