"""The QA context: a pure fold over a match's records, read out as computed facts at a moment.

``QAContextBuilder`` is a Consumer (llm_mars/consumers.py): ``initial(run)``
then ``step(state, record)`` for every record in log-time order; it derives no
events of its own. ``snapshot(state, robot)`` turns what it has seen into a
``QAContext`` for one robot (with its tree) or for the team (robot=None, both
robots without trees, team totals). ``build_context`` does the whole fold up to
a time; ``context_topics`` says which of a log's topics it needs. The pose is
the robot's own estimate (PoseEstimated), never the truth.
How the simulator names things is in conventions.py.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Iterable

from ..bt.errors import BTError
from ..bt.xml import NodeDef, parse_document
from ..field import LEGENDARY_RECIPE, load_field, other_team
from ..msgs.base import NS_PER_S, OUR_ROBOTS, ROBOTS
from ..msgs.bt import NodeTransitioned, TreeGenerated
from ..msgs.foxglove import PoseEstimated
from ..msgs.perception import CameraDetections
from ..msgs.run import MatchEnded, RunStarted, ScoreChanged
from ..msgs.sensors import WheelOdometry
from ..msgs.world import ActionOutcome, CollisionDetected, ElementChanged
from ..names import OPPONENTS
from ..record import Record
from ..sim.scoring import in_home_zone
from . import conventions as cv
from .facts import (COLORS, SCORE_KEYS, ActionRef, Failure, OpponentFacts, PlateCake, QAContext, RobotFacts,
                    TeamFacts)

MAX_FAILURES = 2  # failures written per robot (the latest)
MAX_TREE_LEAVES = 12  # the compact tree stops after this many leaves
MOVING_MPS = 0.05  # faster than this: the robot is driving
MOVING_RECENT_NS = NS_PER_S // 2
FAILURE_REASON_WINDOW_NS = NS_PER_S  # a node failure without a reason takes the action's failure this recent


class UnknownRobotError(ValueError):
    """A context asked for a robot that is not one of ours."""


@dataclass
class _Tree:
    nodes: dict[str, NodeDef]  # node_id (path) -> node
    leaves: list[str]  # action leaves, execution (pre-)order
    compact: str


@dataclass
class _RobotState:
    tree: _Tree | None = None
    status: dict[str, str] = field(default_factory=dict)  # node_id -> latest status
    ran: set[str] = field(default_factory=set)
    running_since: dict[str, int] = field(default_factory=dict)
    root_status: str | None = None
    succeeded: int = 0
    failed: int = 0
    failures: list[Failure] = field(default_factory=list)
    action_failure: tuple[int, str] | None = None  # the latest ActionOutcome failure (t_ns, reason)
    pose: tuple[float, float] | None = None  # the latest PoseEstimated
    odom: tuple[float, float, float] | None = None  # dead reckoning from the start pose, when no estimate
    mechanism: tuple[str, dict, int] | None = None  # the mechanism action running (name, params, since)
    last_pose_ns: int | None = None
    moving_ns: int | None = None  # the last time it was seen moving (pose or odometry)
    cherries_collected: int = 0
    cherries_in_basket: int = 0
    steals: set[int] = field(default_factory=set)  # t_ns of takes from an opponent plate
    funny: bool = False
    estimate: int | None = None
    collisions: int = 0
    last_collision: tuple[str, int] | None = None


@dataclass
class _Opponent:
    seen: int = 0
    pose: tuple[float, float, int] | None = None
    collisions: int = 0


POSE_PERIOD_NS = 100_000_000


class PoseThinner:
    """The pose estimates a QA context is folded from: each robot's first in every 100 ms (the trees' 10 Hz).

    Localization publishes at the odometry's 40 Hz; a context needs where a robot is and when it last
    moved, which 10 Hz tells as well, and poses were half the messages ``ask`` decoded. The fold applies
    this itself, and ``ask`` gives the same predicate to the log reader so the skipped messages are not
    even decoded: either way the fold sees the same poses (each topic's messages come in time order)."""

    def __init__(self) -> None:
        self._next: dict[str, int] = {}

    def __call__(self, topic: str, log_time_ns: int) -> bool:
        if not topic.endswith("/pose_estimate"):
            return True
        if log_time_ns < self._next.get(topic, -1):
            return False
        self._next[topic] = (log_time_ns // POSE_PERIOD_NS + 1) * POSE_PERIOD_NS
        return True


@dataclass
class QAState:
    """What the fold has seen so far (mutated in place by step; owned by one fold)."""

    team: str
    start_ns: int
    last_ns: int = 0
    ended: bool = False
    seq: int = 0
    robots: dict[str, _RobotState] = field(default_factory=lambda: {r: _RobotState() for r in OUR_ROBOTS})
    opponents: dict[str, _Opponent] = field(default_factory=lambda: {o: _Opponent() for o in OPPONENTS})
    holder: dict[str, str] = field(default_factory=dict)  # element -> robot holding it
    on_plates: dict[str, tuple[str, float, float, int, str | None]] = field(default_factory=dict)
    on_cakes: dict[str, tuple[str, float, float]] = field(default_factory=dict)  # cherry -> (plate, x, y)
    basket: dict[str, int] = field(default_factory=lambda: {"blue": 0, "green": 0})
    scores: dict[str, tuple[int, dict[str, int]]] = field(default_factory=dict)
    poses: PoseThinner = field(default_factory=PoseThinner)


# ---------------------------------------------------------------- trees

def _key_value(node: NodeDef) -> str | None:
    port = cv.KEY_PORT.get(node.type_name)
    if port is not None and port in node.attrs:
        v = node.attrs[port]
        return None if v.startswith("{") else v
    if node.type_name == "GoToPoint" and "x" in node.attrs and "y" in node.attrs:
        return f"{node.attrs['x']},{node.attrs['y']}"
    return cv.IMPLICIT_TARGET.get(node.type_name)


def _compact(node: NodeDef, budget: list[int]) -> str:
    if not node.children:
        budget[0] -= 1
        value = _key_value(node)
        return node.type_name if value is None or node.type_name in cv.IMPLICIT_TARGET else f"{node.type_name} {value}"
    numbers = [v for v in node.attrs.values() if re.fullmatch(r"-?\d+(?:\.\d+)?", v)]
    head = node.type_name + (" " + numbers[0] if numbers else "")
    parts: list[str] = []
    for c in node.children:
        if budget[0] <= 0:
            parts.append("...")
            break
        parts.append(_compact(c, budget))
    return f"{head}({', '.join(parts)})"


def _expand_subtrees(node: NodeDef, trees: dict[str, NodeDef], depth: int = 0) -> NodeDef:
    """A SubTree node gets the subtree's root as its child (path p/0), so node ids run through it."""
    if node.type_name == "SubTree" and node.subtree_id in trees and depth < 8:
        sub = trees[node.subtree_id]
        return NodeDef(node.type_name, node.attrs, node.line, node.path,
                       [_expand_subtrees(_rebase(sub, node.path + "/0"), trees, depth + 1)], node.name,
                       node.explicit_kind, node.subtree_id)
    node.children = [_expand_subtrees(c, trees, depth) for c in node.children]
    return node


def _rebase(node: NodeDef, path: str) -> NodeDef:
    return NodeDef(node.type_name, dict(node.attrs), node.line, path,
                   [_rebase(c, f"{path}/{i}") for i, c in enumerate(node.children)], node.name,
                   node.explicit_kind, node.subtree_id)


def parse_tree(xml: str) -> _Tree | None:
    """The tree a robot runs, indexed by node id; None when the XML does not parse (the context says so)."""
    try:
        doc = parse_document(xml)
    except BTError:
        return None
    trees = {tid: t.root for tid, t in doc.trees.items()}
    root = _expand_subtrees(trees[doc.main_tree_id], trees)
    nodes = {n.path: n for n in root.walk()}
    leaves = [n.path for n in root.walk() if not n.children and cv.is_action_node(n.type_name, n.explicit_kind)]
    return _Tree(nodes, leaves, _compact(root, [MAX_TREE_LEAVES]))


# ---------------------------------------------------------------- names

_ABS_PLATE_RE = re.compile(r"\bplate_(blue|green)_(\d)\b")
_ABS_BASKET_RE = re.compile(r"\bbasket_(blue|green)\b")


def relative_text(text: str, team: str) -> str:
    """Absolute names in a reason ("not at plate_blue_2") -> the team-relative ones the trees use (plate_2)."""
    text = _ABS_PLATE_RE.sub(lambda m: ("" if m.group(1) == team else "opponent_") + f"plate_{m.group(2)}", text)
    return _ABS_BASKET_RE.sub(lambda m: "basket" if m.group(1) == team else "opponent_basket", text)


def _places(team: str) -> list[tuple[str, float, float]]:
    f = load_field()
    names = [n for n in f.relative_place_names() if n != "home"]  # home is plate_5: one name per spot
    return [(n, *f.position(n, team)) for n in names]  # type: ignore[arg-type]


def nearest_place(x_m: float, y_m: float, team: str) -> str:
    return min(_places(team), key=lambda p: math.hypot(p[1] - x_m, p[2] - y_m))[0]


def _param_target(params: dict, team: str) -> str | None:
    for key in cv.PARAM_TARGET_KEYS:
        if key in params:
            return relative_text(str(params[key]), team)
    return None


def start_pose(robot: str, team: str) -> tuple[float, float, float]:
    """Where a robot of ours starts (field.json), the origin of its dead reckoning."""
    f = load_field()
    spec = f.raw["robots"][robot]
    x, y = f.plates[f.plate_name(team, int(spec["start_plate"]))]  # type: ignore[arg-type]
    yaw = float(spec["start_yaw_rad"])
    if team != "blue":  # field.json gives the blue side's yaw: mirror about x = 1
        yaw = math.atan2(math.sin(yaw), -math.cos(yaw))
    return x, y, yaw


def _dead_reckon(pose: tuple[float, float, float], odom: WheelOdometry) -> tuple[float, float, float]:
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    yaw += odom.dyaw_rad
    return x + c * odom.dx_m - s * odom.dy_m, y + s * odom.dx_m + c * odom.dy_m, math.atan2(math.sin(yaw), math.cos(yaw))


def _s(state: QAState, t_ns: int) -> float:
    return round((t_ns - state.start_ns) / NS_PER_S, 1)


# ---------------------------------------------------------------- the fold

class QAContextBuilder:
    """Consumer (consumers.Consumer) keeping the facts QA contexts are made of; ``snapshot`` reads them."""

    name = "qa.context"
    derived_topics: tuple[str, ...] = ()

    def initial(self, run: RunStarted | None = None) -> QAState:
        return QAState(team=run.team if run is not None else "blue", start_ns=run.t_ns if run is not None else 0)

    def step(self, state: QAState, record: Record) -> tuple[QAState, list]:
        ev = record.event
        state.seq += 1
        state.last_ns = max(state.last_ns, record.log_time_ns)
        if isinstance(ev, NodeTransitioned):
            if ev.robot in state.robots:
                self._transition(state, state.robots[ev.robot], ev)
        elif isinstance(ev, ElementChanged):
            self._element(state, ev)
        elif isinstance(ev, PoseEstimated):
            robot = record.robot
            if robot in state.robots and state.poses(record.topic, record.log_time_ns):
                r = state.robots[robot]
                x, y, _ = ev.xy_yaw()
                t = ev.stamp_ns()
                if r.pose is not None and r.last_pose_ns is not None and t > r.last_pose_ns:
                    speed = math.hypot(x - r.pose[0], y - r.pose[1]) / ((t - r.last_pose_ns) / NS_PER_S)
                    if speed > MOVING_MPS:
                        r.moving_ns = t
                r.pose, r.last_pose_ns = (x, y), t
        elif isinstance(ev, ActionOutcome):
            self._action(state, ev)
        elif isinstance(ev, WheelOdometry):
            r = state.robots.get(ev.robot)
            if r is not None and r.pose is None:
                r.odom = _dead_reckon(r.odom if r.odom is not None else start_pose(ev.robot, state.team), ev)
                if math.hypot(ev.vx_mps, ev.vy_mps) > MOVING_MPS:
                    r.moving_ns = ev.t_ns
        elif isinstance(ev, ScoreChanged):
            state.scores[ev.team] = (ev.total, dict(ev.breakdown))
        elif isinstance(ev, CollisionDetected):
            self._collision(state, ev)
        elif isinstance(ev, CameraDetections):
            for m in ev.markers:
                if m.robot in state.opponents:
                    o = state.opponents[m.robot]
                    o.seen += 1
                    o.pose = (m.x_m, m.y_m, ev.frame_t_ns)
        elif isinstance(ev, TreeGenerated):
            if ev.robot in state.robots:  # a new tree: its nodes start afresh; what the robot did stays
                r = state.robots[ev.robot]
                r.tree, r.status, r.ran, r.running_since, r.root_status = parse_tree(ev.xml), {}, set(), {}, None
        elif isinstance(ev, MatchEnded):
            state.ended = True
        elif isinstance(ev, RunStarted):
            state.team, state.start_ns = ev.team, ev.t_ns
        return state, []

    # -- fold steps --------------------------------------------------------------------------------
    def _transition(self, s: QAState, r: _RobotState, ev: NodeTransitioned) -> None:
        node = r.tree.nodes.get(ev.node_id) if r.tree is not None else None
        type_name = node.type_name if node is not None else ev.node_type  # the runtime logs the type there
        r.status[ev.node_id] = ev.status
        if ev.status in ("RUNNING", "SUCCESS", "FAILURE"):
            r.ran.add(ev.node_id)
            if ev.node_id == "0":
                r.root_status = ev.status
        if ev.status == "RUNNING" and ev.previous != "RUNNING":
            r.running_since[ev.node_id] = ev.t_ns
        if not cv.is_action_node(type_name, node.explicit_kind if node is not None else None):
            return
        if ev.status == "SUCCESS":
            r.succeeded += 1
        elif ev.status == "FAILURE":
            r.failed += 1
            reason = ev.reason
            if reason is None and r.action_failure is not None \
                    and ev.t_ns - r.action_failure[0] <= FAILURE_REASON_WINDOW_NS:
                reason = r.action_failure[1]
            target = _key_value(node) if node is not None else None
            r.failures.append(Failure(type_name, target, _s(s, ev.t_ns), relative_text(reason or "unknown", s.team)))
            del r.failures[:-MAX_FAILURES]

    def _element(self, s: QAState, ev: ElementChanged) -> None:
        who = ev.robot or ev.holder
        if ev.holder is not None:
            s.holder[ev.element_id] = ev.holder
        else:
            s.holder.pop(ev.element_id, None)
        s.on_plates.pop(ev.element_id, None)
        s.on_cakes.pop(ev.element_id, None)
        r = s.robots.get(who) if who is not None else None
        if ev.change in cv.TAKEN:
            if r is not None and ev.kind == "cherry" and (ev.place or "").startswith("support_"):
                r.cherries_collected += 1
            opp_prefix = f"plate_{other_team(s.team)}_"  # type: ignore[arg-type]
            if r is not None and ev.kind == "layer" and (ev.place or "").startswith(opp_prefix):
                r.steals.add(ev.t_ns)
        elif ev.change in cv.PLACED and ev.kind == "layer" and (ev.place or "").startswith("plate_"):
            s.on_plates[ev.element_id] = (ev.place or "", ev.x_m, ev.y_m, s.seq, who)
        elif ev.change in cv.ON_CAKE and ev.kind == "cherry" and (ev.place or "").startswith("plate_"):
            s.on_cakes[ev.element_id] = (ev.place or "", ev.x_m, ev.y_m)
        elif ev.change in cv.IN_BASKET:
            team = (ev.place or "").rsplit("_", 1)[-1]
            if team in s.basket:
                s.basket[team] += 1
            if r is not None:
                r.cherries_in_basket += 1

    def _action(self, s: QAState, ev: ActionOutcome) -> None:
        r = s.robots.get(ev.robot)
        if r is None:
            return
        if ev.phase == "started":
            r.mechanism = (ev.action, dict(ev.params), ev.t_ns)
        else:
            r.mechanism = None
        if ev.phase == "failed":
            r.action_failure = (ev.t_ns, ev.reason or "unknown")
            if r.tree is None:  # no tree to blame: the mechanism's failure is the robot's
                r.failed += 1
                node = cv.ACTION_NODE.get(ev.action, ev.action)
                target = _param_target(ev.params, s.team) or cv.IMPLICIT_TARGET.get(node)
                r.failures.append(Failure(node, target, _s(s, ev.t_ns),
                                          relative_text(ev.reason or "unknown", s.team)))
                del r.failures[:-MAX_FAILURES]
        elif ev.phase == "succeeded":
            if r.tree is None:
                r.succeeded += 1
            if ev.action == cv.ACTION_FUNNY:
                r.funny = True
            elif ev.action == cv.ACTION_ANNOUNCE:
                r.estimate = cv.announced_value(ev.reason, ev.params)

    def _collision(self, s: QAState, ev: CollisionDetected) -> None:
        r = s.robots.get(ev.robot)
        if r is None:
            return
        r.collisions += 1
        r.last_collision = (ev.other, ev.t_ns)
        if ev.other in s.opponents:
            s.opponents[ev.other].collisions += 1

    # -- read out ----------------------------------------------------------------------------------
    def snapshot(self, s: QAState, robot: str | None = None, at_ns: int | None = None) -> QAContext:
        """The facts now (or as of at_ns, the time written in the context) for one robot or the team."""
        if robot is not None and robot not in s.robots:
            raise UnknownRobotError(f"no QA context for robot {robot!r}; ours: {', '.join(s.robots)}")
        t_ns = at_ns if at_ns is not None else s.last_ns
        plates = _plate_cakes(s)
        cakes = [(c.by, c.layers == LEGENDARY_RECIPE) for c in plates]
        names = [robot] if robot is not None else list(OUR_ROBOTS)
        robots = tuple(self._robot_facts(s, n, cakes, robot is not None, at_ns) for n in names)
        ours = s.scores.get(s.team, (0, {}))
        theirs = s.scores.get(other_team(s.team), (0, {}))  # type: ignore[arg-type]
        team = None
        if robot is None:
            everyone = tuple(self._robot_facts(s, n, cakes, False, at_ns) for n in OUR_ROBOTS)
            estimates = [r.estimate for r in everyone if r.estimate is not None]
            team = TeamFacts(
                sorted_cakes=sum(r.sorted_cakes for r in everyone),
                unsorted_cakes=sum(r.unsorted_cakes for r in everyone),
                cherries_collected=sum(r.cherries_collected for r in everyone),
                cherries_in_basket=s.basket.get(s.team, 0),
                cakes_stolen=sum(r.cakes_stolen for r in everyone),
                at_base=all(r.at_base for r in everyone), funny_action=any(r.funny_action for r in everyone),
                estimate=estimates[-1] if estimates else None)
        opponents = tuple(self._opponent_facts(s, o) for o in OPPONENTS if s.opponents[o].seen
                          or s.opponents[o].collisions)
        return QAContext(_s(s, t_ns), s.team, s.ended, ours[0], theirs[0],
                         {k: int(ours[1].get(k, 0)) for k in SCORE_KEYS}, robots, opponents, robot, team,
                         tuple(plates))

    def _robot_facts(self, s: QAState, name: str, cakes: list[tuple[str | None, bool]], with_tree: bool,
                     at_ns: int | None = None) -> RobotFacts:
        r = s.robots[name]
        held = [e for e, h in s.holder.items() if h == name]
        layers = {c: sum(1 for e in held if cv.layer_color(e) == c) for c in COLORS}
        cherries = sum(1 for e in held if e.startswith("cherry"))
        x = y = place = None
        at_base = False
        pose = r.pose if r.pose is not None else (r.odom[:2] if r.odom is not None else None)
        if pose is not None:
            place = nearest_place(pose[0], pose[1], s.team)
            at_base = in_home_zone(load_field(), s.team, pose[0], pose[1])
            if with_tree:  # robot contexts give coordinates too, rounded as written
                x, y = round(pose[0], 2), round(pose[1], 2)
        now, nxt = _now_and_next(s, r)
        if r.tree is None and r.mechanism is not None:
            act, params, since = r.mechanism
            node = cv.ACTION_NODE.get(act, act)
            now = ActionRef(node, _param_target(params, s.team) or cv.IMPLICIT_TARGET.get(node), _s(s, since))
        elif r.tree is None and r.moving_ns is not None and (at_ns if at_ns is not None else s.last_ns) \
                - r.moving_ns <= MOVING_RECENT_NS:
            now = ActionRef("GoTo", None, None)  # driving somewhere: a log without a tree does not say where
        status = (r.root_status or ("RUNNING" if r.ran else "not_started")).lower()
        if r.tree is None:
            status = "no_tree"
        last = r.last_collision
        return RobotFacts(
            name=name, tree=r.tree.compact if with_tree and r.tree is not None else None,
            tree_status=status, succeeded=r.succeeded, failed=r.failed, x_m=x, y_m=y, place=place,
            layers=layers, cherries=cherries, now=now, next=nxt, failures=tuple(r.failures),
            sorted_cakes=sum(1 for who, legendary in cakes if who == name and legendary),
            unsorted_cakes=sum(1 for who, legendary in cakes if who == name and not legendary),
            cherries_collected=r.cherries_collected, cherries_in_basket=r.cherries_in_basket,
            cakes_stolen=len(r.steals), at_base=at_base, funny_action=r.funny, estimate=r.estimate,
            collisions=r.collisions, last_collision=last[0] if last else None,
            last_collision_s=_s(s, last[1]) if last else None)

    def _opponent_facts(self, s: QAState, name: str) -> OpponentFacts:
        o = s.opponents[name]
        if o.pose is None:
            return OpponentFacts(name, o.seen, collisions=o.collisions)
        x, y, t = o.pose
        return OpponentFacts(name, o.seen, nearest_place(x, y, s.team), _s(s, t), o.collisions)


def _plate_cakes(s: QAState) -> list[PlateCake]:
    """Cakes standing on our plates, by plate, each in the order its first layer was put down."""
    by_plate: dict[str, list[tuple[str, tuple[str, float, float, int, str | None]]]] = {}
    for el, rest in s.on_plates.items():
        if rest[0].startswith(f"plate_{s.team}_"):
            by_plate.setdefault(rest[0], []).append((el, rest))
    out: list[PlateCake] = []
    for plate in sorted(by_plate):
        clusters: list[list[tuple[str, tuple[str, float, float, int, str | None]]]] = []
        for el, rest in sorted(by_plate[plate], key=lambda e: e[1][3]):
            for c in clusters:
                if math.hypot(c[0][1][1] - rest[1], c[0][1][2] - rest[2]) <= cv.SAME_CAKE_RADIUS_M:
                    c.append((el, rest))
                    break
            else:
                clusters.append([(el, rest)])
        for c in clusters:
            x, y = c[0][1][1], c[0][1][2]
            cherry = any(p == plate and math.hypot(cx - x, cy - y) <= cv.SAME_CAKE_RADIUS_M
                         for p, cx, cy in s.on_cakes.values())
            colors = tuple(cv.layer_color(el) or "unknown" for el, _ in c)
            out.append(PlateCake(relative_text(plate, s.team), colors, cherry, c[-1][1][4]))
    return out


def _now_and_next(s: QAState, r: _RobotState) -> tuple[ActionRef | None, ActionRef | None]:
    if r.tree is None or r.root_status in ("SUCCESS", "FAILURE"):
        return None, None
    tree = r.tree
    running = [n for n in tree.leaves if r.status.get(n) == "RUNNING"]
    now_id = max(running, key=lambda n: r.running_since.get(n, 0)) if running else None
    now = None
    if now_id is not None:
        node = tree.nodes[now_id]
        now = ActionRef(node.type_name, _key_value(node), _s(s, r.running_since.get(now_id, s.start_ns)))
    if now_id is not None:
        start = tree.leaves.index(now_id) + 1
    else:
        ran = [i for i, n in enumerate(tree.leaves) if n in r.ran]
        start = max(ran) + 1 if ran else 0
    for n in tree.leaves[start:]:
        if n in r.ran:
            continue
        ancestors = ["/".join(n.split("/")[:k]) for k in range(1, n.count("/") + 1)]
        if any(r.status.get(a) in ("SUCCESS", "FAILURE") for a in ancestors):
            continue  # its Sequence or Fallback is already over: it will not run
        node = tree.nodes[n]
        return now, ActionRef(node.type_name, _key_value(node))
    return now, None


def context_topics(available: set[str]) -> list[str]:
    """The topics a QA context is folded from, of those a log has; odometry only where a robot has no pose
    estimate."""
    fixed = [RunStarted.TOPIC, MatchEnded.TOPIC, ScoreChanged.TOPIC, ElementChanged.TOPIC, CameraDetections.TOPIC]
    per_robot = [TreeGenerated.TOPIC, NodeTransitioned.TOPIC, ActionOutcome.TOPIC, CollisionDetected.TOPIC]
    topics = fixed + [t.format(robot=r) for t in per_robot for r in ROBOTS]
    for r in OUR_ROBOTS:
        pose = PoseEstimated.TOPIC.format(robot=r)
        topics.append(pose if pose in available else WheelOdometry.TOPIC.format(robot=r))
    return [t for t in topics if t in available]


def build_context(records: Iterable[Record], robot: str | None = None, at_ns: int | None = None) -> QAContext:
    """Fold the records up to at_ns (default: all of them) and read the context for a robot or the team."""
    builder = QAContextBuilder()
    state: QAState | None = None
    for record in records:
        if at_ns is not None and record.log_time_ns > at_ns:
            break
        if state is None:
            run = record.event if isinstance(record.event, RunStarted) else None
            state = builder.initial(run)
        state, _ = builder.step(state, record)
    if state is None:
        state = builder.initial(None)
    return builder.snapshot(state, robot, at_ns)


def contexts_at(records: Iterable[Record], times_ns: Iterable[int],
                robots: Iterable[str | None] = (None, *OUR_ROBOTS)) -> dict[tuple[str | None, int], QAContext]:
    """Contexts at many times in one fold (the dataset samples a match this way)."""
    wanted = sorted(set(times_ns))
    who = list(robots)
    builder = QAContextBuilder()
    state = builder.initial(None)
    out: dict[tuple[str | None, int], QAContext] = {}
    k = 0
    for record in records:
        while k < len(wanted) and record.log_time_ns > wanted[k]:
            out.update({(r, wanted[k]): builder.snapshot(state, r, wanted[k]) for r in who})
            k += 1
        state, _ = builder.step(state, record)
    for t in wanted[k:]:
        out.update({(r, t): builder.snapshot(state, r, t) for r in who})
    return out
