"""Two `llm-mars ask` processes on the same log at once: both answer.

Readers open the log read-only and take no lock, so two questions about one match (two terminals,
a chat and a script) do not wait for or break each other. Both start before either can finish
(Popen both, then wait); each must exit 0 with its own answer. The same is checked against an
unfinished (cut) log, which each reader scans on its own.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parent.parent.parent
QUESTIONS = ("what is the score?", "where is black samurai at the end?")


def _ask_both(log: Path) -> list[tuple[int, str, str]]:
    # The reference answerer: this pins concurrent reads of one log, not the qa adapter's wording.
    procs = [subprocess.Popen([sys.executable, "-m", "llm_mars", "ask", str(log), q, "--answerer", "reference"],
                              cwd=ROOT,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for q in QUESTIONS]
    results = []
    for p in procs:
        out, err = p.communicate(timeout=180)
        results.append((p.returncode, out, err))
    return results


@pytest.mark.parametrize("cut", [False, True])
def test_two_ask_processes_on_one_log_both_answer(short_log: Path, tmp_path: Path, cut: bool) -> None:
    log = short_log
    if cut:
        log = tmp_path / "cut.mcap"
        log.write_bytes(short_log.read_bytes()[:-8])  # no footer: both scan it
    before = log.read_bytes()
    results = _ask_both(log)
    for code, out, err in results:
        assert code == 0, err
        assert out.strip() and "Traceback" not in err
        assert "answered by" in err
    assert "points" in results[0][1]  # the score question got a score
    assert "black samurai" in results[1][1].lower() or "black_samurai" in results[1][1]
    if cut:
        assert all("Based on a recovered log" in out for _, out, _ in results)
    assert log.read_bytes() == before  # readers never touch the file
