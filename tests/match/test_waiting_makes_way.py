"""A robot that waits in place for what its action needs (a cake to put its cherry on) stands idle: it makes
way for a teammate whose goal it blocks, like a robot whose tree is done (match/make_way.py), and its action
goes on once it is back."""
from __future__ import annotations

import pytest

from llm_mars.match import MatchSpec, run_match
from llm_mars.record import ListSink

from .helpers import final_xy, outcomes, tree

# Black Samurai puts a one-layer cake on plate 1, then one on plate 2. Orange Shogun collects cherries at the
# south support, whose access spot is next to plate 1 (it blocks the samurai's goal there), and waits there
# for the samurai's cake on plate 2 to drop a cherry on it.
SAMURAI = ('<TakeStack stack="stack_brown_3"/><PlaceCake plate="plate_1"/><TakeStack stack="stack_brown_4"/>'
           '<PlaceCake plate="plate_2"/>')
SHOGUN = '<CollectCherries support="support_south" count="3"/><DropCherry plate="plate_2"/>'


@pytest.fixture(scope="module")
def match() -> ListSink:
    sink = ListSink()
    run_match(MatchSpec(seed=3, opponents="none", duration_s=70.0),
              {"black_samurai": tree("black_samurai", SAMURAI), "orange_shogun": tree("orange_shogun", SHOGUN)}, sink)
    return sink


def test_the_waiting_robot_clears_the_teammates_goal(match):
    moved = outcomes(match, "orange_shogun", "make_way", "started")
    assert moved and "black_samurai" in (moved[0].reason or "")
    placed = outcomes(match, "black_samurai", "place_cake", "succeeded")
    assert [dict(e.params)["plate"] for e in placed] == ["plate_1", "plate_2"]
    assert moved[0].t_ns < placed[0].t_ns


def test_its_cherry_goes_on_the_cake_it_waited_for(match):
    placed = outcomes(match, "black_samurai", "place_cake", "succeeded")
    drops = outcomes(match, "orange_shogun", "drop_cherry", "succeeded")
    assert drops and drops[0].t_ns > placed[-1].t_ns
    assert not outcomes(match, "orange_shogun", "drop_cherry", "failed")


def test_two_robots_sent_to_each_others_start_plates_both_get_there():
    # Each one's goal is the spot the other holds: both wait, then the one pausing before its next try makes
    # way; the other gets through, and the first one goes on once its own goal is free.
    from llm_mars.field import load_field

    sink = ListSink()
    result = run_match(MatchSpec(seed=2, opponents="none", duration_s=40.0),
                       {"black_samurai": tree("black_samurai", '<GoTo place="plate_3"/>'),
                        "orange_shogun": tree("orange_shogun", '<GoTo place="plate_5"/>')}, sink)
    assert result.tree_status == {"black_samurai": "SUCCESS", "orange_shogun": "SUCCESS"}
    assert outcomes(sink, "black_samurai", "make_way", "started")
    field = load_field()
    for robot, plate in (("black_samurai", "plate_3"), ("orange_shogun", "plate_5")):
        px, py = field.position(plate, "blue")
        x, y = final_xy(sink, robot)
        assert abs(x - px) <= 0.225 and abs(y - py) <= 0.225, (robot, x, y)
