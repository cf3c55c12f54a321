"""QA samples: {"context": str, "question": str, "answer": str}.

The QA helper's context builder will write contexts of computed facts from a
match log. Until then this makes a synthetic set of the same shape: a few
``key = value`` facts and questions that read one of them, so the qa adapter's
training and inference path is exercised end to end.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..llm.program import COLORS, ROBOTS

STAGE_ID = 702

_FACTS: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    # key template, value kind, question templates
    ("score", "int", ("what is the score?", "how many points do we have?", "what's our score", "score?")),
    ("{robot} position", "place", ("where is {robot_words}?", "where is {robot_words} now", "position of {robot_words}?")),
    ("{robot} layers held", "int", ("how many layers does {robot_words} hold?", "layers held by {robot_words}?")),
    ("{robot} cherries held", "int", ("how many cherries does {robot_words} have?", "cherries in {robot_words}?")),
    ("{robot} current task", "task", ("what is {robot_words} doing?", "what task is {robot_words} on?")),
    ("cherries in basket", "int", ("how many cherries are in the basket?", "basket cherries?")),
    ("cakes on plates", "int", ("how many cakes are on our plates?", "number of cakes placed?")),
    ("time left", "int", ("how much time is left?", "how many seconds remain?")),
    ("{robot} collisions", "int", ("how many collisions did {robot_words} have?", "did {robot_words} collide, how often?")),
)
_PLACES = ("plate 1", "plate 2", "plate 3", "plate 4", "plate 5", "home", "basket", "center", "support north",
           "support south", "stack brown 1", "stack pink 2", "stack yellow 3")
_TASKS = ("take_layers", "build_cake", "collect_cherries", "fill_basket", "return_home", "idle", "funny_action")
_ROBOT_WORDS = {"black_samurai": ("black samurai", "the samurai", "bs"),
                "orange_shogun": ("orange shogun", "the shogun", "os")}


@dataclass(frozen=True)
class QAConfig:
    n_samples: int = 11000
    seed: int = 0
    min_facts: int = 3
    max_facts: int = 8


def _value(rng: np.random.Generator, kind: str) -> str:
    if kind == "int":
        return str(int(rng.integers(0, 120)))
    if kind == "place":
        return _PLACES[int(rng.integers(len(_PLACES)))]
    return _TASKS[int(rng.integers(len(_TASKS)))]


def make_qa_sample(rng: np.random.Generator) -> dict[str, str]:
    n = int(rng.integers(3, 9))
    facts: dict[str, str] = {}
    questions: dict[str, tuple[str, ...]] = {}
    for _ in range(n * 3):
        if len(facts) >= n:
            break
        key_t, kind, qs = _FACTS[int(rng.integers(len(_FACTS)))]
        robot = ROBOTS[int(rng.integers(2))]
        key = key_t.format(robot=robot)
        if key in facts:
            continue
        facts[key] = _value(rng, kind)
        words = _ROBOT_WORDS[robot][int(rng.integers(3))]
        questions[key] = tuple(q.format(robot_words=words) for q in qs)
    keys = list(facts)
    asked = keys[int(rng.integers(len(keys)))]
    qs = questions[asked]
    context = " ; ".join(f"{k} = {v}" for k, v in facts.items())
    _ = COLORS  # contexts will mention layer colours once the QA helper builds them
    return {"context": context, "question": qs[int(rng.integers(len(qs)))], "answer": facts[asked]}


def generate_qa_samples(cfg: QAConfig) -> list[dict[str, str]]:
    rng = np.random.default_rng([cfg.seed, STAGE_ID])
    return [make_qa_sample(rng) for _ in range(cfg.n_samples)]
