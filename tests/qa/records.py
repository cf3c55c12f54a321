"""A tiny hand-written match for QA tests: every fact in it is known by construction."""
from __future__ import annotations

from llm_mars.msgs import (
    ActionOutcome, CameraDetections, CollisionDetected, ElementChanged, MarkerDetection, MatchEnded, NodeTransitioned,
    Pose, PoseEstimated, RunStarted, ScoreChanged, Timestamp, TreeGenerated, TruthPose,
)
from llm_mars.record import ListSink, Record

S = 1_000_000_000
TREE = ('<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>'
        '<CollectCherries support="support_north"/><FillBasket/>'
        '<Fallback><TakeStack stack="stack_brown_1"/><TakeStack stack="stack_brown_2"/></Fallback>'
        '<PlaceCake plate="plate_2"/><ReturnHome/></Sequence></BehaviorTree></root>')


def _nt(sink: ListSink, t_s: float, node_id: str, name: str, prev: str, status: str, reason: str | None = None) -> None:
    sink.write(NodeTransitioned(t_ns=int(t_s * S), robot="orange_shogun", node_id=node_id, node_name=name,
                                node_type=name, previous=prev, status=status, reason=reason))  # type: ignore[arg-type]


def _pose(sink: ListSink, t_s: float, x: float, y: float, truth: tuple[float, float] | None = None) -> None:
    ts = Timestamp.from_ns(int(t_s * S))
    sink.write(PoseEstimated(timestamp=ts, frame_id="field", pose=Pose.planar(x, y, 0.0)), "orange_shogun")
    if truth is not None:
        sink.write(TruthPose(timestamp=ts, frame_id="field", pose=Pose.planar(*truth, 0.0)), "orange_shogun")


def hand_match() -> list[Record]:
    """orange_shogun collects 4 cherries at support_north (3 s), puts 3 in the basket (6 s), fails on
    stack_brown_1 (9 s, "stack_brown_1 is empty"), takes stack_brown_2 (12 s) and is placing a cake on
    plate_2 from 14 s; it bumps opponent_1 at 7 s. black_samurai has no tree and only gets odometry-free
    silence. Score: 5 (basket present) then 13 at 6 s."""
    sink = ListSink()
    sink.write(RunStarted(t_ns=0, run_id="hand", seed=1, team="blue", opponents="patrol", config={},
                          package_version="0"))
    sink.write(TreeGenerated(t_ns=0, robot="orange_shogun", command_id=1, xml=TREE, model_id="hand", base_hash="",
                             adapter_id="", adapter_hash="", decoding={}))
    sink.write(ScoreChanged(t_ns=0, team="blue", total=5, breakdown={"basket": 5}))
    _nt(sink, 0.1, "0", "Sequence", "IDLE", "RUNNING")
    _nt(sink, 0.1, "0/0", "CollectCherries", "IDLE", "RUNNING")
    _pose(sink, 1.0, 0.5, 2.5, truth=(0.1, 0.1))  # the estimate, not the truth, must reach the context
    _pose(sink, 2.0, 0.79, 2.84, truth=(0.1, 0.1))
    for k in range(4):
        sink.write(ElementChanged(t_ns=3 * S, element_id=f"cherry_north_{k}", kind="cherry", change="taken",
                                  place="support_north", holder="orange_shogun", x_m=0.8, y_m=2.85,
                                  robot="orange_shogun"))
    _nt(sink, 3.1, "0/0", "CollectCherries", "RUNNING", "SUCCESS")
    _nt(sink, 3.1, "0/1", "FillBasket", "IDLE", "RUNNING")
    _pose(sink, 5.0, 0.23, 2.79)
    for k in range(3):
        sink.write(ElementChanged(t_ns=6 * S, element_id=f"cherry_north_{k}", kind="cherry", change="in_basket",
                                  place="basket_blue", holder=None, x_m=0.225, y_m=3.05, robot="orange_shogun"))
    sink.write(ScoreChanged(t_ns=6 * S, team="blue", total=13, breakdown={"basket": 13}))
    _nt(sink, 6.1, "0/1", "FillBasket", "RUNNING", "SUCCESS")
    _nt(sink, 6.1, "0/2", "Fallback", "IDLE", "RUNNING")
    _nt(sink, 6.1, "0/2/0", "TakeStack", "IDLE", "RUNNING")
    for a, b in (("orange_shogun", "opponent_1"), ("opponent_1", "orange_shogun")):
        sink.write(CollisionDetected(t_ns=7 * S, robot=a, other=b, x_m=0.5, y_m=1.5))
    sink.write(CameraDetections(t_ns=8 * S, frame_t_ns=int(7.9 * S), cakes=[],
                                markers=[MarkerDetection(marker_id=6, robot="opponent_1", x_m=1.0, y_m=1.52,
                                                         yaw_rad=0.0)]))
    _pose(sink, 8.5, 0.72, 1.13)
    sink.write(ActionOutcome(t_ns=9 * S, robot="orange_shogun", action="take_stack", phase="failed",
                             reason="stack_brown_1 is empty", params={"stack": "stack_brown_1"}))
    _nt(sink, 9.1, "0/2/0", "TakeStack", "RUNNING", "FAILURE")  # no reason: the action's is used
    _nt(sink, 9.1, "0/2/1", "TakeStack", "IDLE", "RUNNING")
    _pose(sink, 11.0, 1.27, 1.12)
    for k in range(3):
        sink.write(ElementChanged(t_ns=12 * S, element_id=f"layer_brown_2_{k}", kind="layer", change="taken",
                                  place="stack_brown_2", holder="orange_shogun", x_m=1.275, y_m=1.125,
                                  robot="orange_shogun"))
    _nt(sink, 12.1, "0/2/1", "TakeStack", "RUNNING", "SUCCESS")
    _nt(sink, 12.1, "0/2", "Fallback", "RUNNING", "SUCCESS")
    _nt(sink, 14.0, "0/3", "PlaceCake", "IDLE", "RUNNING")
    _pose(sink, 15.0, 1.7, 0.3)
    sink.write(MatchEnded(t_ns=16 * S, reason="stopped", scores={"blue": 13}, breakdown={"blue": {"basket": 13}}))
    return sorted(sink.records, key=lambda r: r.log_time_ns)


def write_hand_log(path):  # type: ignore[no-untyped-def]
    """hand_match() written as an MCAP log at ``path`` (returned)."""
    from llm_mars.log.writer import LogWriter

    with LogWriter(path) as w:
        for r in hand_match():
            w.write(r.event, r.robot)
    return path
