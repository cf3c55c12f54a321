"""Ground truth for QA items: the value a question's spec asks for, read from a match log,
and whether an answer sentence states that value.

A spec is a small dict (``{"q": "cherries_collected", "robot": "black_samurai", "at": 40}``);
its vocabulary is the QA grader's vocabulary (quantities, parameters, how answers state
values). This module computes every value straight from the logged events and never from
the answering code (``llm_mars.qa``, ``llm_mars.dataset``, ``llm_mars.llm``): a grader that
shared the answerer's reading of the log would approve the answerer's mistakes.

- ``truth(spec, records) -> Truth``: the value as of ``spec["at"]`` seconds (inclusive) or the end.
- ``check(answer, truth) -> bool``: does the sentence state that value.
- ``TRUTH_TOPICS``: the topics ``truth`` reads (``app.eval_files.read_truth_records`` reads them from a log).
- ``declined(answer)``: does the sentence decline to answer ("can't answer").

Definitions that are a choice (each documented where it is made):
- a "failed action" of a robot that runs a behavior tree is one of its tree's action nodes
  ending FAILURE (that covers the mechanism failures, which fail their node, and the
  navigation failures, which never reach the mechanism); a robot without a logged tree
  (the opponents) fails when a mechanism action fails;
- cakes placed = successful ``place_cake`` actions;
- stacks taken = successful ``take_stack`` actions;
- the estimate error is measured against the final score as logged (the estimate bonus included);
- a robot arrives home when its true pose enters its team's home zone from outside (starting
  there is not arriving);
- what a robot is doing is its tree's running action node, else (outside the tree: making way
  for a teammate, or a robot without a tree) its running mechanism action, else nothing.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Sequence

from ..field import COLORS, load_field, other_team
from ..msgs.base import NS_PER_S, OUR_ROBOTS, ROBOTS
from ..msgs.bt import NodeTransitioned, TreeGenerated
from ..msgs.foxglove import TruthPose
from ..msgs.run import MatchEnded, RunStarted, ScoreChanged
from ..msgs.world import ActionOutcome, CollisionDetected, ElementChanged
from ..names import OPPONENTS
from ..record import Record
from ..sim.scoring import BREAKDOWN_KEYS, in_home_zone

KINDS: tuple[str, ...] = (
    "number", "time", "yesno", "plates", "layers", "winner", "status", "action", "reason", "never", "abstain",
)
QUANTITIES: tuple[str, ...] = (
    "score", "score_part", "winner", "margin", "cherries_collected", "cherries_in_basket", "cherries_held",
    "layers_held", "cakes_placed", "plates_with_cake", "cake_on_plate", "cherry_on_plate", "stacks_taken",
    "collisions", "collided", "failures", "failure_reason", "first_time", "home_at_end", "tree_status",
    "doing", "estimate", "estimate_error", "match_end", "unanswerable",
)
EVENTS: tuple[str, ...] = (
    "points", "cake_placed", "stack_taken", "cherries_collected", "cherry_in_basket", "home", "failure",
    "collision",
)
SPEC_FIELDS: frozenset[str] = frozenset({"q", "robot", "at", "plate", "color", "part", "event", "side"})
ROBOT_GROUPS: dict[str, tuple[str, ...]] = {
    "team": OUR_ROBOTS, "opponents": OPPONENTS, **{r: (r,) for r in ROBOTS},
}
TIME_TOLERANCE_S = 1.0


@dataclass(frozen=True)
class Truth:
    q: str
    value: object
    kind: str


# Every topic ``truth`` reads (and nothing heavy: no scans, images or odometry); app.eval_files reads a log's.
TRUTH_TOPICS: tuple[str, ...] = ("/run/started", "/score", "/run/ended", "/world/elements") + tuple(
    topic for robot in ROBOTS for topic in (f"/{robot}/action", f"/{robot}/collision", f"/truth/{robot}/pose",
                                            f"/{robot}/bt/transition", f"/{robot}/bt/tree"))


# ------------------------------------------------------------------ the spec
def _spec_error(name: str, why: str) -> ValueError:
    return ValueError(f"spec field {name!r}: {why}")


def _is_number(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _validate(spec: object) -> str:
    if not isinstance(spec, dict):
        raise _spec_error("q", f"a spec is a dict, got {type(spec).__name__}")
    q = spec.get("q")
    if q not in QUANTITIES:
        raise _spec_error("q", f"unknown quantity {q!r}")
    extra = sorted(set(spec) - SPEC_FIELDS)
    if extra:
        raise _spec_error(extra[0], "not a spec parameter")
    at = spec.get("at")
    if at is not None and (not _is_number(at) or at < 0 or at != at):
        raise _spec_error("at", f"a match time in seconds >= 0, got {at!r}")
    return q


def _at_ns(spec: dict) -> int | None:
    at = spec.get("at")
    return None if at is None else int(round(float(at) * NS_PER_S))


def _robots(spec: dict) -> tuple[str, ...]:
    name = spec.get("robot", "team")
    if name not in ROBOT_GROUPS:
        raise _spec_error("robot", f"unknown robot {name!r}")
    return ROBOT_GROUPS[name]


def _one_robot(spec: dict) -> str:
    # Tree status and the running action belong to one tree: a group has no single answer.
    robots = _robots(spec)
    if len(robots) != 1:
        raise _spec_error("robot", f"{spec.get('q')} needs one robot, got {spec.get('robot', 'team')!r}")
    return robots[0]


def _choice(spec: dict, name: str, choices: Sequence[str], default: str | None = None) -> str:
    v = spec.get(name, default)
    if v not in choices:
        raise _spec_error(name, f"one of {', '.join(choices)}, got {v!r}")
    return v  # type: ignore[return-value]


def _plate(spec: dict) -> int:
    n_plates = len(load_field().plates) // 2
    v = spec.get("plate")
    if isinstance(v, str) and v.isdigit():
        v = int(v)
    if not isinstance(v, int) or isinstance(v, bool) or not 1 <= v <= n_plates:
        raise _spec_error("plate", f"one of our plates 1-{n_plates}, got {v!r}")
    return v


# ------------------------------------------------------------------ the match as of a time
def _stamp(record: Record) -> int:
    # TruthPose is a Foxglove message: its time is its timestamp, not a t_ns field.
    return record.event.stamp_ns()


@dataclass(frozen=True)
class _Match:
    team: str  # ours
    records: tuple[Record, ...]  # up to the spec's time
    tree_robots: frozenset[str]  # robots whose tree is in the log at all (decides what a failure is)

    def events(self, kind: type | tuple[type, ...], robots: Iterable[str] | None = None) -> list[Any]:
        wanted = None if robots is None else set(robots)
        return [r.event for r in self.records if isinstance(r.event, kind)
                and (wanted is None or getattr(r.event, "robot", None) in wanted)]

    def team_of(self, robot: str) -> str:
        return self.team if robot in OUR_ROBOTS else other_team(self.team)  # type: ignore[arg-type]


def _match(records: Sequence[Record], at_ns: int | None) -> _Match:
    started = [r.event for r in records if isinstance(r.event, RunStarted)]
    if not started:
        raise ValueError("records: no /run/started event, so whose team is ours is unknown")
    kept = tuple(r for r in records if at_ns is None or _stamp(r) <= at_ns)
    trees = frozenset(r.event.robot for r in records
                      if isinstance(r.event, (NodeTransitioned, TreeGenerated)))
    return _Match(started[0].team, kept, trees)


def _side_team(m: _Match, side: str) -> str:
    return m.team if side == "ours" else other_team(m.team)  # type: ignore[arg-type]


# ------------------------------------------------------------------ scores
def _final(m: _Match) -> MatchEnded | None:
    ended = m.events(MatchEnded)
    return ended[-1] if ended else None


def _breakdown(m: _Match, team: str) -> dict[str, int]:
    # The match's end record is the authority once it is in the window; before, the latest change.
    final = _final(m)
    if final is not None and team in final.breakdown:
        return dict(final.breakdown[team])
    changes = [e for e in m.events(ScoreChanged) if e.team == team]
    return dict(changes[-1].breakdown) if changes else {k: 0 for k in BREAKDOWN_KEYS}


def _total(m: _Match, team: str) -> int:
    final = _final(m)
    if final is not None and team in final.scores:
        return int(final.scores[team])
    changes = [e for e in m.events(ScoreChanged) if e.team == team]
    return int(changes[-1].total) if changes else 0


def _q_score(spec: dict, m: _Match) -> Truth:
    side = _choice(spec, "side", ("ours", "theirs"), "ours")
    return Truth("score", _total(m, _side_team(m, side)), "number")


def _q_score_part(spec: dict, m: _Match) -> Truth:
    part = _choice(spec, "part", BREAKDOWN_KEYS)
    return Truth("score_part", int(_breakdown(m, m.team).get(part, 0)), "number")


def _q_winner(spec: dict, m: _Match) -> Truth:
    ours, theirs = _total(m, m.team), _total(m, _side_team(m, "theirs"))
    return Truth("winner", "ours" if ours > theirs else "theirs" if theirs > ours else "tie", "winner")


def _q_margin(spec: dict, m: _Match) -> Truth:
    return Truth("margin", abs(_total(m, m.team) - _total(m, _side_team(m, "theirs"))), "number")


# ------------------------------------------------------------------ game elements
def _last_changes(m: _Match) -> dict[str, tuple[int, ElementChanged]]:
    """Each element's latest change and its position in the log: where it is now."""
    out: dict[str, tuple[int, ElementChanged]] = {}
    for i, r in enumerate(m.records):
        if isinstance(r.event, ElementChanged):
            out[r.event.element_id] = (i, r.event)
    return out


