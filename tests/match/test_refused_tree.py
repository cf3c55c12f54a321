"""A tree the robots' library refuses is refused before the log is opened: no empty log is left behind,
and a log already at that path is not truncated."""
from __future__ import annotations

import pytest

from llm_mars.bt.errors import BTError
from llm_mars.match import MatchSpec, play_to_log

BAD = '<root BTCPP_format="4"><BehaviorTree ID="black_samurai"><NoSuchNode/></BehaviorTree></root>'


def test_a_refused_tree_leaves_no_log_and_keeps_an_old_one(tmp_path):
    out = tmp_path / "match.mcap"
    with pytest.raises(BTError, match="unknown node 'NoSuchNode'"):
        play_to_log(MatchSpec(seed=0), {"black_samurai": BAD}, out=out)
    assert not out.exists()
    out.write_bytes(b"an older log")
    with pytest.raises(BTError):
        play_to_log(MatchSpec(seed=0), {"black_samurai": BAD}, out=out)
    assert out.read_bytes() == b"an older log"


def test_a_tree_file_for_both_robots_must_hold_a_tree_for_each(tmp_path):
    from llm_mars.match import load_tree_arguments, tree_id_warnings

    one = tmp_path / "one.xml"
    one.write_text('<root BTCPP_format="4"><BehaviorTree ID="orange_shogun"><ReturnHome/></BehaviorTree></root>')
    with pytest.raises(ValueError, match="no tree with ID 'black_samurai': name the robot"):
        load_tree_arguments([str(one)])
    trees = load_tree_arguments([f"black_samurai={one}"])
    assert tree_id_warnings(trees) == ["the tree given for black_samurai is named 'orange_shogun': black_samurai "
                                       "runs it anyway (the main tree)"]
    assert tree_id_warnings(load_tree_arguments([f"orange_shogun={one}"])) == []  # the control


def test_match_refuses_an_empty_command_and_trees_with_a_command(tmp_path):
    from llm_mars.cli import main

    tree = tmp_path / "t.xml"
    tree.write_text('<root BTCPP_format="4"><BehaviorTree ID="black_samurai"><ReturnHome/></BehaviorTree></root>')
    assert main(["match", "--command", "", "--out", str(tmp_path / "a.mcap")]) == 2
    assert main(["match", "--tree", f"black_samurai={tree}", "--command", "go home",
                 "--out", str(tmp_path / "b.mcap")]) == 2
    assert not (tmp_path / "a.mcap").exists() and not (tmp_path / "b.mcap").exists()


def test_match_does_not_replace_a_log_named_by_hand_unless_forced(tmp_path, capsys):
    from llm_mars.cli import main

    kept = tmp_path / "kept.mcap"
    kept.write_bytes(b"a log someone kept")
    assert main(["match", "--seed", "0", "--until-done", "--opponents", "none", "--out", str(kept)]) == 2
    assert "the file exists" in capsys.readouterr().err and kept.read_bytes() == b"a log someone kept"
    tree = tmp_path / "t.xml"
    tree.write_text('<root BTCPP_format="4"><BehaviorTree ID="black_samurai"><AlwaysSuccess/></BehaviorTree>'
                    '<BehaviorTree ID="orange_shogun"><AlwaysSuccess/></BehaviorTree></root>')
    assert main(["match", "--tree", str(tree), "--until-done", "--opponents", "none", "--out", str(kept),
                 "--force"]) == 0
    assert kept.read_bytes()[:8] != b"a log so"
