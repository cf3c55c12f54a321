"""Camera detection on frames from the renderer: markers to robot poses, Hough cakes with colour and layers."""
from __future__ import annotations

import base64
import math

import numpy as np
import pytest

from llm_mars.consumers import fold
from llm_mars.field import load_field
from llm_mars.localization.consumer import LocalizationConfig, LocalizationConsumer
from llm_mars.synthetic.sensors import SyntheticConfig, generate
from llm_mars.msgs.foxglove import CompressedImage, LogLine, PoseEstimated, Timestamp
from llm_mars.msgs.perception import CameraDetections
from llm_mars.perception.detect import CameraDetector, DetectionError, PerceptionConsumer, default_detector
from llm_mars.record import Record, make_record
from llm_mars.sim.camera import CameraScene, SceneCake, SceneRobot, render_frame

ROBOTS = (
    SceneRobot(1, 0.225, 2.775, -1.5708),  # black_samurai at its start
    SceneRobot(2, 0.6, 1.3, 0.4),  # orange_shogun mid-field
    SceneRobot(6, 1.5, 2.2, 2.5),
    SceneRobot(7, 1.4, 0.35, -2.0),  # far end of the table
)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


@pytest.fixture(scope="module")
def detector() -> CameraDetector:
    return default_detector()


def test_finds_every_robot_marker_with_small_pose_error(detector):
    names = {int(s["marker_id"]): n for n, s in load_field().raw["robots"].items()}
    for seed in range(3):
        jpeg = render_frame(CameraScene(ROBOTS, ()), np.random.default_rng(seed))
        markers = detector.detect(jpeg)[0]
        assert [m.marker_id for m in markers] == [1, 2, 6, 7]
        for m, truth in zip(markers, ROBOTS):
            assert m.robot == names[m.marker_id]
            assert math.hypot(m.x_m - truth.x_m, m.y_m - truth.y_m) < 0.012
            assert abs(_wrap(m.yaw_rad - truth.yaw_rad)) < math.radians(3.0)


CAKES = (
    SceneCake(0.725, 1.125, ("brown", "brown", "brown")),
    SceneCake(1.775, 0.775, ("yellow",)),
    SceneCake(1.775, 2.425, ("pink", "pink")),
    SceneCake(0.725, 2.3, ("brown", "yellow", "pink")),
    SceneCake(1.2, 1.9, ("pink", "yellow")),
    SceneCake(0.3, 0.5, ("yellow", "yellow", "yellow")),
)


def test_finds_cakes_with_top_colour_and_layer_count(detector):
    jpeg = render_frame(CameraScene((), CAKES), np.random.default_rng(0))
    cakes = detector.detect(jpeg)[1]
    assert len(cakes) == len(CAKES)
    for truth in CAKES:
        c = min(cakes, key=lambda c: math.hypot(c.x_m - truth.x_m, c.y_m - truth.y_m))
        assert math.hypot(c.x_m - truth.x_m, c.y_m - truth.y_m) < 0.02
        assert c.top_color == truth.layers[-1]
        assert c.layers == len(truth.layers), truth
        assert 0.045 < c.radius_m < 0.075


def test_empty_table_has_no_cakes_or_markers(detector):
    markers, cakes = detector.detect(render_frame(CameraScene((), ()), np.random.default_rng(1)))
    assert markers == [] and cakes == []


def _image_record(t_ns: int, jpeg: bytes) -> Record:
    img = CompressedImage(timestamp=Timestamp.from_ns(t_ns), frame_id="camera", data=base64.b64encode(jpeg).decode(),
                          format="jpeg")
    return make_record(img)


def test_consumer_turns_images_into_late_detections_and_ignores_the_rest():
    consumer = PerceptionConsumer()
    syn = generate(SyntheticConfig(duration_s=0.05))
    jpeg = render_frame(CameraScene(ROBOTS[:2], CAKES[:2]), np.random.default_rng(2))
    log = make_record(LogLine(timestamp=Timestamp.from_ns(1), level=2, message="x", name="n", file="f", line=1))
    records = [log, _image_record(200_000_000, jpeg), *syn.records[1:]]
    out = fold(consumer, syn.run, records)
    assert len(out) == 1
    det, robot = out[0]
    assert isinstance(det, CameraDetections) and robot is None
    assert det.frame_t_ns == 200_000_000 and det.t_ns == 300_000_000
    assert [m.robot for m in det.markers] == ["black_samurai", "orange_shogun"]
    assert len(det.cakes) == 2
    again = fold(PerceptionConsumer(), syn.run, records)
    assert again[0][0].model_dump_json() == det.model_dump_json()


