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

from ..llm.program import (COLORS, N_PLATES, N_STACKS, N_WAYPOINTS, SUPPORTS, Item, Program, Task, Wrapper,
                           format_program)
from ..names import OUR_ROBOTS, ROBOT_NAMES
from .paraphrase import (ANAPHORA_TEMPLATES, ANY_TEMPLATES, CLOSERS, CONTEXT_SENTENCES, CONTINUE_3RD_TEMPLATES,
                         CONTINUE_TEMPLATES, DELIVER_TEMPLATES, GROUP_JOINERS, JOINERS, OPENERS,
                         SUBJECT_3RD_TEMPLATES, SUBJECT_TEMPLATES, TASK_TEMPLATES, TEAM_SENTENCES, TERSE_TEMPLATES,
                         WRAPPER_TEMPLATES, Phraser, third_person)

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
    p_retry: float = 0.1  # per chunk
    p_fallback: float = 0.07
    p_if_time: float = 0.06
    p_any: float = 0.16  # a clause left to "someone" (often said without any robot)
    p_both: float = 0.05
    p_chunk: float = 0.35  # a linked pair/run: same-type list, cake + cherry, collect + basket, ...
    p_grouped: float = 0.6  # command names each robot once and lists its tasks
    p_third_person: float = 0.2
    p_terse: float = 0.08
    p_context: float = 0.3  # a sentence that sets the scene and asks for nothing
    typo_rate: float = 0.03


@dataclass(frozen=True)
class Clause:
    robot: str  # black_samurai | orange_shogun | any | both
    item: Item
    link: str | None = None  # how it refers to the clause before it: run | cherry | basket | cake | there | deliver
    chunk: int = 0


RUN_TYPES = ("take_layers", "go_to", "build_cake")


def _sample_task(rng: np.random.Generator, kind: str, robot: str, like: Task | None = None) -> Task:
    """A random task of that kind; ``like`` keeps the variant (stack vs colour, recipe) of a run."""
    p: dict[str, str | int] = {}
    color = COLORS[int(rng.integers(3))]
    if kind == "take_layers":
        p["color"] = color
        with_stack = ("stack" in like.params) if like is not None else rng.random() < 0.6
        if with_stack:
            p["stack"] = f"stack_{color}_{int(rng.integers(1, N_STACKS + 1))}"
    elif kind == "build_cake":
        p["plate"] = f"plate_{int(rng.integers(1, N_PLATES + 1))}"
        p["recipe"] = str(like.params["recipe"]) if like is not None else ("legendary" if rng.random() < 0.5 else "any")
    elif kind == "cherry_on_cake":
        p["plate"] = f"plate_{int(rng.integers(1, N_PLATES + 1))}"
    elif kind == "collect_cherries":
        if rng.random() < 0.85:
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
        # A stack twice as often as another place: "go to the brown stack 1" must not read as taking it,
        # and next to the take_layers orders that name a stack, one in seven was too few.
        u = int(rng.integers(8))
        n = int(rng.integers(1, N_PLATES + 1))
        stack = f"stack_{color}_{min(n, N_STACKS)}"
        p["place"] = (f"plate_{n}", f"opponent_plate_{n}", stack, f"support_{SUPPORTS[int(rng.integers(4))]}",
                      "basket", "center", f"wp_{min(n, N_WAYPOINTS)}", stack)[u]
    elif kind == "estimate_score":
        if rng.random() < 0.4:
            p["estimate"] = int(rng.integers(10, 160))
    elif kind == "wait":
        p["seconds"] = int(rng.choice([1, 2, 3, 5, 8, 10, 15, 20, 30, int(rng.integers(1, 60))]))
    return Task(robot, kind, p)


