from __future__ import annotations

import base64
import math

import cv2
import numpy as np

from llm_mars.msgs.foxglove import CompressedImage, LaserScan, TruthPose
from llm_mars.msgs.sensors import WheelOdometry
from llm_mars.sim.camera import ARUCO_DICT_ID, CAMERA, marker_corners_field
from llm_mars.sim.demo import DeadReckoning

from .simkit import make_sim, teleport


def test_lidar_sees_beacons_bright_and_borders_dim():
    sim, sink = make_sim()
    teleport(sim, "black_samurai", 1.0, 1.5, 0.0)
    sim.run_until(100_000_000)
    scan = [r for r in sink.records if r.topic == "/black_samurai/scan"][0].event
    assert isinstance(scan, LaserScan) and len(scan.ranges) == 360 and scan.frame_id == "black_samurai/laser"
    assert scan.timestamp.to_ns() == 100_000_000
    ranges, inten = np.array(scan.ranges), np.array(scan.intensities)
    bright = np.flatnonzero(inten >= 200)
    # beacon (2.094, 1.5) straight ahead: 1.094 - 0.05 m
    ahead = [i for i in bright if i <= 3 or i >= 357]
    assert ahead and abs(ranges[ahead[0]] - 1.044) < 0.06
    # three beacons of the blue team, each a few beams wide
    groups = np.split(bright, np.flatnonzero(np.diff(bright) > 1) + 1)
    assert len(groups) in (3, 4)  # the one ahead may wrap around beam 0
    side = ranges[90]  # left (+y): the y = 3 border 1.5 m away
    assert side == 0.0 or abs(side - 1.5) < 0.1
    assert (inten[(ranges > 0) & (inten < 200)] < 60).all()
    assert 0.0 < np.mean(ranges == 0.0) < 0.15  # a few dropped beams


def test_truth_for_all_robots_and_odometry_for_ours():
    sim, sink = make_sim(opponents="static")
    sim.run_until(1_000_000_000)
    truth_topics = {r.topic for r in sink.records if isinstance(r.event, TruthPose)}
    assert truth_topics == {f"/truth/{n}/pose" for n in ("black_samurai", "orange_shogun", "opponent_1", "opponent_2")}
    odo = [r for r in sink.records if isinstance(r.event, WheelOdometry)]
    assert {r.event.robot for r in odo} == {"black_samurai", "orange_shogun"} and len(odo) == 80


def test_odometry_drifts_but_tracks_motion():
    sim, sink = make_sim(seed=2)
    teleport(sim, "orange_shogun", 1.8, 2.8)  # out of the way
    teleport(sim, "black_samurai", 0.5, 0.6, 1.5708)
    est = DeadReckoning(0.5, 0.6, 1.5708)
    sim.set_velocity("black_samurai", 0.5, 0.0, 0.3)
    n = 0
    while sim.now_ns < 4_000_000_000:
        sim.step()
        for r in sink.records[n:]:
            if isinstance(r.event, WheelOdometry) and r.event.robot == "black_samurai":
                est.update(r.event)
        n = len(sink.records)
    x, y, _ = sim.truth_pose("black_samurai")
    err = math.hypot(est.x_m - x, est.y_m - y)
    assert 1e-4 < err < 0.15  # never exact, never lost over ~2 m


def test_camera_frame_png_and_every_marker_found(tmp_path):
    sim, sink = make_sim(opponents="static", camera=True)
    sim.run_until(200_000_000)
    frames = sink.events(CompressedImage)
    assert len(frames) == 1 and frames[0].format == "jpeg" and frames[0].timestamp.to_ns() == 200_000_000
    img = cv2.imdecode(np.frombuffer(base64.b64decode(frames[0].data), np.uint8), cv2.IMREAD_COLOR)
    assert img.shape == (CAMERA.height_px, CAMERA.width_px, 3)
    path = tmp_path / "frame.png"
    assert cv2.imwrite(str(path), img)
    png = cv2.imread(str(path))
    detector = cv2.aruco.ArucoDetector(cv2.aruco.getPredefinedDictionary(ARUCO_DICT_ID), cv2.aruco.DetectorParameters())
    corners, ids, _ = detector.detectMarkers(png)
    expected = {int(sim.field.raw["robots"][n]["marker_id"]) for n in sim.robots}
    assert ids is not None and set(ids.ravel().tolist()) == expected
    # the detected corners are where the camera model puts the robot's marker (within a few px)
    for c, marker_id in zip(corners, ids.ravel()):
        name = next(n for n in sim.robots if sim.field.raw["robots"][n]["marker_id"] == marker_id)
        want = CAMERA.project(marker_corners_field(*sim.truth_pose(name)))
        assert np.abs(c[0] - want).max() < 3.0
