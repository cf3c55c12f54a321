"""The compact task program the model writes, and its parse back into tasks.

The model does not write XML: it writes the tasks of the command in the order
the command says them, each after the robot that does it, in a word-level form
whose values are the same tokens as in the command,

    black_samurai take_layers stack brown 1 ; orange_shogun retry 3 ( collect_cherries support north 10 )
    ; black_samurai build_cake plate 2 legendary ; any return_home ; both funny_action

and ``expand.py`` turns each robot's tasks into subtrees over the node library.
Following the command's order keeps the alignment monotone (clause i of the
command is item i of the program), which a small model learns far more easily
than regrouping by robot. ``any`` marks a task the command left to "someone";
``allocate_any`` gives it to a robot; ``both`` is one task said for both robots.
Tasks carry the evaluation format (robot, type, params).
"""
from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass, field, replace
from typing import Union

from ..names import OUR_ROBOTS

ASSIGNEES: tuple[str, ...] = OUR_ROBOTS + ("any", "both")
COLORS: tuple[str, ...] = ("brown", "yellow", "pink")
SUPPORTS: tuple[str, ...] = ("blue", "green", "south", "north")
RECIPES: tuple[str, ...] = ("legendary", "any")
MAX_RECIPE_LAYERS = 3  # "build_cake plate 2 layers brown pink": colours from the bottom
N_PLATES = 5
N_STACKS = 4
N_WAYPOINTS = 4
MAX_COLLECT = 10  # a collector's load
MAX_BASKET = 40  # every cherry of the four supports: more than one load is more than one trip
MAX_ITEMS = 16  # tasks or wrapped groups in one program
MAX_TASKS_PER_WRAPPER = 3
MAX_NUMBER = 999
# The whole program of a clause that gives no order: an aside, a greeting, a remark ("ok you two, listen").
NONE = "none"

# Task types of the evaluation (eval/bench_format.py uses the same names).
TASK_TYPES: tuple[str, ...] = (
    "take_layers", "build_cake", "cherry_on_cake", "collect_cherries", "fill_basket", "steal_cake",
    "go_to", "return_home", "funny_action", "estimate_score", "wait",
)
WRAPPERS: tuple[str, ...] = ("retry", "fallback", "if_time_left")
_EVAL_FIELDS: dict[str, tuple[str, ...]] = {
    "take_layers": ("color", "stack"), "build_cake": ("plate", "recipe"), "cherry_on_cake": ("plate",),
    "collect_cherries": ("support", "count"), "fill_basket": ("count",), "steal_cake": ("from_plate", "to_plate"),
    "go_to": ("place",), "wait": ("seconds",),
}

# Tokens of the program language that are not plain English words: the tokenizer
# keeps each of them as one token.
PROGRAM_KEYWORDS: tuple[str, ...] = OUR_ROBOTS + TASK_TYPES + ("if_time_left",)  # "any", "both" are words

_KEYWORD_ALT = "|".join(sorted(PROGRAM_KEYWORDS, key=len, reverse=True))
_TOKEN_RE = re.compile(r"(?<!\w)(?:" + _KEYWORD_ALT + r")(?!\w)|[^\W\d_]+|\d|[^\w\s]|_")


class ProgramError(ValueError):
    """A program text that is not in the program language; says which token and why."""


@dataclass(frozen=True)
class Task:
    """One task of a command, in the evaluation format: who does what, with which values."""

    robot: str  # black_samurai | orange_shogun | any
    type: str
    params: dict[str, str | int] = field(default_factory=dict)

    def as_dict(self) -> dict[str, object]:
        return {"robot": self.robot, "type": self.type, "params": dict(self.params)}

    def as_eval(self) -> dict[str, object]:
        """The benchmark file's task form (eval/bench_format.py): flat, only the fields it grades."""
        params: dict[str, object] = {k: v for k, v in self.params.items()
                                     if k in _EVAL_FIELDS.get(self.type, ()) and v != "any"}
        if self.type == "build_cake" and self.params.get("colors"):
            params["layer_colors"] = str(self.params["colors"]).split()
        return {"type": self.type, "robot": self.robot, **params}


