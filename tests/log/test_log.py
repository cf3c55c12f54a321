from __future__ import annotations

import io
import shutil

import pytest
from mcap.reader import make_reader
from mcap.writer import Writer

from llm_mars.cli import main
from llm_mars.log import (
    CorruptLogError, EmptyLogError, LogNotFoundError, LogReader, LogWriter, NotALogError, check_log, log_info,
    read_records, recover_log,
)
from llm_mars.msgs import EVENT_TYPES, PoseEstimated, Pose, RunStarted, Timestamp, WheelOdometry
from tests.event_examples import covered_types, examples

NS = 1_000_000_000


def odom(t_ns: int, robot: str = "black_samurai") -> WheelOdometry:
    return WheelOdometry(t_ns=t_ns, robot=robot, dx_m=t_ns * 1e-12, dy_m=0.0, dyaw_rad=0.001,
                         vx_mps=0.4, vy_mps=0.0, wz_radps=0.04)


def write_match_like(path, seconds: float = 6.0, step_ns: int = 25_000_000) -> int:
    """A run of odometry and pose events, 40 Hz for two robots; returns how many events."""
    n = 0
    with LogWriter(path) as w:
        w.write(RunStarted(t_ns=0, run_id="r", seed=1, team="blue", opponents="none", config={},
                           package_version="0.1.0"))
        n += 1
        t = 0
        while t < seconds * NS:
            for robot in ("black_samurai", "orange_shogun"):
                w.write(odom(t, robot))
                w.write(PoseEstimated(timestamp=Timestamp.from_ns(t), frame_id="field",
                                      pose=Pose.planar(t * 1e-10, 1.0, 0.0)), robot=robot)
                n += 2
            t += step_ns
    return n


def test_every_event_type_has_an_example():
    assert covered_types() == set(EVENT_TYPES)


def test_round_trip_of_every_event_type_through_a_real_mcap_file(tmp_path):
    path = tmp_path / "all.mcap"
    items = examples()
    with LogWriter(path) as w:
        for event, robot in items:
            w.write(event, robot)
    records = LogReader(path).records()
    assert not LogReader(path).recovered
    expected = sorted(((e.topic(r), e.stamp_ns(), e) for e, r in items), key=lambda x: x[1])
    assert [(r.topic, r.log_time_ns, r.event) for r in records] == expected
    assert all(type(r.event) is type(e) for r, (_, _, e) in zip(records, expected))
    assert check_log(path).ok


def test_topics_are_ros_style_and_robot_comes_from_the_topic(tmp_path):
    path = tmp_path / "t.mcap"
    with LogWriter(path) as w:
        w.write(PoseEstimated(timestamp=Timestamp.from_ns(5), frame_id="field", pose=Pose.planar(1, 2, 0)),
                robot="orange_shogun")
        w.write(odom(10))
    recs = read_records(path)
    assert [r.topic for r in recs] == ["/orange_shogun/pose_estimate", "/black_samurai/odom"]
    assert [r.robot for r in recs] == ["orange_shogun", "black_samurai"]


