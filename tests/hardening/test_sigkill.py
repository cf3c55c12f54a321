"""A match process killed with SIGKILL mid-run: `llm-mars log recover` gives a valid file that lacks
at most the last second of simulation time.

The match (the shipped strategy, patrolling opponents, a full 100 s match) runs in a subprocess
through killed_match.py, the real CLI with a probe recording how far the log writer got. Once it
has written >= KILL_AT_S of simulation time it gets SIGKILL: no exception handler, no ``finally``,
no footer. Then, against what the probe says the process had written:

- the killed file is readable as it is (the unfinished-file fallback) and says it is unfinished;
- `llm-mars log recover` (a second subprocess) writes a file `check_log` passes;
- the recovered file holds every event of every whole second before the second the process was in
  (the writer closes a chunk at each whole second), nothing of later seconds, and its last message
  is less than 1 s (plus one 10 ms world step) before the last event the process wrote.

The default kill point is 8.7 s (about 5-15 s of wall time here); --runslow adds kill points late in
the match, where more than 20 MB are on disk.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from llm_mars.log import LogReader, check_log, read_records
from llm_mars.msgs.base import NS_PER_S

from .killed_match import SIZE, read_probe

HERE = Path(__file__).parent
ROOT = HERE.parent.parent
STRATEGY = ROOT / "llm_mars" / "data" / "strategies" / "legendary_team.xml"
STEP_NS = 10_000_000  # the world's time step


def _start(tmp_path: Path, seed: int) -> tuple[subprocess.Popen[bytes], Path, Path]:
    probe = tmp_path / "probe.bin"
    probe.write_bytes(b"\0" * SIZE)
    log = tmp_path / "killed.mcap"
    cmd = [sys.executable, str(HERE / "killed_match.py"), str(probe), "match", "--tree", str(STRATEGY),
           "--seed", str(seed), "--opponents", "patrol", "--out", str(log)]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    return proc, probe, log


def _kill_when(proc: subprocess.Popen[bytes], probe: Path, at_s: float, wall_limit_s: float = 120.0) -> None:
    deadline = time.monotonic() + wall_limit_s
    while read_probe(str(probe))[0] < at_s * NS_PER_S:
        if proc.poll() is not None:
            out, err = proc.communicate()
            pytest.fail(f"the match ended before {at_s} s (rc {proc.returncode}): {err.decode()[-2000:]}")
        if time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"the match did not reach {at_s} s of simulation within {wall_limit_s} s")
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate()
    assert proc.returncode == -signal.SIGKILL


def kill_and_recover(tmp_path: Path, at_s: float, seed: int = 5) -> None:
    proc, probe, log = _start(tmp_path, seed)
    _kill_when(proc, probe, at_s)
    reached_ns, total, per_second = read_probe(str(probe))  # read after death: the final state
    assert reached_ns >= at_s * NS_PER_S and total > 0

    killed = LogReader(log)
    assert killed.recovered  # no footer: the process never got to finish the file
    assert not check_log(log).ok

    out = tmp_path / "recovered.mcap"
    done = subprocess.run([sys.executable, "-m", "llm_mars", "log", "recover", str(log), str(out)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "unfinished file, recovered" in done.stdout
    result = check_log(out)
    assert result.ok, result.problems[:3]

    records = read_records(out)
    times = [r.log_time_ns for r in records]
    last_ns = max(times)
    open_second = reached_ns // NS_PER_S  # the chunk of this second was still in memory
    assert reached_ns - last_ns < NS_PER_S + STEP_NS, (reached_ns, last_ns)
    before_open = sum(1 for t in times if t < open_second * NS_PER_S)
    assert before_open == sum(per_second[:open_second]), "an event of a closed second is missing"
    assert len(records) <= total
    assert records[0].topic == "/run/started"
    # Every kept message decodes (check_log) and is a prefix, in time, of what was written.
    assert all(t < (open_second + 1) * NS_PER_S for t in times)
    print(f"SIGKILL at {reached_ns / 1e9:.3f} s of simulation: recovered {len(records)} of {total} events, "
          f"last at {last_ns / 1e9:.3f} s (lost {(reached_ns - last_ns) / 1e9:.3f} s)")


def test_sigkilled_match_recovers_to_within_one_second(tmp_path: Path) -> None:
    kill_and_recover(tmp_path, at_s=8.7)  # mid-second: most of the open second is lost


@pytest.mark.slow
@pytest.mark.parametrize("at_s", [3.5, 37.2, 71.9])
def test_sigkilled_match_recovers_late_in_the_match(tmp_path: Path, at_s: float) -> None:
    kill_and_recover(tmp_path, at_s=at_s, seed=7)