def _chunk(rng: np.random.Generator, robot: str, left: int, chunk: int) -> list[Clause]:
    """Two to four linked tasks of one robot, as people say them together."""
    kinds = ["run", "cherry", "basket", "there", "deliver"] + (["legendary"] if left >= 4 else [])
    kind = kinds[int(rng.integers(len(kinds)))]
    if kind == "deliver":  # take layers and put them down as a cake ("bring brown stack 1 to plate 3")
        take = _sample_task(rng, "take_layers", robot)
        plate = f"plate_{int(rng.integers(1, N_PLATES + 1))}"
        cake = Task(robot, "build_cake", {"plate": plate, "recipe": "any"})
        out = [Clause(robot, take, None, chunk), Clause(robot, cake, "deliver", chunk)]
        if left >= 3 and rng.random() < 0.3:  # "... and put a cherry on it"
            out.append(Clause(robot, Task(robot, "cherry_on_cake", {"plate": plate}), "cherry", chunk))
        return out
    if kind == "run":
        t0 = _sample_task(rng, RUN_TYPES[int(rng.integers(len(RUN_TYPES)))], robot)
        out = [Clause(robot, t0, None, chunk)]
        for _ in range(int(rng.integers(1, min(3, left - 1) + 1)) if left > 2 else 1):
            out.append(Clause(robot, _sample_task(rng, t0.type, robot, like=t0), "run", chunk))
        return out
    if kind == "cherry":
        cake = _sample_task(rng, "build_cake", robot)
        return [Clause(robot, cake, None, chunk),
                Clause(robot, Task(robot, "cherry_on_cake", {"plate": cake.params["plate"]}), "cherry", chunk)]
    if kind == "basket":
        return [Clause(robot, _sample_task(rng, "collect_cherries", robot), None, chunk),
                Clause(robot, Task(robot, "fill_basket", {}), "basket", chunk)]
    if kind == "there":
        return [Clause(robot, _sample_task(rng, "go_to", robot), None, chunk),
                Clause(robot, _sample_task(rng, "wait", robot), "there", chunk)]
    colours = list(COLORS)
    if rng.random() < 0.3:
        rng.shuffle(colours)
    with_stack = rng.random() < 0.5
    takes = [Task(robot, "take_layers", {"color": c, **({"stack": f"stack_{c}_{int(rng.integers(1, 5))}"}
                                                        if with_stack else {})}) for c in colours]
    cake = Task(robot, "build_cake", {"plate": f"plate_{int(rng.integers(1, N_PLATES + 1))}", "recipe": "legendary"})
    return ([Clause(robot, takes[0], None, chunk)] + [Clause(robot, t, "run", chunk) for t in takes[1:]]
            + [Clause(robot, cake, "cake", chunk)])


def sample_strategy(rng: np.random.Generator, cfg: DatasetConfig) -> list[Clause]:
    """A random team strategy of min_tasks..max_tasks tasks as clauses in command order."""
    n_tasks = int(rng.integers(cfg.min_tasks, cfg.max_tasks + 1))
    types = list(TASK_WEIGHTS)
    weights = np.array([TASK_WEIGHTS[t] for t in types])
    weights = weights / weights.sum()
    clauses: list[Clause] = []
    left = n_tasks
    chunk = 0
    while left > 0:
        chunk += 1
        u = rng.random()
        robot = "any" if u < cfg.p_any else OUR_ROBOTS[int(rng.integers(2))]
        kind = str(rng.choice(types, p=weights))
        if left >= 2 and kind in BOTH_TYPES and rng.random() < cfg.p_both * 4:
            clauses.append(Clause("both", _sample_task(rng, kind, "both"), None, chunk))
            left -= 2
            continue
        if left >= 2 and rng.random() < cfg.p_chunk:
            part = _chunk(rng, robot, left, chunk)
            clauses += part
            left -= len(part)
            continue
        w = rng.random()
        if left >= 2 and w < cfg.p_fallback:
            a = _sample_task(rng, kind, robot)
            b = _sample_task(rng, kind if rng.random() < 0.6 else str(rng.choice(types, p=weights)), robot)
            clauses.append(Clause(robot, Wrapper("fallback", None, (a, b)), None, chunk))
            left -= 2
        elif w < cfg.p_fallback + cfg.p_retry:
            item = Wrapper("retry", int(rng.integers(2, 6)), (_sample_task(rng, kind, robot),))
            clauses.append(Clause(robot, item, None, chunk))
            left -= 1
        elif w < cfg.p_fallback + cfg.p_retry + cfg.p_if_time:
            secs = int(rng.choice([5, 10, 15, 20, 25, 30, 40, 50, 60]))
            item = Wrapper("if_time_left", secs, (_sample_task(rng, kind, robot),))
            clauses.append(Clause(robot, item, None, chunk))
            left -= 1
        else:
            clauses.append(Clause(robot, _sample_task(rng, kind, robot), None, chunk))
            left -= 1
    return clauses