def _layer_color(element_id: str) -> str | None:
    parts = element_id.split("_")
    return parts[1] if len(parts) > 1 and parts[0] == "layer" and parts[1] in COLORS else None


def _held(m: _Match, robots: Iterable[str], kind: str, color: str | None = None) -> int:
    # Held = the latest change was a take by this robot; a put-down of any sort clears the holder.
    wanted = set(robots)
    return sum(1 for _, e in _last_changes(m).values()
               if e.kind == kind and e.change == "taken" and e.holder in wanted
               and (color is None or _layer_color(e.element_id) == color))


def _plate_name(m: _Match, number: int) -> str:
    return f"plate_{m.team}_{number}"


def _cakes_on(m: _Match, plate: str) -> tuple[tuple[str, ...], ...]:
    """The cakes standing on a plate, each bottom to top, in the order they were put down.

    One placement puts a cake's layers at one slot of the plate, bottom first, so layers that
    stand at the same point are one cake and their log order is their height order."""
    slots: dict[tuple[float, float], list[tuple[int, str]]] = {}
    for i, e in _last_changes(m).values():
        if e.kind == "layer" and e.change == "placed" and e.place == plate:
            slot = (round(e.x_m, 3), round(e.y_m, 3))
            slots.setdefault(slot, []).append((i, _layer_color(e.element_id) or "?"))
    cakes = sorted(sorted(layers) for layers in slots.values())
    return tuple(tuple(color for _, color in cake) for cake in cakes)