@dataclass(frozen=True)
class Wrapper:
    """retry N ( ... ), fallback ( ... ; ... ), if_time_left S ( ... ) around some tasks."""

    kind: str
    value: int | None
    tasks: tuple[Task, ...]


Item = Union[Task, Wrapper]


@dataclass(frozen=True)
class Program:
    """(assignee, item) pairs in the command's order; assignee is a robot, "any" or "both"."""

    items: tuple[tuple[str, Item], ...]

    def tasks(self) -> list[Task]:
        """Every task, in order; a "both" item counts once per robot."""
        out: list[Task] = []
        for who, it in self.items:
            for robot in (OUR_ROBOTS if who == "both" else (who,)):
                out.extend(_assigned(it, robot).tasks if isinstance(it, Wrapper) else (_assigned(it, robot),))
        return out

    def robot_items(self, robot: str) -> tuple[Item, ...]:
        """The items of one assignee, in order (for a robot: its own and the "both" ones)."""
        return tuple(_assigned(it, robot) for who, it in self.items
                     if who == robot or (who == "both" and robot in OUR_ROBOTS))


def for_robot(item: Item, robot: str) -> Item:
    """The item, every task of it given to ``robot``."""
    if isinstance(item, Wrapper):
        return replace(item, tasks=tuple(replace(t, robot=robot) for t in item.tasks))
    return replace(item, robot=robot)


def drop_repeated_takes(prog: Program) -> Program:
    """The program without a take the model wrote twice: the same stack taken again right after (a stack's
    layers all go into one gripper: the second take finds it empty), or a take by colour beside a take of
    that colour's named stack ("take the yellow layers from yellow stack 2" is one take); and an announcement
    written twice in a row (one robot announces a score once: the second is the model's echo, the one with
    the number said kept)."""
    out: list[tuple[str, Item]] = []
    for who, it in prog.items:
        prev = out[-1] if out else None
        if isinstance(it, Task) and it.type == "estimate_score" and prev is not None and prev[0] == who \
                and isinstance(prev[1], Task) and prev[1].type == "estimate_score" \
                and (prev[1] == it or not prev[1].params or not it.params):
            if not prev[1].params:
                out[-1] = (who, it)  # keep the one with the number said
            continue
        if isinstance(it, Task) and it.type == "take_layers" and prev is not None and prev[0] == who \
                and isinstance(prev[1], Task) and prev[1].type == "take_layers" \
                and prev[1].params.get("color") == it.params.get("color"):
            a, b = prev[1].params.get("stack"), it.params.get("stack")
            if a == b or a is None or b is None:
                if a is None and b is not None:
                    out[-1] = (who, it)  # keep the named stack
                continue
        out.append((who, it))
    return Program(tuple(out))


def drop_summaries(prog: Program) -> Program:
    """A sentence's program without an order for both robots that the orders after it give each robot in full
    ("both of you grab pink layers, samurai from pink 2 and shogun from pink 4": two takes, not four; the
    order for both, read first, would take the nearest stack, one the other robot was given)."""
    items = list(prog.items)

    def said_again(i: int, it: Task) -> bool:
        for robot in OUR_ROBOTS:
            if not any(who == robot and isinstance(t, Task) and t.type == it.type and t.params != it.params
                       and all(str(v) in " ".join(map(str, t.params.values())) for v in it.params.values())
                       for who, t in items[i + 1:]):
                return False
        return True

    return Program(tuple((who, it) for i, (who, it) in enumerate(items)
                         if not (who == "both" and isinstance(it, Task) and said_again(i, it))))