def strategy_program(clauses: list[Clause]) -> Program:
    """The program of clauses in the order the command says them."""
    items: list[tuple[str, Item]] = []
    for c in clauses:
        it = c.item
        if isinstance(it, Task):
            it = Task(c.robot, it.type, dict(it.params))
        else:
            it = Wrapper(it.kind, it.value, tuple(Task(c.robot, t.type, dict(t.params)) for t in it.tasks))
        items.append((c.robot, it))
    return Program(tuple(items))


# ------------------------------------------------------------------ rendering

def _fill(ph: Phraser, template: str, **slots: str) -> str:
    # Typos touch the template's own words only, never the values or robot names.
    words = [w if "{" in w else ph.typo(w) for w in template.split(" ")]
    return " ".join(words).format(**slots)


def _task_key(t: Task) -> str:
    p = t.params
    if t.type == "take_layers":
        return "take_layers/stack" if "stack" in p else "take_layers/color"
    if t.type == "build_cake":
        return f"build_cake/{p['recipe']}"
    if t.type == "collect_cherries":
        if "support" not in p:
            return "collect_cherries/nosupport_count" if "count" in p else "collect_cherries/nosupport"
        return "collect_cherries/count" if "count" in p else "collect_cherries/plain"
    if t.type == "fill_basket":
        return "fill_basket/count" if "count" in p else "fill_basket/plain"
    if t.type == "estimate_score":
        return "estimate_score/count" if "estimate" in p else "estimate_score/plain"
    return t.type


def _slots(ph: Phraser, t: Task) -> dict[str, str]:
    p = t.params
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
        slots["count"] = ph.count(int(p["count"]))
    if "estimate" in p:
        slots["n"] = ph.number(int(p["estimate"]))
    if "seconds" in p:
        slots["n"] = ph.number(int(p["seconds"]))
    if "place" in p:
        slots["place"] = ph.place(str(p["place"]))
    return slots


_GO_PREFIX_TYPES = ("collect_cherries", "take_layers", "fill_basket", "steal_cake", "build_cake")


def task_phrase(ph: Phraser, t: Task, families: list[str], terse: bool = False) -> str:
    key = _task_key(t)
    if not terse and t.type in _GO_PREFIX_TYPES and ph.rng.random() < 0.06:
        return ph.choice(("go ", "go and ")) + task_phrase(ph, t, families)  # "go suck up cherries at ..."
    if terse and t.type == "go_to" and str(t.params["place"]).startswith(("stack_", "plate_", "opponent_")):
        # A bare "stack pink 2" in a terse list means taking it; going there needs its verb.
        template, fam = ph.pick("terse/go_to_named", ("to {place}", "drive to {place}", "go to {place}"))
    elif terse:
        template, fam = ph.pick("terse/" + key, TERSE_TEMPLATES[key])
    else:
        template, fam = ph.pick(key, TASK_TEMPLATES[key])
    families.append(fam)
    return _fill(ph, template, **_slots(ph, t))


def run_value(ph: Phraser, t: Task) -> str:
    """The part of a task that differs from the previous one of a run ("yellow stack 1", "waypoint 4")."""
    p = t.params
    if t.type == "take_layers":
        if "stack" in p:
            _, c, n = str(p["stack"]).split("_")
            return ph.stack(c, int(n))
        return ph.choice(("a {c} one", "a {c} stack", "{c}", "one {c} stack")).format(c=p["color"])
    if t.type == "go_to":
        return ph.place(str(p["place"]))
    n = int(str(p["plate"]).split("_")[1])
    return ph.choice(("another on {p}", "one on {p}", "a second one on {p}", "also {p}")).format(p=ph.plate(n))