def test_reader_filters_by_topic_and_time_range_in_log_time_order(tmp_path):
    path = tmp_path / "f.mcap"
    with LogWriter(path) as w:
        for t in (30, 10, 20, 20):  # out of order on purpose; ties keep write order
            w.write(odom(t * NS // 10))
        w.write(odom(15 * NS // 10, robot="orange_shogun"))
    recs = read_records(path, topics=["/black_samurai/odom"], start_ns=NS, end_ns=3 * NS)
    assert [r.log_time_ns for r in recs] == [NS, 2 * NS, 2 * NS]
    everything = read_records(path)
    assert [r.log_time_ns for r in everything] == sorted(r.log_time_ns for r in everything)


def test_a_few_topics_are_read_through_the_message_index_as_a_full_walk_reads_them(tmp_path):
    from llm_mars.log.bulk import _fast_scan

    path = tmp_path / "f.mcap"
    write_match_like(path, seconds=3.0)
    reader = LogReader(path)
    assert reader.summary is not None and len(reader.summary.chunk_indexes) >= 3
    wanted = {"/orange_shogun/odom", "/black_samurai/pose_estimate", "/run/started"}
    indexed = _fast_scan(path, wanted, reader.summary)
    full = _fast_scan(path, None)
    assert indexed is not None and full is not None
    picked = [(t, n, d) for t, n, d in zip(full.topics, full.log_times_ns, full.data) if t in wanted]
    assert list(zip(indexed.topics, indexed.log_times_ns, indexed.data)) == picked and len(picked) == 1 + 2 * 120
    assert [r.event for r in reader.records(topics=wanted)] == [r.event for r in read_records(path) if r.topic in wanted]


def _frame(t_ns: int):
    import base64

    from llm_mars.msgs import CompressedImage

    return CompressedImage(timestamp=Timestamp.from_ns(t_ns), frame_id="camera", format="jpeg",
                           data=base64.b64encode(bytes([t_ns % 251]) * 3000).decode())


def _scan(t_ns: int):
    from llm_mars.msgs import LaserScan

    return LaserScan(timestamp=Timestamp.from_ns(t_ns), frame_id="black_samurai/laser", pose=Pose.planar(0, 0, 0),
                     start_angle=0.0, end_angle=3.0, ranges=[1.0, 2.0], intensities=[0.0, 9.0])


def write_with_sensors(path, seconds: float = 3.0) -> list[tuple[str, int]]:
    """Odometry at 40 Hz, scans at 10 Hz, camera frames at 5 Hz, at shared times; (topic, time) as written."""
    written = []
    with LogWriter(path) as w:
        w.write(RunStarted(t_ns=0, run_id="r", seed=1, team="blue", opponents="none", config={},
                           package_version="0.1.0"))
        written.append(("/run/started", 0))
        for t in range(0, int(seconds * NS), 25_000_000):
            w.write(odom(t))
            written.append(("/black_samurai/odom", t))
            if t % 100_000_000 == 0:
                w.write(_scan(t), "black_samurai")
                written.append(("/black_samurai/scan", t))
            if t % 200_000_000 == 0:
                w.write(_frame(t))
                written.append(("/camera/image/compressed", t))
    return written


def test_camera_frames_and_scans_have_chunks_of_their_own_and_read_back_in_write_order(tmp_path, monkeypatch):
    from mcap.reader import make_reader as mcap_reader

    from llm_mars.log import bulk

    path = tmp_path / "s.mcap"
    written = write_with_sensors(path)
    reader = LogReader(path)
    channels = {c.id: c.topic for c in reader.summary.channels.values()}
    held = [{channels[i] for i in c.message_index_offsets} for c in reader.summary.chunk_indexes]
    assert {"/camera/image/compressed"} in held and {"/black_samurai/scan"} in held
    assert all(len(h) == 1 or not h & {"/camera/image/compressed", "/black_samurai/scan"} for h in held)
    # Equal times across chunk groups come back in the order written, through every read path.
    assert [(r.topic, r.log_time_ns) for r in reader.records()] == written
    batch = bulk.scan_messages(path)
    assert list(zip(batch.topics, batch.log_times_ns)) == written
    with open(path, "rb") as f:  # any MCAP reader sees one file: every message, in log-time order
        seen = [(c.topic, m.log_time) for _, c, m in mcap_reader(f).iter_messages(log_time_order=True)]
    assert sorted(seen, key=lambda x: x[1]) == seen and sorted(seen) == sorted(written)
    # A reader of other topics never decompresses the camera's or the scans' chunks.
    sizes: list[int] = []
    real = bulk._decompress
    monkeypatch.setattr(bulk, "_decompress", lambda c, data, size: sizes.append(size) or real(c, data, size))
    odom_only = reader.records(topics=["/black_samurai/odom"])
    assert [(r.topic, r.log_time_ns) for r in odom_only] == [w for w in written if w[0] == "/black_samurai/odom"]
    with_odom = [c for c, h in zip(reader.summary.chunk_indexes, held) if "/black_samurai/odom" in h]
    assert sorted(sizes) == sorted(c.uncompressed_size for c in with_odom)
    sizes.clear()
    batch = bulk.scan_messages(path, {"/black_samurai/odom", "/run/started"})  # what a replay reads
    assert list(zip(batch.topics, batch.log_times_ns)) == [w for w in written
                                                           if "scan" not in w[0] and "camera" not in w[0]]
    assert sorted(sizes) == sorted(c.uncompressed_size for c in with_odom)


def test_a_cut_file_with_chunk_groups_recovers_in_write_order(tmp_path):
    path = tmp_path / "s.mcap"
    written = write_with_sensors(path, seconds=4.0)
    data = path.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: int(len(data) * 0.7)])
    got = [(r.topic, r.log_time_ns) for r in LogReader(cut).records()]
    assert LogReader(cut).recovered and len(got) > len(written) // 3
    assert got == [w for w in written if w in set(got)]  # what was kept, in the order written
    assert {"/camera/image/compressed", "/black_samurai/scan", "/black_samurai/odom"} <= {t for t, _ in got}


def _cut_after_first_chunk_from(full, t_ns: int) -> bytes:
    """The file's bytes up to the end of its first chunk that starts at ``t_ns`` or later."""
    with open(full, "rb") as f:
        chunks = sorted(make_reader(f).get_summary().chunk_indexes, key=lambda c: c.chunk_start_offset)
    first = next(c for c in chunks if c.message_start_time >= t_ns)
    return full.read_bytes()[: first.chunk_start_offset + first.chunk_length]


def test_a_cut_file_says_up_to_when_every_topic_is_complete(tmp_path):
    full = tmp_path / "s.mcap"
    written = write_with_sensors(full, seconds=4.0)
    assert LogReader(full).complete_until_ns() is None  # a finished file is whole
    # Each second's chunks are closed group after group (events, camera, scans): cut after the events' chunk
    # of second 2, the file has odometry to 2.975 s but frames and scans only to the end of second 1.
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(_cut_after_first_chunk_from(full, 2 * NS))
    reader = LogReader(cut)
    kept = [(r.topic, r.log_time_ns) for r in reader.records()]
    assert max(t for topic, t in kept if topic.endswith("/odom")) == 2 * NS + 975_000_000
    assert max(t for topic, t in kept if topic.startswith("/camera")) == 1_800_000_000
    assert reader.complete_until_ns() == 1_800_000_000
    assert [w for w in written if w[1] <= 1_800_000_000] == [k for k in kept if k[1] <= 1_800_000_000]
    # `log recover` keeps every message and the mark: its whole file says the same time.
    recover_log(cut, tmp_path / "fixed.mcap")
    fixed = LogReader(tmp_path / "fixed.mcap")
    assert not fixed.recovered and fixed.complete_until_ns() == 1_800_000_000 and len(fixed.records()) == len(kept)


def test_a_cut_file_with_a_damaged_chunk_records_its_gap_from_the_scan(tmp_path):
    """No summary to ask: the damaged chunk's times come from its header, its topics and count from the
    message index records the writer put after it. `log recover` keeps both marks: the cut and the gap."""
    full = tmp_path / "full.mcap"
    write_match_like(full, seconds=4.0)
    with open(full, "rb") as f:
        chunks = sorted(make_reader(f).get_summary().chunk_indexes, key=lambda c: c.chunk_start_offset)
    second, last = chunks[1], chunks[-1]
    data = bytearray(full.read_bytes()[: last.chunk_start_offset + last.chunk_length])  # cut: no summary
    for i in range(second.chunk_start_offset + second.chunk_length // 2, second.chunk_start_offset
                   + second.chunk_length // 2 + 32):
        data[i] ^= 0xFF
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(bytes(data))
    lost = [r for r in read_records(full) if second.message_start_time <= r.log_time_ns <= second.message_end_time]
    reader = LogReader(cut)
    assert reader.recovered and len(reader.damaged) == 1
    gap = reader.damaged[0]
    assert (gap.start_ns, gap.end_ns, gap.messages) == (second.message_start_time, second.message_end_time,
                                                        len(lost))
    assert gap.topics == sorted({r.topic for r in lost}) and gap.offset == second.chunk_start_offset
    assert gap.bytes == second.chunk_length
    report = recover_log(cut, tmp_path / "fixed.mcap")
    fixed = LogReader(tmp_path / "fixed.mcap")
    assert report.gaps == (gap,) and fixed.gaps() == (gap,) and fixed.damaged == ()
    assert fixed.complete_until_ns() is not None and check_log(tmp_path / "fixed.mcap").ok


def test_same_events_written_twice_give_byte_identical_files():
    blobs = []
    for _ in range(2):
        buf = io.BytesIO()
        with LogWriter(buf) as w:
            for event, robot in examples():
                w.write(event, robot)
        blobs.append(buf.getvalue())
    assert blobs[0] == blobs[1]


def test_chunks_close_every_simulated_second(tmp_path):
    path = tmp_path / "c.mcap"
    write_match_like(path, seconds=5.0)
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    ends = sorted(c.message_end_time for c in summary.chunk_indexes)
    assert len(ends) >= 5
    assert all(b - a <= NS for a, b in zip(ends, ends[1:]))


@pytest.mark.parametrize("fraction", [0.5, 0.9])
def test_recovery_of_a_cut_file_keeps_every_message_of_every_closed_chunk(tmp_path, fraction):
    full = tmp_path / "full.mcap"
    write_match_like(full, seconds=8.0)
    data = full.read_bytes()
    cut_at = int(len(data) * fraction)
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[:cut_at])
    with open(full, "rb") as f:
        reader = make_reader(f)
        closed = [c for c in reader.get_summary().chunk_indexes if c.chunk_start_offset + c.chunk_length <= cut_at]
    expected = sum(1 for r in read_records(full) if any(
        c.message_start_time <= r.log_time_ns <= c.message_end_time for c in closed))
    assert LogReader(cut).recovered
    report = recover_log(cut, tmp_path / "fixed.mcap")
    assert report.messages_kept == expected > 0
    fixed = LogReader(tmp_path / "fixed.mcap")
    assert not fixed.recovered
    assert len(fixed.records()) == expected
    assert check_log(tmp_path / "fixed.mcap").ok
    assert fixed.run() is not None


def test_a_writer_that_never_finished_loses_at_most_one_second(tmp_path):
    path = tmp_path / "crash.mcap"
    w = LogWriter(path)
    t = 0
    while t <= 5_500_000_000:
        w.write(odom(t))
        t += 25_000_000
    shutil.copy(path, tmp_path / "snapshot.mcap")  # the bytes on disk at the moment of a crash
    w.close()
    recs = LogReader(tmp_path / "snapshot.mcap").records()
    assert recs[-1].log_time_ns >= 5_500_000_000 - NS


def test_check_names_the_first_bad_message(tmp_path):
    path = tmp_path / "bad.mcap"
    with open(path, "wb") as f:
        w = Writer(f)
        w.start()
        sid = w.register_schema("llm_mars.WheelOdometry", "jsonschema", b"{}")
        cid = w.register_channel("/black_samurai/odom", "json", sid)
        w.add_message(cid, log_time=5, data=odom(5).model_dump_json().encode(), publish_time=5)
        w.add_message(cid, log_time=7, data=b'{"t_ns": 7, "robot": "black_samurai"}', publish_time=7)
        w.finish()
    result = check_log(path)
    assert not result.ok
    assert "message #1 on /black_samurai/odom at t=7 ns" in result.first_problem
    assert "dx_m" in result.first_problem
    with pytest.raises(CorruptLogError, match="t=7 ns"):
        read_records(path)


def test_bad_paths_and_foreign_files_raise_clear_errors(tmp_path):
    with pytest.raises(LogNotFoundError, match="no such file"):
        LogReader(tmp_path / "missing.mcap")
    (tmp_path / "empty.mcap").write_bytes(b"")
    with pytest.raises(EmptyLogError, match="empty file"):
        LogReader(tmp_path / "empty.mcap")
    (tmp_path / "notes.txt").write_text("hello, not a log\n")
    with pytest.raises(NotALogError, match="not an MCAP file"):
        LogReader(tmp_path / "notes.txt")
    (tmp_path / "head.mcap").write_bytes(b"\x89MCAP0\r\n\x01\x02")
    with pytest.raises(CorruptLogError, match="no complete chunk"):
        LogReader(tmp_path / "head.mcap")


@pytest.mark.parametrize("name,content,needle", [
    ("missing.mcap", None, "no such file"),
    ("empty.mcap", b"", "empty file"),
    ("text.mcap", b"just some text\n", "not an MCAP file"),
])
def test_log_info_cli_gives_one_clear_line_and_exit_2(tmp_path, capsys, name, content, needle):
    path = tmp_path / name
    if content is not None:
        path.write_bytes(content)
    code = main(["log", "info", str(path)])
    err = capsys.readouterr().err
    assert code == 2
    assert needle in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_log_info_cli_on_a_truncated_file_shows_the_recovered_view(tmp_path, capsys):
    full = tmp_path / "full.mcap"
    write_match_like(full, seconds=4.0)
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(full.read_bytes()[: int(full.stat().st_size * 0.7)])
    assert main(["log", "info", str(cut)]) == 0
    out = capsys.readouterr().out
    assert "unfinished file" in out and "/black_samurai/odom" in out
    info = log_info(cut)
    assert info.recovered and 0 < info.message_count < log_info(full).message_count


def test_log_recover_cli_reports_kept_messages(tmp_path, capsys):
    full = tmp_path / "full.mcap"
    n = write_match_like(full, seconds=3.0)
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(full.read_bytes()[: int(full.stat().st_size * 0.5)])
    assert main(["log", "recover", str(cut), str(tmp_path / "out.mcap")]) == 0
    out = capsys.readouterr().out
    assert "recovered: kept" in out
    kept = log_info(tmp_path / "out.mcap").message_count
    assert 0 < kept < n
    assert main(["log", "check", str(tmp_path / "out.mcap")]) == 0


def test_lean_writer_writes_the_same_bytes_as_mcaps_writer(monkeypatch):
    """LeanWriter reaches into mcap's Writer: at mcap's zstd level its file must match mcap's own, chunk
    splits included; at its own level it holds the same messages."""
    from mcap.reader import make_reader

    from llm_mars.log import lean_mcap
    from llm_mars.log.lean_mcap import LeanWriter

    def written(writer_type) -> bytes:
        out = io.BytesIO()
        w = writer_type(out, chunk_size=4096)
        w.start(profile="", library="test")
        schema = w.register_schema(name="s", encoding="jsonschema", data=b"{}")
        channels = [w.register_channel(topic=f"/t{i}", message_encoding="json", schema_id=schema) for i in range(3)]
        for k in range(500):  # out-of-order times and sizes that cross the chunk limit
            t = (k * 7919) % 1000 * 1_000_000
            w.add_message(channels[k % 3], t, b"x" * (k % 97), t + 1, sequence=k)
            if k == 250:
                w.flush()
        w.finish()
        return out.getvalue()

    lean = LeanWriter(io.BytesIO())
    assert lean._lean, "mcap's Writer internals changed: LeanWriter fell back to the slow add_message"
    ours = written(LeanWriter)
    mcaps = written(Writer)

    def messages(data: bytes) -> list[tuple[int, int, bytes]]:
        return [(m.channel_id, m.log_time, m.data) for _, _, m in make_reader(io.BytesIO(data)).iter_messages()]

    assert messages(ours) == messages(mcaps) and len(messages(ours)) == 500
    monkeypatch.setattr(lean_mcap, "ZSTD_LEVEL", 3)
    assert written(LeanWriter) == mcaps


def test_a_tee_sink_writes_each_event_to_every_sink_in_order():
    from llm_mars.msgs.run import MatchEnded
    from llm_mars.record import ListSink, TeeSink

    a, b = ListSink(), ListSink()
    tee = TeeSink(a, b)
    for t in (1, 2):
        tee.write(MatchEnded(t_ns=t, reason="time_up", scores={"blue": 0}, breakdown={}))
    assert [r.event.t_ns for r in a.records] == [r.event.t_ns for r in b.records] == [1, 2]