def _q_cherries_collected(spec: dict, m: _Match) -> Truth:
    # Only takes from a support: a cherry that came with a stolen cake was not collected.
    robots = set(_robots(spec))
    n = sum(1 for e in m.events(ElementChanged) if e.kind == "cherry" and e.change == "taken"
            and e.robot in robots and (e.place or "").startswith("support_"))
    return Truth("cherries_collected", n, "number")


def _q_cherries_in_basket(spec: dict, m: _Match) -> Truth:
    basket = f"basket_{m.team}"
    n = sum(1 for _, e in _last_changes(m).values() if e.change == "in_basket" and e.place == basket)
    return Truth("cherries_in_basket", n, "number")


def _q_cherries_held(spec: dict, m: _Match) -> Truth:
    return Truth("cherries_held", _held(m, _robots(spec), "cherry"), "number")


def _q_layers_held(spec: dict, m: _Match) -> Truth:
    color = spec.get("color")
    if color is not None:
        color = _choice(spec, "color", COLORS)
    return Truth("layers_held", _held(m, _robots(spec), "layer", color), "number")


def _succeeded(m: _Match, robots: Iterable[str], action: str) -> list[ActionOutcome]:
    return [e for e in m.events(ActionOutcome, robots) if e.action == action and e.phase == "succeeded"]


def _q_cakes_placed(spec: dict, m: _Match) -> Truth:
    return Truth("cakes_placed", len(_succeeded(m, _robots(spec), "place_cake")), "number")


def _q_stacks_taken(spec: dict, m: _Match) -> Truth:
    return Truth("stacks_taken", len(_succeeded(m, _robots(spec), "take_stack")), "number")


def _q_plates_with_cake(spec: dict, m: _Match) -> Truth:
    n_plates = len(load_field().plates) // 2
    plates = tuple(n for n in range(1, n_plates + 1) if _cakes_on(m, _plate_name(m, n)))
    return Truth("plates_with_cake", plates, "plates")


def _q_cake_on_plate(spec: dict, m: _Match) -> Truth:
    return Truth("cake_on_plate", _cakes_on(m, _plate_name(m, _plate(spec))), "layers")


def _q_cherry_on_plate(spec: dict, m: _Match) -> Truth:
    plate = _plate_name(m, _plate(spec))
    on = any(e.kind == "cherry" and e.change == "on_cake" and e.place == plate
             for _, e in _last_changes(m).values())
    return Truth("cherry_on_plate", on, "yesno")


# ------------------------------------------------------------------ collisions and failures
_SAME_COLLISION_NS = NS_PER_S // 2  # the simulator reports a contact again only after this long


def _collisions(m: _Match, robots: Sequence[str]) -> list[CollisionDetected]:
    """The group's collisions; one between two of its own robots is logged by both and counts once."""
    out: list[CollisionDetected] = []
    for e in m.events(CollisionDetected, robots):
        if e.other in robots and any(c.robot == e.other and c.other == e.robot
                                     and abs(c.t_ns - e.t_ns) <= _SAME_COLLISION_NS for c in out):
            continue
        out.append(e)
    return out


def _q_collisions(spec: dict, m: _Match) -> Truth:
    return Truth("collisions", len(_collisions(m, _robots(spec))), "number")


def _q_collided(spec: dict, m: _Match) -> Truth:
    return Truth("collided", bool(_collisions(m, _robots(spec))), "yesno")


# The robots' own actions (the node library's Action nodes). Control nodes, decorators and
# conditions also change status, but their FAILURE or RUNNING is not an action of the robot.
ACTION_NODES: dict[str, str] = {
    "GoTo": "go_to", "GoToPoint": "go_to", "TakeStack": "take_stack", "TakeLayers": "take_stack",
    "Restack": "restack", "PlaceCake": "place_cake", "CollectCherries": "collect_cherries",
    "DropCherry": "drop_cherry", "FillBasket": "fill_basket", "StealCake": "steal_cake",
    "ReturnHome": "return_home", "FunnyAction": "funny_action", "AnnounceScore": "announce_score",
    "Wait": "wait", "Sleep": "wait",
}
# Mechanism actions (ActionOutcome.action) by the same names, for robots without a tree and
# for what a robot does outside its tree (making way for a teammate).
MECHANISM_ACTIONS: dict[str, str] = {
    "take_stack": "take_stack", "restack": "restack", "place_cake": "place_cake",
    "collect_cherries": "collect_cherries", "drop_cherry": "drop_cherry", "fill_basket": "fill_basket",
    "steal_cake": "steal_cake", "funny_action": "funny_action", "announce_score": "announce_score",
    "wait": "wait", "make_way": "make_way",
}