def linked_phrase(ph: Phraser, c: Clause, families: list[str]) -> tuple[str, str]:
    """(joiner, phrase) of a clause that refers to the one before it."""
    t = c.item
    assert isinstance(t, Task)
    if c.link == "run":
        if t.type == "go_to":
            return ph.choice((", ", ", then ", " and then ", " and after that ")), ph.choice(("", "", "to ")) + run_value(ph, t)
        return ph.choice((", ", " and ", ", then ", ", ")), run_value(ph, t)
    if c.link == "cherry":
        if ph.rng.random() < 0.3:
            return "", ph.choice((" with a cherry on top", " and top it with a cherry", " with a cherry"))
        key = "cherry_after_cake"
    elif c.link == "basket":
        key = "basket_after_collect"
    elif c.link == "cake":
        key = "cake_after_takes" if t.params.get("recipe") == "legendary" else "anycake_after_takes"
    elif c.link == "deliver":
        key = "deliver_after_take"
    else:  # there
        return ph.choice((" and ", ", then ", " and then ")), _fill(ph, ph.choice(
            ("wait there {n} seconds", "wait there for {n} s", "stay there {n} seconds", "pause there {n} seconds")),
            n=ph.number(int(t.params["seconds"])))
    template, fam = ph.pick(key, ANAPHORA_TEMPLATES[key])
    families.append(fam)
    return ph.choice((" and ", ", then ", " and then ", ", ")), _fill(ph, template, **_slots(ph, t))


def item_phrase(ph: Phraser, it: Item, families: list[str], terse: bool = False) -> str:
    if isinstance(it, Task):
        return task_phrase(ph, it, families, terse)
    template, fam = ph.pick(it.kind, WRAPPER_TEMPLATES[it.kind])
    families.append(fam)
    if it.kind == "fallback":
        vp, vp2 = task_phrase(ph, it.tasks[0], families), task_phrase(ph, it.tasks[1], families)
        return _fill(ph, template, vp=vp, vp2=vp2)
    vp = " and ".join(task_phrase(ph, t, families) for t in it.tasks)
    return _fill(ph, template, vp=vp, n=ph.number(int(it.value or 0)))


def _plural_cakes(ph: Phraser, a: Item, b: Item) -> str:
    assert isinstance(a, Task) and isinstance(b, Task)
    n1, n2 = (ph.number(int(str(t.params["plate"]).split("_")[1])) for t in (a, b))
    adj = "legendary " if a.params.get("recipe") == "legendary" else ph.choice(("", "", "simple "))
    return _fill(ph, ph.choice(("build two {adj}cakes on plates {n1} and {n2}", "{adj}cakes on plates {n1} and {n2}",
                                "make {adj}cakes on plates {n1} and {n2}", "build {adj}cakes, on plates {n1} and {n2}",
                                "put two {adj}cakes on plates {n1} and {n2}")), adj=adj, n1=n1, n2=n2)


def deliver_phrase(ph: Phraser, take: Item, cake: Item, families: list[str]) -> str:
    """One phrase for a take_layers and the build_cake (any recipe) that puts those layers down."""
    assert isinstance(take, Task) and isinstance(cake, Task)
    key = "deliver/stack" if "stack" in take.params else "deliver/color"
    template, fam = ph.pick(key, DELIVER_TEMPLATES[key])
    families.append(fam)
    return _fill(ph, template, **_slots(ph, take), plate=_slots(ph, cake)["plate"])


