from __future__ import annotations

import json

import pytest

from llm_mars.cli import main
from llm_mars.log import LogReader, check_log, read_records
from llm_mars.match import MatchSpec, play_to_log, run_id_for
from llm_mars.msgs import ActionOutcome, PoseEstimated, TreeGenerated, TruthPose
from llm_mars.replay.consumers import replay_consumers
from llm_mars.replay.corpus import SHORT_TREE

SHORT = SHORT_TREE  # drive to wp_3, funny action: a match of about 3 s


@pytest.fixture(scope="module")
def short_match(tmp_path_factory):
    d = tmp_path_factory.mktemp("match")
    result, path = play_to_log(MatchSpec(seed=3, opponents="none"), {"black_samurai": SHORT}, out=d / "a.mcap")
    return result, path, d


def test_a_tree_drives_the_robot_on_its_estimate_and_the_log_holds_the_story(short_match):
    result, path, _ = short_match
    assert result.tree_status == {"black_samurai": "SUCCESS"}
    assert result.end_reason == "all_trees_done" and result.end_s < 20
    records = read_records(path)
    funny = [r.event for r in records if isinstance(r.event, ActionOutcome) and r.event.action == "funny_action"]
    assert [e.phase for e in funny] == ["started", "succeeded"]
    trees = [r.event for r in records if isinstance(r.event, TreeGenerated)]
    assert [t.robot for t in trees] == ["black_samurai"] and trees[0].model_id == "hand"
    estimates = [r for r in records if r.topic == "/black_samurai/pose_estimate"]
    truths = {r.log_time_ns: r.event for r in records if r.topic == "/truth/black_samurai/pose"}
    assert len(estimates) > 100
    worst = max(abs(e.event.xy_yaw()[0] - truths[e.log_time_ns].xy_yaw()[0]) +
                abs(e.event.xy_yaw()[1] - truths[e.log_time_ns].xy_yaw()[1]) for e in estimates
                if e.log_time_ns in truths)
    assert worst < 0.05  # the robot knew where it was all along
    assert isinstance(estimates[0].event, PoseEstimated) and isinstance(truths[0], TruthPose)
    assert check_log(path).ok


def test_same_seed_and_trees_give_a_byte_identical_log(short_match, tmp_path):
    result, path, _ = short_match
    again, path2 = play_to_log(MatchSpec(seed=3, opponents="none"), {"black_samurai": SHORT}, out=tmp_path / "b.mcap")
    assert again.run_id == result.run_id == run_id_for(MatchSpec(seed=3, opponents="none"),
                                                        {"black_samurai": SHORT}, None)
    assert path.read_bytes() == path2.read_bytes()


def test_replay_reproduces_the_live_perception_and_localization(short_match):
    _, path, _ = short_match
    result = replay_consumers(path, ["perception", "localization"], verify=True)
    assert result.ok, result.summary()
    assert result.derived_counts["/black_samurai/pose_estimate"] == result.recorded_counts[
        "/black_samurai/pose_estimate"] > 100


def test_match_cli_runs_hand_written_trees_and_prints_the_score(tmp_path, capsys):
    tree = tmp_path / "bs.xml"
    tree.write_text(SHORT)
    out = tmp_path / "cli.mcap"
    code = main(["match", "--tree", f"black_samurai={tree}", "--seed", "3", "--opponents", "none",
                 "--out", str(out), "--json"])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert report["trees"] == {"black_samurai": "SUCCESS"}
    assert report["scores"]["blue"] >= 5  # funny action (+ basket presence)
    assert LogReader(out).run().seed == 3


def test_match_cli_names_a_missing_tree_file_and_an_unknown_robot(tmp_path, capsys):
    assert main(["match", "--tree", f"black_samurai={tmp_path / 'nope.xml'}"]) == 2
    assert "no such file" in capsys.readouterr().err
    tree = tmp_path / "t.xml"
    tree.write_text(SHORT)
    assert main(["match", "--tree", f"grey_ninja={tree}"]) == 2
    assert "unknown robot 'grey_ninja'" in capsys.readouterr().err


def test_an_invalid_tree_is_refused_with_its_line_before_the_match(tmp_path, capsys):
    tree = tmp_path / "bad.xml"
    tree.write_text(SHORT.replace("FunnyAction", "FunyAction"))
    assert main(["match", "--tree", f"black_samurai={tree}", "--out", str(tmp_path / "x.mcap")]) == 2
    err = capsys.readouterr().err
    assert "FunyAction" in err and "did you mean 'FunnyAction'" in err and "line" in err
