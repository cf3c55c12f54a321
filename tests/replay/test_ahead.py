"""Perception worked ahead in worker processes: what a replay in line derives, its errors as raised."""
from __future__ import annotations

import base64
from pathlib import Path

import pytest

from llm_mars.log import LogWriter
from llm_mars.msgs import RunStarted, Timestamp
from llm_mars.msgs.foxglove import CompressedImage
from llm_mars.perception.detect import DetectionError
from llm_mars.replay import ahead, consumers, replay_consumers

GOLDEN = Path(__file__).resolve().parents[2] / "replay" / "goto_funny_seed2.mcap"  # 17 camera frames


@pytest.fixture
def started(monkeypatch) -> list[int]:
    """Work ahead from the first frame, and count the workers started."""
    monkeypatch.setattr(consumers, "AHEAD_MIN_RECORDS", 1)
    counts: list[int] = []
    real_start = ahead.AheadConsumer.start

    def start(self, run, commands):
        counts.append(self._n)
        real_start(self, run, commands)

    monkeypatch.setattr(ahead.AheadConsumer, "start", start)
    return counts


def test_worked_ahead_the_replay_derives_what_it_derives_in_line(started):
    in_line = replay_consumers(GOLDEN, ["perception", "localization"], workers=1, verify=True)
    assert started == []
    worked_ahead = replay_consumers(GOLDEN, ["perception", "localization"], workers=2, verify=True)
    assert started == [2]
    assert in_line.ok is True and worked_ahead.ok is True
    assert worked_ahead.derived_counts["/camera/detections"] == 17
    assert worked_ahead.derived_hashes == in_line.derived_hashes


def test_few_frames_or_perception_alone_are_detected_in_line(monkeypatch):
    monkeypatch.setattr(ahead.AheadConsumer, "start", lambda *a: pytest.fail("workers started"))
    both = replay_consumers(GOLDEN, ["perception", "dead_reckoning"], workers=2)  # 17 frames: too few
    assert both.derived_counts["/camera/detections"] == 17
    monkeypatch.setattr(consumers, "AHEAD_MIN_RECORDS", 1)
    alone = replay_consumers(GOLDEN, ["perception"], workers=2)  # in line, OpenCV's threads use the cores
    assert alone.derived_counts == {"/camera/detections": 17}


def _log_with_a_bad_frame(path: Path) -> Path:
    empty = base64.b64encode(b"").decode()  # valid base64 of no image: the first frame fails
    with LogWriter(path) as w:
        w.write(RunStarted(t_ns=0, run_id="r", seed=1, team="blue", opponents="none", config={},
                           package_version="0.1.0"))
        for i, data in enumerate((empty, "not base64!")):
            w.write(CompressedImage(timestamp=Timestamp.from_ns((i + 1) * 200_000_000), frame_id="camera",
                                    format="jpeg", data=data))
    return path


def test_a_frame_that_fails_raises_the_consumers_error_as_in_line(tmp_path, started):
    log = _log_with_a_bad_frame(tmp_path / "bad.mcap")
    with pytest.raises(DetectionError) as in_line:
        replay_consumers(log, ["perception", "dead_reckoning"], workers=1)
    with pytest.raises(DetectionError) as worked_ahead:
        replay_consumers(log, ["perception", "dead_reckoning"], workers=2)
    assert started == [2]
    assert str(worked_ahead.value) == str(in_line.value)
    assert "not a decodable image (0 bytes)" in str(in_line.value)