def _failures(m: _Match, robots: Iterable[str]) -> list[tuple[int, str | None]]:
    """(time, reason) of each failed action, in log order.

    A robot with a tree fails when an action node of its tree fails: a take whose goal is
    blocked never reaches the mechanism, yet the operator's action failed. Its mechanism
    failures fail their node too, so counting both would count them twice."""
    out: list[tuple[int, str | None]] = []
    for r in m.records:
        e = r.event
        robot = getattr(e, "robot", None)
        if robot not in robots:
            continue
        if robot in m.tree_robots:
            if isinstance(e, NodeTransitioned) and e.status == "FAILURE" and e.node_type in ACTION_NODES:
                out.append((e.t_ns, e.reason))
        elif isinstance(e, ActionOutcome) and e.phase == "failed":
            out.append((e.t_ns, e.reason))
    return out


def _q_failures(spec: dict, m: _Match) -> Truth:
    return Truth("failures", len(_failures(m, _robots(spec))), "number")


def _q_failure_reason(spec: dict, m: _Match) -> Truth:
    failed = _failures(m, _robots(spec))
    if not failed:
        return Truth("failure_reason", None, "never")
    return Truth("failure_reason", failed[-1][1] or "", "reason")


# ------------------------------------------------------------------ home
def _poses(m: _Match, robot: str) -> list[tuple[int, float, float]]:
    topic = f"/truth/{robot}/pose"
    out = []
    for r in m.records:
        if r.topic == topic and isinstance(r.event, TruthPose):
            x, y, _ = r.event.xy_yaw()
            out.append((_stamp(r), x, y))
    return out


def _is_home(m: _Match, robot: str, x: float, y: float) -> bool:
    return in_home_zone(load_field(), m.team_of(robot), x, y)  # type: ignore[arg-type]


def _home_arrival_ns(m: _Match, robot: str) -> int | None:
    # Arriving is entering from outside: a robot that starts in its home zone has not arrived.
    was_home: bool | None = None
    for t, x, y in _poses(m, robot):
        home = _is_home(m, robot, x, y)
        if home and was_home is False:
            return t
        was_home = home
    return None


def _q_home_at_end(spec: dict, m: _Match) -> Truth:
    def home(robot: str) -> bool:
        poses = _poses(m, robot)
        return bool(poses) and _is_home(m, robot, poses[-1][1], poses[-1][2])

    return Truth("home_at_end", all(home(r) for r in _robots(spec)), "yesno")


# ------------------------------------------------------------------ first times
def _first_points_ns(m: _Match, robots: Sequence[str]) -> int | None:
    # Points belong to a team, not a robot: the group's team's first total above its start.
    team = m.team_of(robots[0])
    changes = [e for e in m.events(ScoreChanged) if e.team == team]
    if not changes:
        return None
    start = max((e.total for e in changes if e.t_ns == 0), default=0)
    return next((e.t_ns for e in changes if e.total > start), None)


def _first_ns(m: _Match, event: str, robots: Sequence[str]) -> int | None:
    times: list[int]
    if event == "points":
        t = _first_points_ns(m, robots)
        times = [] if t is None else [t]
    elif event in ("cake_placed", "stack_taken"):
        action = "place_cake" if event == "cake_placed" else "take_stack"
        times = [e.t_ns for e in _succeeded(m, robots, action)]
    elif event == "cherries_collected":
        times = [e.t_ns for e in m.events(ElementChanged) if e.kind == "cherry" and e.change == "taken"
                 and e.robot in robots and (e.place or "").startswith("support_")]
    elif event == "cherry_in_basket":
        times = [e.t_ns for e in m.events(ElementChanged) if e.change == "in_basket" and e.robot in robots]
    elif event == "home":
        times = [t for t in (_home_arrival_ns(m, r) for r in robots) if t is not None]
    elif event == "failure":
        times = [t for t, _ in _failures(m, robots)]
    else:
        times = [e.t_ns for e in _collisions(m, robots)]
    return min(times) if times else None


def _q_first_time(spec: dict, m: _Match) -> Truth:
    event = _choice(spec, "event", EVENTS)
    t = _first_ns(m, event, _robots(spec))
    return Truth("first_time", None, "never") if t is None else Truth("first_time", t / NS_PER_S, "time")


# ------------------------------------------------------------------ the trees
def _tree_transitions(m: _Match, robot: str) -> list[NodeTransitioned]:
    """The transitions of the robot's current tree: a newly generated tree starts from scratch."""
    out: list[NodeTransitioned] = []
    for e in m.events((NodeTransitioned, TreeGenerated), [robot]):
        if isinstance(e, TreeGenerated):
            out = []
        else:
            out.append(e)
    return out


