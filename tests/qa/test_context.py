from __future__ import annotations

import pytest

from llm_mars.consumers import fold
from llm_mars.llm.program import tokenize_words
from llm_mars.msgs import ActionOutcome, ElementChanged, RunStarted, WheelOdometry
from llm_mars.qa.context import QAContextBuilder, UnknownRobotError, build_context, contexts_at, relative_text
from llm_mars.qa.facts import ActionRef, ContextFormatError, PlateCake, QAContext
from llm_mars.qa.reference import REFERENCE
from llm_mars.synthetic.qa_match import synthetic_match
from llm_mars.record import Record, make_record
from tests.qa.records import S, hand_match


def test_context_counts_holdings_and_results_at_the_end():
    ctx = build_context(hand_match(), "orange_shogun")
    r = ctx.robot("orange_shogun")
    assert (ctx.t_s, ctx.ended, ctx.score, ctx.breakdown["basket"]) == (16.0, True, 13, 13)
    assert (r.cherries, r.layers, r.layer_count) == (1, {"brown": 3, "yellow": 0, "pink": 0}, 3)
    assert (r.cherries_collected, r.cherries_in_basket, r.cakes_stolen) == (4, 3, 0)
    assert (r.succeeded, r.failed, r.collisions, r.last_collision, r.last_collision_s) == (3, 1, 1, "opponent_1", 7.0)


def test_failure_takes_the_action_reason_when_the_node_gives_none():
    r = build_context(hand_match(), "orange_shogun").robot("orange_shogun")
    assert [(f.action, f.target, f.t_s, f.reason) for f in r.failures] == [
        ("TakeStack", "stack_brown_1", 9.1, "stack_brown_1 is empty")]


def test_now_and_next_follow_the_tree_at_a_time():
    records = hand_match()
    at4 = build_context(records, "orange_shogun", 4 * S).robot("orange_shogun")
    assert at4.now == ActionRef("FillBasket", "basket", 3.1)
    assert at4.next == ActionRef("TakeStack", "stack_brown_1")
    at10 = build_context(records, "orange_shogun", 10 * S).robot("orange_shogun")
    assert at10.now == ActionRef("TakeStack", "stack_brown_2", 9.1)
    assert at10.next == ActionRef("PlaceCake", "plate_2")  # the Fallback's other child is not "next"
    end = build_context(records, "orange_shogun").robot("orange_shogun")
    assert (end.now.action, end.next.action) == ("PlaceCake", "ReturnHome")


def test_pose_is_the_estimate_with_the_nearest_place_not_the_truth():
    records = hand_match()
    r = build_context(records, "orange_shogun", 2 * S).robot("orange_shogun")
    assert (r.x_m, r.y_m, r.place) == (0.79, 2.84, "support_north")  # TruthPose said (0.1, 0.1)
    assert build_context(records, "orange_shogun", 9 * S).robot("orange_shogun").place == "stack_brown_1"


def test_team_context_has_both_robots_without_trees_and_team_totals():
    ctx = build_context(hand_match(), None, 7 * S)
    assert [r.name for r in ctx.robots] == ["black_samurai", "orange_shogun"]
    assert all(r.tree is None and r.x_m is None for r in ctx.robots)
    assert ctx.team_facts.cherries_in_basket == 3 and ctx.team_facts.cherries_collected == 4
    assert ctx.robot("black_samurai").tree_status == "no_tree" and ctx.robot("black_samurai").place is None
    assert [o.name for o in ctx.opponents] == ["opponent_1"]  # collided, not yet seen by the camera


def test_opponent_last_seen_from_camera_detections():
    o = build_context(hand_match(), None, 8 * S).opponent("opponent_1")
    assert (o.seen, o.place, o.t_s, o.collisions) == (1, "center", 7.9, 1)


