"""Deterministic expansion of a task program into BT.CPP v4 trees, one per robot.

Each task becomes a snippet over the robot node library, written the way a
robot engineer would: what a task needs first is added when the robot's plan
so far does not provide it (a cake needs layers, a legendary cake all three
colours and a Restack, a cherry on a cake or a basket needs cherries), each
top-level task sits under ForceSuccess so one failed task does not end the
plan, ``retry N`` is RetryUntilSuccessful, ``fallback`` a Fallback, and
``if_time_left S`` a TimeLeft guard that skips its tasks (not the plan) when
time is short.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Sequence

from ..bt.library import robot_library
from ..bt.writer import write_document
from ..field import COLORS, Team, load_field
from ..names import OUR_ROBOTS
from .program import Program, Task, Wrapper, allocate_any

CHERRIES_FOR_ONE_DROP = 3  # collected when a cherry is needed and none is held: a margin for misses
GRIPPERS = 3  # each holds one stack's load: after a Restack of brown + yellow + pink, three legendary cakes
MECHANISM_RETRIES = 3  # every mechanism can slip or miss (seeded failures): an engineer retries it


@dataclass
class _Held:
    """What the robot's plan so far leaves in its grippers and collector (a static estimate)."""

    colours: set[str] = field(default_factory=set)  # colours taken since the last Restack
    n_takes: int = 0  # gripper loads held (cakes to place)
    cherries: int = 0
    legendary: int = 0  # legendary cakes held (after a Restack), placed before anything else
    sorted_recipe: tuple[str, ...] = ()  # the recipe of the last Restack to another recipe ...
    sorted_n: int = 0  # ... and how many of its cakes are still held
    later_collects: int = 0  # cherries the robot's later collect tasks take, by the counts they say
    # Supports a collect task of the program empties: a cherry the plan fetches on its own comes from
    # another one ("samurai, ten cherries from our rack; shogun, a cherry on your cake").
    emptied: frozenset[str] = frozenset()
    emptied_by_others: frozenset[str] = frozenset()  # of those, the ones the teammate's tasks empty


@dataclass(frozen=True)
class Expansion:
    program: Program  # after allocating "any" items and splitting "both"
    trees: dict[str, str]  # robot -> document holding that robot's tree (and the TreeNodesModel)
    document: str  # one document with both trees


def _node(name: str, **ports: object) -> str:
    attrs = "".join(f' {k}="{v}"' for k, v in ports.items())
    return f"<{name}{attrs}/>"


def _seq(children: list[str]) -> str:
    return children[0] if len(children) == 1 else "<Sequence>" + "".join(children) + "</Sequence>"


def _nearest_support(target: str, team: Team, avoid: frozenset[str] = frozenset()) -> str:
    f = load_field()
    tx, ty = f.position(target, team)
    left = [s for s in f.supports if s not in avoid] or list(f.supports)
    return min(left, key=lambda s: (math.hypot(f.position(s, team)[0] - tx, f.position(s, team)[1] - ty), s))


def _collect_near(target: str, team: Team, avoid: frozenset[str], count: int) -> str:
    """Cherries the plan fetches on its own, for a cake or the basket: from the support nearest the target,
    or, when the robot finds that one empty (an opponent took its cherries), from the next nearest. Each
    collect is retried as every mechanism is."""
    first = _nearest_support(target, team, avoid)
    second = _nearest_support(target, team, avoid | {first})
    collects = [_node("CollectCherries", support=s, count=count) for s in dict.fromkeys((first, second))]
    return collects[0] if len(collects) == 1 else "<Fallback>" + "".join(map(_with_retries, collects)) + "</Fallback>"


def emptied_supports(robots_items: dict[str, Sequence[Task | Wrapper]], team: Team) -> dict[str, str]:
    """The supports that the robots' tasks take every cherry of, each with the robot that does: a collect
    of a support's load (or of no count said), and a basket of that many that no collect of the same robot
    fed before it (its cherries come from the support nearest the basket)."""
    load = int(load_field().raw["cherry"]["per_support"])
    out: dict[str, str] = {}
    for robot, items in robots_items.items():
        collected = 0
        for it in items:
            for task in it.tasks if isinstance(it, Wrapper) else (it,):
                if task.type == "collect_cherries":
                    count = int(task.params.get("count", load))
                    collected += count
                    if count >= load:
                        out.setdefault(str(task.params.get("support", f"support_{team}")), robot)
                elif task.type == "fill_basket" and int(task.params.get("count", 0)) >= load > collected:
                    out.setdefault(_nearest_support("basket", team, frozenset(out)), robot)
    return out


