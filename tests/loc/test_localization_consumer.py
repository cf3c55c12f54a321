"""The localization consumer over synthetic drives: accuracy, determinism, what it reads and writes."""
from __future__ import annotations

import math

import numpy as np
import pytest

from llm_mars.consumers import fold
from llm_mars.field import load_field
from llm_mars.localization.consumer import (
    LocalizationConfig,
    LocalizationConsumer,
    LocalizationError,
    start_pose,
)
from llm_mars.localization.odom_history import compose
from llm_mars.synthetic.sensors import SyntheticConfig, generate
from llm_mars.msgs.foxglove import LaserScan, LogLine, Pose, PoseEstimated, Timestamp
from llm_mars.msgs.sensors import PoseCovariance, WheelOdometry
from llm_mars.record import Record, make_record


def _errors(syn, out, robot):
    est = np.asarray([(e.stamp_ns(), *e.xy_yaw()) for e, r in out if r == robot and isinstance(e, PoseEstimated)])
    tr = syn.truth[robot]
    k = np.searchsorted(tr[:, 0], est[:, 0])
    assert np.all(tr[k, 0] == est[:, 0])  # estimates are stamped at odometry times
    pos = np.hypot(est[:, 1] - tr[k, 1], est[:, 2] - tr[k, 2])
    yaw = np.degrees(np.abs((est[:, 3] - tr[k, 3] + math.pi) % (2 * math.pi) - math.pi))
    return est[:, 0] / 1e9, pos, yaw


@pytest.fixture(scope="module")
def offset_drive():
    """Both robots drive 8 s starting 5 cm / 4 deg off their nominal start pose."""
    cfg = SyntheticConfig(duration_s=8.0, seed=11, robots=("black_samurai", "orange_shogun"),
                          start_offset=(0.04, -0.03, math.radians(4.0)))
    return generate(cfg)


def test_filter_converges_from_a_small_initial_error(offset_drive):
    out = fold(LocalizationConsumer(), offset_drive.run, offset_drive.records)
    for robot in ("black_samurai", "orange_shogun"):
        t, pos, yaw = _errors(offset_drive, out, robot)
        assert pos[0] > 0.03  # it really started off
        after = t >= 1.5
        assert pos[after].max() < 0.02, robot
        assert yaw[after].max() < 2.0, robot
        assert math.sqrt(np.mean(pos[after] ** 2)) < 0.01, robot


def test_beacons_beat_odometry_alone(offset_drive):
    full = fold(LocalizationConsumer(LocalizationConfig(use_camera=False)), offset_drive.run, offset_drive.records)
    dead = fold(LocalizationConsumer(LocalizationConfig(use_camera=False, use_beacons=False)), offset_drive.run,
                offset_drive.records)
    _, pos_full, _ = _errors(offset_drive, full, "black_samurai")
    _, pos_dead, _ = _errors(offset_drive, dead, "black_samurai")
    assert np.sqrt(np.mean(pos_full[-80:] ** 2)) < 0.3 * np.sqrt(np.mean(pos_dead[-80:] ** 2))


def test_camera_alone_bounds_the_error(offset_drive):
    out = fold(LocalizationConsumer(LocalizationConfig(use_beacons=False)), offset_drive.run, offset_drive.records)
    t, pos, _ = _errors(offset_drive, out, "orange_shogun")
    assert pos[t >= 3.0].max() < 0.04  # 1 cm marker noise, 5 Hz, 100 ms late


def test_replay_is_bit_identical(offset_drive):
    a = fold(LocalizationConsumer(), offset_drive.run, offset_drive.records)
    b = fold(LocalizationConsumer(), offset_drive.run, offset_drive.records)
    assert len(a) == len(b) > 0
    assert [(e.model_dump_json(), r) for e, r in a] == [(e.model_dump_json(), r) for e, r in b]


