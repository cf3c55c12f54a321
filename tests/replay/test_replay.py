"""Consumer replay: verify passes on a log made by the same consumer, and names the first divergence."""
from __future__ import annotations

from pathlib import Path

import pytest

from llm_mars.log import LogReader, LogWriter
from llm_mars.msgs import LogLine, Pose, PoseEstimated, Timestamp
from llm_mars.record import make_record
from llm_mars.replay import ConsumerUnavailableError, ReplayError, replay_consumers
from llm_mars.replay import registry
from llm_mars.localization.dead_reckoning import DeadReckoningConfig, DeadReckoningConsumer
from llm_mars.replay.diff import first_difference, format_pair
from llm_mars.synthetic.match_log import SyntheticMatchConfig, synthetic_match_events, write_synthetic_match

DURATION_S = 4.0  # 160 odometry readings per robot


class TweakedDeadReckoning(DeadReckoningConsumer):
    """The same fold with a slightly different odometry gain: every estimate moves a little."""

    def __init__(self) -> None:
        super().__init__(DeadReckoningConfig(gain=1.001))


class EstimateEcho:
    """Reads pose estimates and logs their x: shows which estimates a downstream consumer was fed."""

    name = "echo"
    derived_topics = (LogLine.TOPIC,)

    def initial(self, run):
        return 0

    def step(self, state, record):
        if isinstance(record.event, PoseEstimated) and record.robot == "black_samurai":
            x = record.event.pose.position.x
            return state + 1, [(LogLine(timestamp=Timestamp.from_ns(record.log_time_ns), level=1,
                                        message=f"{x!r}", name="echo", file="", line=0), None)]
        return state, []


@pytest.fixture(scope="module")
def log(tmp_path_factory) -> Path:
    return write_synthetic_match(tmp_path_factory.mktemp("replay") / "match.mcap",
                                 SyntheticMatchConfig(duration_s=DURATION_S))


@pytest.fixture
def test_consumers(monkeypatch):
    for name, attr in (("tweaked", "TweakedDeadReckoning"), ("echo", "EstimateEcho")):
        monkeypatch.setitem(registry.CONSUMERS, name, registry.ConsumerSpec(name, __name__, attr, "test"))


def test_verify_passes_on_a_log_made_by_the_same_consumer(log):
    result = replay_consumers(log, ["dead_reckoning"], verify=True)
    assert result.ok is True
    assert result.divergence is None
    assert result.recorded_counts == result.derived_counts == {
        "/black_samurai/pose_estimate": 160, "/orange_shogun/pose_estimate": 160}
    assert result.records_in == 1 + 2 * 160  # RunStarted and the odometry (the consumer declares its inputs)
    assert "verify: ok" in result.summary()


def test_a_changed_consumer_fails_with_the_first_divergence_named(log, test_consumers):
    result = replay_consumers(log, ["tweaked"], verify=True)
    assert result.ok is False
    d = result.divergence
    assert (d.kind, d.topic, d.t_ns, d.index) == ("content", "/black_samurai/pose_estimate", 25_000_000, 0)
    assert d.field.startswith("pose.position.")
    assert d.recorded != d.derived and abs(d.recorded - d.derived) < 1e-4
    message = d.message()
    assert message.startswith(f"/black_samurai/pose_estimate at 0.025 s (event #0): {d.field} ")
    a, b = format_pair(d.recorded, d.derived)
    assert f"{a} != {b}" in message and a != b


def _rewrite(src: Path, dst: Path, keep) -> None:
    with LogWriter(dst) as out:
        for record in LogReader(src).records():
            if keep(record):
                out.write(record.event, record.robot)


def test_a_missing_recorded_event_is_a_divergence(log, tmp_path):
    cut = tmp_path / "fewer.mcap"  # the orange estimates stop at 2 s in the log; the replay goes on
    _rewrite(log, cut, lambda r: not (r.topic == "/orange_shogun/pose_estimate" and r.log_time_ns > 2_000_000_000))
    result = replay_consumers(cut, ["dead_reckoning"], verify=True)
    d = result.divergence
    assert (d.kind, d.topic, d.index, d.t_ns) == ("extra", "/orange_shogun/pose_estimate", 80, 2_025_000_000)
    assert result.recorded_counts["/orange_shogun/pose_estimate"] == 80
    assert result.derived_counts["/orange_shogun/pose_estimate"] == 160
    assert "recorded 80, replayed 160" in d.message()


