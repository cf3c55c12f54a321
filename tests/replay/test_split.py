"""Localization replayed one robot per forked process: what the replay in line gives, its errors as raised."""
from __future__ import annotations

import subprocess
import sys
import threading
from pathlib import Path

import pytest

from llm_mars.localization import consumer as loc
from llm_mars.localization.consumer import LocalizationConsumer, LocalizationError
from llm_mars.log import LogWriter
from llm_mars.msgs import RunStarted
from llm_mars.msgs.sensors import WheelOdometry
from llm_mars.replay import consumers, replay_consumers, split

GOLDEN = Path(__file__).resolve().parents[2] / "replay" / "team_patrol_seed1.mcap"


@pytest.fixture
def forked(monkeypatch) -> list[int]:
    """Split from the first record, and count the parts forked."""
    monkeypatch.setattr(consumers, "SPLIT_MIN_RECORDS", 1)
    counts: list[int] = []
    real = split.run_forked

    def run_forked(tasks):
        counts.append(len(tasks))
        return real(tasks)

    monkeypatch.setattr(consumers, "run_forked", run_forked)
    return counts


def test_split_replay_gives_the_result_in_line(forked):
    in_line = replay_consumers(GOLDEN, ["localization"], workers=1, verify=True)
    assert forked == []
    parts = replay_consumers(GOLDEN, ["localization"], workers=2, verify=True)
    assert forked == [2]
    assert in_line.ok is True and parts.ok is True
    a, b = in_line.to_json(), parts.to_json()
    for key in ("records_in", "records_in_by_topic", "derived_counts", "derived_hashes", "recorded_counts",
                "sim_span_s", "verified", "divergence"):
        assert a[key] == b[key], key
    assert set(b["derived_counts"]) == {"/black_samurai/pose_estimate", "/black_samurai/pose_estimate/covariance",
                                        "/orange_shogun/pose_estimate", "/orange_shogun/pose_estimate/covariance"}
    assert b["records_in_by_topic"]["/camera/detections"] > 0  # read by both parts, counted once


def test_a_window_and_a_changed_consumer_give_the_divergence_in_line(forked, monkeypatch):
    real = loc._estimate_events

    def nudged(robot, t_ns, f):  # orange's estimates move 1 mm from 3 s on
        out = real(robot, t_ns, f)
        if robot == "orange_shogun" and t_ns >= 3_000_000_000:
            est = out[0][0]
            pose = est.pose.model_copy(update={"position": est.pose.position.model_copy(
                update={"x": est.pose.position.x + 1e-3})})
            out[0] = (est.model_copy(update={"pose": pose}), robot)
        return out

    monkeypatch.setattr(loc, "_estimate_events", nudged)
    in_line = replay_consumers(GOLDEN, ["localization"], workers=1, verify=True, start_s=1.0, end_s=8.0)
    parts = replay_consumers(GOLDEN, ["localization"], workers=2, verify=True, start_s=1.0, end_s=8.0)
    assert forked == [2]
    assert in_line.ok is False and parts.ok is False
    assert parts.divergence == in_line.divergence
    assert parts.divergence.topic == "/orange_shogun/pose_estimate" and parts.divergence.t_ns == 3_000_000_000
    assert parts.derived_hashes == in_line.derived_hashes and parts.records_in == in_line.records_in


def _log_with_a_repeated_reading(path: Path) -> Path:
    """Both robots' odometry; orange's reading at 1 s comes twice (time did not move on)."""
    with LogWriter(path) as w:
        w.write(RunStarted(t_ns=0, run_id="r", seed=1, team="blue", opponents="none", config={},
                           package_version="0.1.0"))
        for k in range(1, 81):
            t = k * 25_000_000
            for robot in ("black_samurai", "orange_shogun"):
                for _ in range(2 if robot == "orange_shogun" and k == 40 else 1):
                    w.write(WheelOdometry(t_ns=t, robot=robot, dx_m=0.005, dy_m=0.0, dyaw_rad=0.0, vx_mps=0.2,
                                          vy_mps=0.0, wz_radps=0.0), robot)
    return path


def test_a_part_that_fails_raises_the_consumers_error_as_in_line(tmp_path, forked):
    log = _log_with_a_repeated_reading(tmp_path / "bad.mcap")
    with pytest.raises(LocalizationError) as in_line:
        replay_consumers(log, ["localization"], workers=1)
    with pytest.raises(LocalizationError) as parts:
        replay_consumers(log, ["localization"], workers=2)
    assert forked == [2]
    assert str(parts.value) == str(in_line.value)
    assert "/orange_shogun/odom went back in time" in str(in_line.value)


def test_an_output_log_another_consumer_or_a_running_thread_replays_in_line(tmp_path, forked):
    replay_consumers(GOLDEN, ["localization"], workers=2, out_path=tmp_path / "out.mcap")
    replay_consumers(GOLDEN, ["localization", "dead_reckoning"], workers=2)
    stop = threading.Event()
    thread = threading.Thread(target=stop.wait)
    thread.start()
    try:
        assert split.can_fork() is False
        replay_consumers(GOLDEN, ["localization"], workers=2)
    finally:
        stop.set()
        thread.join()
    assert forked == []


def test_a_progress_bar_does_not_stop_the_split(forked):
    from tqdm import tqdm

    with tqdm(total=1, disable=True) as bar:  # starts tqdm's monitor thread, even disabled
        bar.update()
        assert tqdm.monitor is None or split.can_fork() is True
        replay_consumers(GOLDEN, ["localization"], workers=2)
    assert forked == [2]


def test_parts_derive_disjoint_concrete_topics():
    parts = split.parts_of(LocalizationConsumer())
    assert [p.robot for p in parts] == ["black_samurai", "orange_shogun"]
    assert parts[1].input_topics == ("/orange_shogun/odom", "/orange_shogun/scan", "/camera/detections")
    assert parts[1].derived_topics == ("/orange_shogun/pose_estimate", "/orange_shogun/pose_estimate/covariance")
    assert split.parts_of(parts[0]) == []  # a part is one robot already

    class Overlapping:
        def parts(self):
            return [parts[0], parts[0]]

    assert split.parts_of(Overlapping()) == []
    with pytest.raises(ValueError, match="not one of"):
        LocalizationConsumer(robot="opponent_1")


def test_a_forked_part_that_dies_is_named():
    import os

    with pytest.raises(split.SplitWorkerError, match="exit status 3"):
        split.run_forked([lambda: 1, lambda: os._exit(3)])


def test_warm_up_loads_every_kernel_a_real_fold_calls():
    """In a fresh interpreter: after ``warm_up`` a whole replay compiles or loads no kernel signature."""
    code = f"""
import numba
from llm_mars.localization import kernels
from llm_mars.localization.consumer import LocalizationConsumer
from llm_mars.replay import replay_consumers
def loaded():
    return {{n: list(d.signatures) for n, d in vars(kernels).items()
            if isinstance(d, numba.core.registry.CPUDispatcher)}}
LocalizationConsumer().warm_up()
before = loaded()
assert before["beacon_sightings"] and before["roughen"] and before["mahalanobis2_3"], before
replay_consumers({str(GOLDEN)!r}, ["localization"], workers=1)
after = loaded()
assert after == before, {{n: s for n, s in after.items() if s != before[n]}}
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