def render_command(ph: Phraser, clauses: list[Clause], grouped: bool, families: list[str],
                   style: str = "plain") -> tuple[str, list[Clause]]:
    """The operator's words for a strategy, and its clauses in the order the words say them.

    Each robot's clauses keep their order; grouping moves a robot's clauses together.

    style: plain (imperative), third (third person: "bs takes ..."), terse (verbless lists).
    """
    if grouped:
        order = {"black_samurai": 0, "orange_shogun": 1, "any": 2, "both": 3}
        first = OUR_ROBOTS[int(ph.rng.integers(2))]
        if first == "orange_shogun":
            order["black_samurai"], order["orange_shogun"] = 1, 0
        clauses = sorted(clauses, key=lambda c: order[c.robot])  # stable: keeps per-robot order
    parts: list[str] = []
    prev: Clause | None = None
    skip: set[int] = set()
    for idx, c in enumerate(clauses):
        terse = style == "terse" and isinstance(c.item, Task) and c.robot not in ("any", "both")
        if idx in skip:
            prev = c
            continue
        if c.link is not None and prev is not None and prev.chunk == c.chunk:
            joiner, phrase = linked_phrase(ph, c, families)
            parts.append(joiner + (third_person(phrase) if style == "third" else phrase))
            prev = c
            continue
        nxt = clauses[idx + 1] if idx + 1 < len(clauses) else None
        after = clauses[idx + 2] if idx + 2 < len(clauses) else None
        if (isinstance(c.item, Task) and c.item.type == "build_cake" and nxt is not None and nxt.link == "run"
                and nxt.chunk == c.chunk and not (after is not None and after.chunk == c.chunk and after.link == "run")
                and ph.rng.random() < 0.5):
            vp = _plural_cakes(ph, c.item, nxt.item)  # "build two legendary cakes on plates 1 and 3"
            skip.add(idx + 1)
        elif (not terse and nxt is not None and nxt.link == "deliver" and nxt.chunk == c.chunk
              and ph.rng.random() < 0.6):
            vp = deliver_phrase(ph, c.item, nxt.item, families)  # "put brown stack 1 on plate 3"
            skip.add(idx + 1)
        else:
            vp = item_phrase(ph, c.item, families, terse)
        if style == "third":
            vp3 = third_person(vp)
        if c.robot == (prev.robot if prev else None) and c.robot not in ("any", "both"):
            if style == "third":
                tmpl, fam = ph.pick("continue3", CONTINUE_3RD_TEMPLATES)
            elif terse:
                tmpl, fam = ph.pick("continue_terse", ("{vp}", "then {vp}", "{vp}"))
            else:
                tmpl, fam = ph.pick("continue", CONTINUE_TEMPLATES)
            parts.append(ph.choice((", ", ", ", "; ", " ", ", and ") if terse else JOINERS)
                         + _fill(ph, tmpl, vp=vp, vp3=vp3 if style == "third" else vp))
        else:
            name = ph.choice(ROBOT_NAMES[c.robot])
            # A clause without any robot reads as "anyone" only where it cannot continue a named robot's list.
            bare_ok = prev is None or prev.robot in ("any", "both")
            if c.robot == "any" and bare_ok and ph.rng.random() < 0.6:
                tmpl, fam = ph.pick("any", ANY_TEMPLATES)
            elif style == "third" and c.robot != "any":
                tmpl, fam = ph.pick("subject3", SUBJECT_3RD_TEMPLATES)
            elif terse:
                tmpl, fam = ph.pick("subject_terse", ("{r}: {vp}", "{r} - {vp}", "{r}, {vp}"))
            else:
                tmpl, fam = ph.pick("subject", SUBJECT_TEMPLATES)
            joiner = ph.choice(GROUP_JOINERS) if parts else ""
            vp3v = vp3 if style == "third" else vp
            parts.append(joiner + _fill(ph, tmpl, r=name, vp=vp, vp3=vp3v))
        families.append(fam)
        prev = c
    text = ph.choice(OPENERS) + "".join(parts) + ph.choice(CLOSERS)
    text = re.sub(r"\band,? and\b", "and", text)  # a joiner's "and" meeting a clause's own "and"
    if ph.rng.random() < 0.3:
        text = ph.choice(CONTEXT_SENTENCES) + " " + text
    if ph.rng.random() < 0.12:
        text = ph.choice(TEAM_SENTENCES).format(team=ph.team) + " " + text
    return (text if ph.rng.random() < 0.5 else text.lower()), clauses


def make_sample(rng: np.random.Generator, cfg: DatasetConfig, index: int) -> dict[str, object]:
    team = "blue" if rng.random() < 0.7 else "green"
    ph = Phraser(rng, cfg.split, cfg.seed, cfg.typo_rate, team)
    clauses = sample_strategy(rng, cfg)
    families: list[str] = []
    u = rng.random()
    style = "third" if u < cfg.p_third_person else ("terse" if u < cfg.p_third_person + cfg.p_terse else "plain")
    command, said = render_command(ph, clauses, bool(rng.random() < cfg.p_grouped), families, style)
    prog = strategy_program(said)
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
            # One document with both robots' trees (and the TreeNodesModel once).
            s["document"] = expand_program(parse_program(str(s["program"])), team=str(s["team"])).document  # type: ignore[arg-type]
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
