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