def task_nodes(t: Task, held: _Held, team: Team) -> list[str]:
    """The nodes of one task, in order; updates what the robot holds afterwards."""
    p = t.params
    if t.type == "take_layers":
        held.colours.add(str(p["color"]))
        held.n_takes = min(GRIPPERS, held.n_takes + 1)
        return [_node("TakeStack", stack=p["stack"])] if p.get("stack") else [_node("TakeLayers", color=p["color"])]
    if t.type == "build_cake" and p.get("colors"):
        return _recipe_cake_nodes(t, tuple(str(p["colors"]).split()), held)
    if t.type == "build_cake":
        out: list[str] = []
        if p.get("recipe") == "legendary" and held.legendary == 0:
            # Brown, yellow and pink stacks re-stacked give a legendary cake per gripper: the next
            # legendary cakes of the plan are already held and only need placing.
            missing = [c for c in COLORS if c not in held.colours]
            out += [_node("TakeLayers", color=c) for c in missing]
            out.append(_node("Restack"))
            held.n_takes = min(GRIPPERS, held.n_takes + len(missing))
            held.legendary = held.n_takes
            held.colours.clear()
        elif held.n_takes == 0:
            out.append(_node("TakeLayers", color=COLORS[0]))
            held.n_takes = 1
        out.append(_node("PlaceCake", plate=p["plate"]))
        held.n_takes -= 1
        held.legendary = max(0, held.legendary - 1)  # the sim places the best held cake first
        if held.n_takes == 0:
            held.colours.clear()
        return out
    if t.type == "cherry_on_cake":
        out = []
        if held.cherries <= 0:
            out.append(_collect_near(str(p["plate"]), team, held.emptied, CHERRIES_FOR_ONE_DROP))
            held.cherries = CHERRIES_FOR_ONE_DROP
        held.cherries -= 1
        return out + [_node("DropCherry", plate=p["plate"])]
    if t.type == "collect_cherries":
        # No count said: as many as the collector holds, less the room that later collects with a count
        # need ("collect cherries, then six from the north rack": a full collector could take none there).
        capacity = int(load_field().robot["cherry_capacity"])
        count = int(p.get("count", max(1, capacity - held.cherries - held.later_collects)))
        held.cherries = min(10, held.cherries + count)
        # No support named: the one on our side of the field.
        return [_node("CollectCherries", support=p.get("support", f"support_{team}"), count=count)]
    if t.type == "fill_basket":
        want = int(p.get("count", 0))
        out = []
        if held.cherries < max(1, want):
            # Past one load the collector takes what it holds; FillBasket's trips bring the rest.
            capacity = int(load_field().robot["cherry_capacity"])
            need = min(want, capacity) if want > 0 else capacity
            out.append(_collect_near("basket", team, held.emptied_by_others, need))
            held.cherries = min(10, held.cherries + need)
        # No count said ("collect ten cherries and basket them"): every cherry the plan collected is meant
        # for the basket, so that many is the count FillBasket makes up for when some miss.
        count = want if want > 0 else held.cherries
        held.cherries = max(0, held.cherries - count)
        return out + [_node("FillBasket", count=count)]
    if t.type == "steal_cake":
        return [_node("StealCake", from_plate=p["from_plate"], to_plate=p["to_plate"])]
    if t.type == "go_to":
        return [_node("GoTo", place=p["place"])]
    if t.type == "return_home":
        return [_node("ReturnHome")]
    if t.type == "funny_action":
        return [_node("FunnyAction")]
    if t.type == "estimate_score":
        return [_node("AnnounceScore", estimate=int(p.get("estimate", -1)))]
    if t.type == "wait":
        return [_node("Wait", seconds=f"{float(p['seconds']):g}")]
    raise ValueError(f"no expansion for task type {t.type!r}")