def test_undecodable_image_is_a_clear_error():
    consumer = PerceptionConsumer()
    with pytest.raises(DetectionError, match="not a decodable image"):
        consumer.step(None, _image_record(0, b"not a jpeg"))


def test_detections_from_rendered_frames_localize_a_robot():
    """Camera-only localization fed by the detector (not by synthetic marker poses)."""
    syn = generate(SyntheticConfig(duration_s=4.0, seed=3, robots=("orange_shogun",), camera_hz=5.0,
                                   camera_occlusion=0.0))
    truth = syn.truth["orange_shogun"]
    rng = np.random.default_rng([3, 304])
    records = [r for r in syn.records if not isinstance(r.event, CameraDetections)]
    frames = []
    for t_ns in range(200_000_000, 4_000_000_001, 200_000_000):
        k = int(np.searchsorted(truth[:, 0], t_ns))
        x, y, yaw = truth[k, 1:]
        frames.append(_image_record(t_ns, render_frame(CameraScene((SceneRobot(2, x, y, yaw),), ()), rng)))
    dets = [make_record(e) for e, _ in fold(PerceptionConsumer(), syn.run, frames)]
    assert all(len(d.event.markers) == 1 for d in dets)
    merged = sorted(records + dets, key=lambda r: r.log_time_ns)  # what a log reader hands over
    out = fold(LocalizationConsumer(LocalizationConfig(use_beacons=False)), syn.run, merged)
    est = np.asarray([(e.stamp_ns(), *e.xy_yaw()) for e, r in out if isinstance(e, PoseEstimated)])
    k = np.searchsorted(truth[:, 0], est[:, 0])
    pos = np.hypot(est[:, 1] - truth[k, 1], est[:, 2] - truth[k, 2])
    assert pos[est[:, 0] > 2e9].max() < 0.03


