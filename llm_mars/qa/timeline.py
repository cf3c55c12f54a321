"""The match as a timeline: one fold over a log's records, then any question at any time.

The QA context (context.py) is a snapshot at one time for one robot. A question such as "when did we
first score?" or "how many stacks did the opponents take by 30 s?" needs the events themselves, so
``fold_timeline`` keeps them, typed and in log order, and the query executor (queries.py) filters them
by time. Everything here is what the log holds: elements, actions, collisions, scores, tree
transitions and the recorded poses; nothing is inferred from the world model.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable

from ..msgs.base import NS_PER_S, OUR_ROBOTS
from ..msgs.bt import NodeTransitioned, TreeGenerated
from ..msgs.foxglove import PoseEstimated, TruthPose
from ..msgs.run import MatchEnded, RunStarted, ScoreChanged
from ..msgs.world import ActionOutcome, CollisionDetected, ElementChanged
from ..record import Record
from .conventions import is_action_node

POSE_STEP_NS = NS_PER_S // 10  # pose samples kept: one a tick is as fine as any question asks


@dataclass(frozen=True)
class Pose:
    t_ns: int
    x_m: float
    y_m: float


@dataclass
class Timeline:
    """The typed events of one match, each list in log order."""

    team: str = "blue"
    opponents: str = ""
    start_ns: int = 0
    last_ns: int = 0  # the last record's time: a question past it asks about what was never recorded
    ended_ns: int | None = None
    end_reason: str | None = None
    scores: list[ScoreChanged] = field(default_factory=list)
    final: MatchEnded | None = None
    elements: list[ElementChanged] = field(default_factory=list)
    actions: list[ActionOutcome] = field(default_factory=list)
    collisions: list[CollisionDetected] = field(default_factory=list)
    transitions: dict[str, list[NodeTransitioned]] = field(default_factory=dict)
    roots: dict[str, str] = field(default_factory=dict)  # robot -> the root node's id of its tree
    trees: dict[str, list[TreeGenerated]] = field(default_factory=dict)
    poses: dict[str, list[Pose]] = field(default_factory=dict)  # the recorded true pose, thinned
    estimates: dict[str, list[Pose]] = field(default_factory=dict)  # the robots' own estimates, thinned
    robots: set[str] = field(default_factory=set)  # every robot the log names

    @property
    def their_team(self) -> str:
        return "green" if self.team == "blue" else "blue"

    @property
    def end_ns(self) -> int:
        return self.ended_ns if self.ended_ns is not None else self.last_ns


def _root_id(tr: NodeTransitioned, roots: dict[str, str]) -> None:
    # The first node a tree ticks is its root; its id is the shortest path-like id of the tree.
    known = roots.get(tr.robot)
    if known is None or (len(tr.node_id) < len(known) and known.startswith(tr.node_id)):
        roots[tr.robot] = tr.node_id


def _add_pose(poses: dict[str, list[Pose]], robot: str, t_ns: int, x: float, y: float) -> None:
    seq = poses.setdefault(robot, [])
    if seq and t_ns - seq[-1].t_ns < POSE_STEP_NS:
        seq[-1] = Pose(seq[-1].t_ns, x, y) if t_ns == seq[-1].t_ns else seq[-1]
        return
    seq.append(Pose(t_ns, x, y))


def fold_timeline(records: Iterable[Record]) -> Timeline:
    """The timeline of a match from its records (any order of topics; log order within the stream)."""
    tl = Timeline()
    for rec in records:
        e = rec.event
        tl.last_ns = max(tl.last_ns, rec.log_time_ns)
        if isinstance(e, RunStarted):
            tl.team, tl.opponents, tl.start_ns = e.team, e.opponents, e.t_ns
        elif isinstance(e, ScoreChanged):
            tl.scores.append(e)
        elif isinstance(e, MatchEnded):
            tl.final, tl.ended_ns, tl.end_reason = e, e.t_ns, e.reason
        elif isinstance(e, ElementChanged):
            tl.elements.append(e)
        elif isinstance(e, ActionOutcome):
            tl.actions.append(e)
        elif isinstance(e, CollisionDetected):
            tl.collisions.append(e)
        elif isinstance(e, NodeTransitioned):
            tl.transitions.setdefault(e.robot, []).append(e)
            _root_id(e, tl.roots)
        elif isinstance(e, TreeGenerated):
            tl.trees.setdefault(e.robot, []).append(e)
        elif isinstance(e, (TruthPose, PoseEstimated)):
            p = e.pose.position
            poses = tl.poses if isinstance(e, TruthPose) else tl.estimates
            _add_pose(poses, rec.topic.split("/")[-2], rec.log_time_ns, p.x, p.y)
        robot = getattr(e, "robot", None)
        if robot:
            tl.robots.add(robot)
    tl.robots |= set(OUR_ROBOTS)
    return tl


def timeline_topics(available: set[str], poses: Iterable[str] | None = None) -> list[str]:
    """The topics the timeline is folded from, of those a log has. ``poses``: the robots whose recorded
    poses are read too; they are most of a log's messages, and only questions of place need them."""
    fixed = [RunStarted.TOPIC, MatchEnded.TOPIC, ScoreChanged.TOPIC, ElementChanged.TOPIC]
    per_robot = [TreeGenerated.TOPIC, NodeTransitioned.TOPIC, ActionOutcome.TOPIC, CollisionDetected.TOPIC]
    robots = {t.split("/")[1] for t in available if t.count("/") >= 2 and not t.startswith("/truth/")}
    robots |= {t.split("/")[2] for t in available if t.startswith("/truth/")}
    topics = fixed + [t.format(robot=r) for t in per_robot for r in sorted(robots)]
    topics += [TruthPose.TOPIC.format(robot=r) for r in sorted(poses or ())]
    return [t for t in topics if t in available]


def running_action(tl: Timeline, robot: str, at_ns: int) -> NodeTransitioned | None:
    """The action leaf the robot's tree was running at a time (the latest to start and not yet end)."""
    running: dict[str, NodeTransitioned] = {}
    for tr in tl.transitions.get(robot, []):
        if tr.t_ns > at_ns:
            break
        if not is_action_node(tr.node_type):
            continue
        if tr.status == "RUNNING":
            running[tr.node_id] = tr
        else:
            running.pop(tr.node_id, None)
    if not running:
        return None
    return max(running.values(), key=lambda tr: tr.t_ns)


def tree_status(tl: Timeline, robot: str, at_ns: int) -> str:
    """"no_tree", "not_started", "running", "success" or "failure": the root's last status by then."""
    if robot not in tl.trees or not any(t.t_ns <= at_ns for t in tl.trees[robot]):
        return "no_tree"
    root = tl.roots.get(robot)
    status = "not_started"
    for tr in tl.transitions.get(robot, []):
        if tr.t_ns > at_ns:
            break
        if tr.node_id == root and tr.status != "IDLE":  # a finished tree is reset to IDLE in the same tick
            status = {"RUNNING": "running", "SUCCESS": "success", "FAILURE": "failure"}.get(tr.status, status)
    return status


def pose_at(seq: list[Pose], at_ns: int) -> Pose | None:
    """The last pose recorded at or before a time."""
    found = None
    for p in seq:
        if p.t_ns > at_ns:
            break
        found = p
    return found
