"""One writer per log: a second writer of the same path is refused before it truncates anything, and a
reader tells a log still being written from one whose writer died."""
from __future__ import annotations

import pytest

from llm_mars.log.errors import LogInUseError
from llm_mars.log.reader import LogReader
from llm_mars.log.writer import LogWriter, being_written
from llm_mars.msgs.run import RunStarted


def _start() -> RunStarted:
    return RunStarted(t_ns=0, run_id="r", seed=1, team="blue", opponents="none", config={}, package_version="0")


def test_a_second_writer_of_the_same_path_is_refused_and_the_first_log_is_kept(tmp_path):
    path = tmp_path / "match.mcap"
    first = LogWriter(path)
    first.write(_start())
    with pytest.raises(LogInUseError, match="another process is writing"):
        LogWriter(path)
    first.close()
    assert LogReader(path).records()[0].event.run_id == "r"  # whole: nothing was truncated
    second = LogWriter(path)  # the lock is gone with the writer: the path can be written again
    second.close()


def test_a_log_being_written_is_told_apart_from_a_cut_one(tmp_path):
    path = tmp_path / "live.mcap"
    w = LogWriter(path, flush_interval_ns=1)
    w.write(_start())
    w.write(RunStarted(t_ns=2_000_000_000, run_id="r2", seed=1, team="blue", opponents="none", config={},
                       package_version="0"))
    assert being_written(path)
    live = LogReader(path)  # its closed chunks read as they are, and why they end there
    assert live.recovered and live.being_written
    w.close()
    assert not being_written(path) and not LogReader(path).being_written
