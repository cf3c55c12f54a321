"""The camera child: frames drawn and read by perception in another process give the log a match
makes without it, byte for byte, whichever process made each frame."""
from __future__ import annotations

import os

import numpy as np
import pytest

from llm_mars.log import LogWriter
from llm_mars.match import MatchSpec, camera_ahead, run_match, shipped_strategy
from llm_mars.match.camera_ahead import CameraAhead
from llm_mars.names import OUR_ROBOTS
from llm_mars.perception.detect import PerceptionConsumer
from llm_mars.record import ListSink, make_record
from llm_mars.sim.config import SimConfig
from llm_mars.sim.sensors import camera_image, camera_shot
from llm_mars.sim.simulation import Simulation

pytestmark = pytest.mark.skipif(os.name != "posix", reason="the child's pipe is polled with select")

SPEC = MatchSpec(seed=2, opponents="patrol", duration_s=6.0)
SEEN: dict[str, CameraAhead] = {}  # the child of the last match played with one


def _shots(n: int) -> list:
    sim = Simulation(SimConfig(seed=2, opponents="patrol"), ListSink())
    rng = np.random.default_rng([2, 7])
    shots = []
    for k in range(n):
        sim.run_until((k + 1) * 200_000_000)
        shots.append(camera_shot(sim.now_ns, sim.world, rng))
    return shots


def test_the_child_makes_the_frame_and_detections_this_process_would():
    perception = PerceptionConsumer()
    child = CameraAhead(perception)
    try:
        assert child.wait_ready(30.0)
        for shot in _shots(3):
            ticket = child.submit(shot)
            assert ticket.sent
            image, emitted = child.result(ticket)
            here = camera_image(shot.t_ns, shot.develop())
            assert image == here
            assert emitted == perception.step(None, make_record(here))[1]
            assert emitted[0][0].t_ns == shot.t_ns + perception.latency_ns and emitted[0][0].markers
        assert child.made_here == 0 and child.frames == 3
    finally:
        child.close()


def test_a_frame_submitted_while_the_child_is_busy_is_made_here():
    child = CameraAhead(PerceptionConsumer())
    try:
        assert child.wait_ready(30.0)
        first, second = _shots(2)
        a, b = child.submit(first), child.submit(second)
        assert a.sent and not b.sent
        assert child.result(a)[0].timestamp.to_ns() == first.t_ns
        assert child.result(b)[0].timestamp.to_ns() == second.t_ns
        assert child.made_here == 1
    finally:
        child.close()


def _log(tmp_path, name: str, ahead: bool, monkeypatch=None, kill_after: int | None = None) -> bytes:
    if monkeypatch is not None:  # the child takes frames from the first one on (it has imported)
        monkeypatch.setattr(camera_ahead, "_started", [])  # none started early by another test's command
        real_init = CameraAhead.__init__

        def ready_init(self, perception):
            real_init(self, perception)
            assert self.wait_ready(30.0)
            if kill_after is not None:
                real_submit = self.submit

                def submit(shot):
                    if self.frames == kill_after:
                        self._proc.kill()
                    return real_submit(shot)

                self.submit = submit
            SEEN["child"] = self

        monkeypatch.setattr(CameraAhead, "__init__", ready_init)
    path = tmp_path / name
    xml = shipped_strategy()
    with LogWriter(path) as log:
        run_match(SPEC, {r: xml for r in OUR_ROBOTS}, log, camera_ahead=ahead)
    return path.read_bytes()


def test_a_match_with_the_camera_child_logs_what_one_without_it_logs(tmp_path, monkeypatch):
    without = _log(tmp_path, "inline.mcap", ahead=False)
    with_child = _log(tmp_path, "ahead.mcap", ahead=True, monkeypatch=monkeypatch)
    child = SEEN.pop("child")
    assert child.frames == 30 and child.made_here < child.frames
    assert with_child == without


def test_a_child_that_dies_leaves_its_frames_to_this_process_and_the_log_unchanged(tmp_path, monkeypatch):
    without = _log(tmp_path, "inline.mcap", ahead=False)
    with_child = _log(tmp_path, "killed.mcap", ahead=True, monkeypatch=monkeypatch, kill_after=5)
    child = SEEN.pop("child")
    assert child.made_here >= 30 - 6
    assert with_child == without


def test_a_child_started_early_is_taken_by_the_next_match_that_uses_its_config(monkeypatch):
    monkeypatch.setattr(camera_ahead, "_started", [])
    monkeypatch.setattr(camera_ahead, "worth_it", lambda match_s, camera_enabled: True)
    camera_ahead.start_early()
    early = camera_ahead._started[0]
    camera_ahead.start_early()  # one is enough
    assert camera_ahead._started == [early]
    perception = PerceptionConsumer()
    taken = camera_ahead.take_or_start(perception)
    try:
        assert taken is early and taken.perception is perception and camera_ahead._started == []
    finally:
        taken.close()


def test_a_short_match_or_two_cores_make_the_frames_in_line(monkeypatch):
    assert not camera_ahead.worth_it(5.0, True)
    assert not camera_ahead.worth_it(100.0, False)
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1})
    assert not camera_ahead.worth_it(100.0, True)  # two cores: the child and the match compete (bench live)
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1, 2})
    assert camera_ahead.worth_it(100.0, True)