def open_steals(prog: Program) -> Program:
    """The program with each steal taking from whichever of their plates holds a cake (``any``): for a command
    that names none of their plates, the plate number the model wrote would be a guess."""
    def steal(t: Task) -> Task:
        return Task(t.robot, t.type, {**t.params, "from_plate": "any"}) if t.type == "steal_cake" else t

    return Program(tuple((who, steal(it) if isinstance(it, Task) else
                          Wrapper(it.kind, it.value, tuple(steal(t) for t in it.tasks))) for who, it in prog.items))


def _assigned(it: Item, robot: str) -> Item:
    if isinstance(it, Task):
        return it if it.robot == robot else Task(robot, it.type, dict(it.params))
    return Wrapper(it.kind, it.value, tuple(Task(robot, t.type, dict(t.params)) for t in it.tasks))


def tokenize_words(text: str) -> list[str]:
    """The same split as the model's pre-tokenizer, keeping program keywords whole."""
    return _TOKEN_RE.findall(unicodedata.normalize("NFKC", text).lower())


# ---------------------------------------------------------------- formatting

def _num(n: int) -> str:
    return str(int(n))


def _plate_words(name: str) -> str:
    # plate_2 -> "plate 2"; opponent_plate_2 -> "opponent plate 2"
    return name.replace("_", " ")


def place_words(place: str) -> str:
    if place.startswith("wp_"):
        return "waypoint " + place[3:]
    if place.startswith("support_"):
        return "support " + place[8:]
    return place.replace("_", " ")


def format_task(t: Task) -> str:
    p = t.params
    if t.type == "take_layers":
        return f"take_layers {place_words(str(p['stack']))}" if p.get("stack") else f"take_layers {p['color']}"
    if t.type == "build_cake":
        if p.get("colors"):  # a recipe said by its layers: "brown at the bottom, pink on top"
            return f"build_cake {_plate_words(str(p['plate']))} layers {p['colors']}"
        return f"build_cake {_plate_words(str(p['plate']))} {p.get('recipe', 'any')}"
    if t.type == "cherry_on_cake":
        return f"cherry_on_cake {_plate_words(str(p['plate']))}"
    if t.type == "collect_cherries":
        s = "collect_cherries" + (f" {place_words(str(p['support']))}" if "support" in p else "")
        return s + (f" {_num(int(p['count']))}" if "count" in p else "")
    if t.type == "fill_basket":
        return "fill_basket" + (f" {_num(int(p['count']))}" if "count" in p else "")
    if t.type == "steal_cake":
        return f"steal_cake {_plate_words(str(p['from_plate']))} {_plate_words(str(p['to_plate']))}"
    if t.type == "go_to":
        return f"go_to {place_words(str(p['place']))}"
    if t.type == "estimate_score":
        return "estimate_score" + (f" {_num(int(p['estimate']))}" if "estimate" in p else "")
    if t.type == "wait":
        return f"wait {_num(int(p['seconds']))}"
    if t.type in ("return_home", "funny_action"):
        return t.type
    raise ProgramError(f"unknown task type {t.type!r}")


def format_item(it: Item) -> str:
    if isinstance(it, Task):
        return format_task(it)
    inner = " ; ".join(format_task(t) for t in it.tasks)
    head = it.kind if it.value is None else f"{it.kind} {_num(it.value)}"
    return f"{head} ( {inner} )"


def format_program(prog: Program) -> str:
    """The program's text; ``none`` for a part of a command that holds no task ("Samurai, radio check.")."""
    if not prog.items:
        return NONE
    return " ; ".join(f"{who} {format_item(it)}" for who, it in prog.items)


# ---------------------------------------------------------------- parsing

