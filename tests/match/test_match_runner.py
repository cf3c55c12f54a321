"""A match in segments (the chat's commands): new trees continue the same world, clock and log."""
from __future__ import annotations

import pytest

from llm_mars.log import LogWriter, check_log, read_records
from llm_mars.match import MatchRunner, MatchSpec
from llm_mars.msgs import CommandReceived, MatchEnded, RunStarted, TreeGenerated, TreeTicked, TruthPose
from llm_mars.record import ListSink
from llm_mars.replay.consumers import replay_consumers

from .helpers import tree

SPEC = MatchSpec(seed=3, opponents="patrol")


TAKE = {"black_samurai": tree("black_samurai", '<TakeLayers color="brown"/>')}
PLACE = {"black_samurai": tree("black_samurai", '<PlaceCake plate="plate_1"/>')}


def two_segments(sink) -> tuple[MatchRunner, dict]:
    """Take the brown layers, pause; then put them on plate 1 from where the robot stands."""
    match = MatchRunner(SPEC, sink)
    match.start(TAKE, command="take the brown layers")
    first = {"outcome": match.run_until_done(), "t_s": match.now_s, "scores": match.scores(),
             "held": match.sim.held_layers("black_samurai"), "pose": match.sim.truth_pose("black_samurai"),
             "opponent": match.sim.truth_pose("opponent_1")}
    match.replace_trees(PLACE, command="put the cake on plate 1")
    first["second_outcome"] = match.run_until_done()
    return match, first


@pytest.fixture(scope="module")
def segmented(tmp_path_factory):
    path = tmp_path_factory.mktemp("runner") / "two.mcap"
    with LogWriter(path) as log:
        match, first = two_segments(log)
        result = match.finish(play_out=False)
    return path, match, first, result


def test_the_second_tree_continues_the_world_where_the_first_left_it(segmented):
    path, match, first, result = segmented
    assert first["outcome"] == first["second_outcome"] == "paused"
    assert first["held"] == [["brown", "brown", "brown"], [], []]  # held across the switch ...
    assert match.sim.held_layers("black_samurai") == [[], [], []]  # ... and placed by the second tree
    assert match.sim.plate_cakes("plate_1")[0][1] == ("brown", "brown", "brown")
    assert result.scores["blue"] == first["scores"]["blue"] + 3 and result.end_reason == "stopped"
    records = read_records(path)
    switch_ns = int(round(first["t_s"] * 1e9))
    truth = [r for r in records if isinstance(r.event, TruthPose) and r.topic == "/truth/black_samurai/pose"]
    at_switch = [r.event.xy_yaw() for r in truth if r.log_time_ns == switch_ns]
    assert at_switch and at_switch[0] == pytest.approx(first["pose"])  # the pose at the switch, not the start
    opp = [r.event.xy_yaw() for r in records if r.topic == "/truth/opponent_1/pose" and r.log_time_ns == switch_ns]
    assert opp[0] == pytest.approx(first["opponent"])  # the opponents go on from there too


def test_one_log_one_run_two_commands_at_increasing_times(segmented):
    path, _, first, result = segmented
    records = read_records(path)
    events = [r.event for r in records]
    assert sum(isinstance(e, RunStarted) for e in events) == 1
    assert sum(isinstance(e, MatchEnded) for e in events) == 1
    switch_ns = int(round(first["t_s"] * 1e9))
    assert [(e.command_id, e.t_ns) for e in events if isinstance(e, CommandReceived)] == [(1, 0), (2, switch_ns)]
    assert [(e.robot, e.command_id, e.t_ns) for e in events if isinstance(e, TreeGenerated)] == \
        [("black_samurai", 1, 0), ("black_samurai", 2, switch_ns)]
    ticks = [e for e in events if isinstance(e, TreeTicked)]
    assert [(e.t_ns, e.tick) for e in ticks if e.t_ns >= switch_ns][0] == (switch_ns, 0)  # the new tree, at once
    times = [r.log_time_ns for r in records]
    assert times == sorted(times)
    assert check_log(path).ok


def test_replay_reproduces_the_live_consumers_across_the_switch(segmented):
    path = segmented[0]
    result = replay_consumers(path, ["perception", "localization"], verify=True)
    assert result.ok, result.summary()


def test_a_segmented_match_gives_a_byte_identical_log(segmented, tmp_path):
    with LogWriter(tmp_path / "again.mcap") as log:
        match, _ = two_segments(log)
        match.finish(play_out=False)
    assert (tmp_path / "again.mcap").read_bytes() == segmented[0].read_bytes()


def test_a_tree_that_does_not_build_leaves_the_match_as_it_was():
    sink = ListSink()
    match = MatchRunner(MatchSpec(seed=3, opponents="none"), sink)
    with pytest.raises(ValueError):
        match.start({"black_samurai": tree("black_samurai", "<FunyAction/>")})
    assert sink.records == [] and not match.started
    match.start(TAKE)
    assert match.run_until_done() == "paused"
    before = (len(sink.records), match.now_s, match.scores())
    with pytest.raises(ValueError, match="FunyAction"):
        match.replace_trees({"black_samurai": tree("black_samurai", "<FunyAction/>")}, command="typo")
    with pytest.raises(ValueError, match="no such robot"):
        match.replace_trees({"grey_ninja": TAKE["black_samurai"]})
    assert (len(sink.records), match.now_s, match.scores()) == before and match.commands == 0
    result = match.finish()  # no opponents, every tree done: nothing else would move
    assert result.end_reason == "all_trees_done" and result.end_s == before[1]
    with pytest.raises(RuntimeError, match="has ended"):
        match.replace_trees(TAKE)
