"""Command -> program samples: random team strategies, their programs and commands.

A strategy is a list of clauses in the order the command says them; each clause
gives one robot (or "any" robot, or "both") one task or one wrapped group of
tasks. The program lists each robot's clauses in that order. Commands are
rendered through the phrasings of ``paraphrase``, from one split's families.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np

from ..llm.program import (COLORS, N_PLATES, N_STACKS, N_WAYPOINTS, ROBOTS, SUPPORTS, Item, Program, Task, Wrapper,
                           format_program)
from .paraphrase import (CLOSERS, CONTINUE_TEMPLATES, GROUP_JOINERS, JOINERS, OPENERS, ROBOT_NAMES,
                         SUBJECT_TEMPLATES, TASK_TEMPLATES, WRAPPER_TEMPLATES, Phraser)

STAGE_ID = 701  # rng stream of this generator: np.random.default_rng([seed, STAGE_ID, split])

# How often each task type is drawn (cakes and cherries are most of a match).
TASK_WEIGHTS: dict[str, float] = {
    "take_layers": 0.2, "build_cake": 0.13, "cherry_on_cake": 0.08, "collect_cherries": 0.12,
    "fill_basket": 0.09, "steal_cake": 0.06, "go_to": 0.09, "return_home": 0.07, "funny_action": 0.05,
    "estimate_score": 0.05, "wait": 0.06,
}
BOTH_TYPES = ("return_home", "funny_action", "wait", "go_to")


@dataclass(frozen=True)
class DatasetConfig:
    n_samples: int = 7500
    seed: int = 0
    split: str = "train"  # train | test (held-out families)
    min_tasks: int = 1
    max_tasks: int = 6
    p_retry: float = 0.1  # per task
    p_fallback: float = 0.07
    p_if_time: float = 0.06
    p_any: float = 0.08  # a clause left to "someone"
    p_both: float = 0.05
    p_grouped: float = 0.6  # command names each robot once and lists its tasks
    typo_rate: float = 0.03


@dataclass(frozen=True)
class Clause:
    robot: str  # black_samurai | orange_shogun | any | both
    item: Item


def _sample_task(rng: np.random.Generator, kind: str, robot: str) -> Task:
    p: dict[str, str | int] = {}
    color = COLORS[int(rng.integers(3))]
    if kind == "take_layers":
        p["color"] = color
        if rng.random() < 0.6:
            p["stack"] = f"stack_{color}_{int(rng.integers(1, N_STACKS + 1))}"
    elif kind == "build_cake":
        p["plate"] = f"plate_{int(rng.integers(1, N_PLATES + 1))}"
        p["recipe"] = "legendary" if rng.random() < 0.5 else "any"
    elif kind == "cherry_on_cake":
        p["plate"] = f"plate_{int(rng.integers(1, N_PLATES + 1))}"
    elif kind == "collect_cherries":
        p["support"] = f"support_{SUPPORTS[int(rng.integers(4))]}"
        if rng.random() < 0.5:
            p["count"] = int(rng.integers(1, 11))
    elif kind == "fill_basket":
        if rng.random() < 0.35:
            p["count"] = int(rng.integers(1, 11))
    elif kind == "steal_cake":
        p["from_plate"] = f"opponent_plate_{int(rng.integers(1, N_PLATES + 1))}"
        p["to_plate"] = f"plate_{int(rng.integers(1, N_PLATES + 1))}"
    elif kind == "go_to":
        u = int(rng.integers(7))
        n = int(rng.integers(1, N_PLATES + 1))
        p["place"] = (f"plate_{n}", f"opponent_plate_{n}", f"stack_{color}_{min(n, N_STACKS)}",
                      f"support_{SUPPORTS[int(rng.integers(4))]}", "basket", "center",
                      f"wp_{min(n, N_WAYPOINTS)}")[u]
    elif kind == "estimate_score":
        if rng.random() < 0.4:
            p["estimate"] = int(rng.integers(10, 160))
    elif kind == "wait":
        p["seconds"] = int(rng.choice([1, 2, 3, 5, 8, 10, 15, 20, 30, int(rng.integers(1, 60))]))
    return Task(robot, kind, p)


def sample_strategy(rng: np.random.Generator, cfg: DatasetConfig) -> list[Clause]:
    """A random team strategy of min_tasks..max_tasks tasks as clauses in command order."""
    n_tasks = int(rng.integers(cfg.min_tasks, cfg.max_tasks + 1))
    types = list(TASK_WEIGHTS)
    weights = np.array([TASK_WEIGHTS[t] for t in types])
    weights = weights / weights.sum()
    clauses: list[Clause] = []
    left = n_tasks
    while left > 0:
        u = rng.random()
        robot = "any" if u < cfg.p_any else ROBOTS[int(rng.integers(2))]
        kind = str(rng.choice(types, p=weights))
        if left >= 2 and kind in BOTH_TYPES and rng.random() < cfg.p_both * 4:
            clauses.append(Clause("both", _sample_task(rng, kind, "both")))
            left -= 2
            continue
        w = rng.random()
        if left >= 2 and w < cfg.p_fallback:
            a = _sample_task(rng, kind, robot)
            b = _sample_task(rng, kind if rng.random() < 0.6 else str(rng.choice(types, p=weights)), robot)
            clauses.append(Clause(robot, Wrapper("fallback", None, (a, b))))
            left -= 2
        elif w < cfg.p_fallback + cfg.p_retry:
            clauses.append(Clause(robot, Wrapper("retry", int(rng.integers(2, 6)), (_sample_task(rng, kind, robot),))))
            left -= 1
        elif w < cfg.p_fallback + cfg.p_retry + cfg.p_if_time:
            secs = int(rng.choice([5, 10, 15, 20, 25, 30, 40, 50, 60]))
            clauses.append(Clause(robot, Wrapper("if_time_left", secs, (_sample_task(rng, kind, robot),))))
            left -= 1
        else:
            clauses.append(Clause(robot, _sample_task(rng, kind, robot)))
            left -= 1
    return clauses


def _with_robot(it: Item, robot: str) -> Item:
    if isinstance(it, Task):
        return Task(robot, it.type, dict(it.params))
    return Wrapper(it.kind, it.value, tuple(Task(robot, t.type, dict(t.params)) for t in it.tasks))


def strategy_program(clauses: list[Clause]) -> Program:
    sections: dict[str, list[Item]] = {"black_samurai": [], "orange_shogun": [], "any": []}
    for c in clauses:
        targets = ROBOTS if c.robot == "both" else (c.robot,)
        for r in targets:
            sections[r].append(_with_robot(c.item, r))
    return Program(tuple((r, tuple(items)) for r, items in sections.items() if items))


# ------------------------------------------------------------------ rendering

def _fill(ph: Phraser, template: str, **slots: str) -> str:
    # Typos touch the template's own words only, never the values or robot names.
    words = [w if "{" in w else ph.typo(w) for w in template.split(" ")]
    return " ".join(words).format(**slots)


def task_phrase(ph: Phraser, t: Task, families: list[str]) -> str:
    p = t.params
    if t.type == "take_layers":
        key = "take_layers/stack" if "stack" in p else "take_layers/color"
    elif t.type == "build_cake":
        key = f"build_cake/{p['recipe']}"
    elif t.type == "collect_cherries":
        key = "collect_cherries/count" if "count" in p else "collect_cherries/plain"
    elif t.type == "fill_basket":
        key = "fill_basket/count" if "count" in p else "fill_basket/plain"
    elif t.type == "estimate_score":
        key = "estimate_score/count" if "estimate" in p else "estimate_score/plain"
    else:
        key = t.type
    template, fam = ph.pick(key, TASK_TEMPLATES[key])
    families.append(fam)
    slots: dict[str, str] = {}
    if "stack" in p:
        _, c, n = str(p["stack"]).split("_")
        slots["stack"] = ph.stack(c, int(n))
    if "color" in p:
        slots["color"] = str(p["color"])
    if t.type in ("build_cake", "cherry_on_cake"):
        slots["plate"] = ph.plate(int(str(p["plate"]).split("_")[1]))
    if t.type == "steal_cake":
        slots["opp"] = ph.opp_plate(int(str(p["from_plate"]).rsplit("_", 1)[1]))
        slots["plate"] = ph.plate(int(str(p["to_plate"]).split("_")[1]))
    if "support" in p:
        slots["support"] = ph.support(str(p["support"])[8:])
    if "count" in p:
        slots["count"] = ph.number(int(p["count"]))
    if "estimate" in p:
        slots["n"] = ph.number(int(p["estimate"]))
    if "seconds" in p:
        slots["n"] = ph.number(int(p["seconds"]))
    if "place" in p:
        slots["place"] = ph.place(str(p["place"]))
    return _fill(ph, template, **slots)


def item_phrase(ph: Phraser, it: Item, families: list[str]) -> str:
    if isinstance(it, Task):
        return task_phrase(ph, it, families)
    template, fam = ph.pick(it.kind, WRAPPER_TEMPLATES[it.kind])
    families.append(fam)
    if it.kind == "fallback":
        vp, vp2 = task_phrase(ph, it.tasks[0], families), task_phrase(ph, it.tasks[1], families)
        return _fill(ph, template, vp=vp, vp2=vp2)
    vp = " and ".join(task_phrase(ph, t, families) for t in it.tasks)
    return _fill(ph, template, vp=vp, n=ph.number(int(it.value or 0)))


def render_command(ph: Phraser, clauses: list[Clause], grouped: bool, families: list[str]) -> str:
    """The operator's words for a strategy. Each robot's clauses keep their order."""
    if grouped:
        order = {"black_samurai": 0, "orange_shogun": 1, "any": 2, "both": 3}
        first = ROBOTS[int(ph.rng.integers(2))]
        if first == "orange_shogun":
            order["black_samurai"], order["orange_shogun"] = 1, 0
        clauses = sorted(clauses, key=lambda c: order[c.robot])  # stable: keeps per-robot order
    parts: list[str] = []
    prev_robot: str | None = None
    for c in clauses:
        vp = item_phrase(ph, c.item, families)
        if c.robot == prev_robot and c.robot not in ("any", "both"):
            tmpl, fam = ph.pick("continue", CONTINUE_TEMPLATES)
            parts.append(ph.choice(JOINERS) + _fill(ph, tmpl, vp=vp))
        else:
            tmpl, fam = ph.pick("subject", SUBJECT_TEMPLATES)
            name = ph.choice(ROBOT_NAMES[c.robot])
            joiner = ph.choice(GROUP_JOINERS) if parts else ""
            parts.append(joiner + _fill(ph, tmpl, r=name, vp=vp))
        families.append(fam)
        prev_robot = c.robot
    text = ph.choice(OPENERS) + "".join(parts) + ph.choice(CLOSERS)
    text = re.sub(r"\band,? and\b", "and", text)  # a joiner's "and" meeting a clause's own "and"
    return text if ph.rng.random() < 0.5 else text.lower()


def make_sample(rng: np.random.Generator, cfg: DatasetConfig, index: int) -> dict[str, object]:
    ph = Phraser(rng, cfg.split, cfg.seed, cfg.typo_rate)
    clauses = sample_strategy(rng, cfg)
    prog = strategy_program(clauses)
    families: list[str] = []
    command = render_command(ph, clauses, bool(rng.random() < cfg.p_grouped), families)
    team = "blue" if rng.random() < 0.7 else "green"
    tasks = [t.as_dict() for t in prog.tasks()]
    return {
        "id": f"{cfg.split}-{cfg.seed}-{index}", "split": cfg.split, "team": team, "command": command,
        "program": format_program(prog), "tasks": tasks, "n_tasks": len(tasks), "families": sorted(set(families)),
    }


def iter_samples(cfg: DatasetConfig) -> Iterator[dict[str, object]]:
    rng = np.random.default_rng([cfg.seed, STAGE_ID, 0 if cfg.split == "train" else 1])
    for i in range(cfg.n_samples):
        yield make_sample(rng, cfg, i)


def generate_samples(cfg: DatasetConfig, with_trees: bool = False) -> list[dict[str, object]]:
    out = list(iter_samples(cfg))
    if with_trees:
        from ..llm.expand import expand_program
        from ..llm.program import parse_program
        for s in out:
            s["trees"] = expand_program(parse_program(str(s["program"])), team=str(s["team"])).trees
    return out


def write_jsonl(samples: list[dict[str, object]], path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w") as f:
        for s in samples:
            f.write(json.dumps(s, sort_keys=True) + "\n")
    return path


def read_jsonl(path: str | Path) -> list[dict[str, object]]:
    return [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]