def _recipe_cake_nodes(t: Task, colours: tuple[str, ...], held: _Held) -> list[str]:
    """A cake of given layers ("brown at the bottom, pink on top"): a stack of each colour, the sorter set
    to that recipe (every gripper then holds such a cake: the next ones only need placing), the cake put
    down. One colour needs no sorter: that stack's layers are the cake."""
    place = _node("PlaceCake", plate=t.params["plate"], recipe=";".join(colours))
    if held.sorted_recipe == colours and held.sorted_n > 0:
        held.sorted_n -= 1
        held.n_takes = max(0, held.n_takes - 1)
        return [place]
    distinct = tuple(dict.fromkeys(colours))
    if held.legendary > 0 and len(distinct) > 1 and max(colours.count(c) for c in distinct) <= held.legendary:
        # The legendary cakes still held have a layer of each colour: the sorter makes this recipe of them
        # (the grippers have no room for more stacks).
        n = held.legendary // max(colours.count(c) for c in distinct)
        held.sorted_recipe, held.sorted_n = colours, n - 1
        held.colours.clear()
        held.legendary = 0
        held.n_takes = max(0, held.n_takes - 1)
        return [_node("Restack", recipe=";".join(colours)), place]
    out = [_node("TakeLayers", color=c) for c in distinct if c not in held.colours]
    held.n_takes = min(GRIPPERS, held.n_takes + len(out))
    if len(distinct) > 1:
        out.append(_node("Restack", recipe=";".join(colours)))
        layers_per_colour = min(3 * GRIPPERS, 3 * held.n_takes) // len(distinct)  # a stack holds three layers
        held.sorted_recipe, held.sorted_n = colours, max(0, min(held.n_takes, layers_per_colour) - 1)
    held.colours.clear()
    held.legendary = 0
    held.n_takes = max(0, held.n_takes - 1)
    return out + [place]


def _copy(h: _Held) -> _Held:
    return _Held(set(h.colours), h.n_takes, h.cherries, h.legendary, h.sorted_recipe, h.sorted_n)


_MECHANISMS = ("TakeStack", "TakeLayers", "Restack", "PlaceCake", "CollectCherries", "DropCherry", "FillBasket",
               "StealCake", "FunnyAction", "AnnounceScore")


RETRY_PAUSE_MS = 1000  # simulation time between two attempts: a teammate on the plate has moved on


# Going home fails while the teammate or an opponent stands where a robot would park: tried again, later.
HOME_RETRIES = 5
HOME_RETRY_PAUSE_MS = 2000


def _with_retries(node: str) -> str:
    """A mechanism action under RetryUntilSuccessful: a slipped layer or a missed cherry is tried again,
    after a pause (RetryUntilSuccessful alone ticks the next attempt in the same tick, as in BT.CPP, so a
    blocker that lasts a moment would use up every attempt at once)."""
    name = node[1:].split(" ", 1)[0].rstrip("/>")
    if name == "ReturnHome":
        attempts, pause_ms = HOME_RETRIES, HOME_RETRY_PAUSE_MS
    elif name in _MECHANISMS:
        attempts, pause_ms = MECHANISM_RETRIES, RETRY_PAUSE_MS
    else:
        return node
    pause = f'<ForceFailure><Sleep msec="{pause_ms}"/></ForceFailure>'
    return (f'<RetryUntilSuccessful num_attempts="{attempts}"><Fallback>{node}{pause}</Fallback>'
            f'</RetryUntilSuccessful>')


def _retrying(nodes: list[str]) -> list[str]:
    return [_with_retries(n) for n in nodes]


def item_xml(it: Task | Wrapper, held: _Held, team: Team) -> str:
    if isinstance(it, Task):
        return _seq(_retrying(task_nodes(it, held, team)))
    if it.kind == "fallback":
        # Each alternative starts from what was held before the fallback; afterwards assume the first's result.
        before = _copy(held)
        alts = []
        for i, t in enumerate(it.tasks):
            h = held if i == 0 else _copy(before)
            alts.append(_seq(_retrying(task_nodes(t, h, team))))
        return "<Fallback>" + "".join(alts) + "</Fallback>"
    body = _seq(_retrying([n for t in it.tasks for n in task_nodes(t, held, team)]))
    if it.kind == "retry":
        return f'<RetryUntilSuccessful num_attempts="{it.value}">{body}</RetryUntilSuccessful>'
    if it.kind == "if_time_left":
        guard = _node("TimeLeft", seconds=f"{float(it.value or 0):g}")
        return f"<Fallback><Sequence>{guard}{body}</Sequence><AlwaysSuccess/></Fallback>"
    raise ValueError(f"unknown wrapper {it.kind!r}")


FAILED_TASKS = "failed_tasks"  # the blackboard entry that counts a robot's failed tasks
# Tasks a robot does where it stands: said after "go home", they are done at home.
_IN_PLACE = frozenset({"funny_action", "estimate_score", "wait"})


def _homeward(it: Task | Wrapper) -> bool:
    return any(t.type == "return_home" for t in (it.tasks if isinstance(it, Wrapper) else (it,)))


def _in_place(it: Task | Wrapper) -> bool:
    return all(t.type in _IN_PLACE for t in (it.tasks if isinstance(it, Wrapper) else (it,)))