def test_one_robot_estimates_do_not_depend_on_the_other_robots_records(offset_drive):
    both = fold(LocalizationConsumer(), offset_drive.run, offset_drive.records)
    only = [r for r in offset_drive.records if "orange_shogun" not in r.topic]
    alone = fold(LocalizationConsumer(), offset_drive.run, only)

    def mine(out):
        return [e.model_dump_json() for e, r in out if r == "black_samurai"]

    # Camera frames carry both markers, so drop the camera to compare the streams alone.
    cfg = LocalizationConfig(use_camera=False)
    assert mine(fold(LocalizationConsumer(cfg), offset_drive.run, offset_drive.records)) == mine(
        fold(LocalizationConsumer(cfg), offset_drive.run, only)
    )
    assert len(mine(both)) == len(mine(alone))


def test_publishes_a_pose_per_odometry_reading_and_the_covariance_when_it_changes(offset_drive):
    out = fold(LocalizationConsumer(), offset_drive.run, offset_drive.records)
    odom = [r for r in offset_drive.records if isinstance(r.event, WheelOdometry)]
    poses = [(e, r) for e, r in out if isinstance(e, PoseEstimated)]
    covs = [(e, r) for e, r in out if isinstance(e, PoseCovariance)]
    assert len(poses) == len(odom)
    for robot in ("black_samurai", "orange_shogun"):
        pose_t = [e.stamp_ns() for e, r in poses if r == robot]
        cov_t = [e.t_ns for e, r in covs if r == robot]
        # With the first estimate, then with estimates, after each update of the filter (scans at 10 Hz,
        # camera at 5 Hz): never two alike in a row.
        assert cov_t[0] == pose_t[0] and set(cov_t) <= set(pose_t)
        assert len(pose_t) / 4 <= len(cov_t) < len(pose_t) / 1.5
        mine = [e for e, r in covs if r == robot]
        assert all(a.covariance != b.covariance for a, b in zip(mine, mine[1:]))
    e, robot = poses[0]
    assert e.frame_id == "field"
    assert e.topic(robot) == f"/{robot}/pose_estimate"
    c = covs[-1][0]
    cov = np.asarray(c.covariance).reshape(3, 3)
    np.testing.assert_allclose(cov, cov.T)
    assert 0 < cov[0, 0] < 0.02**2 and 0 < c.effective_particles <= 500


def test_ignores_topics_it_does_not_use(offset_drive):
    consumer = LocalizationConsumer()
    state = consumer.initial(offset_drive.run)
    before = {r: f.particles.copy() for r, f in state.filters.items()}
    noise = [
        make_record(LogLine(timestamp=Timestamp.from_ns(5), level=2, message="hi", name="x", file="f", line=1)),
        make_record(offset_drive.run),
        # Odometry and scans of a robot that is not ours.
        make_record(WheelOdometry(t_ns=10, robot="opponent_1", dx_m=0.1, dy_m=0, dyaw_rad=0, vx_mps=0, vy_mps=0,
                                  wz_radps=0)),
        next(Record("/opponent_1/scan", r.log_time_ns, r.event) for r in offset_drive.records
             if isinstance(r.event, LaserScan)),
    ]
    for rec in noise:
        state, emitted = consumer.step(state, rec)
        assert emitted == []
    for robot, f in state.filters.items():
        np.testing.assert_array_equal(f.particles, before[robot])


def test_odometry_going_back_in_time_is_an_error():
    syn = generate(SyntheticConfig(duration_s=0.1))
    consumer = LocalizationConsumer()
    state = consumer.initial(syn.run)
    odom = [r for r in syn.records if isinstance(r.event, WheelOdometry)]
    state, _ = consumer.step(state, odom[1])
    with pytest.raises(LocalizationError, match="back in time"):
        consumer.step(state, odom[0])


def test_start_pose_mirrors_for_green():
    field = load_field()
    bx, by, byaw = start_pose(field, "orange_shogun", "blue")
    gx, gy, gyaw = start_pose(field, "orange_shogun", "green")
    assert (bx, by) == (0.225, 1.125) and byaw == 0.0
    assert gx == pytest.approx(2.0 - bx) and gy == by
    assert abs(abs(gyaw) - math.pi) < 1e-9
    with pytest.raises(LocalizationError, match="not in field.json"):
        start_pose(field, "r2d2", "blue")


