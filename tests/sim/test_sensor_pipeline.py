"""Camera frames drawn in a worker process (FramePipeline): the same log, byte for byte, and errors that surface."""
from __future__ import annotations

from contextlib import nullcontext

import numpy as np
import pytest

from llm_mars.log.codec import encode
from llm_mars.log.record import ListSink
from llm_mars.msgs.foxglove import CompressedImage
from llm_mars.msgs.run import MatchEnded
from llm_mars.perception.render import FrameNoise
from llm_mars.sim.camera_worker import CameraWorkerError
from llm_mars.sim.config import SimConfig
from llm_mars.sim.demo import run_demo_match
from llm_mars.sim.frame_pipeline import FramePipeline
from llm_mars.sim.sensors import CameraShot, camera_scene
from llm_mars.sim.simulation import Simulation

from .simkit import make_sim


def _logged(records: list) -> list[tuple[str, int, bytes]]:
    return [(r.topic, r.log_time_ns, encode(r.event)) for r in records]


def _demo(render_ahead: bool, seed: int = 3, duration_s: float = 6.0) -> list:
    sink = ListSink()
    run_demo_match(seed, "contest", sink, config=SimConfig(seed=seed, opponents="contest", match_duration_s=duration_s),
                   render_ahead=render_ahead)
    return sink.records


def test_frames_drawn_ahead_give_the_same_messages_in_the_same_order():
    drawn_here, drawn_ahead = _demo(render_ahead=False), _demo(render_ahead=True)
    assert sum(isinstance(r.event, CompressedImage) for r in drawn_ahead) == 30  # 6 s at 5 Hz, all written
    assert _logged(drawn_ahead) == _logged(drawn_here)


def test_a_sink_without_write_camera_shot_gets_each_frame_within_its_step():
    sim, sink = make_sim(camera=True)
    sim.run_until(190_000_000)
    assert not any(isinstance(r.event, CompressedImage) for r in sink.records)
    sim.step()  # to 200 ms: the first frame
    assert isinstance(sink.records[-1].event, CompressedImage)
    assert sink.records[-1].log_time_ns == 200_000_000


def test_every_frame_and_what_follows_it_is_written_by_the_end_of_the_block():
    here, ahead = ListSink(), ListSink()
    for sink in (here, ahead):
        with FramePipeline(sink) if sink is ahead else nullcontext(sink) as out:
            sim = Simulation(SimConfig(seed=1, opponents="patrol", match_duration_s=2.0), out)
            while not sim.finished:
                sim.step()
    assert sum(isinstance(r.event, CompressedImage) for r in ahead.records) == 10
    assert isinstance(ahead.records[-1].event, MatchEnded)
    assert _logged(ahead.records) == _logged(here.records)


def test_a_failure_stopping_the_match_keeps_what_came_before_it():
    def play(sink, fail_at_ns: int) -> None:
        sim = Simulation(SimConfig(seed=2, opponents="patrol", match_duration_s=5.0), sink)
        while sim.now_ns < fail_at_ns:
            sim.step()
        raise KeyboardInterrupt

    here, ahead = ListSink(), ListSink()
    with pytest.raises(KeyboardInterrupt):
        play(here, 1_500_000_000)
    with pytest.raises(KeyboardInterrupt), FramePipeline(ahead) as frames:
        play(frames, 1_500_000_000)
    assert _logged(ahead.records) == _logged(here.records)


def test_a_frame_the_worker_cannot_draw_raises_in_the_match_with_its_traceback():
    sim, _ = make_sim(camera=True)
    scene = camera_scene(sim.world)
    corners = tuple(np.zeros((4, 2)) for _ in scene.robots)
    bad = CameraShot(200_000_000, scene, FrameNoise(corners, window_start=10**9))  # past the noise bank's end
    frames = FramePipeline(ListSink())
    frames.write_camera_shot(bad)
    with pytest.raises(CameraWorkerError, match=r"(?s)failed to draw a frame.*ValueError.*reshape"):
        frames.close()


def test_a_sink_failing_behind_the_pipeline_raises_its_own_error_and_ends_the_worker():
    class RefusesFrames(ListSink):
        def write(self, event, robot=None):
            if isinstance(event, CompressedImage):
                raise OSError("disk full")
            super().write(event, robot)

    def play(sink) -> None:
        sim = Simulation(SimConfig(seed=1, opponents="patrol", match_duration_s=10.0), sink)
        while not sim.finished:
            sim.step()

    refusing, here = RefusesFrames(), ListSink()
    with pytest.raises(OSError, match="disk full"), FramePipeline(refusing) as frames:
        play(frames)
    assert frames._worker._proc.poll() is not None  # the child has ended
    play(here)
    # What the sink took is what it takes without the pipeline up to a refused frame: everything before the
    # first one, and (when the first refusal came during the match) what followed it up to the next.
    frames_at = [r.log_time_ns for r in here.records if isinstance(r.event, CompressedImage)]
    kept = [r for r in here.records if not isinstance(r.event, CompressedImage)]
    got = _logged(refusing.records)
    assert got in (_logged([r for r in kept if r.log_time_ns <= t]) for t in frames_at[:2])
