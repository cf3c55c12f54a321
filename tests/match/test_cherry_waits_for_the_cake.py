"""A cherry for the teammate's cake: the robot that finds the plate still empty waits off it, and drops the
cherry once the cake is there (bt/actions.py, DropCherry)."""
from __future__ import annotations

import math

import pytest

from llm_mars.match import MatchSpec, run_match
from llm_mars.msgs import ActionOutcome
from llm_mars.msgs.bt import NodeTransitioned
from llm_mars.record import ListSink

from .helpers import tree

# Orange Shogun builds a legendary cake on plate 1 (about 17 s); Black Samurai collects one cherry at the
# south support, next to plate 1, and is there long before the cake.
BUILD = ('<TakeStack stack="stack_brown_1"/><TakeStack stack="stack_yellow_1"/><TakeStack stack="stack_pink_1"/>'
         '<Restack/><PlaceCake plate="plate_1"/>')
CHERRY = '<CollectCherries support="support_south" count="1"/><DropCherry plate="plate_1"/>'


@pytest.fixture(scope="module")
def match() -> ListSink:
    sink = ListSink()
    run_match(MatchSpec(seed=2, opponents="none", duration_s=40.0),
              {"orange_shogun": tree("orange_shogun", BUILD), "black_samurai": tree("black_samurai", CHERRY)}, sink)
    return sink


def outcomes(sink: ListSink, robot: str, action: str) -> list[ActionOutcome]:
    return [e for e in sink.events(ActionOutcome) if e.robot == robot and e.action == action and e.phase != "started"]


def test_the_cherry_goes_on_the_cake_once_it_is_there(match):
    placed = [e for e in outcomes(match, "orange_shogun", "place_cake") if e.phase == "succeeded"]
    drops = outcomes(match, "black_samurai", "drop_cherry")
    assert placed, "the shogun's cake was not put down"
    # The samurai tried once before the cake (it stood where it hid the plate from the camera), then waited.
    assert [e.phase for e in drops] == ["failed", "succeeded"]
    assert drops[0].reason == "no cake on plate_blue_1"
    assert drops[0].t_ns < placed[0].t_ns < drops[1].t_ns


def test_it_waits_off_the_plate(match):
    placed = next(e for e in outcomes(match, "orange_shogun", "place_cake") if e.phase == "succeeded")
    tried = outcomes(match, "black_samurai", "drop_cherry")[0]
    px, py = 0.725, 0.225  # plate 1 of blue
    waiting = [r.event.xy_yaw() for r in match.records if r.topic == "/truth/black_samurai/pose"
               and tried.t_ns + 3_000_000_000 <= r.log_time_ns <= placed.t_ns]
    assert waiting and min(math.hypot(x - px, y - py) for x, y, _ in waiting) > 0.4


def test_no_wait_for_a_cake_no_tree_of_the_team_puts_there():
    # The shogun builds on plate 2, not plate 1: the samurai's cherry for plate 1 fails when it finds the
    # plate empty, as the mechanism says, instead of waiting for a cake nobody brings.
    sink = ListSink()
    run_match(MatchSpec(seed=2, opponents="none", duration_s=40.0),
              {"orange_shogun": tree("orange_shogun", BUILD.replace("plate_1", "plate_2")),
               "black_samurai": tree("black_samurai", CHERRY)}, sink)
    drops = outcomes(sink, "black_samurai", "drop_cherry")
    assert [e.phase for e in drops] == ["failed"] and drops[0].reason == "no cake on plate_blue_1"
    ended = [e for e in sink.events(NodeTransitioned) if e.robot == "black_samurai" and e.node_name == "DropCherry"
             and e.status == "FAILURE"]
    assert ended and ended[0].t_ns == drops[0].t_ns