def home_last(items: tuple[Task | Wrapper, ...]) -> tuple[Task | Wrapper, ...]:
    """The robot's items with going home after every task that drives elsewhere: being home is the
    state the match ends in (the referee's end zone), so a task given after it (a task of the other
    robot's sentence, handed over) is done first. What is done in place stays after it."""
    homes = [i for i, it in enumerate(items) if _homeward(it)]
    if not homes:
        return items
    last = homes[-1]
    after = items[last + 1:]
    driving = tuple(it for it in after if not _in_place(it))
    if not driving:
        return items
    # Only the last "go home" moves: an earlier one is a visit home on the way ("go home, then ...").
    return items[:last] + driving + (items[last],) + tuple(it for it in after if _in_place(it))


_OPEN_TAG = re.compile(r"^<([^\s/>]+)([^>]*?)(/?)>")


def _counted(xml: str) -> str:
    """A task's subtree whose FAILURE adds one to FAILED_TASKS (BT.CPP's _onFailure post-condition)."""
    return _OPEN_TAG.sub(lambda m: f'<{m.group(1)}{m.group(2)} _onFailure="{FAILED_TASKS}+=1"{m.group(3)}>',
                         xml, count=1)


# Tasks of the match's end: the show, and the estimate of what the team scored.
_AT_THE_END = frozenset({"funny_action", "estimate_score"})


def _end_of_match(it: Task | Wrapper) -> bool:
    return isinstance(it, Task) and it.type in _AT_THE_END


def waits_for_teammate(prog: Program, robot: str) -> bool:
    """The robot's tree ends with the show or the estimate, said after some of the teammate's work
    ("..., Shogun steals their cake; finally both of you do the funny action"): it waits for the
    teammate's tree first (WaitForTeammate), so that what is said for the end comes after both robots'
    work, and the estimate counts it. ``prog`` is allocated (``allocate_any``): every item has its robot."""
    mine = [i for i, (who, _) in enumerate(prog.items) if who == robot]
    if not mine or not _end_of_match(prog.items[mine[-1]][1]):
        return False
    first_end = mine[-1]
    for i in reversed(mine[:-1]):
        if not _end_of_match(prog.items[i][1]):
            break
        first_end = i
    return any(who != robot and not _end_of_match(it) for who, it in prog.items[:first_end])


def robot_tree_xml(items: tuple[Task | Wrapper, ...], team: Team, emptied: dict[str, str] | None = None,
                   wait_for_teammate: bool = False, robot: str = "") -> str:
    """The root node of one robot's tree (compact XML).

    A task that fails does not stop the ones after it (ForceSuccess), and is counted
    (``FAILED_TASKS``): the last node fails the tree when any task failed, so the tree's status, the
    log and the answers about it say that a task was not done. With ``wait_for_teammate``, a
    WaitForTeammate comes before the tasks of the match's end that close the tree."""
    if not items:
        return "<AlwaysSuccess/>"
    emptied = emptied or {}
    held = _Held(emptied=frozenset(emptied), emptied_by_others=frozenset(s for s, r in emptied.items() if r != robot))
    ordered = home_last(items)
    counts = [sum(int(t.params["count"]) for t in (it.tasks if isinstance(it, Wrapper) else (it,))
                  if t.type == "collect_cherries" and "count" in t.params) for it in ordered]
    end = len(ordered)
    while wait_for_teammate and end > 0 and _end_of_match(ordered[end - 1]):
        end -= 1
    parts = []
    for i, it in enumerate(ordered):
        held.later_collects = sum(counts[i + 1:])
        if i == end and wait_for_teammate:
            parts.append(_node("WaitForTeammate"))
        parts.append(f"<ForceSuccess>{_counted(item_xml(it, held, team))}</ForceSuccess>")
    return (f'<Sequence><Script code="{FAILED_TASKS}:=0"/>' + "".join(parts)
            + f'<ScriptCondition code="{FAILED_TASKS}==0"/></Sequence>')


def expand_program(prog: Program, team: Team = "blue") -> Expansion:
    """Per-robot documents (each with the TreeNodesModel) and one document with both trees."""
    allocated = allocate_any(prog)
    lib = robot_library()
    items = {r: allocated.robot_items(r) for r in OUR_ROBOTS}
    emptied = emptied_supports(items, team)
    roots = {r: robot_tree_xml(items[r], team, emptied, waits_for_teammate(allocated, r), r) for r in OUR_ROBOTS}
    trees = {r: write_document({r: roots[r]}, lib) for r in OUR_ROBOTS}
    return Expansion(allocated, trees, write_document(roots, lib))
