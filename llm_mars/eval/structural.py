"""Static grading: does a robot's tree hold a part that accomplishes the task?

A light walk over the XML (stdlib ElementTree), independent of the BT runtime:
it flattens each robot's tree into its leaf nodes in execution (depth-first)
order, expanding SubTree references (with their port remapping) and literal
``Repeat num_cycles``, then matches each task type to a node pattern of
``bt/library.py``. Order "sequence" compares positions in that order.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Mapping, Sequence

from ..bt.library import robot_library
from ..sim.field import COLORS, Team, load_field
from .bench_format import TEAM_ROBOTS, BenchItem, TaskBase
from .grades import Occurrence, TaskGrade, grades_from

CONTROLS = frozenset({
    "Sequence", "Fallback", "AsyncSequence", "AsyncFallback", "SequenceWithMemory", "SequenceStar", "Parallel",
    "ParallelAll", "ReactiveSequence", "ReactiveFallback", "IfThenElse", "WhileDoElse", "TryCatch",
    "Switch2", "Switch3", "Switch4", "Switch5", "Switch6",
})
DECORATORS = frozenset({
    "Inverter", "RetryUntilSuccessful", "KeepRunningUntilFailure", "Repeat", "Timeout", "Delay", "RunOnce",
    "ForceSuccess", "ForceFailure", "Precondition", "LoopInt", "LoopBool", "LoopDouble", "LoopString",
    "SkipUnlessUpdated", "WaitValueUpdate",
})
BUILTIN_LEAVES = frozenset({
    "AlwaysSuccess", "AlwaysFailure", "Script", "ScriptCondition", "SetBlackboard", "UnsetBlackboard", "Sleep",
    "WasEntryUpdated",
})
_EXPLICIT = frozenset({"Action", "Condition", "Control", "Decorator"})
_META_ATTRS = frozenset({"ID", "name", "_autoremap"})
MAX_UNROLL = 10  # Repeat with a literal num_cycles up to this is walked that many times
SUBTREE_DEPTH = 16
GOTO_POINT_TOLERANCE_M = 0.1  # GoToPoint this close to a place counts as going there


class TreeParseError(ValueError):
    """A tree document the static analysis cannot read."""


@dataclass(frozen=True)
class Step:
    """A leaf node in execution order."""

    index: int
    name: str  # the node type (TakeStack, PlaceCake, ...)
    ports: dict[str, str]  # resolved port values (blackboard references left as "{key}")
    path: str  # child indices from the tree root, through subtrees: "0/2/1"


def _parse(xml: str) -> ET.Element:
    try:
        root = ET.fromstring(xml)
    except ET.ParseError as e:
        raise TreeParseError(f"not well-formed XML: {e}") from None
    if root.tag != "root":
        raise TreeParseError(f"the document's root element is <{root.tag}>, expected <root>")
    return root


def _trees(root: ET.Element) -> dict[str, ET.Element]:
    return {bt.get("ID", ""): bt for bt in root.findall("BehaviorTree")}


def main_tree_id(root: ET.Element, robot: str) -> str | None:
    """The tree a robot runs: the one named after it, else main_tree_to_execute, else the only one."""
    trees = _trees(root)
    if robot in trees:
        return robot
    main = root.get("main_tree_to_execute")
    if main in trees:
        return main
    others = [t for t in trees if t not in TEAM_ROBOTS]
    return others[0] if len(trees) == 1 and others else None


def _node_name(el: ET.Element) -> str:
    return el.get("ID", "") if el.tag in _EXPLICIT else el.tag


def _resolve(value: str, env: Mapping[str, str]) -> str:
    if value.startswith("{") and value.endswith("}"):
        return env.get(value[1:-1], value)
    return value


def flatten(xml: str, robot: str) -> list[Step]:
    """The robot's leaf nodes in depth-first order; [] when the document has no tree for it."""
    root = _parse(xml)
    trees = _trees(root)
    main = main_tree_id(root, robot)
    if main is None:
        return []
    out: list[Step] = []

    def walk(el: ET.Element, path: str, env: Mapping[str, str], depth: int) -> None:
        name = _node_name(el)
        if name == "SubTree" or el.tag == "SubTree":
            target = trees.get(el.get("ID", ""))
            if target is None or depth >= SUBTREE_DEPTH:
                return
            sub_env = dict(env) if el.get("_autoremap") == "true" else {}
            for k, v in el.attrib.items():
                if k not in _META_ATTRS:
                    sub_env[k] = _resolve(v, env)
            for i, child in enumerate(target):
                walk(child, f"{path}/{i}", sub_env, depth + 1)
            return
        children = list(el)
        if not children and name not in CONTROLS and name not in DECORATORS:
            ports = {k: _resolve(v, env) for k, v in el.attrib.items() if k not in _META_ATTRS}
            out.append(Step(len(out), name, ports, path))
            return
        times = 1
        if name == "Repeat":
            try:
                times = max(1, min(MAX_UNROLL, int(el.get("num_cycles", "1"))))
            except ValueError:
                times = 1
        for _ in range(times):
            for i, child in enumerate(children):
                walk(child, f"{path}/{i}", env, depth)

    for i, child in enumerate(trees[main]):
        walk(child, str(i), {}, 0)
    return out


