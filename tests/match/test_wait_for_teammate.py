"""What is said for the end comes after both robots' work: WaitForTeammate (bt/actions.py) in a match, and
where expand.py puts it."""
from __future__ import annotations

from llm_mars.llm.expand import expand_program, waits_for_teammate
from llm_mars.llm.program import allocate_any, parse_program
from llm_mars.match import MatchSpec, run_match
from llm_mars.msgs import ActionOutcome
from llm_mars.record import ListSink

from .helpers import tree

S, O = "black_samurai", "orange_shogun"


def play(trees: dict[str, str], duration_s: float = 40.0) -> ListSink:
    sink = ListSink()
    run_match(MatchSpec(seed=2, opponents="none", duration_s=duration_s), {r: tree(r, b) for r, b in trees.items()}, sink)
    return sink


def done_at(sink: ListSink, robot: str, action: str) -> list[int]:
    return [e.t_ns for e in sink.events(ActionOutcome) if e.robot == robot and e.action == action
            and e.phase == "succeeded"]


def test_the_show_waits_for_the_teammates_work():
    sink = play({S: '<Wait seconds="12"/>', O: '<WaitForTeammate/><FunnyAction/>'})
    [waited], [show] = done_at(sink, S, "wait"), done_at(sink, O, "funny_action")
    assert waited < show < waited + 2_000_000_000
    # Without the wait, the show is over long before.
    alone = play({S: '<Wait seconds="12"/>', O: '<FunnyAction/>'})
    assert done_at(alone, O, "funny_action")[0] < 3_000_000_000


def test_a_teammate_busy_to_the_end_does_not_stop_the_show():
    sink = play({S: '<Wait seconds="60"/>', O: '<WaitForTeammate until_left_s="5"/><FunnyAction/>'})
    [show] = done_at(sink, O, "funny_action")
    assert 35_000_000_000 <= show < 40_000_000_000


def test_two_robots_waiting_for_each_other_both_do_the_show():
    sink = play({S: '<Wait seconds="3"/><WaitForTeammate/><FunnyAction/>',
                 O: '<Wait seconds="8"/><WaitForTeammate/><FunnyAction/>'})
    [s_show], [o_show] = done_at(sink, S, "funny_action"), done_at(sink, O, "funny_action")
    assert 8_000_000_000 <= min(s_show, o_show) and max(s_show, o_show) < 15_000_000_000


def test_a_robot_waiting_on_the_spot_the_teammate_needs_makes_way():
    # Orange Shogun starts on plate 3 and waits there; Black Samurai puts a cake on plate 3.
    sink = play({S: '<TakeLayers color="brown"/><PlaceCake plate="plate_3"/>', O: '<WaitForTeammate/><FunnyAction/>'})
    [placed], [show] = done_at(sink, S, "place_cake"), done_at(sink, O, "funny_action")
    assert placed < show


def ends(program: str) -> dict[str, bool]:
    prog = allocate_any(parse_program(program))
    return {r: waits_for_teammate(prog, r) for r in (S, O)}


def test_the_wait_comes_where_the_end_is_said_after_the_teammates_work():
    assert ends("black_samurai steal_cake any plate 3 ; orange_shogun cherry_on_cake plate 1 ; both funny_action") == \
        {S: True, O: True}
    assert ends("orange_shogun steal_cake opponent plate 4 plate 3 ; black_samurai collect_cherries support north 8 ; "
                "black_samurai estimate_score 55") == {S: True, O: False}
    # Said first, or before other work of the same robot, or said before the teammate's work: no wait.
    assert ends("both funny_action ; black_samurai build_cake plate 1 any") == {S: False, O: False}
    assert ends("black_samurai build_cake plate 1 any ; orange_shogun estimate_score 40 ; orange_shogun return_home") \
        == {S: False, O: False}
    assert ends("black_samurai funny_action ; orange_shogun build_cake plate 1 any") == {S: False, O: False}
    trees = expand_program(parse_program("black_samurai build_cake plate 1 any ; orange_shogun estimate_score 40 ; "
                                         "orange_shogun funny_action")).trees
    shogun = trees[O]
    assert shogun.index("<WaitForTeammate/>") < shogun.index("<AnnounceScore") < shogun.index("<FunnyAction/>")
    assert "WaitForTeammate/>" not in trees[S].split("<TreeNodesModel>")[0]