def _q_tree_status(spec: dict, m: _Match) -> Truth:
    robot = _one_robot(spec)
    if robot not in m.tree_robots:
        raise _spec_error("robot", f"{robot} runs no behavior tree in this log")
    # The root resets to IDLE right after it finishes: its last other status is the outcome.
    # A tree halted while running keeps "running" (it never finished).
    names = {"RUNNING": "running", "SUCCESS": "succeeded", "FAILURE": "failed"}
    status = "not started"
    for e in _tree_transitions(m, robot):
        if "/" not in e.node_id and e.status in names:
            status = names[e.status]
    return Truth("tree_status", status, "status")


def _running_nodes(m: _Match, robot: str) -> list[str]:
    status: dict[str, tuple[str, str]] = {}
    for e in _tree_transitions(m, robot):
        status[e.node_id] = (e.node_type, e.status)
    return [t for t, s in status.values() if s == "RUNNING" and t in ACTION_NODES]


def _running_mechanism(m: _Match, robot: str) -> str | None:
    current: str | None = None
    for e in m.events(ActionOutcome, [robot]):
        current = e.action if e.phase == "started" else None
    return current


def _q_doing(spec: dict, m: _Match) -> Truth:
    if spec.get("at") is None:
        raise _spec_error("at", "doing asks about a moment: give the time")
    robot = _one_robot(spec)
    groups = {ACTION_NODES[t] for t in _running_nodes(m, robot)}
    if not groups:
        # Outside its tree a robot still acts when the team needs it (making way for a teammate);
        # a robot without a tree acts only through its mechanisms.
        action = _running_mechanism(m, robot)
        if action is not None:
            groups = {MECHANISM_ACTIONS.get(action, action)}
    return Truth("doing", tuple(sorted(groups)), "action")


# ------------------------------------------------------------------ the estimate and the end
_ANNOUNCED_RE = re.compile(r"announced\s+(-?\d+)")


def _estimate(m: _Match) -> int | None:
    # The last announcement counts (the world keeps one per team). The reason carries the value
    # when the robot announced its own estimate (params say -1 then).
    value: int | None = None
    for e in _succeeded(m, OUR_ROBOTS, "announce_score"):
        hit = _ANNOUNCED_RE.search(e.reason or "")
        if hit:
            value = int(hit.group(1))
        elif _is_number(e.params.get("estimate")) and e.params["estimate"] >= 0:
            value = int(e.params["estimate"])
    return value


def _q_estimate(spec: dict, m: _Match) -> Truth:
    value = _estimate(m)
    return Truth("estimate", None, "never") if value is None else Truth("estimate", value, "number")


def _q_estimate_error(spec: dict, m: _Match) -> Truth:
    value = _estimate(m)
    if value is None:
        return Truth("estimate_error", None, "never")
    return Truth("estimate_error", abs(value - _total(m, m.team)), "number")


def _q_match_end(spec: dict, m: _Match) -> Truth:
    final = _final(m)
    t = final.t_ns if final is not None else max((_stamp(r) for r in m.records), default=0)
    return Truth("match_end", t / NS_PER_S, "time")


_HANDLERS: dict[str, Callable[[dict, _Match], Truth]] = {
    "score": _q_score, "score_part": _q_score_part, "winner": _q_winner, "margin": _q_margin,
    "cherries_collected": _q_cherries_collected, "cherries_in_basket": _q_cherries_in_basket,
    "cherries_held": _q_cherries_held, "layers_held": _q_layers_held, "cakes_placed": _q_cakes_placed,
    "plates_with_cake": _q_plates_with_cake, "cake_on_plate": _q_cake_on_plate,
    "cherry_on_plate": _q_cherry_on_plate, "stacks_taken": _q_stacks_taken, "collisions": _q_collisions,
    "collided": _q_collided, "failures": _q_failures, "failure_reason": _q_failure_reason,
    "first_time": _q_first_time, "home_at_end": _q_home_at_end, "tree_status": _q_tree_status,
    "doing": _q_doing, "estimate": _q_estimate, "estimate_error": _q_estimate_error,
    "match_end": _q_match_end,
}


def truth(spec: dict, records: Sequence[Record]) -> Truth:
    """The value the spec asks for, from the records (log order) up to ``spec["at"]`` s inclusive."""
    q = _validate(spec)
    _robots(spec)  # a bad robot is a bad spec even where the quantity ignores it
    if q == "unanswerable":  # nothing of the log is asked: it need not even say whose team is ours
        return Truth(q, None, "abstain")
    return _HANDLERS[q](spec, _match(records, _at_ns(spec)))


# ================================================================== reading an answer
_DECLINED_RE = re.compile(r"\b(?:can't|cannot|can not)\s+answer\b")


def _normalize(answer: str) -> str:
    text = re.sub(r"([a-z])([A-Z])", r"\1 \2", answer)  # PlaceCake -> Place Cake
    text = text.lower().replace("\u2019", "'").replace("\u2018", "'")
    return re.sub(r"(\d)(s|sec|secs|seconds?)\b", r"\1 \2", text)  # 31.4s -> 31.4 s


