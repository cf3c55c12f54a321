"""The simulator's quicker paths give what the plain ones give (same draws, same values, same events)."""
from __future__ import annotations

import numpy as np

from llm_mars.log.codec import encode
from llm_mars.msgs.foxglove import LaserScan
from llm_mars.sim.camera import (CAMERA, CameraScene, SceneCake, SceneRobot, draw_image, frame_noise,
                                        marker_corners_field, render_image, _robot_points)
from llm_mars.sim.lidar_rays import _uniform_into

from .simkit import make_sim, teleport


def test_a_scan_built_without_validation_is_the_validated_scan():
    sim, sink = make_sim(opponents="static")
    teleport(sim, "black_samurai", 0.4, 1.0, 0.3)
    sim.run_until(300_000_000)
    scans = [r.event for r in sink.records if isinstance(r.event, LaserScan)]
    assert len(scans) == 6
    for scan in scans:
        validated = LaserScan.model_validate(scan.model_dump())
        assert validated == scan and encode(validated) == encode(scan)


def test_uniform_drawn_in_place_is_numpys_uniform():
    a, b = np.random.default_rng([3, 303]), np.random.default_rng([3, 303])
    out = np.empty(360)
    for low, high in ((205.0, 250.0), (10.0, 55.0), (-1.5, 0.25)):
        _uniform_into(b, low, high, out)
        assert np.array_equal(out, a.uniform(low, high, 360))
    assert a.random() == b.random()  # the same stream consumed


def test_a_frame_drawn_from_its_draws_is_the_frame_rendered_from_the_generator():
    scene = CameraScene((SceneRobot(1, 0.4, 0.5, 0.2), SceneRobot(7, 1.6, 2.7, -2.9), SceneRobot(3, 1.0, 1.5, 3.1)),
                        (SceneCake(0.7, 1.1, ("brown", "yellow", "pink"), True),))
    a, b = np.random.default_rng(5), np.random.default_rng(5)
    assert np.array_equal(render_image(scene, a), draw_image(scene, frame_noise(scene, b)))
    assert a.random() == b.random()


def test_every_robots_marker_corners_at_once_are_marker_corners_field():
    robots = [SceneRobot(i, 0.3 * i, 0.2 + 0.5 * i, yaw) for i, yaw in enumerate((0.0, 1.2, -2.5, 3.14159))]
    corners = _robot_points(robots)[:, -4:]
    for robot, got in zip(robots, corners):
        assert np.array_equal(got, marker_corners_field(robot.x_m, robot.y_m, robot.yaw_rad))


def test_projection_is_the_camera_matrices_formula():
    points = np.random.default_rng(2).uniform((0.0, 0.0, 0.0), (2.0, 3.0, 0.4), (200, 3))
    c = (points - np.array(CAMERA.position_m)) @ CAMERA.r_matrix().T
    k = CAMERA.k_matrix()
    want = np.stack([k[0, 0] * c[:, 0] / c[:, 2] + k[0, 2], k[1, 1] * c[:, 1] / c[:, 2] + k[1, 2]], axis=1)
    assert np.array_equal(CAMERA.project(points), want)
