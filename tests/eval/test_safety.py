"""Safety: which collisions of ours were our robot's doing (judged from the truth before contact)."""
from __future__ import annotations

import pytest

from llm_mars.msgs.foxglove import Pose, Timestamp, TruthPose
from llm_mars.msgs.world import CollisionDetected
from llm_mars.eval.safety import judge_collisions
from llm_mars.record import ListSink

PERIOD_NS = 25_000_000  # TruthPose at 40 Hz


def _truth(sink: ListSink, robot: str, t_ns: int, x: float, y: float) -> None:
    sink.write(TruthPose(timestamp=Timestamp.from_ns(t_ns), frame_id="field", pose=Pose.planar(x, y, 0.0)),
               robot=robot)


def _approach(sink: ListSink, robot: str, start: tuple[float, float], v: tuple[float, float], until_ns: int) -> None:
    for k in range(until_ns // PERIOD_NS + 1):
        t = k * PERIOD_NS
        _truth(sink, robot, t, start[0] + v[0] * t / 1e9, start[1] + v[1] * t / 1e9)


def test_driving_into_the_border_is_our_fault_standing_still_when_hit_is_not() -> None:
    sink = ListSink()
    _approach(sink, "black_samurai", (0.5, 0.35), (0.0, -0.4), 500_000_000)  # toward y = 0 at 0.4 m/s
    sink.write(CollisionDetected(t_ns=500_000_000, robot="black_samurai", other="border", x_m=0.5, y_m=0.15))
    _approach(sink, "orange_shogun", (1.0, 1.5), (0.0, 0.0), 500_000_000)
    _approach(sink, "opponent_1", (1.0, 1.9), (0.0, -0.3), 500_000_000)  # it comes to us
    sink.write(CollisionDetected(t_ns=500_000_000, robot="orange_shogun", other="opponent_1", x_m=1.0, y_m=1.5))
    judged = judge_collisions(sink.records)
    assert [(c.robot, c.other, c.ours_at_fault) for c in judged] == [
        ("black_samurai", "border", True), ("orange_shogun", "opponent_1", False)]
    assert judged[0].approach_mps == pytest.approx(0.4, abs=1e-6)
    assert judged[1].approach_mps == pytest.approx(0.0, abs=1e-9)


def test_sliding_along_a_support_is_not_driving_into_it() -> None:
    sink = ListSink()
    # beside support_blue (x 0..0.03, y 1.35..1.65), moving along y only
    _approach(sink, "black_samurai", (0.18, 1.2), (0.0, 0.5), 400_000_000)
    sink.write(CollisionDetected(t_ns=400_000_000, robot="black_samurai", other="support_blue", x_m=0.18, y_m=1.4))
    # and one that heads into it at an angle
    _approach(sink, "orange_shogun", (0.3, 1.5), (-0.3, 0.1), 400_000_000)
    sink.write(CollisionDetected(t_ns=400_000_000, robot="orange_shogun", other="support_blue", x_m=0.18, y_m=1.54))
    judged = judge_collisions(sink.records)
    assert [c.ours_at_fault for c in judged] == [False, True]
    assert judged[1].approach_mps == pytest.approx(0.3, abs=0.02)


def test_opponents_collisions_are_not_judged() -> None:
    sink = ListSink()
    _approach(sink, "opponent_2", (1.5, 0.5), (0.0, -0.4), 200_000_000)
    sink.write(CollisionDetected(t_ns=200_000_000, robot="opponent_2", other="border", x_m=1.5, y_m=0.15))
    assert judge_collisions(sink.records) == []


@pytest.mark.slow
def test_no_collision_of_our_doing_in_20_contest_matches_of_the_shipped_strategy() -> None:
    from llm_mars.bench.matches import safety

    result = safety(20, "contest")
    assert result["our_fault_collisions"] == 0, [m["our_fault"] for m in result["per_match"] if m["our_fault"]]


def test_a_collision_whose_blame_cannot_be_told_is_undecided_not_innocent() -> None:
    sink = ListSink()
    # No truth of our robot before the contact: nothing says whether it drove into the obstacle.
    sink.write(CollisionDetected(t_ns=500_000_000, robot="black_samurai", other="opponent_2", x_m=1.0, y_m=1.0))
    judged = judge_collisions(sink.records)
    assert [(c.ours_at_fault, c.undecided) for c in judged] == [(False, True)]
    decided = ListSink()
    _approach(decided, "black_samurai", (0.5, 0.35), (0.0, -0.4), 500_000_000)
    decided.write(CollisionDetected(t_ns=500_000_000, robot="black_samurai", other="border", x_m=0.5, y_m=0.15))
    assert [(c.ours_at_fault, c.undecided) for c in judge_collisions(decided.records)] == [(True, False)]


def test_the_safety_bench_runs_given_trees_through_its_whole_path() -> None:
    from llm_mars.bench.matches import safety

    trees = {r: f'<root BTCPP_format="4"><BehaviorTree ID="{r}"><Sequence><GoTo place="center"/></Sequence>'
                f'</BehaviorTree></root>' for r in ("black_samurai", "orange_shogun")}
    out = safety(1, trees=[trees], duration_s=3.0)
    assert out["matches"] == 1 and out["per_match"][0]["trees"]
    assert {"our_fault_collisions", "undecided_collisions", "all_collisions_of_ours"} <= set(out)
    assert out["undecided_collisions"] == sum(len(m["undecided"]) for m in out["per_match"])


@pytest.mark.parametrize("seed", [0, 2])
def test_the_readme_match_starts_without_our_robots_touching(seed: int) -> None:
    # The default command sends both robots across the start plates at once (a stack on the one's way,
    # cherries beyond on the other's): they meet head-on in the first seconds.
    from llm_mars.bench.matches import _model_trees, safety
    from llm_mars.match.commanding import default_command

    out = safety(1, "patrol", trees=_model_trees((default_command(),)), duration_s=5.0, first_seed=seed)
    assert out["per_match"][0]["seed"] == seed
    assert out["all_collisions_of_ours"] == 0, out["per_match"][0]
