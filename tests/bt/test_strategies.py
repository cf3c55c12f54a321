"""Every shipped strategy is a strict v4 document that validates against the TreeNodesModel it carries."""
from __future__ import annotations

from importlib import resources

import pytest

from llm_mars.bt.actions import TeamClaims
from llm_mars.bt.library import robot_library
from llm_mars.bt.validate import validate_document
from llm_mars.bt.xml import parse_document

from .helpers import FakeRobot, robot_tree

STRATEGIES = resources.files("llm_mars.data").joinpath("strategies")
FILES = sorted(p.name for p in STRATEGIES.iterdir() if p.name.endswith(".xml"))


def test_there_is_a_team_strategy_and_small_ones():
    assert "legendary_team.xml" in FILES and len(FILES) >= 4


@pytest.mark.parametrize("name", FILES)
def test_strategy_is_strict_v4_and_validates_against_its_own_model(name):
    text = STRATEGIES.joinpath(name).read_text()
    d = parse_document(text)
    assert d.format == "4" and d.warnings == []
    assert d.model is not None, "every document carries its TreeNodesModel"
    assert validate_document(d, d.model) == []
    assert validate_document(d, robot_library()) == []  # and the model is the current library's


def _run_team(time_left_after: int | None = None, max_ticks: int = 400) -> tuple[FakeRobot, FakeRobot, dict]:
    text = STRATEGIES.joinpath("legendary_team.xml").read_text()
    claims = TeamClaims()
    robots = {name: FakeRobot(name, claims=claims) for name in ("black_samurai", "orange_shogun")}
    robots["orange_shogun"].xy = (0.225, 1.125)
    trees = {name: robot_tree(ctx, text, tree_id=name)[0] for name, ctx in robots.items()}
    status = {name: "RUNNING" for name in robots}
    for tick in range(max_ticks):
        if time_left_after is not None and tick == time_left_after:
            for ctx in robots.values():
                ctx.time_left = 14.0
        for name, tree in trees.items():
            if status[name] == "RUNNING":
                status[name] = tree.tick_once()
            robots[name].step()
        if "RUNNING" not in status.values():
            break
    return robots["black_samurai"], robots["orange_shogun"], status


def _in_home_zone(xy: tuple[float, float]) -> bool:
    from llm_mars.field import load_field
    from llm_mars.sim.scoring import in_home_zone
    return in_home_zone(load_field(), "blue", *xy)


def test_team_strategy_parks_both_robots_in_the_home_zone_apart():
    assert _in_home_zone((0.18, 2.82)) and _in_home_zone((0.52, 2.48))
    assert ((0.52 - 0.18) ** 2 + (2.82 - 2.48) ** 2) ** 0.5 > 0.15 * 2 + 0.08 + 0.07  # navigator's robot clearance


def test_team_strategy_builds_nine_cakes_with_cherries_and_finishes_at_home():
    black, orange, status = _run_team()
    assert status == {"black_samurai": "SUCCESS", "orange_shogun": "SUCCESS"}
    assert black.cakes == {"plate_3": 3} and orange.cakes == {"plate_1": 3, "plate_2": 3}
    for ctx, stacks in ((black, 3), (orange, 6)):
        started = [name for kind, name in ctx.log if kind == "start"]
        assert started.count("take_stack") == stacks and started.count("drop_cherry") == 3
        assert "restack" in started and "funny_action" in started
    assert ("start", "fill_basket") in black.log and ("start", "announce_score") in black.log
    assert black.xy == (0.18, 2.82) and orange.xy == (0.52, 2.48)
    assert black.cherries == 0 and orange.cherries == 0


def test_team_strategy_stops_working_with_15_s_left_and_still_goes_home():
    black, orange, status = _run_team(time_left_after=6)
    assert status == {"black_samurai": "SUCCESS", "orange_shogun": "SUCCESS"}
    assert sum(black.cakes.values()) == 0  # halted while taking stacks
    halted_at = max(i for i, e in enumerate(black.log) if e in (("stop", None), ("halt", None)))
    assert black.log.index(("start", "funny_action")) > halted_at  # the finish comes after the halt
    assert black.xy == (0.18, 2.82) and orange.xy == (0.52, 2.48)