def test_xml_round_trips_and_stays_short():
    for seed in range(3):
        records = synthetic_match(seed)
        for robot in ("orange_shogun", "black_samurai", None):
            for at in (5 * S, 20 * S, None):
                ctx = build_context(records, robot, at)
                text = ctx.to_xml()
                assert QAContext.from_xml(text) == ctx
                # robot context: tree + ~150 tokens of facts; team: two robots without trees; and a line
                # of at most 14 tokens per cake on our plates ("cake: plate_1 layers brown yellow pink ...")
                cake_lines = [line for line in text.splitlines() if line.startswith("cake:")]
                assert len(cake_lines) == len(ctx.plates)
                assert all(len(tokenize_words(line)) <= 14 for line in cake_lines)
                assert len(tokenize_words(text)) <= (240 if robot else 300) + 14 * len(cake_lines)


def test_builder_is_a_pure_consumer_and_contexts_at_matches_build_context():
    records = synthetic_match(4)
    run = records[0].event
    assert isinstance(run, RunStarted)
    assert fold(QAContextBuilder(), run, records) == []
    many = contexts_at(records, [3 * S, 11 * S], robots=("black_samurai", None))
    assert many[("black_samurai", 11 * S)] == build_context(records, "black_samurai", 11 * S)
    assert many[(None, 3 * S)] == build_context(records, None, 3 * S)
    assert build_context(records, "orange_shogun") == build_context(list(records), "orange_shogun")


def test_log_without_tree_reads_mechanism_actions_and_odometry():
    run = RunStarted(t_ns=0, run_id="x", seed=0, team="blue", opponents="none", config={}, package_version="0")
    odo = [WheelOdometry(t_ns=k * 25_000_000, robot="black_samurai", dx_m=0.01, dy_m=0.0, dyaw_rad=0.0,
                         vx_mps=0.4, vy_mps=0.0, wz_radps=0.0) for k in range(1, 41)]  # 0.4 m forward
    acts = [ActionOutcome(t_ns=2 * S, robot="black_samurai", action="collect_cherries", phase="started",
                          params={"support": "support_north", "count": 10})]
    records = [make_record(e) for e in [run, *odo, *acts]]
    r = build_context(records, "black_samurai").robot("black_samurai")
    # starts on plate_blue_5 (0.225, 2.775) facing -y: dead reckoning moves it to y = 2.375
    assert r.x_m == pytest.approx(0.225, abs=0.006) and r.y_m == pytest.approx(2.375, abs=0.006)
    assert r.now == ActionRef("CollectCherries", "support_north", 2.0) and r.tree_status == "no_tree"
    moving = build_context(records[:30], "black_samurai", 700_000_000).robot("black_samurai")
    assert moving.now == ActionRef("GoTo", None, None)


def test_relative_names_and_errors():
    assert relative_text("not at plate_blue_2, no cake on plate_green_1", "blue") == \
        "not at plate_2, no cake on opponent_plate_1"
    assert relative_text("not at basket_green", "green") == "not at basket"
    with pytest.raises(UnknownRobotError):
        build_context(hand_match(), "opponent_1")
    with pytest.raises(ContextFormatError):
        QAContext.from_xml("<qa>\nscore: lots\n</qa>")
    with pytest.raises(ContextFormatError):
        QAContext.from_xml("not xml at all")


def test_poses_are_folded_at_10_hz_and_a_thinned_read_gives_the_same_context():
    from llm_mars.record import make_record
    from llm_mars.msgs import Pose, PoseEstimated, Timestamp
    from llm_mars.qa.context import PoseThinner, build_context
    from tests.qa.records import hand_match

    base = hand_match()
    poses = [make_record(PoseEstimated(timestamp=Timestamp.from_ns(k * 25_000_000), frame_id="field",
                                       pose=Pose.planar(0.3 + 0.01 * min(k, 40), 0.5, 0.0)), "black_samurai")
             for k in range(1, 200)]  # 40 Hz for 5 s: moving for the first second, then still
    records = sorted(base + poses, key=lambda r: r.log_time_ns)
    keep = PoseThinner()
    thinned = [r for r in records if keep(r.topic, r.log_time_ns)]
    kept = [r.log_time_ns for r in thinned if r.topic == "/black_samurai/pose_estimate"]
    assert kept == [25_000_000] + [k * 100_000_000 for k in range(1, 50)]  # the first, then one per 100 ms
    not_poses = [r for r in records if not r.topic.endswith("/pose_estimate")]
    assert [r for r in thinned if not r.topic.endswith("/pose_estimate")] == not_poses  # nothing else dropped
    for robot in (None, "black_samurai"):
        assert build_context(records, robot).to_xml() == build_context(thinned, robot).to_xml()