class _Reader:
    def __init__(self, tokens: list[str]) -> None:
        self.toks = tokens
        self.i = 0

    def peek(self) -> str | None:
        return self.toks[self.i] if self.i < len(self.toks) else None

    def take(self, *allowed: str) -> str:
        tok = self.peek()
        if tok is None:
            raise ProgramError(f"program ends early at token {self.i}; expected {' or '.join(allowed) or 'more'}")
        if allowed and tok not in allowed:
            raise ProgramError(f"token {self.i} {tok!r}: expected {' or '.join(allowed)}")
        self.i += 1
        return tok

    def number(self, lo: int, hi: int) -> int:
        digits = ""
        while (tok := self.peek()) is not None and tok.isdigit() and len(tok) == 1:
            digits += tok
            self.i += 1
        if not digits:
            raise ProgramError(f"token {self.i} {self.peek()!r}: expected a number")
        n = int(digits)
        if not lo <= n <= hi:
            raise ProgramError(f"number {n} before token {self.i} is out of range {lo}..{hi}")
        return n

    def maybe_number(self, lo: int, hi: int) -> int | None:
        tok = self.peek()
        return self.number(lo, hi) if tok is not None and tok.isdigit() else None

    def plate(self) -> str:
        if self.peek() == "opponent":
            self.take("opponent")
            self.take("plate")
            return f"opponent_plate_{self.number(1, N_PLATES)}"
        self.take("plate")
        return f"plate_{self.number(1, N_PLATES)}"

    def own_plate(self) -> str:
        self.take("plate")
        return f"plate_{self.number(1, N_PLATES)}"

    def stack(self) -> str:
        self.take("stack")
        color = self.take(*COLORS)
        return f"stack_{color}_{self.number(1, N_STACKS)}"

    def support(self) -> str:
        self.take("support")
        return f"support_{self.take(*SUPPORTS)}"

    def place(self) -> str:
        tok = self.peek()
        if tok in ("plate", "opponent"):
            return self.plate()
        if tok == "stack":
            return self.stack()
        if tok == "support":
            return self.support()
        if tok == "waypoint":
            self.take("waypoint")
            return f"wp_{self.number(1, N_WAYPOINTS)}"
        return self.take("basket", "home", "center")


def _parse_task(r: _Reader, robot: str) -> Task:
    kind = r.take(*TASK_TYPES)
    p: dict[str, str | int] = {}
    if kind == "take_layers":
        if r.peek() == "stack":
            p["stack"] = r.stack()
            p["color"] = str(p["stack"]).split("_")[1]
        else:
            p["color"] = r.take(*COLORS)
    elif kind == "build_cake":
        p["plate"] = r.own_plate()
        if r.peek() == "layers":
            r.take("layers")
            colors = [r.take(*COLORS)]
            while len(colors) < MAX_RECIPE_LAYERS and r.peek() in COLORS:
                colors.append(r.take(*COLORS))
            p["recipe"], p["colors"] = "any", " ".join(colors)
        else:
            p["recipe"] = r.take(*RECIPES)
    elif kind == "cherry_on_cake":
        p["plate"] = r.own_plate()
    elif kind == "collect_cherries":
        if r.peek() == "support":  # left out when the command names no support
            p["support"] = r.support()
        if (n := r.maybe_number(1, MAX_COLLECT)) is not None:
            p["count"] = n
    elif kind == "fill_basket":
        if (n := r.maybe_number(1, MAX_BASKET)) is not None:
            p["count"] = n
    elif kind == "steal_cake":
        if r.peek() == "any":  # no plate of theirs said: the robot takes a cake it sees on one
            r.take("any")
            p["from_plate"] = "any"
        else:
            r.take("opponent")
            r.take("plate")
            p["from_plate"] = f"opponent_plate_{r.number(1, N_PLATES)}"
        p["to_plate"] = r.own_plate()
    elif kind == "go_to":
        p["place"] = r.place()
    elif kind == "estimate_score":
        if (n := r.maybe_number(0, MAX_NUMBER)) is not None:
            p["estimate"] = n
    elif kind == "wait":
        p["seconds"] = r.number(1, 100)
    return Task(robot, kind, p)