def declined(answer: str) -> bool:
    return bool(_DECLINED_RE.search(_normalize(answer)))


@dataclass(frozen=True)
class _Num:
    pos: int
    end: int
    value: float
    is_time: bool  # "31.4 s", "at 31.4", "t=31.4"
    is_name: bool  # part of a name: "opponent 1", "plate 3", "pink stack 2"
    is_count_of: str | None  # the noun right after it ("3 layers"), if any


_NUM_RE = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?)(?!\w)(?!\.\d)")
_UNIT_AFTER_RE = re.compile(r"\s*(?:s|sec|secs|seconds?)\b")
_TIME_BEFORE_RE = re.compile(r"(?:\bat(?:\s+time)?|\bt\s*[=:])\s*(?:about|around|roughly|~)?\s*$")
_NOUN_AFTER_RE = re.compile(
    r"\s*-?\s*(points?|pts|cherr\w*|cakes?|layers?|plates|stacks?|robots?|collisions?|failures?|times"
    r"|actions?)\b")
_LIST_GAP_RE = re.compile(r"^\s*(?:,|and|&|or|,\s*and|,\s*or)\s*$")
# Words a number names a thing after. "plate" is among them except when the numbers ARE plates.
# Singular: "opponent 1" is a name, "the opponents: 2 stacks" a count.
_NAMES_BEFORE = (r"(?:\b(?:opponent|robot|cake|waypoints?|wp|(?:stacks?|supports?)"
                 r"(?:\s*[_-]?\s*(?:brown|yellow|pink|north|south|blue|green))?)|#)\s*[#:_-]?\s*$")
_OTHER_PLATES_BEFORE = r"\b(?:their|opponents?'?|opponent's|other team's|the other)\s+plates?\s*[#:_-]?\s*$"
_NAME_BEFORE_RE = re.compile(_NAMES_BEFORE + "|" + _OTHER_PLATES_BEFORE + r"|\bplates?\s*[#:_-]?\s*$")
_NAME_BEFORE_PLATES_RE = re.compile(_NAMES_BEFORE + "|" + _OTHER_PLATES_BEFORE)


def _numbers(text: str, name_before: re.Pattern[str] = _NAME_BEFORE_RE) -> list[_Num]:
    out: list[_Num] = []
    for hit in _NUM_RE.finditer(text):
        before, after = text[:hit.start()], text[hit.end():]
        noun = _NOUN_AFTER_RE.match(after)
        unit = bool(_UNIT_AFTER_RE.match(after))
        is_time = unit or (bool(_TIME_BEFORE_RE.search(before)) and noun is None)
        is_name = bool(name_before.search(before))
        # "plates 1, 2 and 4": a list goes on naming what its first number named.
        if out and out[-1].is_name and _LIST_GAP_RE.match(text[out[-1].end:hit.start()]):
            is_name = True
        out.append(_Num(hit.start(), hit.end(), float(hit.group(1)), is_time, is_name and not is_time,
                        noun.group(1) if noun else None))
    return out


def _quantities(text: str) -> list[_Num]:
    """Numbers that can state a count: not times, not parts of names."""
    return [n for n in _numbers(text) if not n.is_time and not n.is_name]


_NONE_WORDS_RE = re.compile(r"\b(?:never|not|no|none|nothing|zero|nobody|neither)\b|n't\b")


def _first_token_is_none(text: str) -> bool | None:
    """Of the never-words and the numbers that state a count, is the first a never-word?

    "0" is a never-word. None when the answer has neither."""
    tokens = [(h.start(), True) for h in _NONE_WORDS_RE.finditer(text)]
    tokens += [(n.pos, n.value == 0) for n in _quantities(text)]
    return min(tokens)[1] if tokens else None


# Words that state a count of zero. Narrower than the never-words: "not counting the end zone,
# 34 points" states 34, and "No, ..." opens an answer without counting anything.
_ZERO_WORDS_RE = re.compile(r"\b(?:none|zero|nothing|never)\b|\bno\b(?!\s*[,.;:!?])"
                            r"|\bnot (?:\w+ )?any\b|n't (?:\w+ )?any\b")


def _check_number(text: str, t: Truth) -> bool:
    # The first number that states a count is the answer's value ("no ..." before any number
    # states 0). For a difference the answer often shows its terms first ("49 to 8, a margin
    # of 41"), so the last number may state it instead.
    tokens = [(h.start(), 0.0) for h in _ZERO_WORDS_RE.finditer(text)]
    tokens += [(n.pos, n.value) for n in _quantities(text)]
    if not tokens:
        return False
    tokens.sort()
    stated = [tokens[0][1]]
    if t.q in ("margin", "estimate_error"):
        stated.append(tokens[-1][1])
    return any(v == float(t.value) for v in stated)  # type: ignore[arg-type]


def _check_time(text: str, t: Truth) -> bool:
    nums = _numbers(text)
    # A time carries its unit or an "at"; an answer that gives neither ("31.4") still gives one.
    times = [n for n in nums if n.is_time] or [n for n in nums if not n.is_name and n.is_count_of is None]
    return bool(times) and abs(times[0].value - float(t.value)) <= TIME_TOLERANCE_S  # type: ignore[arg-type]


