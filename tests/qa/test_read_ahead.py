"""A fresh `llm-mars ask` reads the question in a forked child: same answers as in-process, safe fallbacks."""
from __future__ import annotations

import json
import subprocess
import sys
import threading

import pytest

from llm_mars.app import read_ahead
from llm_mars.app.ask import ask, default_answerer
from llm_mars.qa.questions import Query, QuestionError
from tests.qa.records import write_hand_log

pytest.importorskip("onnxruntime")
QUESTIONS = ("Why did Orange Shogun stop at 9 s?", "What is the score?", "How many cherries does Orange Shogun hold?")


@pytest.fixture(scope="module")
def log_path(tmp_path_factory):
    return write_hand_log(tmp_path_factory.mktemp("read_ahead") / "hand.mcap")


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "llm_mars.cli", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the read-ahead forks on Linux only")
def test_the_command_answers_as_the_model_does_in_process(log_path):
    if default_answerer().name != "qa":
        pytest.skip("no shipped qa model")
    for q in QUESTIONS:
        done = _cli("ask", str(log_path), q, "--json", "--answerer", "qa")
        assert done.returncode == 0, done.stderr
        fresh = json.loads(done.stdout)
        here = ask(log_path, q, answerer=default_answerer())
        assert (fresh["answer"], fresh["answerer"], fresh["kind"]) == (here.answer, "qa", here.kind), q


def test_a_child_left_uncollected_is_stopped():
    script = ("from llm_mars.app import read_ahead; r = read_ahead.start('What is the score?'); "
              "print(r is not None); r is not None and r.close(); print('closed')")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == (["True", "closed"] if sys.platform.startswith("linux") else ["False", "closed"])


def test_a_missing_log_is_an_error_with_the_child_stopped(tmp_path):
    done = _cli("ask", str(tmp_path / "none.mcap"), "What is the score?")
    assert done.returncode != 0 and "no such file" in done.stderr


def test_nothing_is_forked_in_a_process_that_is_not_fresh(monkeypatch):
    monkeypatch.setitem(sys.modules, "onnxruntime", sys.modules.get("onnxruntime", object()))
    assert read_ahead.start("What is the score?") is None
    monkeypatch.delitem(sys.modules, "onnxruntime")
    for name in read_ahead._NOT_FRESH:
        monkeypatch.delitem(sys.modules, name, raising=False)
    stop = threading.Event()
    worker = threading.Thread(target=stop.wait)
    worker.start()
    try:
        assert read_ahead.start("What is the score?") is None  # threads running: no fork
    finally:
        stop.set()
        worker.join()


def test_the_read_ahead_answers_only_its_own_question():
    query = Query(kind="score", subject=None, robot=None, at_s=None, param=None)
    read = read_ahead._Read("What is the score?", query)
    assert read("What is the score?") == query
    with pytest.raises(ValueError, match="read ahead for"):
        read("How many cherries?")
    with pytest.raises(QuestionError):
        read_ahead._Read("gibberish", None)("gibberish")
