"""A match's records built by hand, one event at a time, for tests whose every fact is known by
construction (the QA ground truth's, the typed answerer's, the QA context's). Times are in seconds."""
from __future__ import annotations

from llm_mars.msgs.base import NS_PER_S
from llm_mars.msgs.bt import NodeTransitioned, TreeGenerated
from llm_mars.msgs.foxglove import Pose, PoseEstimated, Timestamp, TruthPose
from llm_mars.msgs.run import MatchEnded, RunStarted, ScoreChanged
from llm_mars.msgs.world import ActionOutcome, CollisionDetected, ElementChanged
from llm_mars.record import Record, make_record

PARTS = ("cake_layers", "legendary", "cake_cherries", "basket", "end_zone", "funny_action", "estimate")


def ns(t_s: float) -> int:
    return int(round(t_s * NS_PER_S))


class Match:
    """Builds a record list the way the simulator logs a match: in time order, one event at a time."""

    def __init__(self, team: str = "blue", opponents: str = "contest", run_id: str = "r") -> None:
        self.team = team
        self.records: list[Record] = []
        self.add(RunStarted(t_ns=0, run_id=run_id, seed=1, team=team, opponents=opponents, config={},
                            package_version="0"))

    def add(self, event, robot: str | None = None) -> Match:
        self.records.append(make_record(event, robot))
        return self

    def score(self, t: float, team: str, **parts: int) -> Match:
        breakdown = {k: parts.get(k, 0) for k in PARTS}
        total = sum(breakdown.values())
        return self.add(ScoreChanged(t_ns=ns(t), team=team, total=total, breakdown=breakdown))

    def end(self, t: float, ours: dict[str, int], theirs: dict[str, int]) -> Match:
        other = "green" if self.team == "blue" else "blue"
        full = {team: {k: parts.get(k, 0) for k in PARTS}
                for team, parts in ((self.team, ours), (other, theirs))}
        scores = {team: sum(parts.values()) for team, parts in full.items()}
        return self.add(MatchEnded(t_ns=ns(t), reason="time_up", scores=scores, breakdown=full))

    def pose(self, t: float, robot: str, x: float, y: float) -> Match:
        stamp = Timestamp.from_ns(ns(t))
        return self.add(TruthPose(timestamp=stamp, frame_id="field", pose=Pose.planar(x, y, 0.0)), robot)

    def estimate(self, t: float, robot: str, x: float, y: float) -> Match:
        stamp = Timestamp.from_ns(ns(t))
        return self.add(PoseEstimated(timestamp=stamp, frame_id="field", pose=Pose.planar(x, y, 0.0)), robot)

    def action(self, t: float, robot: str, action: str, phase: str, reason: str | None = None,
               **params) -> Match:
        return self.add(ActionOutcome(t_ns=ns(t), robot=robot, action=action, phase=phase, reason=reason,
                                      params=params))

    def element(self, t: float, element_id: str, change: str, place: str | None, holder: str | None,
                robot: str, x: float = 0.0, y: float = 0.0) -> Match:
        kind = "layer" if element_id.startswith("layer") else "cherry"
        return self.add(ElementChanged(t_ns=ns(t), element_id=element_id, kind=kind, change=change,
                                       place=place, holder=holder, x_m=x, y_m=y, robot=robot))

    def tree(self, t: float, robot: str, xml: str = "<root/>") -> Match:
        return self.add(TreeGenerated(t_ns=ns(t), robot=robot, command_id=1, xml=xml, model_id="hand",
                                      base_hash="", adapter_id="", adapter_hash="", decoding={}))

    def node(self, t: float, robot: str, node_id: str, node_type: str, previous: str, status: str,
             reason: str | None = None) -> Match:
        return self.add(NodeTransitioned(t_ns=ns(t), robot=robot, node_id=node_id, node_name=node_type,
                                         node_type=node_type, previous=previous, status=status,
                                         reason=reason))

    def collision(self, t: float, robot: str, other: str, x: float = 1.0, y: float = 1.0) -> Match:
        return self.add(CollisionDetected(t_ns=ns(t), robot=robot, other=other, x_m=x, y_m=y))