_YES_NO_RE = re.compile(r"\b(yes|no)\b")


def _check_yesno(text: str, t: Truth) -> bool:
    hit = _YES_NO_RE.search(text)
    return hit is not None and (hit.group(1) == "yes") == bool(t.value)


def _check_never(text: str, t: Truth) -> bool:
    return _first_token_is_none(text) is True


_EMPTY_WORDS_RE = re.compile(r"\b(?:no|none|nothing|empty|neither|not)\b|n't\b")


def _check_plates(text: str, t: Truth) -> bool:
    text = re.sub(r"\bplate_(\d+)\b", r"plate \1", text)
    nums = [n for n in _numbers(text, _NAME_BEFORE_PLATES_RE)
            if not n.is_time and not n.is_name and n.is_count_of is None]
    if not t.value:
        return not nums and bool(_EMPTY_WORDS_RE.search(text))
    stated = {int(n.value) for n in nums}
    return all(n.value == int(n.value) for n in nums) and stated == set(t.value)  # type: ignore[arg-type]


# A colour word names a layer, except in a stack's name ("the pink stack 2").
_COLOR_RE = re.compile(r"(?:\b(\d+|one|two|three|four|five|six)\s+)?\b(brown|yellow|pink)\b"
                       r"(?!\s*[-_]?\s*stacks?\b)")
_COUNT_IS_NAME_RE = re.compile(r"\b(?:plates?|stacks?|waypoints?|opponents?)\s*$")  # "plate 3 pink ..."
_WORD_COUNTS = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6}


def _colors_stated(text: str) -> list[str]:
    """The layer colours an answer names, in order; "3 pink" names pink three times."""
    out: list[str] = []
    for hit in _COLOR_RE.finditer(text):
        count = hit.group(1)
        n = 1
        if count is not None and not _COUNT_IS_NAME_RE.search(text[:hit.start()]):
            n = _WORD_COUNTS.get(count) or int(count)
        out += [hit.group(2)] * n
    return out


def _check_layers(text: str, t: Truth) -> bool:
    colors = _colors_stated(text)
    if not t.value:
        return not colors and bool(_EMPTY_WORDS_RE.search(text))
    return colors == [c for cake in t.value for c in cake]  # type: ignore[union-attr]


_WINNER_RES: tuple[tuple[str, re.Pattern[str]], ...] = (
    ("ours", re.compile(r"\b(?:we|our team|our side|our robots|us)\s+(?:have\s+)?(?:won|win|wins|beat)\b"
                        r"|\bwe(?:'re| are) (?:the )?winners?\b|\b(?:victory|win) for us\b")),
    ("theirs", re.compile(r"\b(?:we|our team|our side|our robots)\s+(?:have\s+)?(?:lost|lose|loses)\b"
                          r"|\b(?:they|the opponents?|opponents?|their team|the other team|the opposing team)"
                          r"\s+(?:have\s+)?(?:won|win|wins|beat)\b")),
    ("tie", re.compile(r"\b(?:tie|tied|draw|drawn)\b")),
)


def _first_label(text: str, patterns: Iterable[tuple[str, re.Pattern[str]]]) -> str | None:
    """The label of the pattern matching earliest (the longest match where two start together)."""
    hits = [(h.start(), -(h.end() - h.start()), label) for label, p in patterns for h in p.finditer(text)]
    return min(hits)[2] if hits else None


def _check_winner(text: str, t: Truth) -> bool:
    return _first_label(text, _WINNER_RES) == t.value


_STATUS_RES: tuple[tuple[str, re.Pattern[str]], ...] = (
    ("not started", re.compile(r"\b(?:not (?:yet )?(?:been )?started|never started|(?:hasn't|has not|had not|"
                               r"hadn't|didn't|did not) (?:yet )?(?:start|started|begun)|not begun)\b")),
    ("running", re.compile(r"\b(?:running|still going|in progress)\b")),
    ("succeeded", re.compile(r"\b(?:succeeded|succeeds|success|successful|successfully)\b")),
    ("failed", re.compile(r"\b(?:failed|fails|failure)\b")),
)


def _check_status(text: str, t: Truth) -> bool:
    return _first_label(text, _STATUS_RES) == t.value