def test_an_extra_recorded_event_is_a_divergence(log, tmp_path):
    more = tmp_path / "more.mcap"
    events = synthetic_match_events(SyntheticMatchConfig(duration_s=DURATION_S))
    with LogWriter(more) as out:
        for event, robot in events:
            out.write(event, robot)
        out.write(PoseEstimated(timestamp=Timestamp.from_ns(4_500_000_000), frame_id="field",
                                pose=Pose.planar(1.0, 1.0, 0.0)), "black_samurai")
    d = replay_consumers(more, ["dead_reckoning"], verify=True).divergence
    assert (d.kind, d.topic, d.index, d.t_ns) == ("missing", "/black_samurai/pose_estimate", 160, 4_500_000_000)


def test_window_limits_the_derived_output_but_folds_from_the_start(log, test_consumers):
    full = replay_consumers(log, ["dead_reckoning"])
    part = replay_consumers(log, ["dead_reckoning"], start_s=1.0, end_s=2.0, verify=True)
    assert part.ok is True
    assert part.derived_counts == {"/black_samurai/pose_estimate": 40, "/orange_shogun/pose_estimate": 40}
    assert full.derived_hashes != part.derived_hashes
    with pytest.raises(ReplayError, match="empty window"):
        replay_consumers(log, ["dead_reckoning"], start_s=2.0, end_s=1.0)


def test_out_path_holds_run_started_and_the_derived_events(log, tmp_path):
    out = tmp_path / "derived.mcap"
    result = replay_consumers(log, ["dead_reckoning"], out_path=out)
    records = LogReader(out).records()
    assert records[0].topic == "/run/started"
    assert len(records) == 1 + sum(result.derived_counts.values())
    assert {r.topic for r in records[1:]} == {"/black_samurai/pose_estimate", "/orange_shogun/pose_estimate"}
    recorded = [r for r in LogReader(log).records(topics=["/black_samurai/pose_estimate"])]
    replayed = [r for r in records if r.topic == "/black_samurai/pose_estimate"]
    assert [r.event for r in replayed] == [r.event for r in recorded]


def test_topic_filter_feeds_only_those_topics(log):
    result = replay_consumers(log, ["dead_reckoning"], topics=["/black_samurai/odom"], verify=True)
    assert result.derived_counts == {"/black_samurai/pose_estimate": 160}
    assert result.divergence.kind == "missing" and result.divergence.topic == "/orange_shogun/pose_estimate"


def test_later_consumers_see_what_earlier_ones_derived(log, test_consumers):
    chained = replay_consumers(log, ["tweaked", "echo"], out_path=None)
    alone = replay_consumers(log, ["echo"])  # fed the recorded estimates
    assert chained.derived_counts["/rosout"] == alone.derived_counts["/rosout"] == 160
    assert chained.derived_hashes["/rosout"] != alone.derived_hashes["/rosout"]


def test_a_consumer_that_has_not_landed_gives_a_clear_error(log, monkeypatch):
    monkeypatch.setitem(registry.CONSUMERS, "qa_context",
                        registry.ConsumerSpec("qa_context", "llm_mars.not_written_yet", "Consumer", "test"))
    with pytest.raises(ConsumerUnavailableError, match="consumer 'qa_context' is not available"):
        replay_consumers(log, ["qa_context"])
    with pytest.raises(ConsumerUnavailableError, match="unknown consumer 'nope'"):
        replay_consumers(log, ["nope"])


def test_a_log_without_run_started_is_refused(tmp_path):
    path = tmp_path / "norun.mcap"
    with LogWriter(path) as out:
        out.write(LogLine(timestamp=Timestamp.from_ns(0), level=2, message="x", name="t", file="", line=0))
    with pytest.raises(ReplayError, match="no RunStarted"):
        replay_consumers(path, ["dead_reckoning"])


