"""Frames and scans made in a worker process (SensorPipeline): the same log, byte for byte, and errors that surface."""
from __future__ import annotations

from contextlib import nullcontext

import numpy as np
import pytest

from llm_mars.field import load_field
from llm_mars.log.codec import encode
from llm_mars.msgs.foxglove import CompressedImage, LaserScan
from llm_mars.msgs.run import MatchEnded
from llm_mars.record import ListSink
from llm_mars.sim.camera import FrameNoise
from llm_mars.sim.sensor_worker import SensorWorker, SensorWorkerError
from llm_mars.sim.config import CameraConfig, LidarConfig, SimConfig
from llm_mars.sim.demo import run_demo_match
from llm_mars.sim.sensor_pipeline import SensorPipeline
from llm_mars.sim.sensors import CameraShot, LidarModel, camera_image, camera_scene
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


def test_a_sink_without_write_shot_gets_each_frame_within_its_step():
    sim, sink = make_sim(camera=True)
    sim.run_until(190_000_000)
    assert not any(isinstance(r.event, CompressedImage) for r in sink.records)
    sim.step()  # to 200 ms: the first frame
    assert isinstance(sink.records[-1].event, CompressedImage)
    assert sink.records[-1].log_time_ns == 200_000_000


def test_every_frame_and_what_follows_it_is_written_by_the_end_of_the_block():
    here, ahead = ListSink(), ListSink()
    for sink in (here, ahead):
        with SensorPipeline(sink) if sink is ahead else nullcontext(sink) as out:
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
    with pytest.raises(KeyboardInterrupt), SensorPipeline(ahead) as frames:
        play(frames, 1_500_000_000)
    assert _logged(ahead.records) == _logged(here.records)


def _bad_frame() -> CameraShot:
    sim, _ = make_sim(camera=True)
    scene = camera_scene(sim.world)
    corners = tuple(np.zeros((4, 2)) for _ in scene.robots)
    return CameraShot(200_000_000, scene, FrameNoise(corners, window_start=10**9))  # past the noise bank's end


def test_a_shot_the_worker_cannot_develop_raises_with_its_traceback():
    worker = SensorWorker()
    try:
        worker.send(_bad_frame())
        with pytest.raises(SensorWorkerError, match=r"(?s)sensor worker failed to develop a shot.*ValueError.*reshape"):
            worker.take()
    finally:
        worker.close()


def test_a_frame_that_cannot_be_drawn_raises_in_the_match_with_its_traceback():
    frames = SensorPipeline(ListSink())
    frames.write_shot(_bad_frame())
    # Drawn by the worker or, at the end, here: the same error either way.
    with pytest.raises(SensorWorkerError, match=r"(?s)failed to develop a shot.*ValueError.*reshape"):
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
    with pytest.raises(OSError, match="disk full"), SensorPipeline(refusing) as frames:
        play(frames)
    assert frames._worker._proc.poll() is not None  # the child has ended
    play(here)
    # What the sink took is what it takes without the pipeline up to a refused frame: everything before the
    # first one, and (when the first refusal came during the match) what followed it up to the next.
    frames_at = [r.log_time_ns for r in here.records if isinstance(r.event, CompressedImage)]
    kept = [r for r in here.records if not isinstance(r.event, CompressedImage)]
    got = _logged(refusing.records)
    assert got in (_logged([r for r in kept if r.log_time_ns <= t]) for t in frames_at[:2])


def test_scans_made_in_the_worker_give_the_same_messages_without_the_camera_too():
    def demo(render_ahead: bool) -> list:
        sink = ListSink()
        cfg = SimConfig(seed=4, opponents="patrol", match_duration_s=3.0, camera=CameraConfig(enabled=False))
        run_demo_match(4, "patrol", sink, config=cfg, render_ahead=render_ahead)
        return sink.records

    here, ahead = demo(render_ahead=False), demo(render_ahead=True)
    assert sum(isinstance(r.event, LaserScan) for r in ahead) == 60  # 3 s at 10 Hz, two robots
    assert _logged(ahead) == _logged(here)


def test_the_generators_of_two_lidars_are_each_drawn_in_their_own_order_in_the_worker():
    # Two LiDARs with generators of their own, whose shots interleave: the worker keeps a copy of each
    # and must draw from each in that LiDAR's order (never again from a generator's start).
    def pair() -> list[LidarModel]:
        return [LidarModel(LidarConfig(), load_field(), "blue", np.random.default_rng([9, k])) for k in (1, 2)]

    rays = ("black_samurai", (np.array([0.0, 2e8]), np.array([0.5, 0.6]), np.array([0.5, 0.5]), np.array([0.0, 0.3])),
            np.array([[1.5, 1.5, 0.15]]))
    inline = pair()
    expected = [encode(scan) for _ in range(3) for model in inline for scan in model.scan_many(200_000_000, [rays])]
    sink, models = ListSink(), pair()
    with SensorPipeline(sink) as ahead:
        for _ in range(3):
            for model in models:
                ahead.write_shot(model.shot(200_000_000, [rays]))
    got = [encode(r.event) for r in sink.records if isinstance(r.event, LaserScan)]
    assert got == expected
    assert len(set(got)) == 6  # the same rays six times: only the draws tell the scans apart
    frames = [r for r in sink.records if r.topic == "/tf"]  # each scan's frame placed for viewers
    assert len(frames) == 6 and frames[0].event.child_frame_id == "black_samurai/laser"
    assert (frames[0].event.translation.x, frames[0].event.translation.y) == pytest.approx((0.6, 0.5))


def test_at_the_end_this_process_draws_the_newest_frames_while_the_worker_draws_the_oldest():
    sim, _ = make_sim(camera=True)
    shots = []
    for k in range(12):
        sim.run_until(sim.now_ns + 200_000_000)
        shots.append(CameraShot((k + 1) * 200_000_000, camera_scene(sim.world), FrameNoise(
            tuple(np.full((4, 2), 0.1 * k) for _ in sim.world.robots), window_start=3 * k)))
    sink = ListSink()
    frames = SensorPipeline(sink)
    for shot in shots:
        frames.write_shot(shot)
    frames.close()  # at once: the worker is still starting, so this process draws frames too
    assert 1 <= frames.frames_drawn_here <= 12
    assert [r.event for r in sink.records] == [camera_image(s.t_ns, s.develop()) for s in shots]
