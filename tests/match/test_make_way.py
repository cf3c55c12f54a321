"""An idle teammate standing on a goal makes way, then comes back when it can (match/make_way.py)."""
from __future__ import annotations

import pytest

from llm_mars.match import MatchSpec, run_match
from llm_mars.record import ListSink

from .helpers import final_xy, outcomes, tree


def play(trees: dict[str, str]) -> ListSink:
    sink = ListSink()
    run_match(MatchSpec(seed=2, opponents="none", duration_s=40.0), trees, sink)
    return sink


@pytest.fixture(scope="module")
def onto_the_shoguns_start():
    # Orange Shogun starts on plate 3 and has nothing to do; Black Samurai is sent there.
    return play({"black_samurai": tree("black_samurai", '<TakeLayers color="brown"/><PlaceCake plate="plate_3"/>'
                                                        '<GoTo place="wp_2"/>')})


def test_the_idle_robot_leaves_the_goal_and_the_other_one_gets_there(onto_the_shoguns_start):
    sink = onto_the_shoguns_start
    way = outcomes(sink, "orange_shogun", "make_way")
    assert [e.phase for e in way] == ["started", "succeeded"]
    assert way[0].params["for"] == "black_samurai" and way[0].reason == "clearing the way for black_samurai"
    placed = [e for e in outcomes(sink, "black_samurai", "place_cake") if e.phase == "succeeded"]
    assert placed and way[0].t_ns < placed[0].t_ns < way[1].t_ns


def test_it_comes_back_where_it_stood_once_the_spot_is_free(onto_the_shoguns_start):
    sink = onto_the_shoguns_start
    way = outcomes(sink, "orange_shogun", "make_way")
    assert way[1].reason == "back where it stood"
    poses = [r.event for r in sink.records if r.topic == "/truth/orange_shogun/pose"]
    start, end = poses[0].xy_yaw(), poses[-1].xy_yaw()
    assert max(abs(a - b) for a, b in zip(start[:2], end[:2])) < 0.05  # back on plate 3
    away = max(abs(p.xy_yaw()[0] - start[0]) + abs(p.xy_yaw()[1] - start[1]) for p in poses)
    assert away > 0.3  # and it did leave


def test_a_robot_still_running_its_tree_is_not_moved():
    # Orange Shogun waits on plate 3 inside its own tree: it is busy, so it stays while it waits; the
    # samurai's drive to the plate is planned again after pauses, and once the wait is over the shogun
    # makes way and the cake goes down.
    sink = play({"black_samurai": tree("black_samurai", '<TakeLayers color="brown"/><PlaceCake plate="plate_3"/>'),
                 "orange_shogun": tree("orange_shogun", '<Wait seconds="12"/>')})
    moves = outcomes(sink, "orange_shogun", "make_way")
    assert moves and all(e.t_ns >= 12_000_000_000 for e in moves)
    placed = [e for e in outcomes(sink, "black_samurai", "place_cake") if e.phase == "succeeded"]
    assert placed and placed[0].t_ns > moves[0].t_ns


def test_two_robots_parking_at_home_do_not_make_way_for_each_other():
    # The end zone's two parking spots are 0.354 m apart: neither covers the other's goal.
    sink = play({"black_samurai": tree("black_samurai", "<ReturnHome/>"),
                 "orange_shogun": tree("orange_shogun", "<ReturnHome/>")})
    assert outcomes(sink, "orange_shogun", "make_way") == outcomes(sink, "black_samurai", "make_way") == []
    assert [e for e in outcomes(sink, "orange_shogun") if e.phase == "failed"] == []


def test_a_teammate_parked_on_the_open_side_takes_the_corner_and_leaves_its_spot_to_the_other():
    # Black Samurai holds the corner spot (parked there first), leaves, and comes back; Orange Shogun parked
    # on the open-side spot meanwhile, walling the corner in: it takes the corner itself and gives up its
    # own spot's claim, so the samurai's ReturnHome parks there and both end in the end zone.
    from llm_mars.field import load_field
    from llm_mars.sim.scoring import in_home_zone

    sink = ListSink()
    result = run_match(MatchSpec(seed=2, opponents="none", duration_s=60.0),
                       {"black_samurai": tree("black_samurai", '<ReturnHome/><GoTo place="wp_2"/><ReturnHome/>'),
                        "orange_shogun": tree("orange_shogun", "<ReturnHome/>")}, sink)
    assert result.tree_status == {"black_samurai": "SUCCESS", "orange_shogun": "SUCCESS"}
    way = outcomes(sink, "orange_shogun", "make_way")
    assert [(e.phase, e.reason) for e in way] == [("started", "parking in the corner spot for black_samurai"),
                                                  ("succeeded", "parked in the corner spot")]
    for robot in ("black_samurai", "orange_shogun"):
        assert in_home_zone(load_field(), "blue", *final_xy(sink, robot)), robot



