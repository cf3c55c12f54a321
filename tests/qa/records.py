"""A tiny hand-written match for QA tests: every fact in it is known by construction."""
from __future__ import annotations

from llm_mars.msgs import CameraDetections, MarkerDetection, MatchEnded, ScoreChanged
from llm_mars.record import Record
from tests.match_builder import Match

S = 1_000_000_000
TREE = ('<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>'
        '<CollectCherries support="support_north"/><FillBasket/>'
        '<Fallback><TakeStack stack="stack_brown_1"/><TakeStack stack="stack_brown_2"/></Fallback>'
        '<PlaceCake plate="plate_2"/><ReturnHome/></Sequence></BehaviorTree></root>')
O = "orange_shogun"


def hand_match() -> list[Record]:
    """orange_shogun collects 4 cherries at support_north (3 s), puts 3 in the basket (6 s), fails on
    stack_brown_1 (9 s, "stack_brown_1 is empty"), takes stack_brown_2 (12 s) and is placing a cake on
    plate_2 from 14 s; it bumps opponent_1 at 7 s. black_samurai has no tree and only gets odometry-free
    silence. Score: 5 (basket present) then 13 at 6 s."""
    m = Match(opponents="patrol", run_id="hand").tree(0, O, TREE)
    m.add(ScoreChanged(t_ns=0, team="blue", total=5, breakdown={"basket": 5}))
    m.node(0.1, O, "0", "Sequence", "IDLE", "RUNNING")
    m.node(0.1, O, "0/0", "CollectCherries", "IDLE", "RUNNING")
    # The estimate, not the truth, must reach the context.
    m.estimate(1.0, O, 0.5, 2.5).pose(1.0, O, 0.1, 0.1)
    m.estimate(2.0, O, 0.79, 2.84).pose(2.0, O, 0.1, 0.1)
    for k in range(4):
        m.element(3, f"cherry_north_{k}", "taken", "support_north", O, O, x=0.8, y=2.85)
    m.node(3.1, O, "0/0", "CollectCherries", "RUNNING", "SUCCESS")
    m.node(3.1, O, "0/1", "FillBasket", "IDLE", "RUNNING")
    m.estimate(5.0, O, 0.23, 2.79)
    for k in range(3):
        m.element(6, f"cherry_north_{k}", "in_basket", "basket_blue", None, O, x=0.225, y=3.05)
    m.add(ScoreChanged(t_ns=6 * S, team="blue", total=13, breakdown={"basket": 13}))
    m.node(6.1, O, "0/1", "FillBasket", "RUNNING", "SUCCESS")
    m.node(6.1, O, "0/2", "Fallback", "IDLE", "RUNNING")
    m.node(6.1, O, "0/2/0", "TakeStack", "IDLE", "RUNNING")
    m.collision(7, O, "opponent_1", x=0.5, y=1.5).collision(7, "opponent_1", O, x=0.5, y=1.5)
    m.add(CameraDetections(t_ns=8 * S, frame_t_ns=int(7.9 * S), cakes=[],
                           markers=[MarkerDetection(marker_id=6, robot="opponent_1", x_m=1.0, y_m=1.52, yaw_rad=0.0)]))
    m.estimate(8.5, O, 0.72, 1.13)
    m.action(9, O, "take_stack", "failed", "stack_brown_1 is empty", stack="stack_brown_1")
    m.node(9.1, O, "0/2/0", "TakeStack", "RUNNING", "FAILURE")  # no reason: the action's is used
    m.node(9.1, O, "0/2/1", "TakeStack", "IDLE", "RUNNING")
    m.estimate(11.0, O, 1.27, 1.12)
    for k in range(3):
        m.element(12, f"layer_brown_2_{k}", "taken", "stack_brown_2", O, O, x=1.275, y=1.125)
    m.node(12.1, O, "0/2/1", "TakeStack", "RUNNING", "SUCCESS")
    m.node(12.1, O, "0/2", "Fallback", "RUNNING", "SUCCESS")
    m.node(14.0, O, "0/3", "PlaceCake", "IDLE", "RUNNING")
    m.estimate(15.0, O, 1.7, 0.3)
    m.add(MatchEnded(t_ns=16 * S, reason="stopped", scores={"blue": 13}, breakdown={"blue": {"basket": 13}}))
    return sorted(m.records, key=lambda r: r.log_time_ns)


def write_hand_log(path):  # type: ignore[no-untyped-def]
    """hand_match() written as an MCAP log at ``path`` (returned)."""
    from llm_mars.log.writer import LogWriter

    with LogWriter(path) as w:
        for r in hand_match():
            w.write(r.event, r.robot)
    return path