# What an answer calls each action. Verbs say what the robot does; nouns only hint at it
# ("plate" is where a cake goes, but also where a cherry is dropped), so a verb decides first.
_VERB_WORDS: tuple[tuple[str, str], ...] = (
    ("take_stack", r"\btak(?:e|es|ing|en)\b|\btook\b|\bgrabb?\w*|\bpick(?:s|ed|ing)? up\b"
                   r"|\bgripp?(?:ing|ed|s)?\b"),
    ("restack", r"\bre-?stack\w*|\bstacking\b|\bsort(?:s|ed|ing)?\b|\brearrang\w*"),
    ("place_cake", r"\bplac(?:e|es|ed|ing)\b|\bput(?:s|ting)?\b|\bbuild\w*|\bset(?:s|ting)? down\b"),
    ("collect_cherries", r"\bcollect\w*|\bsuck\w*|\bgather\w*"
                         r"|\btak(?:e|es|ing) (?:\d+ |the |some )?cherr(?:y|ies)\b"),
    ("drop_cherry", r"\bdrop\w*|\bput(?:s|ting)? (?:a |one |the )?cherry on\b"),
    ("fill_basket", r"\bfill\w*|\bemptying\b|\bunload\w*"
                    r"|\bput(?:s|ting)? (?:the |its |all |\d+ )?cherries in(?:to)?\b"),
    ("steal_cake", r"\bsteal\w*|\bstole\w*|\btak(?:e|es|ing) (?:a |the |their )?cakes? (?:from|off)\b"),
    ("return_home", r"\breturn\w*|\b(?:go(?:es|ing)?|head\w*|driv\w*|com(?:e|es|ing)) (?:back )?home\b"),
    ("funny_action", r"\bdisguis\w*|\bdress\w*"),
    ("announce_score", r"\bannounc\w*|\bestimat\w*"),
    ("wait", r"\bwait\w*|\bpaus\w*|\bsleep\w*"),
    ("make_way", r"\bmak(?:e|es|ing) (?:way|room)\b|\bclear\w* the way\b|\byield\w*"
                 r"|\b(?:step|mov)\w* aside\b"),
    ("go_to", r"\bgo(?:es|ing)?\b|\bwent\b|\bdriv\w*|\bmov(?:e|es|ed|ing)\b|\bhead\w*|\bnavigat\w*"
              r"|\btravel\w*"),
    ("idle", r"\bnothing\b|\bidle\b|\bno action\b|\bnot doing\b|n't doing\b|\bno task\b|\binactive\b"),
)
_NOUN_WORDS: tuple[tuple[str, str], ...] = (
    ("take_stack", r"\bstacks?\b"),
    ("place_cake", r"\bcakes?\b|\bplates?\b"),
    ("collect_cherries", r"\bcherr(?:y|ies)\b|\bsupports?\b"),
    ("fill_basket", r"\bbasket\b"),
    ("return_home", r"\bhome\b|\bend zone\b"),
    ("funny_action", r"\bfunny\b|\bcostume\b"),
    ("go_to", r"\bwaypoints?\b|\bcent(?:re|er)\b"),
)
_VERBS = tuple((g, re.compile(p)) for g, p in _VERB_WORDS)
_NOUNS = tuple((g, re.compile(p)) for g, p in _NOUN_WORDS)


def _action_stated(text: str, start: int = 0, skip: str | None = None) -> tuple[str, int] | None:
    """(action, where its words end) the answer names first from ``start``: a verb, else a noun."""
    for table in (_VERBS, _NOUNS):
        hits = [(h.start(), -(h.end() - h.start()), g, h.end()) for g, p in table
                for h in p.finditer(text, start) if g != skip]
        if hits:
            _, _, group, end = min(hits)
            return group, end
    return None


def _check_action(text: str, t: Truth) -> bool:
    wanted = set(t.value) or {"idle"}  # type: ignore[arg-type]
    text = text.replace("_", " ")
    stated = _action_stated(text)
    if stated is None:
        return False
    group, end = stated
    if group == "go_to" and "go_to" not in wanted:
        # Every action drives to where it acts: "heading to stack 2 to take it" says take.
        stated = _action_stated(text, end, skip="go_to")
        return stated is not None and stated[0] in wanted
    return group in wanted


_STOP_WORDS = frozenset(
    "a an the to of on in at by for with from and or is was were be it its no not any has had have this that "
    "there their our we they".split())


def _content_words(text: str) -> list[str]:
    words = re.findall(r"[a-z]+", text.replace("_", " "))
    return [w for w in words if w not in _STOP_WORDS and len(w) > 1]


def _same_word(a: str, b: str) -> bool:
    # Inflections share a stem: slipped/slip, occupied/occupy, grippers/gripper.
    if a == b:
        return True
    k = min(5, len(a), len(b))
    return k >= 4 and a[:k] == b[:k]


def _check_reason(text: str, t: Truth) -> bool:
    needed = _content_words(str(t.value))
    if not needed:
        return _first_token_is_none(text) is not True
    said = _content_words(text)
    found = sum(1 for w in needed if any(_same_word(w, s) for s in said))
    return found >= 1 and 2 * found >= len(needed)


_CHECKS: dict[str, Callable[[str, Truth], bool]] = {
    "number": _check_number, "time": _check_time, "yesno": _check_yesno, "plates": _check_plates,
    "layers": _check_layers, "winner": _check_winner, "status": _check_status, "action": _check_action,
    "reason": _check_reason, "never": _check_never,
}


def check(answer: str, t: Truth) -> bool:
    """Does the answer sentence state the true value? A declined answer is right only where the
    question cannot be answered, and there only a declined answer is right."""
    if t.kind not in KINDS:
        raise ValueError(f"truth kind {t.kind!r} is not one of {', '.join(KINDS)}")
    if t.kind == "abstain":
        return declined(answer)
    if declined(answer):
        return False
    return _CHECKS[t.kind](_normalize(answer), t)