def _filling_the_basket_beside(shogun: str, samurai_first: str = "") -> tuple[ListSink, object]:
    # The basket's throwing spot is in the end zone: a shogun parked there is in the samurai's way.
    sink = ListSink()
    result = run_match(MatchSpec(seed=2, opponents="none", duration_s=60.0),
                       {"black_samurai": tree("black_samurai", samurai_first + '<CollectCherries support="support_blue" '
                                                               'count="4"/><FillBasket count="3"/>'),
                        "orange_shogun": tree("orange_shogun", shogun)}, sink)
    return sink, result


def _both_home(sink: ListSink) -> None:
    from llm_mars.field import load_field
    from llm_mars.sim.scoring import in_home_zone

    for robot in ("black_samurai", "orange_shogun"):
        assert in_home_zone(load_field(), "blue", *final_xy(sink, robot)), robot


def test_a_robot_parked_where_it_closes_the_way_in_makes_way_once():
    # The shogun parks beside the end zone's open side at once (the samurai still stands at home): not on
    # the throwing spot, but its body closes the way in, and the samurai's planner finds no path. It
    # makes way once, keeping far enough that the way stays open, and comes back after the throw.
    sink, result = _filling_the_basket_beside("<ReturnHome/>")
    assert result.tree_status == {"black_samurai": "SUCCESS", "orange_shogun": "SUCCESS"}
    filled = [e for e in outcomes(sink, "black_samurai", "fill_basket") if e.phase == "succeeded"]
    way = outcomes(sink, "orange_shogun", "make_way")
    assert [e.phase for e in way] == ["started", "succeeded"] and way[1].reason == "back where it stood"
    assert len(filled) == 1 and way[0].t_ns < filled[0].t_ns < way[1].t_ns
    _both_home(sink)


def test_a_teammate_that_ended_on_the_spot_off_the_parking_spots_parks_so_that_both_fit():
    # The shogun parks on the corner spot, right by the throwing spot; the samurai ends its tree on the
    # throwing spot, where no parking spot is left beside it: it parks on the corner spot itself, and
    # the shogun takes the spot that fits beside it.
    sink, result = _filling_the_basket_beside('<Wait seconds="3"/><ReturnHome/>', '<GoTo place="wp_2"/>')
    assert result.tree_status == {"black_samurai": "SUCCESS", "orange_shogun": "SUCCESS"}
    parked = outcomes(sink, "black_samurai", "make_way")
    assert [(e.phase, e.reason) for e in parked] == [("started", "parking on home_spot_a for orange_shogun"),
                                                     ("succeeded", "parked on home_spot_a")]
    way = outcomes(sink, "orange_shogun", "make_way")
    assert [e.phase for e in way] == ["started", "succeeded"] and way[1].t_ns > parked[1].t_ns
    _both_home(sink)


def test_a_robot_whose_end_zone_spot_was_taken_while_it_made_way_parks_on_the_other_one():
    # The samurai comes home while the shogun, home first, makes way; the spots change hands in the
    # exchange, and the shogun, finding its own spot taken, takes the other one: both end in the zone.
    from llm_mars.llm.expand import expand_program
    from llm_mars.llm.program import parse_program

    trees = expand_program(parse_program(
        "orange_shogun go_to waypoint 1 ; orange_shogun collect_cherries support south 6 ; orange_shogun return_home ;"
        " black_samurai steal_cake opponent plate 2 plate 1 ; black_samurai return_home")).trees
    sink = ListSink()
    run_match(MatchSpec(seed=9996, opponents="none", opponent_cakes={"opponent_plate_2": ("brown", "yellow")},
                        end_when_done=False), trees, sink)
    for robot in ("black_samurai", "orange_shogun"):
        x, y = final_xy(sink, robot)
        assert x < 0.45 and y > 2.55, (robot, x, y)  # in the blue end zone (plate 5's square)


def test_a_teammate_coming_back_to_the_corner_spot_parks_beside_the_one_that_took_it():
    # The samurai, parked in the corner spot (over the basket's throwing spot), makes way for the shogun
    # filling the basket, and comes back to that spot; the shogun, going home from the basket inside the
    # zone, takes the corner itself: the samurai's way back turns to the open-side spot, and both end home.
    from llm_mars.field import load_field
    from llm_mars.llm.expand import expand_program
    from llm_mars.llm.program import parse_program
    from llm_mars.sim.scoring import in_home_zone

    trees = expand_program(parse_program("both return_home ; orange_shogun fill_basket 5")).trees
    sink = ListSink()
    result = run_match(MatchSpec(seed=12211, opponents="static", duration_s=40.0), trees, sink)
    assert result.tree_status == {"black_samurai": "SUCCESS", "orange_shogun": "SUCCESS"}
    assert [(e.phase, e.reason) for e in outcomes(sink, "orange_shogun", "make_way")] == [
        ("started", "parking in the corner spot for black_samurai"), ("succeeded", "parked in the corner spot")]
    assert [e.phase for e in outcomes(sink, "black_samurai", "make_way")] == ["started", "succeeded"]
    for robot in ("black_samurai", "orange_shogun"):
        assert in_home_zone(load_field(), "blue", *final_xy(sink, robot)), robot