def _layer_or_cherry(t_s: float, el: str, change: str, place: str, x: float, y: float, robot: str) -> Record:
    return make_record(ElementChanged(t_ns=int(t_s * S), element_id=el, kind="cherry" if el.startswith("cherry")
                                      else "layer", change=change, place=place,
                                      holder=robot if change == "taken" else None, x_m=x, y_m=y, robot=robot))


def _with_plates() -> list[Record]:
    """hand_match, then cakes on our plates 2 (three brown layers, a cherry on top) and 1 (legendary), and a layer
    on an opponent plate (not ours: no fact)."""
    extra = [_layer_or_cherry(15, f"layer_brown_2_{k}", "placed", "plate_blue_2", 1.7, 0.3, "orange_shogun")
             for k in range(3)]
    extra.append(_layer_or_cherry(15.5, "cherry_north_3", "on_cake", "plate_blue_2", 1.7, 0.3, "orange_shogun"))
    extra += [_layer_or_cherry(15.8, f"layer_{c}_1_0", "placed", "plate_blue_1", 0.2, 0.4, "black_samurai")
              for c in ("brown", "yellow", "pink")]
    extra.append(_layer_or_cherry(15.9, "layer_pink_3_0", "placed", "plate_green_1", 2.8, 0.4, "black_samurai"))
    return sorted([r for r in hand_match() if r.log_time_ns < 16 * S] + extra, key=lambda r: r.log_time_ns)


def test_the_cakes_on_our_plates_are_facts_of_every_context_and_answer_plate_questions():
    records = _with_plates()
    for robot in (None, "black_samurai", "orange_shogun"):
        ctx = build_context(records, robot)
        assert ctx.plates == (PlateCake("plate_1", ("brown", "yellow", "pink"), False, "black_samurai"),
                              PlateCake("plate_2", ("brown", "brown", "brown"), True, "orange_shogun"))
        assert QAContext.from_xml(ctx.to_xml()) == ctx
        assert "cake: plate_2 layers brown brown brown cherry yes by orange_shogun" in ctx.to_xml()
    team = build_context(records).to_xml()
    assert REFERENCE(team, "What is on plate 1?") == (
        "Plate 1 has 1 cake: brown, yellow, pink from the bottom (legendary), put there by Black Samurai.")
    assert REFERENCE(team, "What did Orange Shogun put on plate #2?") == (
        "Plate 2 has 1 cake: brown, brown, brown from the bottom with a cherry, put there by Orange Shogun.")
    assert REFERENCE(team, "What is on plate 3?") == "There is no cake on plate 3."
    assert REFERENCE(team, "How many cakes have we placed?") == "The team placed 2 cakes."
    assert REFERENCE(build_context(records, "orange_shogun").to_xml(),
                     "How many cakes has Orange Shogun placed?") == "Orange Shogun placed 1 cake."
    assert build_context(records, None, 14 * S).plates == ()  # before anything was put down
    # A layer taken off a plate (the legendary cake's top, by a thief) is no longer on it; the cherry goes with
    # the cake it was on.
    later = records + [_layer_or_cherry(17, "layer_pink_1_0", "taken", "plate_blue_1", 0.2, 0.4, "opponent_1"),
                       _layer_or_cherry(18, "cherry_north_3", "taken", "plate_blue_2", 1.7, 0.3, "opponent_1")]
    assert build_context(sorted(later, key=lambda r: r.log_time_ns)).plates == (
        PlateCake("plate_1", ("brown", "yellow"), False, "black_samurai"),
        PlateCake("plate_2", ("brown", "brown", "brown"), False, "orange_shogun"))
