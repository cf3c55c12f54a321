"""What a user reads when something is wrong, and what help and docs say: one line naming what and where.

- A log cut before its first complete chunk (at 100 bytes, inside the MCAP magic) says it is cut short, at
  which byte, and that `log recover` has nothing to keep; a file of bytes that are no records says that.
- Every `llm-mars log recover` a message suggests is written out with its input and output.
- A folder given as `match --out` (or `replay -o`) is refused by name before the match runs.
- `train bt` without a base names the shipped base; every subcommand shows in its parent's help; no help
  text quotes a measured figure; the run ids of the docs' examples are real ones; the SQL index made next
  to logs in the repository is ignored by git.
"""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from llm_mars.cli import build_parser
from llm_mars.log.errors import DamagedChunkError, LogError
from llm_mars.log.writer import LogWriter

from .conftest import run_cli
from .test_bad_logs import _chunk_offsets, _flip, assert_clear_error

ROOT = Path(__file__).parent.parent.parent


@pytest.fixture(scope="module")
def cut_logs(short_log: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("cut_logs")
    src = short_log.read_bytes()
    start, length = _chunk_offsets(short_log)[1]
    files = {"cut_100": src[:100], "cut_5": src[:5], "cut_20": src[:20],
             "garbage": src[:100] + bytes(range(256)) * 4, "damaged_chunk": _flip(src, start + length // 2, 64)}
    out = {}
    for name, data in files.items():
        out[name] = d / f"{name}.mcap"
        out[name].write_bytes(data)
    return out


@pytest.mark.parametrize("argv", [["log", "info"], ["log", "check"], ["log", "recover"], ["ask"]])
@pytest.mark.parametrize("kind, size", [("cut_100", 100), ("cut_20", 20)])
def test_a_log_cut_before_its_first_chunk_says_cut_short_where_and_what_recover_can_do(
        cut_logs: dict[str, Path], argv: list[str], kind: str, size: int, tmp_path: Path) -> None:
    path = cut_logs[kind]
    extra = {"recover": [str(tmp_path / "fixed.mcap")], "ask": ["what is the score?"]}.get(argv[-1], [])
    r = run_cli([*argv, str(path), *extra])
    assert_clear_error(r, argv[0], path)
    assert "unpack requires" not in r.err and "buffer" not in r.err, r.err
    assert "cut short" in r.err and f"byte {size}" in r.err and "no complete chunk" in r.err, r.err
    assert "log recover" in r.err and "nothing to recover" in r.err, r.err
    assert not (tmp_path / "fixed.mcap").exists()


def test_a_log_cut_inside_its_magic_and_one_of_garbage_say_which(cut_logs: dict[str, Path]) -> None:
    r = run_cli(["log", "info", str(cut_logs["cut_5"])])
    assert_clear_error(r, "log", cut_logs["cut_5"])
    assert "cut short" in r.err and "5 bytes" in r.err, r.err
    r = run_cli(["log", "check", str(cut_logs["garbage"])])
    assert_clear_error(r, "log", cut_logs["garbage"])
    assert "not a readable MCAP log" in r.err and "cut short" not in r.err, r.err


def _recover_suggestions(text: str) -> list[list[str]]:
    return [m.split() for m in re.findall(r"`llm-mars log recover([^`]*)`", text)]


def test_every_suggested_log_recover_names_its_input_and_output(cut_logs: dict[str, Path]) -> None:
    path = cut_logs["damaged_chunk"]
    seen = []
    for argv in (["log", "check", str(path)], ["log", "info", str(path)], ["ask", str(path), "what is the score?"],
                 ["replay", str(path)]):
        r = run_cli(argv)
        seen += _recover_suggestions(r.out + r.err)
    seen += _recover_suggestions(str(DamagedChunkError(str(path), 123, "CRC mismatch")))
    assert len(seen) >= 4, seen
    for args in seen:
        assert args == [str(path), "FIXED.mcap"], seen


def test_a_folder_as_match_out_is_refused_by_name_before_the_match(tmp_path: Path) -> None:
    from llm_mars.replay.corpus import SHORT_TREE

    tree = tmp_path / "tree.xml"
    tree.write_text(SHORT_TREE)
    folder = tmp_path / "logs_here"
    folder.mkdir()
    r = run_cli(["match", "--opponents", "none", "--tree", f"black_samurai={tree}", "--out", str(folder)])
    assert_clear_error(r, "match", folder)
    assert "Errno" not in r.err and "is a folder" in r.err and "file" in r.err, r.err
    assert list(folder.iterdir()) == []  # nothing was written in it
    afile = tmp_path / "afile"
    afile.write_text("")
    r = run_cli(["match", "--opponents", "none", "--tree", f"black_samurai={tree}", "--out", str(afile / "x.mcap")])
    assert_clear_error(r, "match")
    assert "Errno" not in r.err and f"{afile} is a file" in r.err, r.err
    with pytest.raises(LogError, match="is a directory"):
        LogWriter(folder)


def test_train_an_adapter_without_a_base_names_the_shipped_base(tmp_path: Path,
                                                                monkeypatch: pytest.MonkeyPatch) -> None:
    from llm_mars.llm import default_model_available

    monkeypatch.chdir(tmp_path)
    r = run_cli(["train", "bt"])
    assert_clear_error(r, "train")
    assert "no base model at out/model/base" in r.err and "llm-mars train base" in r.err, r.err
    if default_model_available():
        assert "the shipped base is" in r.err and str(Path("llm_mars", "data", "model", "base")) in r.err, r.err
    assert not (tmp_path / "out").exists()


def _parsers(parser, name: str = "llm-mars"):
    """Each parser of the CLI with its subcommands' (name, help) pairs."""
    import argparse

    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            listed = {choice.dest: choice.help for choice in action._choices_actions}
            yield name, action, listed
            for sub, p in action.choices.items():
                yield from _parsers(p, f"{name} {sub}")


def test_every_subcommand_is_listed_in_its_parents_help() -> None:
    for name, action, listed in _parsers(build_parser()):
        for sub in action.choices:
            assert listed.get(sub), f"`{name} --help` does not list `{sub}`"
    assert "export" in build_parser()._subparsers._group_actions[0].choices["schemas"].format_help()


def test_no_help_text_quotes_a_measured_figure() -> None:
    def texts(parser):
        yield parser.description or ""
        for action in parser._actions:
            yield action.help or ""
            for choice in getattr(action, "_choices_actions", []):
                yield choice.help or ""
            if hasattr(action, "_choices_actions"):
                for sub in action.choices.values():
                    yield from texts(sub)

    all_texts = list(texts(build_parser()))
    assert any("typed (default)" in t for t in all_texts)  # the walk reaches the subcommands' options
    figures = [t for t in all_texts if re.search(r"\d(\.\d+)?\s?%", t) or re.search(r"\baccura", t, re.I)]
    assert not figures, figures  # figures live in README's table, measured; help says what a command does


def test_the_run_ids_of_the_docs_examples_are_real_ones() -> None:
    from llm_mars.log import LogReader

    real = {LogReader(p).metadata()["run"]["run_id"] for p in sorted((ROOT / "replay").glob("*.mcap"))}
    assert real and all(re.fullmatch(r"run-\d+-[0-9a-f]{10}", r) for r in real), real
    for doc in ("llm_mars/store/VIEWS.md", "llm_mars/viz/README.md"):
        ids = re.findall(r"\brun-[0-9A-Za-z]+(?:-[0-9a-f]+)?\b", (ROOT / doc).read_text())
        ids = [i for i in ids if i != "run-id"]
        assert ids, doc
        for i in ids:
            assert i in real, f"{doc}: {i} is no run id of a log in replay/ ({sorted(real)})"


@pytest.mark.skipif(shutil.which("git") is None or not (ROOT / ".git").exists(), reason="not a git checkout")
def test_the_sql_index_next_to_logs_in_the_repository_is_ignored_by_git() -> None:
    from llm_mars.store.index import INDEX_DIRNAME

    for logs in ("replay", "logs", "out/eval/logs"):
        index_file = Path(logs) / INDEX_DIRNAME / "manifest.json"
        r = subprocess.run(["git", "-C", str(ROOT), "check-ignore", "-q", str(index_file)])
        assert r.returncode == 0, f"{index_file} (where `llm-mars sql --logs {logs}` writes its index) is not ignored"


def test_a_log_whose_writer_has_closed_no_chunk_yet_says_it_is_being_written(tmp_path: Path) -> None:
    path = tmp_path / "live.mcap"
    writer = LogWriter(path)  # holds the lock, as a match that has just started
    try:
        writer._stream.flush()  # its header is on disk, no chunk yet
        r = run_cli(["log", "info", str(path)])
        assert_clear_error(r, "log", path)
        assert "still being written" in r.err and "cut short" not in r.err, r.err
    finally:
        writer.close()