def _parse_item(r: _Reader, robot: str) -> Item:
    tok = r.peek()
    if tok not in WRAPPERS:
        return _parse_task(r, robot)
    kind = r.take(*WRAPPERS)
    value: int | None = None
    if kind == "retry":
        value = r.number(2, 10)
    elif kind == "if_time_left":
        value = r.number(1, 100)
    r.take("(")
    tasks = [_parse_task(r, robot)]
    while r.peek() == ";":
        r.take(";")
        tasks.append(_parse_task(r, robot))
    r.take(")")
    if len(tasks) > MAX_TASKS_PER_WRAPPER:
        raise ProgramError(f"{kind} before token {r.i} wraps {len(tasks)} tasks; at most {MAX_TASKS_PER_WRAPPER}")
    if kind == "fallback" and len(tasks) < 2:
        raise ProgramError(f"fallback before token {r.i} needs at least two alternatives")
    return Wrapper(kind, value, tuple(tasks))


def parse_program(text: str | list[str]) -> Program:
    """Parse a program (text or word tokens); raises ProgramError saying where it is wrong."""
    tokens = tokenize_words(text) if isinstance(text, str) else [t for t in text if t not in ("<eos>",)]
    if tokens == [NONE]:
        return Program(())
    r = _Reader(tokens)
    items: list[tuple[str, Item]] = []
    while True:
        who = r.take(*ASSIGNEES)
        items.append((who, _parse_item(r, who)))
        if r.peek() is None:
            break
        r.take(";")
    # The same bound as the grammar (grammar.py), so every grammatical program parses.
    if len(items) > MAX_ITEMS:
        raise ProgramError(f"the program has {len(items)} items; at most {MAX_ITEMS}")
    return Program(tuple(items))


def _depends_on(task: Task, earlier: list[Task]) -> str | None:
    """The robot that must do ``task`` because an earlier task leaves it what ``task`` needs, if any:
    a cherry goes on a cake its plate's builder (or thief) put there (on another cake, from whoever collected
    cherries), the basket is filled by whoever collected cherries, a cake is built by whoever picked up
    layers. Giving such a task to the other
    robot would split one job between two robots that do not wait for each other (the cherry's robot
    arrives at an empty plate)."""
    wants = {"cherry_on_cake": ("build_cake", "steal_cake"), "fill_basket": ("collect_cherries",),
             "build_cake": ("take_layers",)}.get(task.type)
    if not wants:
        return None
    plate = task.params.get("plate")
    for t in reversed(earlier):
        if t.type not in wants:
            continue
        if task.type == "cherry_on_cake" and plate != t.params.get("plate" if t.type == "build_cake" else "to_plate"):
            continue
        return t.robot
    if task.type == "cherry_on_cake":
        # a cherry on a cake no earlier task placed: by whoever collected cherries ("shogun, 3 cherries from the
        # green support, then one on each of the cakes on plates 1, 2 and 3")
        return next((t.robot for t in reversed(earlier) if t.type == "collect_cherries"), None)
    return None


def allocate_any(prog: Program) -> Program:
    """Give each "any" item to the robot an earlier task ties it to (``_depends_on``), else to the
    robot with fewer tasks so far (ties: black_samurai); split "both".

    Counts start from every task the command gave a robot by name (or to both), then grow
    as "any" items are given out in order.
    """
    counts = {r: 0 for r in OUR_ROBOTS}
    for who, it in prog.items:
        for r in (OUR_ROBOTS if who == "both" else (who,) if who in OUR_ROBOTS else ()):
            counts[r] += len(it.tasks) if isinstance(it, Wrapper) else 1
    out: list[tuple[str, Item]] = []
    for who, it in prog.items:
        if who == "any":
            first = it.tasks[0] if isinstance(it, Wrapper) else it
            earlier = Program(tuple(out)).tasks()  # what is allocated so far, each task with its robot
            robot = _depends_on(first, earlier) or min(OUR_ROBOTS, key=lambda r: (counts[r], OUR_ROBOTS.index(r)))
            counts[robot] += len(it.tasks) if isinstance(it, Wrapper) else 1
            out.append((robot, _assigned(it, robot)))
        elif who == "both":
            out += [(r, _assigned(it, r)) for r in OUR_ROBOTS]
        else:
            out.append((who, it))
    return Program(tuple(out))