def test_first_difference_names_the_field_path():
    assert first_difference({"a": {"b": [1, 2, 3]}}, {"a": {"b": [1, 2, 4]}}) == ("a.b[2]", 3, 4)
    assert first_difference({"a": 1, "b": 2}, {"a": 1, "b": 2}) is None
    assert first_difference({"a": [1]}, {"a": [1, 2]}) == ("a.length", 1, 2)
    assert first_difference({"a": 1}, {"a": 1, "c": 0}) == ("c", "<missing>", 0)
    assert first_difference({"a": 1}, {"a": 1.0}) == ("a", 1, 1.0)  # a type change is a change
    assert format_pair(0.51234, 0.5123) == ("0.51234", "0.51230")
    assert format_pair(0.1234567891, 0.1234567890) == ("0.1234567891", "0.1234567890")


def test_dead_reckoning_state_is_not_mutated(log):
    consumer = DeadReckoningConsumer()
    run = LogReader(log).run()
    state = consumer.initial(run)
    before = dict(state)
    odom = LogReader(log).records(topics=["/black_samurai/odom"])[0]
    new_state, out = consumer.step(state, odom)
    assert state == before and new_state != state and len(out) == 1
    assert make_record(*out[0]).topic == "/black_samurai/pose_estimate"


def _camera_log(path: Path, seconds: float) -> None:
    """Frames of a robot crossing the table at 5 Hz and, as live, perception's detections 0.1 s after each."""
    import base64

    import numpy as np

    from llm_mars.msgs import CompressedImage, RunStarted
    from llm_mars.perception.detect import PerceptionConsumer
    from llm_mars.sim.camera import CameraScene, SceneRobot, render_frame

    perception, rng = PerceptionConsumer(), np.random.default_rng(5)
    with LogWriter(path) as w:
        w.write(RunStarted(t_ns=0, run_id="r", seed=1, team="blue", opponents="none", config={},
                           package_version="0.1.0"))
        for k in range(int(seconds * 5)):
            t_ns = k * 200_000_000
            jpeg = render_frame(CameraScene((SceneRobot(2, 0.5 + 0.1 * k, 1.2, 0.3),), ()), rng)
            frame = CompressedImage(timestamp=Timestamp.from_ns(t_ns), frame_id="camera",
                                    data=base64.b64encode(jpeg).decode(), format="jpeg")
            w.write(frame)
            for event, robot in perception.step(None, make_record(frame))[1]:
                w.write(event, robot)


def test_a_cut_log_is_replayed_and_verified_up_to_where_every_topic_is_complete(tmp_path):
    from mcap.reader import make_reader

    full = tmp_path / "full.mcap"
    _camera_log(full, seconds=3.0)
    with open(full, "rb") as f:
        chunks = sorted(make_reader(f).get_summary().chunk_indexes, key=lambda c: c.chunk_start_offset)
    # Cut after the events' chunk of second 2 (detections at 2.1..2.9 s) and before its camera chunk (their
    # frames): checked to the end of the file, the replay would miss those five detections.
    first = next(c for c in chunks if c.message_start_time >= 2_000_000_000)
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(full.read_bytes()[: first.chunk_start_offset + first.chunk_length])
    assert len(LogReader(cut).records(topics=["/camera/detections"])) == 15
    result = replay_consumers(cut, ["perception"], verify=True)
    assert result.ok, result.summary()
    assert result.cut_at_ns == 1_800_000_000
    assert result.derived_counts == {"/camera/detections": 9}  # frames 0.0..1.6 s; 1.8 s's is due at 1.9 s
    assert "complete up to 1.800 s" in result.summary() and result.to_json()["cut_at_s"] == 1.8
    assert replay_consumers(full, ["perception"], verify=True).cut_at_ns is None  # a finished log: all of it
    with pytest.raises(ReplayError, match="complete up to 1.800 s only"):
        replay_consumers(cut, ["perception"], start_s=2.5)
