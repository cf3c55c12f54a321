"""Corrupt, truncated and foreign files given as logs, and wrong paths: a clear error, never a traceback.

Every command that takes a log (`log info`, `log check`, `log recover`, `ask`, `replay`, `view`,
`sql --logs`) is given files made here from a real short match log: missing, a folder, empty, text,
random bytes, a PNG, the MCAP magic alone, magic then garbage, cut at 200 bytes, cut in half,
without its footer, with a damaged chunk, with a damaged summary, an MCAP from another tool (ROS 2
CDR), and MCAPs with our topics but messages that are not our events.

- Unusable files: exit code 2 and one line `llm-mars CMD: error: PATH: what is wrong`.
- Cut files (no footer): read as far as their closed chunks go, and said so.
- A damaged chunk in a finished file: `ask`, `replay` and `view` refuse with "damaged chunk"; `log info`
  describes the other chunks and names the gap; `log check` names it; `log recover` skips it, keeps every
  other chunk and records the gap (tests/hardening/test_gaps.py follows the gap through every reader).
- Foreign MCAP files: `log check` fails naming the unknown topic; `ask`, `replay`, `view` refuse.
Most cases run the CLI in this process (fast); a few run `python -m llm_mars` as users do.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.writer import Writer

from llm_mars.log import check_log, read_records

from .conftest import CliResult, run_cli

ROOT = Path(__file__).parent.parent.parent
UNUSABLE = ["missing", "folder", "empty", "text", "random", "png", "magic_only", "magic_garbage", "cut_200"]
CUT = ["cut_half", "no_footer", "damaged_summary"]
LOG_COMMANDS = ["info", "check", "recover", "ask", "replay", "view"]


def _flip(data: bytes, start: int, n: int, mask: int = 0xFF) -> bytes:
    b = bytearray(data)
    for i in range(start, min(start + n, len(b))):
        b[i] ^= mask
    return bytes(b)


def _chunk_offsets(path: Path) -> list[tuple[int, int]]:
    """(offset, length) of the chunks that hold more than camera frames or scans (which have chunks of
    their own, and which most readers skip), in file order."""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    bulky = {cid for cid, c in summary.channels.items() if c.topic.endswith(("/scan", "/image/compressed"))}
    return sorted((c.chunk_start_offset, c.chunk_length) for c in summary.chunk_indexes
                  if set(c.message_index_offsets) - bulky)


def _foreign(path: Path, topic: str, payload: bytes, schema: str = "std_msgs/String",
             encoding: str = "cdr") -> Path:
    with open(path, "wb") as f:
        w = Writer(f)
        w.start(profile="ros2", library="another recorder")
        sid = w.register_schema(schema, "ros2msg", b"string data")
        cid = w.register_channel(topic, encoding, sid)
        for i in range(20):
            w.add_message(cid, i * 10_000_000, payload, i * 10_000_000)
        w.finish()
    return path


@pytest.fixture(scope="module")
def bad(short_log: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("bad_logs")
    src = short_log.read_bytes()
    rng = __import__("numpy").random.default_rng([1011, 0])
    files: dict[str, Path] = {"missing": d / "no_such.mcap", "folder": d / "a_folder.mcap"}
    files["folder"].mkdir()
    contents = {
        "empty": b"", "text": b"hello, this is not a log\n", "random": rng.bytes(5000),
        "png": b"\x89PNG\r\n\x1a\n" + rng.bytes(100), "magic_only": src[:8], "magic_garbage": src[:8] + rng.bytes(3000),
        "cut_200": src[:200], "cut_half": src[: len(src) // 2], "no_footer": src[:-8],
        "damaged_summary": _flip(src, len(src) - 2000, 1000, 0x55),
    }
    start, length = _chunk_offsets(short_log)[1]  # the second chunk: a closed second in the middle
    contents["damaged_chunk"] = _flip(src, start + length // 2, 64)
    for name, data in contents.items():
        files[name] = d / f"{name}.mcap"
        files[name].write_bytes(data)
    files["foreign_ros2"] = _foreign(d / "foreign_ros2.mcap", "/chatter", b"\x00\x01\x00\x00\x05\x00\x00\x00hello")
    files["foreign_our_topic"] = _foreign(d / "foreign_our_topic.mcap", "/run/started", json.dumps({"a": 1}).encode(),
                                          schema="llm_mars.RunStarted", encoding="json")
    files["foreign_binary"] = _foreign(d / "foreign_binary.mcap", "/run/started", b"\x00\xff{{",
                                       schema="llm_mars.RunStarted", encoding="json")
    return files


def _argv(command: str, path: Path, tmp: Path) -> list[str]:
    return {
        "info": ["log", "info", str(path)],
        "check": ["log", "check", str(path)],
        "recover": ["log", "recover", str(path), str(tmp / "out.mcap")],
        "ask": ["ask", str(path), "what is the score?"],
        "replay": ["replay", str(path)],
        "view": ["view", str(path), "-o", str(tmp / "out.rrd")],
    }[command]


def assert_clear_error(r: CliResult, command: str, path: Path | None = None) -> None:
    assert r.code == 2, (r.code, r.out, r.err)
    lines = [line for line in r.err.splitlines() if line.strip()]
    assert len(lines) == 1, r.err
    assert lines[0].startswith(f"llm-mars {command.split()[0]}: error: "), lines[0]
    if path is not None:
        assert str(path) in lines[0] or str(path).replace(str(Path.cwd()) + os.sep, "") in lines[0]
    assert "Traceback" not in r.err + r.out


@pytest.mark.parametrize("command", LOG_COMMANDS)
@pytest.mark.parametrize("kind", UNUSABLE)
def test_unusable_files_give_one_clear_line_and_exit_2(bad: dict[str, Path], kind: str, command: str,
                                                       tmp_path: Path) -> None:
    r = run_cli(_argv(command, bad[kind], tmp_path))
    assert_clear_error(r, "log" if command in ("info", "check", "recover") else command, bad[kind])
    reason = r.err.lower()
    expected = {"missing": "no such file", "folder": "is a directory", "empty": "empty file",
                "text": "not an mcap file", "random": "not an mcap file", "png": "not an mcap file",
                "magic_only": "no complete chunk", "magic_garbage": "no complete chunk",
                "cut_200": "no complete chunk"}[kind]
    assert expected in reason


@pytest.mark.parametrize("kind", CUT)
def test_cut_files_are_read_as_far_as_they_go_and_say_so(bad: dict[str, Path], kind: str, tmp_path: Path) -> None:
    path = bad[kind]
    info = run_cli(["log", "info", str(path)])
    assert info.code == 0 and "unfinished file" in info.out
    check = run_cli(["log", "check", str(path)])
    assert check.code == 1 and "unfinished" in check.out and "bound method" not in check.out
    rec = run_cli(["log", "recover", str(path), str(tmp_path / "r.mcap")])
    assert rec.code == 0 and "unfinished file, recovered" in rec.out
    assert check_log(tmp_path / "r.mcap").ok
    ask = run_cli(["ask", str(path), "what is the score?"])
    assert ask.code == 0 and "Based on a recovered log" in ask.out
    replay = run_cli(["replay", str(path), "--verify"])  # to where every topic is complete, and checked there
    assert replay.code == 0 and "verify: ok" in replay.out and "the log was cut" in replay.out, replay.out
    assert "complete:  every topic up to" in info.out
    assert run_cli(["view", str(path), "-o", str(tmp_path / "v.rrd")]).code == 0


def test_a_damaged_chunk_is_refused_named_and_skipped_by_recover(bad: dict[str, Path], short_log: Path,
                                                                 tmp_path: Path) -> None:
    path = bad["damaged_chunk"]
    for command in ("ask", "replay", "view"):
        r = run_cli(_argv(command, path, tmp_path))
        assert_clear_error(r, command, path)
        assert "damaged chunk" in r.err and "log recover" in r.err
    info = run_cli(_argv("info", path, tmp_path))  # what the other chunks hold, and the gap
    assert info.code == 0 and "damaged file: 1 chunk(s) do not read" in info.out and "gap:" in info.out, info.out
    check = run_cli(["log", "check", str(path)])
    assert check.code == 1 and "damaged" in check.out
    rec = run_cli(["log", "recover", str(path), str(tmp_path / "r.mcap")])
    assert rec.code == 0 and "1 damaged chunk(s) skipped" in rec.out
    assert check_log(tmp_path / "r.mcap").ok
    kept, full = read_records(tmp_path / "r.mcap"), read_records(short_log)
    assert 0 < len(full) - len(kept) < len(full) // 2  # one chunk lost, the later ones kept
    assert kept[-1].log_time_ns == full[-1].log_time_ns


def test_foreign_mcap_files_are_named_as_such(bad: dict[str, Path], tmp_path: Path) -> None:
    ros = bad["foreign_ros2"]
    check = run_cli(["log", "check", str(ros)])
    assert check.code == 1 and "no event type is recorded on topic '/chatter'" in check.out
    info = run_cli(["log", "info", str(ros)])
    assert info.code == 0 and "/chatter" in info.out and "run:" not in info.out  # inspected, no run claimed
    for command in ("ask", "replay", "view"):
        r = run_cli(_argv(command, ros, tmp_path))
        assert_clear_error(r, command, ros)
    assert "not the log of an LLM-MARS match" in run_cli(_argv("ask", ros, tmp_path)).err
    for kind in ("foreign_our_topic", "foreign_binary"):
        for command in ("info", "ask", "replay", "view"):
            r = run_cli(_argv(command, bad[kind], tmp_path))
            assert_clear_error(r, "log" if command == "info" else command, bad[kind])
            assert "RunStarted" in r.err
        assert run_cli(["log", "check", str(bad[kind])]).code == 1


def test_sql_over_a_folder_of_bad_logs_answers_from_the_good_ones(bad: dict[str, Path], short_log: Path,
                                                                  tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    logs.mkdir()
    for kind, path in bad.items():
        if path.is_file():
            (logs / path.name).write_bytes(path.read_bytes())
    (logs / "good.mcap").write_bytes(short_log.read_bytes())
    r = run_cli(["sql", "SELECT path FROM runs ORDER BY path", "--logs", str(logs), "--format", "csv"])
    assert r.code == 0, r.err
    paths = set(r.out.split()[1:])
    assert "good.mcap" in paths
    assert {f"{k}.mcap" for k in CUT} <= paths  # cut logs are indexed from what they hold
    assert "damaged_chunk.mcap" in paths  # the chunks that read; the damaged one is a row of gaps
    assert not paths & {f"{k}.mcap" for k in ("empty", "text", "random", "png", "foreign_binary")}
    from llm_mars.store.index import indexed_logs

    failed = {Path(e.path).name: e.error for e in indexed_logs(logs) if e.error}
    assert "not an MCAP file" in failed["text.mcap"] and "foreign_binary.mcap" in failed
    warned = {line.split(" ", 3)[3].split(" ", 1)[0]: line for line in r.err.splitlines()}  # one line per log
    assert set(warned) == set(failed) | {f"{k}.mcap" for k in (*CUT, "damaged_chunk")}, r.err
    assert "is in the views only in part: 1 damaged chunk(s) not indexed" in warned["damaged_chunk.mcap"]
    assert "unfinished file" in warned["cut_half.mcap"] and "is not in the views" in warned["text.mcap"]


@pytest.mark.parametrize("logs_arg, words", [("no_such_folder", "no such logs folder"),
                                              ("a_file.mcap", "not a folder")])
def test_sql_wrong_logs_path(tmp_path: Path, logs_arg: str, words: str) -> None:
    (tmp_path / "a_file.mcap").write_bytes(b"x")
    r = run_cli(["sql", "SELECT 1", "--logs", str(tmp_path / logs_arg)])
    assert_clear_error(r, "sql")
    assert words in r.err


@pytest.mark.parametrize("argv, words", [
    (["log", "recover", "{log}", "{log}"], "other than the input"),
    (["log", "recover", "{log}", "{tmp}"], "is a directory"),
    (["view", "{log}", "-o", "{tmp}"], "is a directory"),
    (["replay", "{log}", "--consumers", "nope"], "unknown consumer 'nope'"),
    (["replay", "{log}", "--start", "5", "--end", "1"], "empty window"),
    (["replay", "{log}", "--bt-adapter", "{tmp}/nope"], "--bt-adapter {tmp}/nope: no such folder"),
    (["replay", "{log}", "--qa-adapter", "{log}"], "is a file; give the PEFT adapter folder"),
    (["replay", "{log}", "--bt-adapter", "{tmp}"], "not a PEFT adapter folder (adapter_config.json missing)"),
    (["generate", "two cakes", "--base-model", "{tmp}"], "not a Hugging Face causal LM folder (config.json"),
    (["ask", "{log}", "   "], "empty question"),
    (["ask", "{log}", "score?", "--robot", "nobody"], "robot must be one of"),
    (["ask", "{log}", "score?", "--at", "-5"], "seconds >= 0"),
    (["ask", "{log}", "score?", "--at", "inf"], "seconds >= 0"),
    (["ask", "{log}", "score?", "--at", "nan"], "seconds >= 0"),
])
def test_wrong_arguments_with_a_good_log(short_log: Path, tmp_path: Path, argv: list[str], words: str) -> None:
    argv = [a.format(log=short_log, tmp=tmp_path) for a in argv]
    r = run_cli(argv)
    assert_clear_error(r, argv[0])
    assert words.format(tmp=tmp_path) in r.err


@pytest.mark.parametrize("kind, command, code", [("text", "info", 2), ("cut_half", "info", 0),
                                                 ("damaged_chunk", "ask", 2), ("missing", "replay", 2)])
def test_as_a_user_runs_it_no_traceback(bad: dict[str, Path], tmp_path: Path, kind: str, command: str,
                                        code: int) -> None:
    done = subprocess.run([sys.executable, "-m", "llm_mars", *_argv(command, bad[kind], tmp_path)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == code, done.stderr
    assert "Traceback" not in done.stderr
    if code == 2:
        assert len([line for line in done.stderr.splitlines() if "error:" in line]) == 1


def test_a_reader_that_leaves_early_ends_the_command_quietly(short_log: Path) -> None:
    """`llm-mars log info LOG | head -1`: the pipe closes before the output is written."""
    proc = subprocess.Popen([sys.executable, "-m", "llm_mars", "log", "info", str(short_log)], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # nobody reads
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 141, err  # 128 + SIGPIPE, as a shell reports a pipe's early end
    assert err == ""


@pytest.mark.parametrize("content, pair, words", [
    (b"<root><BehaviorTree ID='x'><TakeCak/></BehaviorTree></root>", "black_samurai={f}", "unknown node 'TakeCak'"),
    (b"<root><BehaviorTree ID='x'><ReturnHome/></BehaviorTree></root>", "{f}", "no tree with ID 'black_samurai'"),
    (b"\x00\xff\xfe binary", "{f}", "not a UTF-8 text file"),
    (b"<root", "{f}", "malformed XML"),
    (None, "{tmp}/no_such.xml", "no such file"),
    (b"<root/>", "nobody={f}", "unknown robot 'nobody'"),
])
def test_wrong_tree_files_for_a_match(tmp_path: Path, content: bytes | None, pair: str, words: str) -> None:
    f = tmp_path / "tree.xml"
    if content is not None:
        f.write_bytes(content)
    r = run_cli(["match", "--tree", pair.format(f=f, tmp=tmp_path), "--opponents", "none",
                 "--out", str(tmp_path / "m.mcap")])
    assert_clear_error(r, "match")
    assert words in r.err


def test_replay_of_several_logs_names_the_bad_one(bad: dict[str, Path], short_log: Path) -> None:
    r = run_cli(["replay", str(short_log), str(bad["text"]), "--workers", "1"])
    assert_clear_error(r, "replay")
    assert "not an MCAP file" in r.err