def validate(xml: str, robots: Sequence[str] = TEAM_ROBOTS) -> list[str]:
    """Problems that stop the document from loading (empty: valid), found by the BT parser (llm_mars.bt)
    against the robot library, plus: the document must hold a tree for one of our robots."""
    from ..bt.errors import BTError
    from ..bt.validate import validate_document
    from ..bt.xml import parse_document

    try:
        doc = parse_document(xml)
    except BTError as e:
        return [str(e)]
    problems = [str(e) for e in validate_document(doc, robot_library())]
    try:
        root = _parse(xml)
    except TreeParseError as e:
        return problems + [str(e)]
    if not any(main_tree_id(root, r) for r in robots):
        problems.append(f"no tree for any of {', '.join(robots)}")
    return problems


def light_validate(xml: str, robots: Sequence[str] = TEAM_ROBOTS) -> list[str]:
    """The same question answered by this module's own light walk (no BT parser): known nodes,
    child counts, ports and their values, SubTree targets."""
    try:
        root = _parse(xml)
    except TreeParseError as e:
        return [str(e)]
    lib = robot_library()
    trees = _trees(root)
    problems: list[str] = []
    if not trees:
        problems.append("no <BehaviorTree>")
    if not any(main_tree_id(root, r) for r in robots):
        problems.append(f"no tree for any of {', '.join(robots)}")
    for tid, bt in trees.items():
        if not tid and len(trees) > 1:
            problems.append("a <BehaviorTree> without ID in a document with several trees")
        if len(bt) != 1:
            problems.append(f"tree {tid!r} has {len(bt)} children, needs exactly 1")
        for el in bt.iter():
            if el is bt:
                continue
            problems.extend(_check_node(el, tid, trees, lib))
    return problems


