"""A cherry the plan fetches on its own for a cake comes from the next nearest support when the robot finds the
nearest one empty (llm/expand.py, _collect_near): an opponent, or the teammate, took its cherries first."""
from __future__ import annotations

import pytest

from llm_mars.llm.expand import expand_program
from llm_mars.llm.program import parse_program
from llm_mars.match import MatchSpec, run_match
from llm_mars.record import ListSink

from .helpers import outcomes, tree

# The shogun, nearer the south support, takes all of it first, then drives off (out of the camera's view of
# plate 1).
EMPTY_SOUTH = '<CollectCherries support="support_south" count="10"/><GoTo place="wp_4"/>'
SPEC = MatchSpec(seed=3, opponents="none", duration_s=60.0, own_cakes={"plate_1": ("brown", "yellow")})


def play(samurai: str) -> ListSink:
    sink = ListSink()
    run_match(SPEC, {"orange_shogun": tree("orange_shogun", EMPTY_SOUTH), "black_samurai": samurai}, sink)
    return sink


@pytest.fixture(scope="module")
def planned() -> ListSink:
    # (the samurai waits first: the shogun is at the support before it)
    return play(expand_program(parse_program("black_samurai wait 15 ; black_samurai cherry_on_cake plate 1"))
                .trees["black_samurai"])


def test_the_cherry_comes_from_the_next_support_when_the_nearest_is_empty(planned):
    collects = [(e.phase, dict(e.params).get("support")) for e in outcomes(planned, "black_samurai", "collect_cherries")
                if e.phase != "started"]
    # it knew the south support empty (it saw the shogun take every cherry): it went to the next one at once
    assert collects == [("succeeded", "support_blue")]
    assert [e.phase for e in outcomes(planned, "black_samurai", "drop_cherry") if e.phase != "started"][-1] == \
        "succeeded"


def test_the_control_a_support_said_alone_fails_the_cherry():
    said = tree("black_samurai", '<Sleep msec="15000"/><CollectCherries support="support_south" count="3"/>'
                                 '<DropCherry plate="plate_1"/>')
    sink = play(said)
    assert not outcomes(sink, "black_samurai", "drop_cherry", "succeeded")