def _masks_by_in_range(detector: CameraDetector, bgr: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The colour masks the plain way: one cv2.inRange per colour, for its lit top and for any cake pixel."""
    import cv2

    cfg = detector.config
    hsv = cv2.cvtColor(bgr, cv2.COLOR_BGR2HSV)
    labels = np.zeros(bgr.shape[:2], np.uint8)
    cake = np.zeros(bgr.shape[:2], np.uint8)
    for i, (_, rng) in enumerate(cfg.hsv):
        labels[cv2.inRange(hsv, (rng.h_min, rng.s_min, rng.top_v_min), (rng.h_max, 255, rng.top_v_max)) > 0] = i + 1
        cake |= cv2.inRange(hsv, (rng.h_min, rng.s_min, cfg.cake_v_min), (rng.h_max, 255, 255))
    return labels, (cake > 0).astype(np.uint8)


def test_compiled_masks_are_the_in_range_masks(detector):
    """``_masks`` (``kernels.table_masks``) gives one cv2.inRange per colour and kind: over the whole frame,
    and over a box, the frame's masks there and zero elsewhere."""
    from llm_mars.perception.detect import decode_jpeg

    for seed in (3, 5):
        bgr = decode_jpeg(render_frame(CameraScene(ROBOTS, CAKES), np.random.default_rng(seed)))
        labels, cake = detector._masks(bgr)
        want_labels, want_cake = _masks_by_in_range(detector, bgr)
        assert labels.dtype == want_labels.dtype and cake.dtype == want_cake.dtype
        assert np.array_equal(labels, want_labels) and np.array_equal(cake, want_cake)
        assert labels.any() and cake.any()
        x0, y0, x1, y1 = detector._mask_box
        labels, cake = detector._masks(bgr, detector._mask_box)
        assert labels.shape == cake.shape == bgr.shape[:2]
        assert np.array_equal(labels[y0:y1, x0:x1], want_labels[y0:y1, x0:x1])
        assert np.array_equal(cake[y0:y1, x0:x1], want_cake[y0:y1, x0:x1])
        labels[y0:y1, x0:x1] = 0
        cake[y0:y1, x0:x1] = 0
        assert not labels.any() and not cake.any()
        roi = bgr[40:200, 10:300]
        assert np.array_equal(detector._masks(roi)[1], _masks_by_in_range(detector, roi)[1])


def test_masks_of_the_table_only_give_the_detections_of_the_whole_frame():
    """Thresholding only what the bird's-eye view reads changes nothing, also for a cake whose layer
    ROI reaches past that part (here: a box shrunk to just the cakes' centres)."""
    from llm_mars.perception.detect import decode_jpeg

    bgr = decode_jpeg(render_frame(CameraScene(ROBOTS, CAKES), np.random.default_rng(4)))
    whole = CameraDetector()
    whole._mask_box = (0, 0, bgr.shape[1], bgr.shape[0])
    want = whole.detect_cakes(bgr)
    table = CameraDetector()
    assert table._mask_box != whole._mask_box and len(want) >= 4  # robots hide a few
    assert table.detect_cakes(bgr) == want
    # Every cake's ROI outside the masked part: each comes from the frame itself.
    cake_mask = whole._masks(bgr)[1]
    for cake in want:
        ref = (cake.x_m, cake.y_m, table.config.birdseye_plane_z_m)
        table._mask_box = (0, 0, 1, 1)
        assert table._layers(np.zeros_like(cake_mask), bgr, ref) == whole._layers(cake_mask, bgr, ref)


def test_compiled_disc_counts_are_the_grid_definition():
    from llm_mars.perception import kernels

    rng = np.random.default_rng(6)
    labels = rng.integers(0, 4, (60, 80), dtype=np.uint8)
    for u, v, r in [*rng.uniform((-5, -5, 0.5), (85, 65, 14), (200, 3)).tolist(), (0.0, 0.0, 3.0), (79.5, 59.5, 9.0)]:
        h, w = labels.shape
        x0, x1 = max(int(u - r), 0), min(int(u + r) + 1, w)
        y0, y1 = max(int(v - r), 0), min(int(v + r) + 1, h)
        gy, gx = np.ogrid[y0:y1, x0:x1]
        inside = (gx - u) ** 2 + (gy - v) ** 2 <= r * r
        want = np.bincount(labels[y0:y1, x0:x1][inside], minlength=4)
        got = kernels.disc_counts(labels, u, v, r, 4)
        assert got[:4].tolist() == want.tolist() and got[4] == int(inside.sum())


def test_compiled_silhouette_counts_are_the_opencv_chain():
    """Intersection and union of each prediction with the observed pixels within a pixel of any prediction,
    as the detector computed them with dilate, bitwise_and/or and countNonZero."""
    import cv2

    from llm_mars.perception import kernels

    rng = np.random.default_rng(7)
    for _ in range(30):
        h, w = rng.integers(1, 40, 2)
        preds = (rng.random((3, h, w)) < rng.uniform(0.0, 0.4)).astype(np.uint8)
        observed = (rng.random((h, w)) < 0.5).astype(np.uint8)
        union = preds[0] | preds[1] | preds[2]
        seen = cv2.bitwise_and(observed, cv2.dilate(union, np.ones((3, 3), np.uint8)))
        want = [(cv2.countNonZero(cv2.bitwise_and(p, seen)), cv2.countNonZero(cv2.bitwise_or(p, seen))) for p in preds]
        assert [tuple(c) for c in kernels.silhouette_counts(preds, observed).tolist()] == want


def test_a_cake_found_again_at_the_same_centre_reuses_its_layer_geometry_and_reads_the_same():
    """The layer hypotheses are kept by bird's-eye centre: frames of a table that did not move (other
    noise each) read as a fresh detector reads each of them."""
    kept = CameraDetector()
    frames = [render_frame(CameraScene(ROBOTS, CAKES), np.random.default_rng(seed)) for seed in range(4)]
    for jpeg in frames:
        assert kept.detect(jpeg) == CameraDetector().detect(jpeg)
    found = {k[:3] for k in kept._layer_cache}
    cakes = len(kept.detect(frames[0])[1])  # a robot hides one of them
    assert cakes >= len(CAKES) - 1
    assert cakes <= len(found) < 4 * cakes  # the same centres, frame after frame, mostly