def _check_node(el: ET.Element, tid: str, trees: Mapping[str, ET.Element], lib) -> list[str]:  # noqa: ANN001
    name = _node_name(el)
    where = f"tree {tid!r}: <{el.tag}{' ID=' + repr(name) if el.tag in _EXPLICIT else ''}>"
    n = len(el)
    if name == "SubTree" or el.tag == "SubTree":
        return [] if el.get("ID") in trees else [f"{where}: SubTree to unknown tree {el.get('ID')!r}"]
    if name in CONTROLS:
        return [] if n >= 1 else [f"{where}: a control node needs at least 1 child"]
    if name in DECORATORS:
        return [] if n == 1 else [f"{where}: a decorator needs exactly 1 child, has {n}"]
    if name in BUILTIN_LEAVES:
        return [] if n == 0 else [f"{where}: a leaf has no children"]
    if name not in lib:
        return [f"{where}: unknown node {name!r}"]
    spec = lib[name]
    out = [] if n == 0 else [f"{where}: a leaf has no children"]
    attrs = {k: v for k, v in el.attrib.items() if k not in _META_ATTRS and not k.startswith("_")}
    for k, v in attrs.items():
        port = spec.port(k)
        if port is None:
            out.append(f"{where}: unknown port {k!r}")
        elif v.startswith("{") and v.endswith("}"):
            continue  # a blackboard entry: checked at run time
        elif port.choices and v not in port.choices:
            out.append(f"{where}: port {k}={v!r} is not one of the allowed values")
        elif port.type in ("int", "double", "unsigned"):
            try:
                float(v) if port.type == "double" else int(v)
            except ValueError:
                out.append(f"{where}: port {k}={v!r} is not a {port.type}")
    for p in spec.ports:
        if p.required and p.name not in attrs:
            out.append(f"{where}: missing required port {p.name!r}")
    return out


# -- task patterns ---------------------------------------------------------------------------------

def _num(v: str | None, default: float) -> float | None:
    if v is None:
        return default
    try:
        return float(v)
    except ValueError:
        return None


def _stack_color(stack: str | None) -> str | None:
    s = load_field().stacks.get(stack or "")
    return s["color"] if s else None


def _take_color(step: Step) -> str | None:
    if step.name == "TakeStack":
        return _stack_color(step.ports.get("stack"))
    if step.name == "TakeLayers" and step.ports.get("color") in COLORS:
        return step.ports["color"]
    return None


def _near(step: Step, place: str, team: Team) -> bool:
    if step.name != "GoToPoint":
        return False
    x, y = _num(step.ports.get("x"), math.nan), _num(step.ports.get("y"), math.nan)
    if x is None or y is None:
        return False
    px, py = load_field().position(place, team)
    return math.hypot(x - px, y - py) <= GOTO_POINT_TOLERANCE_M


def _own_plate(p: str | None) -> bool:
    return p is not None and p.startswith("plate_")


