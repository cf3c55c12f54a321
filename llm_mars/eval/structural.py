"""Static grading: does a robot's tree hold a part that accomplishes the task?

A light walk over the XML (stdlib ElementTree), separate from the BT runtime but
using its registry of built-in node names and its script compiler: it flattens each
robot's tree into the leaf nodes that can execute, in execution (depth-first)
order, expanding SubTree references (with their port remapping) and literal
``Repeat num_cycles``, then matches each task type to a node pattern of
``bt/library.py``. Order "sequence", and a task's ``after``, compare positions in that order (within
one robot's tree: two trees' positions do not compare).

Whether a leaf can execute follows BT.CPP 4: every node has a set of outcomes it
may return (SUCCESS, FAILURE, SKIPPED; empty when it never completes), and a
control node ticks a child only when its earlier children may end the way that
lets it go on (a Sequence's earlier children may succeed, a Fallback's may fail).
Where an outcome depends on the match (robot actions, blackboard values) every
outcome is assumed possible, so a leaf is dropped only when no run can reach it.
Along the walk it follows what the robot holds (cakes, cherries), so that a layer
or a cherry serves one PlaceCake, DropCherry or FillBasket only.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from typing import Any, Callable, Mapping, Sequence

from ..bt.actions import FillBasket
from ..bt.builtins import PRE_CONDITIONS, V3_NODE_RENAMES, builtin_node_specs
from ..bt.library import robot_library
from ..bt.nodes import FAILURE, SKIPPED, SUCCESS
from ..bt.script import compile_script, to_bool
from ..field import COLORS, LEGENDARY_RECIPE, Team, load_field
from ..names import OUR_ROBOTS
from ..sim.scoring import cake_points
from .bench_format import BenchItem, TaskBase
from .grades import Constraints, Occurrence, TaskGrade, grades_from

_BUILTIN_KINDS = {s.name: s.kind for s in builtin_node_specs()}
# BT.CPP 4 built-ins that the runtime leaves out (it rejects trees that use them); a generated
# tree may still hold them, and the walk must know their shape to judge what they reach.
_BTCPP_ONLY_CONTROLS = frozenset({"TryCatch", "Switch2", "Switch3", "Switch4", "Switch5", "Switch6"})
_BTCPP_ONLY_DECORATORS = frozenset({
    "LoopInt", "LoopBool", "LoopDouble", "LoopString", "SkipUnlessUpdated", "WaitValueUpdate"})
_BTCPP_ONLY_LEAVES = frozenset({"WasEntryUpdated"})


def _builtin_names(*kinds: str) -> frozenset[str]:
    """Registered built-ins of these kinds, with the v3 names that become them."""
    names = {n for n, k in _BUILTIN_KINDS.items() if k in kinds}
    return frozenset(names | {old for old, new in V3_NODE_RENAMES.items() if new in names})


CONTROLS = _builtin_names("Control") | _BTCPP_ONLY_CONTROLS
DECORATORS = _builtin_names("Decorator") | _BTCPP_ONLY_DECORATORS
BUILTIN_LEAVES = _builtin_names("Action", "Condition") | _BTCPP_ONLY_LEAVES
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
    others = [t for t in trees if t not in OUR_ROBOTS]
    return others[0] if len(trees) == 1 and others else None


def _node_name(el: ET.Element) -> str:
    return el.get("ID", "") if el.tag in _EXPLICIT else el.tag


def _resolve(value: str, env: Mapping[str, str]) -> str:
    if value.startswith("{") and value.endswith("}"):
        return env.get(value[1:-1], value)
    return value


# -- what a robot holds ----------------------------------------------------------------------------

@dataclass(frozen=True)
class Holding:
    """What a robot holds just before a step of its tree, as the simulator keeps it: a load of layers
    per take (PlaceCake puts down one, Restack re-sorts them), and the cherries in the collector. Each
    layer and each cherry is used once. The number of grippers is not enforced: a take beyond it
    still counts."""

    loads: tuple[tuple[str, ...], ...] = ()  # per cake held: layer colours, bottom to top
    cherries: float = 0.0


def _take_load(color: str) -> tuple[str, ...]:
    f = load_field()
    return (color,) * min(int(f.robot["layers_per_gripper"]), int(f.raw["layer"]["per_stack"]))


def _restacked(loads: tuple[tuple[str, ...], ...], recipe: tuple[str, ...] = LEGENDARY_RECIPE
               ) -> tuple[tuple[str, ...], ...]:
    """Restack's loads: as many cakes of the recipe (legendary unless the node says) as the held layers
    allow, the other layers packed after them; unchanged (the sorter refuses) when a colour is short."""
    layers = [c for load in loads for c in load]
    if not recipe or any(layers.count(c) < recipe.count(c) for c in recipe):
        return loads
    n = min(layers.count(c) // recipe.count(c) for c in set(recipe))
    order = tuple(dict.fromkeys(recipe + LEGENDARY_RECIPE))
    rest = [c for c in order for _ in range(layers.count(c) - n * recipe.count(c))]
    per = int(load_field().robot["layers_per_gripper"])
    return tuple([tuple(recipe)] * n + [tuple(rest[i:i + per]) for i in range(0, len(rest), per)])


def _recipe(step: Step) -> tuple[str, ...]:
    """A Restack's recipe port (colours from the bottom, ";"-separated), legendary when empty; () when it
    names a colour the game lacks (the sorter refuses it)."""
    value = step.ports.get("recipe", "") or ""
    colours = tuple(value.split(";")) if value else LEGENDARY_RECIPE
    return colours if all(c in LEGENDARY_RECIPE for c in colours) and len(colours) <= 3 else ()


def _best_load(loads: tuple[tuple[str, ...], ...], want: tuple[str, ...] = ()) -> int | None:
    """The load PlaceCake puts down: the one that scores most (the first of equals) among those whose lowest
    layers are ``want`` (the node's recipe port), None when there is none."""
    f = load_field()
    fitting = [i for i in range(len(loads)) if loads[i][:len(want)] == want]
    if not fitting:
        return None
    return max(fitting, key=lambda i: (cake_points(f, list(loads[i]), False), -i))


def _place_recipe(step: Step) -> tuple[str, ...]:
    value = step.ports.get("recipe", "") or ""
    return tuple(value.split(";")) if value else ()


def _collected(step: Step) -> float:
    return _num(step.ports.get("count"), 10) or 0.0


def _basket_delivery(step: Step, held: float) -> float | None:
    """Cherries a FillBasket puts in the basket when the robot holds ``held`` (None: unreadable count). A
    count past what is held is made up by the action's own trips to a support (``FillBasket.TRIPS``, a
    collector's load each), once the robot brings some."""
    port = _num(step.ports.get("count"), 0)
    if port is None:
        return None
    if port <= 0 or held <= 0:
        return held
    return min(port, held + FillBasket.TRIPS * load_field().robot["cherry_capacity"])


def _places_cake(step: Step) -> bool:
    """A PlaceCake the robot carries out: one on a plate that is literally not ours fails, keeping
    the cake."""
    plate = step.ports.get("plate", "")
    return step.name == "PlaceCake" and (_own_plate(plate) or plate.startswith("{"))


def _after(h: Holding, step: Step) -> Holding:
    """What the robot holds once the step ran."""
    color = _take_color(step)
    if color:
        return replace(h, loads=h.loads + (_take_load(color),))
    if step.name == "Restack":
        return replace(h, loads=_restacked(h.loads, _recipe(step)))
    if _places_cake(step):
        best = _best_load(h.loads, _place_recipe(step))
        return h if best is None else replace(h, loads=h.loads[:best] + h.loads[best + 1:])
    if step.name == "CollectCherries":
        return replace(h, cherries=min(load_field().robot["cherry_capacity"], h.cherries + _collected(step)))
    if step.name == "FillBasket":
        return replace(h, cherries=max(0.0, h.cherries - (_basket_delivery(step, h.cherries) or 0.0)))
    if step.name == "DropCherry":
        return replace(h, cherries=max(0.0, h.cherries - 1))
    return h


def holdings(steps: Sequence[Step]) -> list[Holding]:
    """For each of a robot's steps taken as one run in their order, what the robot holds just before it."""
    out, h = [], Holding()
    for step in steps:
        out.append(h)
        h = _after(h, step)
    return out


# -- outcomes -------------------------------------------------------------------------------------
#
# The walk ticks a node with what the robot holds before it and gets back a Result: for each outcome
# the node may return, what the robot holds after ending that way. When several runs end the same way
# the walk keeps the one with the most successful actions (a Sequence failing at its last child that
# may fail, a Fallback succeeding at its first child that may succeed): the run the tree is written
# for, where each taken layer and each cherry is used once.

Outcomes = frozenset[str]
Result = Mapping[str, Holding]
NEVER: Outcomes = frozenset()  # never completes (runs forever, or cannot be ticked to an end)
EITHER: Outcomes = frozenset({SUCCESS, FAILURE})
ANY: Outcomes = frozenset({SUCCESS, FAILURE, SKIPPED})
_GOES_ON_IN_SEQUENCE = (SUCCESS, SKIPPED)  # a Sequence ticks its next child after these, success first
_MOST_WORK_FIRST = (SUCCESS, FAILURE, SKIPPED)  # of two endings that merge, the first gives what is held

# Built-in leaves whose outcome is fixed. Script runs its code and returns SUCCESS (a script error
# stops the tree, which reaches nothing further either).
_FIXED_LEAVES: dict[str, Outcomes] = {
    "AlwaysSuccess": frozenset({SUCCESS}), "AlwaysFailure": frozenset({FAILURE}),
    "Script": frozenset({SUCCESS}), "SetBlackboard": frozenset({SUCCESS}),
    "UnsetBlackboard": frozenset({SUCCESS}), "Sleep": frozenset({SUCCESS}),
}

# The pre-condition attributes any node may carry: the value that fires each, and what the node
# returns then without being ticked (checked in PRE_CONDITIONS order, the first that fires wins).
_PRE_CONDITION_EFFECT: dict[str, tuple[bool, str]] = {
    "_failureIf": (True, FAILURE), "_successIf": (True, SUCCESS), "_skipIf": (True, SKIPPED),
    "_while": (False, SKIPPED),
}


class _NotConstant(Exception):
    """Raised by _NoBlackboard: the script reads or writes the blackboard."""


class _NoBlackboard:
    def get(self, key: str) -> Any:
        raise _NotConstant

    def set(self, key: str, value: Any) -> None:
        raise _NotConstant

    def has(self, key: str) -> bool:
        raise _NotConstant


def _constant_bool(code: str | None) -> bool | None:
    """The boolean a script always gives ("false", "1 > 2"), or None when it depends on the blackboard,
    cannot be evaluated here, or is missing."""
    if code is None:
        return None
    try:
        return to_bool(compile_script(code)(_NoBlackboard()))
    except Exception:  # noqa: BLE001 - any failure means "not known before the match"
        return None


def _literal_int(value: str | None, default: int | None) -> int | None:
    """A port's integer when it is written literally (or left at its default), else None."""
    if value is None:
        return default
    try:
        return int(value.strip(), 0)
    except ValueError:
        return None


def _threshold(value: int, n: int) -> int:
    """BT.CPP's count ports: a negative value counts from the number of children (-1: all)."""
    return max(n + value + 1, 0) if value < 0 else value


def _ending(result: Result, preferred: Sequence[str]) -> Holding | None:
    """What the robot holds after the first of the preferred outcomes the node may return, or None."""
    return next((result[o] for o in preferred if o in result), None)


def _with(result: Result, outcomes: Outcomes, held: Holding) -> dict[str, Holding]:
    """The result, plus the outcomes it lacks reached with ``held`` (the node did nothing)."""
    return {**{o: held for o in outcomes}, **result}


Tick = Callable[[int, Holding], Result]  # walks child i (so it is reachable) from what is held
Child = Callable[[Holding], Result]  # walks the decorator's child
Attrs = Mapping[str, str]


def _chain(tick: Tick, n: int, held: Holding, done: str, stop: str) -> dict[str, Holding]:
    """A Sequence (done=SUCCESS, stop=FAILURE) or a Fallback (the reverse) of n children: each child is
    ticked only if the previous one may be done or skipped; it stops at a ``stop`` child, ends ``done``
    when every child was done or skipped with at least one done, SKIPPED when every one was skipped."""
    out: dict[str, Holding] = {}
    go_on = (done, SKIPPED)
    any_done, all_skipped = False, True
    for i in range(n):
        r = tick(i, held)
        if stop in r and (stop == FAILURE or stop not in out):
            out[stop] = r[stop]  # a Sequence keeps its last possible failure, a Fallback its first success
        after = _ending(r, go_on)
        if after is None:
            return out
        any_done, all_skipped, held = any_done or done in r, all_skipped and SKIPPED in r, after
    if any_done:
        out[done] = held
    if all_skipped:
        out[SKIPPED] = held
    return out


def _sequence(tick: Tick, n: int, attrs: Attrs, held: Holding) -> Result:
    return _chain(tick, n, held, SUCCESS, FAILURE)


def _fallback(tick: Tick, n: int, attrs: Attrs, held: Holding) -> Result:
    return _chain(tick, n, held, FAILURE, SUCCESS)


def _side_by_side(tick: Tick, n: int, held: Holding) -> tuple[list[Result], Holding]:
    """Parallel children, all ticked; each one's work is counted after the previous one's."""
    seen = []
    for i in range(n):
        seen.append(tick(i, held))
        held = _ending(seen[-1], _MOST_WORK_FIRST) or held
    return seen, held


def _parallel(tick: Tick, n: int, attrs: Attrs, held: Holding) -> Result:
    """It succeeds once success_count children did (skipped ones count when it is negative) and fails on
    a failure (the failure_count-th, or one that makes success impossible)."""
    seen, held = _side_by_side(tick, n, held)
    raw = _literal_int(attrs.get("success_count"), -1)
    need = 1 if raw is None else _threshold(raw, n)
    out = {FAILURE} if any(FAILURE in r for r in seen) else set()
    if sum(1 for r in seen if _ending(r, _GOES_ON_IN_SEQUENCE)) >= need:
        out.add(SUCCESS)
    if all(SKIPPED in r for r in seen):
        out.add(SKIPPED)
    return dict.fromkeys(out, held)


def _parallel_all(tick: Tick, n: int, attrs: Attrs, held: Holding) -> Result:
    """Every child must complete; it fails when max_failures of them failed."""
    seen, held = _side_by_side(tick, n, held)
    if any(not r for r in seen):
        return {}
    raw = _literal_int(attrs.get("max_failures"), 1)
    sure_failures = sum(1 for r in seen if set(r) == {FAILURE})
    out = {FAILURE} if any(FAILURE in r for r in seen) else set()
    if raw is None or sure_failures < _threshold(raw, n):
        out.add(SUCCESS)
    if all(SKIPPED in r for r in seen):
        out.add(SKIPPED)
    return dict.fromkeys(out, held)


def _if_then_else(tick: Tick, n: int, attrs: Attrs, held: Holding) -> Result:
    """IfThenElse and WhileDoElse: the second child when the first succeeds, the third (or FAILURE)
    when it fails; a skipped condition is an error, which ends nothing."""
    condition = tick(0, held)
    then = tick(1, condition[SUCCESS]) if SUCCESS in condition and n > 1 else {}
    if FAILURE not in condition:
        return then
    otherwise = tick(2, condition[FAILURE]) if n > 2 else {FAILURE: condition[FAILURE]}
    return {**otherwise, **then}


def _try_catch(tick: Tick, n: int, attrs: Attrs, held: Holding) -> Result:
    """The first n-1 children as a Sequence; the last one runs after a failure there (or after a halt
    with catch_on_halt), and TryCatch then fails whatever it returns."""
    if n < 2:
        return _tick_all(tick, n, attrs, held)
    tried = _chain(tick, n - 1, held, SUCCESS, FAILURE)
    catches = FAILURE in tried or _constant_bool(attrs.get("catch_on_halt")) is not False
    caught = _ending(tick(n - 1, tried.get(FAILURE, held)), _MOST_WORK_FIRST) if catches else None
    out = {o: h for o, h in tried.items() if o != FAILURE}
    return out if caught is None else {**out, FAILURE: caught}


def _switch(tick: Tick, n: int, attrs: Attrs, held: Holding) -> Result:
    """Which case runs depends on the blackboard, so any child may run and decide."""
    out: dict[str, Holding] = {}
    for i in range(n):
        out = {**tick(i, held), **out}
    return out


def _tick_all(tick: Tick, n: int, attrs: Attrs, held: Holding) -> Result:
    """A node of unknown behaviour: any child may run, and it may return anything."""
    return _with(_switch(tick, n, attrs, held), ANY, held)


_CONTROL_RULES: dict[str, Callable[[Tick, int, Attrs, Holding], Result]] = {
    **dict.fromkeys(("Sequence", "SequenceWithMemory", "ReactiveSequence", "AsyncSequence"), _sequence),
    **dict.fromkeys(("Fallback", "ReactiveFallback", "AsyncFallback"), _fallback),
    "Parallel": _parallel, "ParallelAll": _parallel_all,
    "IfThenElse": _if_then_else, "WhileDoElse": _if_then_else, "TryCatch": _try_catch,
    **dict.fromkeys(("Switch2", "Switch3", "Switch4", "Switch5", "Switch6"), _switch),
}


def _rename(result: Result, renames: Mapping[str, str], preferred: Sequence[str]) -> dict[str, Holding]:
    """The result with outcomes renamed (ForceSuccess: FAILURE -> SUCCESS); of two that merge, the first
    in ``preferred`` gives what is held."""
    out: dict[str, Holding] = {}
    for o in sorted(result, key=lambda o: preferred.index(o)):
        out.setdefault(renames.get(o, o), result[o])
    return out


def _never_ticks(count: int | None) -> bool:
    """A literal count below -1, or 0, ends Repeat/RetryUntilSuccessful before its child is ticked."""
    return count is not None and count != -1 and count <= 0


def _retry(child: Child, attrs: Attrs, held: Holding) -> Result:
    """Returns the child's success; retries a failure num_attempts times (forever with -1), then fails.
    A count from the blackboard may be anything, so it may give up."""
    attempts = _literal_int(attrs.get("num_attempts"), None)
    if _never_ticks(attempts):
        return {FAILURE: held}
    r = child(held)
    out = {o: h for o, h in r.items() if o != FAILURE}
    if attempts is None or (attempts != -1 and FAILURE in r):
        out[FAILURE] = r.get(FAILURE, held)
    return out


def _repeat(child: Child, attrs: Attrs, held: Holding) -> Result:
    """Returns the child's failure; repeats a success num_cycles times (forever with -1), then succeeds.
    A literal count is walked that many times (up to MAX_UNROLL), each round only if the last may succeed;
    a count from the blackboard may be 0, which succeeds at once."""
    cycles = _literal_int(attrs.get("num_cycles"), None)
    if _never_ticks(cycles):
        return {SUCCESS: held}
    rounds = min(MAX_UNROLL, cycles) if cycles is not None and cycles > 0 else 1
    out = {SUCCESS: held} if cycles is None else {}
    for _ in range(rounds):
        r = child(held)
        out.update({o: h for o, h in r.items() if o != SUCCESS})  # a later round has more successes
        if SUCCESS not in r:
            return out
        held = r[SUCCESS]
    if cycles != -1:
        out[SUCCESS] = held
    return out


def _else_status(attrs: Attrs) -> Outcomes:
    """What a Precondition returns without ticking its child: its 'else' port (RUNNING: it never ends)."""
    other = attrs.get("else", FAILURE)
    if other == "RUNNING":
        return NEVER
    return frozenset({other}) if other in ANY else ANY  # ANY: a blackboard reference


def _precondition(child: Child, attrs: Attrs, held: Holding) -> Result:
    """Ticks the child when the 'if' script holds, else returns the 'else' status."""
    holds = _constant_bool(attrs.get("if"))
    if holds is False:
        return dict.fromkeys(_else_status(attrs), held)
    r = child(held)
    return r if holds else _with(r, _else_status(attrs), held)


def _run_once(child: Child, attrs: Attrs, held: Holding) -> Result:
    """The child's result the first time; SKIPPED (then_skip) when the tree ticks it again."""
    skips = _constant_bool(attrs.get("then_skip")) is not False
    return _with(child(held), frozenset({SKIPPED}) if skips else NEVER, held)


def _unknown_decorator(child: Child, attrs: Attrs, held: Holding) -> Result:
    """A decorator whose result depends on the match: its child may run, and it may return anything."""
    return _with(child(held), ANY, held)


_SWAP = {SUCCESS: FAILURE, FAILURE: SUCCESS}
_DecoratorRule = Callable[[Child, Attrs, Holding], Result]
_DECORATOR_RULES: dict[str, _DecoratorRule] = {
    "Inverter": lambda c, a, h: _rename(c(h), _SWAP, _MOST_WORK_FIRST),
    "ForceSuccess": lambda c, a, h: _rename(c(h), {FAILURE: SUCCESS}, _MOST_WORK_FIRST),
    "ForceFailure": lambda c, a, h: _rename(c(h), {SUCCESS: FAILURE}, _MOST_WORK_FIRST),
    # A success ticks the child again: only a failure ends it.
    "KeepRunningUntilFailure": lambda c, a, h: {o: x for o, x in c(h).items() if o == FAILURE},
    "RetryUntilSuccessful": _retry,
    "Repeat": _repeat,
    "Timeout": lambda c, a, h: _with(c(h), frozenset({FAILURE}), h),  # fails when the time runs out first
    "Delay": lambda c, a, h: c(h),
    "WaitValueUpdate": lambda c, a, h: c(h),
    "RunOnce": _run_once,
    "SkipUnlessUpdated": lambda c, a, h: _with(c(h), frozenset({SKIPPED}), h),
    "Precondition": _precondition,
    # A loop over a blackboard queue: the child runs per element, an empty queue returns if_empty.
    **dict.fromkeys(("LoopInt", "LoopBool", "LoopDouble", "LoopString"), _unknown_decorator),
}


def _leaf_outcomes(name: str, attrs: Attrs) -> Outcomes:
    """A robot action or condition may either succeed or fail; some built-ins cannot."""
    if name in _FIXED_LEAVES:
        return _FIXED_LEAVES[name]
    if name == "ScriptCondition":
        value = _constant_bool(attrs.get("code"))
        return EITHER if value is None else frozenset({SUCCESS if value else FAILURE})
    return EITHER


def _with_pre_conditions(attrs: Attrs, held: Holding, body: Callable[[], Result]) -> Result:
    """What a node returns given its _failureIf/_successIf/_skipIf/_while attributes: one whose value
    is known to fire keeps the node from being ticked; an unknown one may or may not fire."""
    maybe: set[str] = set()
    for attr in PRE_CONDITIONS:
        if attr not in attrs:
            continue
        fires_on, result = _PRE_CONDITION_EFFECT[attr]
        value = _constant_bool(attrs[attr])
        if value is None:
            maybe.add(result)
        elif value == fires_on:
            return dict.fromkeys(maybe | {result}, held)
    return _with(body(), frozenset(maybe), held)


class _Walker:
    """Walks one robot's tree from its root, ticking only what can be ticked, and lists the leaves it
    reached, each with what the robot holds before it."""

    def __init__(self, trees: Mapping[str, ET.Element]) -> None:
        self.trees = trees
        self.steps: list[Step] = []
        self.held: list[Holding] = []

    def body(self, children: Sequence[ET.Element], path: str, env: Mapping[str, str], depth: int,
             held: Holding) -> Result:
        """A tree's root children (exactly one in a valid tree), run as a Sequence."""
        return _sequence(self._ticker(children, path, env, depth), len(children), {}, held)

    def node(self, el: ET.Element, path: str, env: Mapping[str, str], depth: int, held: Holding) -> Result:
        return _with_pre_conditions(el.attrib, held, lambda: self._tick(el, path, env, depth, held))

    def _ticker(self, children: Sequence[ET.Element], path: str, env: Mapping[str, str], depth: int) -> Tick:
        return lambda i, held: self.node(children[i], f"{path}/{i}" if path else str(i), env, depth, held)

    def _tick(self, el: ET.Element, path: str, env: Mapping[str, str], depth: int, held: Holding) -> Result:
        name = _node_name(el)
        name = V3_NODE_RENAMES.get(name, name)
        if name == "SubTree":
            return self._subtree(el, path, env, depth, held)
        children = list(el)
        tick = self._ticker(children, path, env, depth)
        if name in CONTROLS and children:
            return _CONTROL_RULES.get(name, _tick_all)(tick, len(children), el.attrib, held)
        if name in DECORATORS and len(children) == 1:
            rule = _DECORATOR_RULES.get(name, _unknown_decorator)
            return rule(lambda h: tick(0, h), el.attrib, held)
        if children or name in CONTROLS or name in DECORATORS:
            return _tick_all(tick, len(children), el.attrib, held)  # malformed: a loader rejects it
        return self._leaf(el, name, path, env, held)

    def _leaf(self, el: ET.Element, name: str, path: str, env: Mapping[str, str], held: Holding) -> Result:
        ports = {k: _resolve(v, env) for k, v in el.attrib.items() if k not in _META_ATTRS}
        step = Step(len(self.steps), _node_name(el), ports, path)
        self.steps.append(step)
        self.held.append(held)
        # A failed action leaves what the robot holds as it was (a slipped layer, a missed plate).
        return {o: _after(held, step) if o == SUCCESS else held for o in _leaf_outcomes(name, el.attrib)}

    def _subtree(self, el: ET.Element, path: str, env: Mapping[str, str], depth: int,
                 held: Holding) -> Result:
        target = self.trees.get(el.get("ID", ""))
        if target is None or depth >= SUBTREE_DEPTH:
            return dict.fromkeys(EITHER, held)
        sub_env = dict(env) if el.get("_autoremap") == "true" else {}
        for k, v in el.attrib.items():
            if k not in _META_ATTRS:
                sub_env[k] = _resolve(v, env)
        return self.body(list(target), path, sub_env, depth + 1, held)


def _walk(xml: str, robot: str) -> tuple[list[Step], list[Holding]]:
    root = _parse(xml)
    trees = _trees(root)
    main = main_tree_id(root, robot)
    if main is None:
        return [], []
    walker = _Walker(trees)
    walker.body(list(trees[main]), "", {}, 0, Holding())
    return walker.steps, walker.held


def flatten(xml: str, robot: str) -> list[Step]:
    """The robot's leaf nodes that can execute, in depth-first order; [] when the document has no tree
    for it."""
    return _walk(xml, robot)[0]


def validate(xml: str, robots: Sequence[str] = OUR_ROBOTS) -> list[str]:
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


def _match(task: TaskBase, steps: list[Step], i: int, team: Team, collect_for_cherry: bool,
           held: Holding) -> str | None:
    """A description of how steps[i] accomplishes the task in this robot's tree, or None;
    ``held`` is what the robot holds before the step."""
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
        best = _best_load(held.loads, _place_recipe(s))
        if best is None:
            return None
        cake = held.loads[best]
        if task.recipe == "legendary" and cake[:len(LEGENDARY_RECIPE)] != LEGENDARY_RECIPE:
            return None
        if task.layer_colors is not None and cake[:len(task.layer_colors)] != tuple(task.layer_colors):
            return None
        if len(cake) < (task.layers or 1):
            return None
        return f"PlaceCake {plate} with a {'/'.join(cake)} cake"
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
        delivered = _basket_delivery(s, held.cherries)
        if delivered is None or delivered < (task.count or 1):
            return None
        return f"FillBasket with {held.cherries:g} cherries held"
    if t == "steal_cake":
        ok = (s.name == "StealCake" and task.from_plate in (None, s.ports.get("from_plate"))
              and task.to_plate in (None, s.ports.get("to_plate")))
        return f"StealCake {s.ports.get('from_plate')} -> {s.ports.get('to_plate')}" if ok else None
    if t == "go_to":
        # "go home" drives into the home zone: what ReturnHome does (the mirror of return_home below).
        if s.name == "ReturnHome" and f.absolute_name(task.place, team) == f.home_plate(team):
            return "ReturnHome"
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
        if s.name != "AnnounceScore":
            return None
        # A value asked is the one announced; without one the node announces the team's own estimate.
        want = getattr(task, "value", None)
        said = _num(s.ports.get("estimate"), math.nan)
        return "AnnounceScore" if want is None or said == want else None
    if t == "wait":
        secs = _num(s.ports.get("seconds"), math.nan) if s.name == "Wait" else None
        ok = secs is not None and not math.isnan(secs) and secs >= (task.seconds or 0.0) - 1e-9
        return f"Wait {secs:g} s" if ok else None
    raise ValueError(f"no structural pattern for task type {t!r}")


def structural_candidates(
    task: TaskBase, steps_by_robot: Mapping[str, list[Step]], team: Team, collect_for_cherry: bool = True,
    held_by_robot: Mapping[str, list[Holding]] | None = None,
) -> list[Occurrence]:
    """The steps that accomplish the task. ``held_by_robot`` gives what each robot holds before each of
    its steps (as the tree walk found it); without it the steps are taken as one run in their order."""
    robots = OUR_ROBOTS if task.robot == "any" else (task.robot,)
    out = []
    for robot in robots:
        steps = steps_by_robot.get(robot, [])
        held = held_by_robot[robot] if held_by_robot and robot in held_by_robot else holdings(steps)
        for i in range(len(steps)):
            d = _match(task, steps, i, team, collect_for_cherry, held[i])
            if d is not None:
                out.append(Occurrence(robot, steps[i].index, (robot, steps[i].path, steps[i].index),
                                      f"{robot}: {d} at {steps[i].path}"))
    return out


def trees_from_document(xml: str) -> dict[str, str]:
    """A document with one BehaviorTree per robot, as {robot: document} (the same text for each)."""
    root = _parse(xml)
    return {r: xml for r in OUR_ROBOTS if main_tree_id(root, r) == r}


def grade_structural(
    item: BenchItem, trees: Mapping[str, str], collect_for_cherry: bool = True
) -> list[TaskGrade]:
    """Structural grade of each task of the item, given each robot's tree document.

    A robot missing from ``trees`` has an empty tree. A document that does not parse
    fails every task (the caller reports validity separately).
    """
    try:
        walks = {r: _walk(x, r) for r, x in trees.items() if r in OUR_ROBOTS}
    except TreeParseError as e:
        return [TaskGrade(i, t.type, False, detail=f"tree unreadable: {e}") for i, t in enumerate(item.tasks)]
    steps = {r: w[0] for r, w in walks.items()}
    held = {r: w[1] for r, w in walks.items()}
    cands = [structural_candidates(t, steps, item.team, collect_for_cherry, held) for t in item.tasks]
    why = [f"no node for it in {'either tree' if t.robot == 'any' else t.robot + ' tree'}" for t in item.tasks]
    # A task said to follow others ("then put a cherry on it", "at the end") comes after them in the tree;
    # positions in two trees do not compare, so the order is checked where one robot does both.
    order = Constraints(sequence=item.order == "sequence", after=tuple(tuple(t.after) for t in item.tasks),
                        cross_robot=False)
    return grades_from([t.type for t in item.tasks], cands, order, why)