def test_green_team_localizes_against_green_beacons():
    syn = generate(SyntheticConfig(duration_s=4.0, team="green", seed=5))
    out = fold(LocalizationConsumer(LocalizationConfig(use_camera=False)), syn.run, syn.records)
    t, pos, yaw = _errors(syn, out, "black_samurai")
    assert pos[t > 1.0].max() < 0.02 and yaw[t > 1.0].max() < 2.0


def _static_scan(laser_pose, beacons, t_ns, mount, n=360, radius=0.05):
    x, y, yaw = laser_pose
    angles = yaw + 2 * math.pi * np.arange(n) / n
    ranges = np.zeros(n)
    inten = np.full(n, 20.0)
    for bx, by in beacons:
        wx, wy = bx - x, by - y
        tca = wx * np.cos(angles) + wy * np.sin(angles)
        d2 = wx * wx + wy * wy - tca * tca
        hit = (d2 <= radius * radius) & (tca > 0)
        ranges[hit] = (tca - np.sqrt(np.maximum(radius * radius - d2, 0.0)))[hit]
        inten[hit] = 230.0
    return LaserScan(timestamp=Timestamp.from_ns(t_ns), frame_id="black_samurai/laser", pose=Pose.planar(*mount),
                     start_angle=0.0, end_angle=2 * math.pi * (n - 1) / n, ranges=ranges.tolist(),
                     intensities=inten.tolist())


@pytest.mark.parametrize("declared_mount, max_error_m", [((0.1, 0.0, 0.0), 0.02), ((0.0, 0.0, 0.0), None)])
def test_laser_mount_offset_is_applied(declared_mount, max_error_m):
    """A laser 10 cm ahead of the centre: the scan's pose says so, and the filter must use it."""
    syn = generate(SyntheticConfig(duration_s=0.05))
    field = load_field()
    x, y, yaw = start_pose(field, "black_samurai", "blue")
    laser = (x + 0.1 * math.cos(yaw), y + 0.1 * math.sin(yaw), yaw)
    consumer = LocalizationConsumer()
    state = consumer.initial(syn.run)
    last = None
    for k in range(1, 121):
        t = k * 25_000_000
        odom = WheelOdometry(t_ns=t, robot="black_samurai", dx_m=0.0, dy_m=0.0, dyaw_rad=0.0, vx_mps=0.0,
                             vy_mps=0.0, wz_radps=0.0)
        state, out = consumer.step(state, make_record(odom))
        last = out[0][0]
        if k % 4 == 0:
            scan = _static_scan(laser, field.raw["beacons"]["blue"], t, declared_mount)
            state, _ = consumer.step(state, make_record(scan, "black_samurai"))
    ex, ey, _ = last.xy_yaw()
    error = math.hypot(ex - x, ey - y)
    if max_error_m is not None:
        assert error < max_error_m, error
    else:
        assert error > 0.05, error  # ignoring the mount puts the robot where its laser is


def test_particles_move_for_a_beacon_update_or_after_four_readings(offset_drive):
    """Odometry waits (at most four readings) and the estimate published meanwhile is the filter's
    estimate moved by the waiting odometry; a beacon update first applies it."""
    consumer = LocalizationConsumer(LocalizationConfig(use_camera=False))
    state = consumer.initial(offset_drive.run)
    f = state.filters["black_samurai"]
    moved_at: list[str] = []
    for rec in offset_drive.records:
        before = f.particles
        state, out = consumer.step(state, rec)
        if f.particles is not before:
            moved_at.append(type(rec.event).__name__)
        assert f.pending_readings <= 4
        for event, robot in out:
            if isinstance(event, PoseEstimated) and robot == "black_samurai":
                np.testing.assert_allclose(event.xy_yaw(), f.pose_now(), atol=1e-12)
                if f.pending is not None:
                    np.testing.assert_allclose(event.xy_yaw()[:2], compose(f.mean_pose, f.pending)[:2], atol=1e-12)
    # Scans (10 Hz) move them, every fourth reading: odometry never has to.
    assert moved_at.count("LaserScan") > 70 and moved_at.count("WheelOdometry") == 0
    with pytest.raises(ValueError, match="motion_update_readings"):
        LocalizationConfig(motion_update_readings=0)