def _match(task: TaskBase, steps: list[Step], i: int, team: Team, collect_for_cherry: bool) -> str | None:
    """A description of how steps[i] accomplishes the task in this robot's tree, or None."""
    s, f, t = steps[i], load_field(), task.type
    before = steps[:i]
    if t == "take_layers":
        if s.name == "TakeStack" and s.ports.get("stack") in f.stacks:
            ok = (task.stack in (None, s.ports["stack"])) and task.color in (None, _take_color(s))
            return f"TakeStack {s.ports['stack']}" if ok else None
        if s.name == "TakeLayers" and task.stack is None and _take_color(s) and task.color in (None, _take_color(s)):
            return f"TakeLayers {s.ports['color']}"
        return None
    if t == "build_cake":
        plate = s.ports.get("plate")
        if s.name != "PlaceCake" or not _own_plate(plate) or task.plate not in (None, plate):
            return None
        takes = [b for b in before if _take_color(b)]
        if task.recipe == "legendary":
            restacks = [b.index for b in before if b.name == "Restack"]
            if not restacks:
                return None
            colours = {_take_color(b) for b in takes if b.index < restacks[-1]}
            if not set(COLORS) <= colours:
                return None
        if not takes or 3 * len(takes) < (task.layers or 1):
            return None
        return f"PlaceCake {plate} after {len(takes)} take(s)" + (" and Restack" if task.recipe == "legendary" else "")
    if t == "cherry_on_cake":
        plate = s.ports.get("plate")
        if s.name != "DropCherry" or not _own_plate(plate) or task.plate not in (None, plate):
            return None
        if collect_for_cherry and not any(b.name == "CollectCherries" for b in before):
            return None
        return f"DropCherry {plate}"
    if t == "collect_cherries":
        if s.name != "CollectCherries" or task.support not in (None, s.ports.get("support")):
            return None
        count = _num(s.ports.get("count"), 10)
        return f"CollectCherries {s.ports.get('support')} count={count:g}" if count and count >= (task.count or 1) else None
    if t == "fill_basket":
        if s.name != "FillBasket":
            return None
        held = min(f.robot["cherry_capacity"], sum(_num(b.ports.get("count"), 10) or 0
                                                   for b in before if b.name == "CollectCherries"))
        port = _num(s.ports.get("count"), 0)
        if port is None:
            return None
        delivered = held if port <= 0 else min(port, held)
        return f"FillBasket after collecting {held:g}" if delivered >= (task.count or 1) else None
    if t == "steal_cake":
        ok = (s.name == "StealCake" and task.from_plate in (None, s.ports.get("from_plate"))
              and task.to_plate in (None, s.ports.get("to_plate")))
        return f"StealCake {s.ports.get('from_plate')} -> {s.ports.get('to_plate')}" if ok else None
    if t == "go_to":
        if s.name == "GoTo" and s.ports.get("place") in f.relative_place_names():
            same = f.absolute_name(s.ports["place"], team) == f.absolute_name(task.place, team)
            return f"GoTo {s.ports['place']}" if same else None
        return f"GoToPoint near {task.place}" if _near(s, task.place, team) else None
    if t == "return_home":
        if s.name == "ReturnHome":
            return "ReturnHome"
        if s.name == "GoTo" and s.ports.get("place") in f.relative_place_names():
            return "GoTo home" if f.absolute_name(s.ports["place"], team) == f.home_plate(team) else None
        return "GoToPoint home" if _near(s, "home", team) else None
    if t == "funny_action":
        return "FunnyAction" if s.name == "FunnyAction" else None
    if t == "estimate_score":
        return "AnnounceScore" if s.name == "AnnounceScore" else None
    if t == "wait":
        secs = _num(s.ports.get("seconds"), math.nan) if s.name == "Wait" else None
        ok = secs is not None and not math.isnan(secs) and secs >= (task.seconds or 0.0) - 1e-9
        return f"Wait {secs:g} s" if ok else None
    raise ValueError(f"no structural pattern for task type {t!r}")


def structural_candidates(
    task: TaskBase, steps_by_robot: Mapping[str, list[Step]], team: Team, collect_for_cherry: bool = True
) -> list[Occurrence]:
    robots = TEAM_ROBOTS if task.robot == "any" else (task.robot,)
    out = []
    for robot in robots:
        steps = steps_by_robot.get(robot, [])
        for i in range(len(steps)):
            d = _match(task, steps, i, team, collect_for_cherry)
            if d is not None:
                out.append(Occurrence(robot, steps[i].index, (robot, steps[i].path, steps[i].index),
                                      f"{robot}: {d} at {steps[i].path}"))
    return out


def trees_from_document(xml: str) -> dict[str, str]:
    """A document with one BehaviorTree per robot, as {robot: document} (the same text for each)."""
    root = _parse(xml)
    return {r: xml for r in TEAM_ROBOTS if main_tree_id(root, r) == r}


def grade_structural(
    item: BenchItem, trees: Mapping[str, str], collect_for_cherry: bool = True
) -> list[TaskGrade]:
    """Structural grade of each task of the item, given each robot's tree document.

    A robot missing from ``trees`` has an empty tree. A document that does not parse
    fails every task (the caller reports validity separately).
    """
    try:
        steps = {r: flatten(x, r) for r, x in trees.items() if r in TEAM_ROBOTS}
    except TreeParseError as e:
        return [TaskGrade(i, t.type, False, detail=f"tree unreadable: {e}") for i, t in enumerate(item.tasks)]
    cands = [structural_candidates(t, steps, item.team, collect_for_cherry) for t in item.tasks]
    why = [f"no node for it in {'either tree' if t.robot == 'any' else t.robot + ' tree'}" for t in item.tasks]
    return grades_from([t.type for t in item.tasks], cands, item.order == "sequence", why)
