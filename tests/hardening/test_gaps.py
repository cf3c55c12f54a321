"""A log with one damaged chunk, recovered: the gap is recorded in the file and every reader reports it.

The log is the short real match of conftest.py (about 3.5 s); one chunk of its events (the second
second, not camera frames or scans) gets 64 bytes flipped, so its CRC fails while the file's framing
and summary stay whole. `log recover` skips the chunk and writes a `gap` metadata record: which
topics, which log-time range (integer ns), how many messages and bytes. Then `log info`, `log check`,
`ask`, `sql` and `replay --verify` each say so; the undamaged log is the control, with no gap anywhere.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from llm_mars.log import LogReader, check_log, log_info, recover_log
from llm_mars.log.codec import DecodeError, decode_metadata, encode_metadata
from llm_mars.log.gaps import LogGap
from llm_mars.log.reader import GAP_METADATA
from llm_mars.log.writer import chunk_group

from .conftest import run_cli
from .test_bad_logs import _chunk_offsets, _flip


@pytest.fixture(scope="module")
def damaged(short_log: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The short log, a copy with one damaged chunk of events, and what `log recover` makes of that copy."""
    d = tmp_path_factory.mktemp("gaps")
    start, length = _chunk_offsets(short_log)[1]  # the second chunk of events: 1 s .. 2 s
    paths = {"whole": short_log, "damaged": d / "damaged.mcap", "recovered": d / "recovered.mcap"}
    paths["damaged"].write_bytes(_flip(short_log.read_bytes(), start + length // 2, 64))
    recover_log(paths["damaged"], paths["recovered"])
    return paths


@pytest.fixture(scope="module")
def gap(damaged: dict[str, Path]) -> LogGap:
    gaps = LogReader(damaged["recovered"]).gaps()
    assert len(gaps) == 1, gaps
    return gaps[0]


def test_recover_records_exactly_what_the_damaged_chunk_held(damaged: dict[str, Path], gap: LogGap) -> None:
    whole = LogReader(damaged["whole"]).records()
    kept = LogReader(damaged["recovered"]).records()
    # The chunk held the events (chunk group 0) logged in [start, end]; those, and only those, are gone.
    held = [r for r in whole if chunk_group(r.topic) == 0 and gap.start_ns <= r.log_time_ns <= gap.end_ns]
    assert gap.messages == len(held) == len(whole) - len(kept) > 0
    assert gap.topics == sorted({r.topic for r in held}) and gap.channel_ids == []
    assert isinstance(gap.start_ns, int) and isinstance(gap.end_ns, int)
    assert 1_000_000_000 <= gap.start_ns <= gap.end_ns < 2_000_000_000
    assert gap.reason == "CRC mismatch" and gap.bytes == _chunk_offsets(damaged["whole"])[1][1]
    assert gap.offset == _chunk_offsets(damaged["whole"])[1][0]
    # The record is an MCAP metadata record named "gap" whose fields any MCAP reader lists as text.
    from mcap.reader import make_reader

    with open(damaged["recovered"], "rb") as f:
        records = [m for m in make_reader(f).iter_metadata() if m.name == GAP_METADATA]
    assert [decode_metadata(LogGap, m.metadata) for m in records] == [gap]
    assert records[0].metadata["start_ns"] == str(gap.start_ns)
    # The damaged file, read in salvage, finds the same gap the recovered file records.
    salvaged = LogReader(damaged["damaged"], salvage=True)
    assert len(salvaged.records()) == len(kept) and salvaged.damaged == (gap,)


def test_log_info_names_the_gap_and_describes_the_readable_part_of_the_damaged_file(
        damaged: dict[str, Path], gap: LogGap) -> None:
    rec = run_cli(["log", "info", str(damaged["recovered"])])
    assert rec.code == 0, rec.err
    assert f"gap:       {gap.span()} ({gap.start_ns}..{gap.end_ns} ns): {gap.messages} messages" in rec.out
    assert "skipped by log recover" in rec.out and gap.topics[0] in rec.out
    as_json = json.loads(run_cli(["log", "info", str(damaged["recovered"]), "--json"]).out)
    assert as_json["gaps"] == [gap.model_dump()] and as_json["damaged"] == []
    dmg = run_cli(["log", "info", str(damaged["damaged"])])  # read as far as it reads, not refused
    assert dmg.code == 0, dmg.err
    assert "damaged file: 1 chunk(s) do not read" in dmg.out and "a damaged chunk of this file" in dmg.out
    assert log_info(damaged["damaged"]).message_count == log_info(damaged["recovered"]).message_count


def test_log_check_reports_the_gaps_of_a_sound_recovered_file(damaged: dict[str, Path], gap: LogGap) -> None:
    r = run_cli(["log", "check", str(damaged["recovered"])])
    assert r.code == 0, r.out  # the file is sound (exit 0): what it lacks is reported, not a problem
    assert "ok," in r.out and "the file records 1 gap(s)" in r.out
    assert f"gap recorded by log recover: {gap.span()}" in r.out
    assert json.loads(run_cli(["log", "check", str(damaged["recovered"]), "--json"]).out)["gaps"] == [gap.model_dump()]
    bad = run_cli(["log", "check", str(damaged["damaged"])])  # the damaged file itself: a problem, exit 1
    assert bad.code == 1 and f"chunk of messages at {gap.span()} is damaged" in bad.out
    assert f"log recover {damaged['damaged']} FIXED.mcap" in bad.out


@pytest.mark.parametrize("question, caveat", [
    ("what is the score?", "cannot take it into account"),  # the whole match: after the gap
    ("where was black samurai at 1.5 s?", "the time asked about falls in it"),
    ("where was black samurai at 3 s?", "cannot take it into account"),
    ("where was black samurai at 0.5 s?", None),  # before the gap: nothing is missing
])
def test_ask_gives_a_caveat_naming_the_missing_range(damaged: dict[str, Path], gap: LogGap, question: str,
                                                     caveat: str | None) -> None:
    r = run_cli(["ask", str(damaged["recovered"]), question])
    control = run_cli(["ask", str(damaged["whole"]), question])
    assert r.code == 0 and control.code == 0, r.err + control.err
    span = f"{gap.start_ns / 1e9:.3f}-{gap.end_ns / 1e9:.3f} s"
    assert "missing" not in control.out
    if caveat is None:
        assert "missing" not in r.out
    else:
        assert r.out.startswith(f"(Part of this match is missing from the log: {span}, {gap.messages} messages "
                                f"on {len(gap.topics)} topics"), r.out
        assert caveat in r.out


def test_sql_has_a_gaps_view_and_warns_of_every_log_read_in_part(damaged: dict[str, Path], gap: LogGap,
                                                                 tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    logs.mkdir()
    for name, path in damaged.items():
        (logs / f"{name}.mcap").write_bytes(path.read_bytes())
    r = run_cli(["sql", "SELECT r.path, r.gaps, g.start_ns, g.end_ns, g.messages, g.source, len(g.topics) "
                        "FROM runs r LEFT JOIN gaps g USING (log_id) ORDER BY r.path", "--logs", str(logs),
                 "--format", "json"])
    assert r.code == 0, r.err
    rows = {row["path"]: row for row in json.loads(r.out)}
    expected = {"gaps": 1, "start_ns": gap.start_ns, "end_ns": gap.end_ns, "messages": gap.messages}
    assert rows["recovered.mcap"] == {**rows["recovered.mcap"], **expected, "source": "recorded"}
    # The damaged file itself is indexed from its other chunks, its damaged chunk a row of gaps.
    assert rows["damaged.mcap"] == {**rows["damaged.mcap"], **expected, "source": "damaged"}
    assert rows["whole.mcap"]["gaps"] == 0 and rows["whole.mcap"]["start_ns"] is None  # the control
    warnings = r.err.splitlines()
    assert len(warnings) == 2, r.err
    assert warnings[0].startswith("llm-mars sql: warning: damaged.mcap is in the views only in part: "
                                  f"1 damaged chunk(s) not indexed ({gap.span()}, {gap.messages} messages")
    assert warnings[1].startswith("llm-mars sql: warning: recovered.mcap is in the views only in part: "
                                  f"1 gap(s) recorded by log recover ({gap.span()}")


def test_replay_verify_says_the_gap_explains_the_divergence(damaged: dict[str, Path], gap: LogGap) -> None:
    r = run_cli(["replay", str(damaged["recovered"]), "--verify", "--consumers", "localization"])
    assert r.code == 1 and "verify: DIVERGES" in r.out, r.out
    assert f"the log has gaps, lost with damaged chunks: {gap.span()}" in r.out and "which explains it" in r.out
    as_json = json.loads(run_cli(["replay", str(damaged["recovered"]), "--verify", "--consumers", "localization",
                                  "--json"]).out)
    assert as_json["gap_explains"] is True and as_json["gaps"] == [gap.model_dump()]
    assert as_json["divergence"]["t_ns"] >= gap.start_ns


def test_the_undamaged_log_reports_no_gap(damaged: dict[str, Path], tmp_path: Path) -> None:
    whole = damaged["whole"]
    assert LogReader(whole).gaps() == () and log_info(whole).gaps == ()
    info = run_cli(["log", "info", str(whole)])
    assert info.code == 0 and "gap" not in info.out and "damaged" not in info.out
    check = run_cli(["log", "check", str(whole)])
    assert check.code == 0 and check.out.strip().endswith("messages checked") and check_log(whole).notes == []
    replay = run_cli(["replay", str(whole), "--verify", "--consumers", "localization"])
    assert replay.code == 0 and "verify: ok" in replay.out and "gap" not in replay.out
    # Recovering a whole finished file records no gap either.
    report = recover_log(whole, tmp_path / "copy.mcap")
    assert report.gaps == () and LogReader(tmp_path / "copy.mcap").gaps() == ()
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "whole.mcap").write_bytes(whole.read_bytes())
    r = run_cli(["sql", "SELECT count(*) AS n FROM gaps", "--logs", str(logs), "--format", "csv"])
    assert r.code == 0 and r.out.split() == ["n", "0"] and r.err == ""


def test_a_damaged_record_length_no_longer_costs_the_rest_of_a_finished_file(damaged: dict[str, Path],
                                                                             tmp_path: Path) -> None:
    """The chunk's length field damaged: a scan from the start stops there, but the summary says where every
    chunk is, and each one whose CRC holds is kept (this one too: its own bytes are sound)."""
    whole = damaged["whole"]
    start, _ = _chunk_offsets(whole)[1]
    cut = tmp_path / "bad_length.mcap"
    cut.write_bytes(_flip(whole.read_bytes(), start + 1, 8, 0x40))
    report = recover_log(cut, tmp_path / "fixed.mcap")
    assert report.chunks_by_index > 0 and report.gaps == ()
    assert len(LogReader(tmp_path / "fixed.mcap").records()) == len(LogReader(whole).records())


def test_gap_metadata_round_trips_and_a_bad_one_is_named() -> None:
    g = LogGap(start_ns=1, end_ns=2, topics=["/score"], messages=None, bytes=10, offset=99, reason="CRC mismatch")
    encoded = encode_metadata(g)
    assert encoded == {"start_ns": "1", "end_ns": "2", "topics": '["/score"]', "channel_ids": "[]", "bytes": "10",
                       "offset": "99", "reason": "CRC mismatch"}  # messages unknown: left out
    assert decode_metadata(LogGap, encoded) == g
    with pytest.raises(DecodeError, match="gap record: field start_ns is not JSON"):
        decode_metadata(LogGap, {**encoded, "start_ns": "one"}, "gap record")
    with pytest.raises(DecodeError, match="LogGap: end_ns: Field required"):
        decode_metadata(LogGap, {k: v for k, v in encoded.items() if k != "end_ns"})


def test_ask_with_an_answerer_gives_the_same_caveat(damaged: dict[str, Path], gap: LogGap) -> None:
    from llm_mars.app.ask import ask
    from llm_mars.qa.reference import REFERENCE

    span = f"{gap.start_ns / 1e9:.3f}-{gap.end_ns / 1e9:.3f} s"
    answer = ask(damaged["recovered"], "what is the score?", answerer=REFERENCE).answer
    assert answer.startswith(f"(Part of this match is missing from the log: {span}"), answer
    assert "missing" not in ask(damaged["whole"], "what is the score?", answerer=REFERENCE).answer
    before = ask(damaged["recovered"], "why did black samurai stop at 0.5 s?", answerer=REFERENCE).answer
    assert "missing" not in before  # the time asked about is before the gap
