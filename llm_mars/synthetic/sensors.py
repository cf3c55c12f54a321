"""A small stand-alone generator of localization inputs: robots driving waypoints, with noisy sensors.

It exists so the filter can be tested and benchmarked without the simulator.
Noise defaults follow the sensor-realism note (shared/reference/eurobot2023.md beside the project)
and are never kinder than it: odometry 1.5 % of distance and 1 deg/m heading drift
with occasional slips; a 360-beam LiDAR at 10 Hz, turning in 0.1 s while the robot
moves, range noise 1 cm + 1 %, 3 % of beams lost; camera marker poses at 5 Hz,
100 ms late, sometimes occluded.

Two faults for recovery tests: a kidnapping (``kidnap_at_s``: the robot is moved
by ``kidnap_offset`` in one step, and its wheels do not notice) and a burst of
slipping odometry (``slip_burst_s``: over that window every reading over-reports
its motion by ``slip_burst_gain``, as wheels spinning against an opponent do).

Conventions match the simulator's contract: odometry at 40 Hz as body-frame
increments; scans stamped at their end, beam i taken (n-1-i)/n of a turn before
the stamp, range 0 for no return, intensity >= 200 only on beacons.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..field import Field, load_field
from ..msgs.base import NS_PER_S
from ..msgs.foxglove import LaserScan
from ..msgs.perception import CameraDetections, MarkerDetection
from ..msgs.run import RunStarted, Team
from ..record import Record
from ..localization.consumer import start_pose
from ..localization.odom_history import compose, inverse
from ..localization.particle_filter import wrap_angle
from .events import Timeline, laser_scan, run_started, truth_pose, wheel_odometry

DEFAULT_WAYPOINTS: dict[str, tuple[tuple[float, float], ...]] = {
    "black_samurai": ((0.6, 2.3), (1.3, 2.1), (1.5, 1.3), (0.9, 0.9), (0.5, 1.7), (0.4, 2.6)),
    "orange_shogun": ((0.6, 1.1), (1.1, 0.6), (1.65, 0.8), (1.4, 1.7), (0.8, 1.5), (0.35, 1.2)),
}

# The order of the topics logged at one instant (Timeline ranks).
_ODOM, _SCAN, _CAMERA, _TRUTH = 0, 1, 2, 3


@dataclass(frozen=True)
class SyntheticConfig:
    duration_s: float = 20.0
    team: Team = "blue"
    seed: int = 7
    robots: tuple[str, ...] = ("black_samurai",)
    # Truth start minus nominal start (x_m, y_m, yaw_rad): the robot put down off its mark.
    start_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    world_step_s: float = 0.005  # truth integration step; 40/10/5 Hz divide it
    max_speed_mps: float = 0.6
    max_accel_mps2: float = 1.2
    max_yaw_rate_radps: float = 2.0
    # Odometry (per reading): the truth is what the robot did; the reading has these errors.
    odom_hz: float = 40.0
    odom_trans_sigma_per_m: float = 0.015
    odom_yaw_sigma_per_m: float = math.radians(1.0)
    odom_yaw_sigma_per_rad: float = 0.01
    odom_scale_bias_sigma: float = 0.012  # per-robot wheel scale error, fixed for the run
    odom_yaw_bias_sigma_per_m: float = math.radians(1.0)  # per-robot heading drift per metre, fixed
    slip_rate_per_s: float = 0.1  # a few slips a match
    slip_gain_max: float = 0.3  # a slipping reading over-reports its motion by up to this fraction
    # LiDAR.
    scan_hz: float = 10.0
    n_beams: int = 360
    scan_period_s: float = 0.1
    range_sigma_m: float = 0.01
    range_sigma_per_m: float = 0.01
    beam_loss: float = 0.03
    max_range_m: float = 8.0
    beacon_radius_m: float = 0.05
    other_team_beacons: bool = True  # both teams' beacons stand around the table
    robot_radius_m: float = 0.15  # the other robots are dull (low-intensity) circles
    # Camera.
    camera_hz: float = 5.0
    camera_delay_s: float = 0.1
    camera_sigma_xy_m: float = 0.01
    camera_sigma_yaw_rad: float = 0.02
    camera_occlusion: float = 0.1
    # Faults (recovery tests). Kidnapping: at this time the robot is moved by the offset (field
    # frame x_m, y_m, yaw_rad) and no odometry reading reports it.
    kidnap_at_s: float | None = None
    kidnap_offset: tuple[float, float, float] = (0.5, 0.0, 0.0)
    # Slip burst: readings ending in [start_s, end_s) report (1 + gain) times their motion.
    slip_burst_s: tuple[float, float] | None = None
    slip_burst_gain: float = 1.0


@dataclass(frozen=True)
class SyntheticRun:
    run: RunStarted
    records: list[Record]  # log-time order
    truth: dict[str, np.ndarray]  # robot -> (T, 4) rows of (t_ns, x_m, y_m, yaw_rad) at every world step


def _drive(
    cfg: SyntheticConfig,
    start: tuple[float, float, float],
    waypoints: tuple[tuple[float, float], ...],
    steps: int,
    kidnap_step: int | None = None,
) -> np.ndarray:
    """Truth poses (steps+1, 3) of a holonomic robot going round its waypoints, turning to face its way.

    At ``kidnap_step`` the robot is moved by ``cfg.kidnap_offset`` before it moves on."""
    poses = np.empty((steps + 1, 3))
    x, y, yaw = start
    vx = vy = 0.0
    k = 0
    dt = cfg.world_step_s
    poses[0] = (x, y, yaw)
    for i in range(1, steps + 1):
        tx, ty = waypoints[k % len(waypoints)]
        dx, dy = tx - x, ty - y
        dist = math.hypot(dx, dy)
        if dist < 0.05:
            k += 1
        speed = min(cfg.max_speed_mps, 1.5 * dist, math.sqrt(2.0 * cfg.max_accel_mps2 * dist))
        want_vx, want_vy = (speed * dx / dist, speed * dy / dist) if dist > 1e-9 else (0.0, 0.0)
        dvx, dvy = want_vx - vx, want_vy - vy
        dv = math.hypot(dvx, dvy)
        limit = cfg.max_accel_mps2 * dt
        if dv > limit:
            dvx, dvy = dvx * limit / dv, dvy * limit / dv
        vx, vy = vx + dvx, vy + dvy
        heading = math.atan2(dy, dx) if dist > 0.05 else yaw
        wz = max(-cfg.max_yaw_rate_radps, min(cfg.max_yaw_rate_radps, 3.0 * float(wrap_angle(heading - yaw))))
        x, y, yaw = x + vx * dt, y + vy * dt, float(wrap_angle(yaw + wz * dt))
        if i == kidnap_step:
            ox, oy, oyaw = cfg.kidnap_offset
            x, y, yaw = x + ox, y + oy, float(wrap_angle(yaw + oyaw))
        poses[i] = (x, y, yaw)
    return poses


def _pose_at(poses: np.ndarray, t_s: np.ndarray, dt: float) -> np.ndarray:
    """Truth interpolated at times t_s (linear; yaw through its wrapped difference)."""
    f = np.clip(t_s / dt, 0.0, poses.shape[0] - 1.000001)
    i = np.floor(f).astype(int)
    a = (f - i)[:, None]
    p0, p1 = poses[i], poses[i + 1]
    out = p0 + a * (p1 - p0)
    out[:, 2] = wrap_angle(p0[:, 2] + a[:, 0] * wrap_angle(p1[:, 2] - p0[:, 2]))
    return out


def _ray_circles(
    origin: np.ndarray, angle: np.ndarray, centres: np.ndarray, radius: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Nearest hit of each ray on a set of circles: (range (n,), index of circle (n,)); inf where none."""
    u = np.stack((np.cos(angle), np.sin(angle)), axis=1)  # (n, 2)
    w = centres[None, :, :] - origin[:, None, :]  # (n, C, 2)
    tca = np.einsum("ncd,nd->nc", w, u)  # (n, C)
    d2 = np.einsum("ncd,ncd->nc", w, w) - tca * tca
    r2 = (radius * radius)[None, :]
    hit = (d2 <= r2) & (tca > 0)
    t = np.where(hit, tca - np.sqrt(np.maximum(r2 - d2, 0.0)), np.inf)
    j = np.argmin(t, axis=1)
    return t[np.arange(t.shape[0]), j], j


def _scan(
    cfg: SyntheticConfig,
    rng: np.random.Generator,
    robot: str,
    t_end_s: float,
    truth: dict[str, np.ndarray],
    beacons: np.ndarray,
) -> LaserScan:
    n = cfg.n_beams
    idx = np.arange(n)
    t_beam = t_end_s - cfg.scan_period_s * (n - 1 - idx) / n
    pose = _pose_at(truth[robot], t_beam, cfg.world_step_s)  # (n, 3): the robot moves while the scan turns
    angles = 2.0 * math.pi * idx / n
    others = [r for r in truth if r != robot]
    centres = [beacons] + [_pose_at(truth[r], t_beam[-1:], cfg.world_step_s)[:, :2] for r in others]
    radius = np.concatenate(
        (np.full(beacons.shape[0], cfg.beacon_radius_m), np.full(len(others), cfg.robot_radius_m))
    )
    rng_m, which = _ray_circles(pose[:, :2], pose[:, 2] + angles, np.concatenate(centres), radius)
    seen = np.isfinite(rng_m) & (rng_m <= cfg.max_range_m) & (rng.random(n) >= cfg.beam_loss)
    sigma = cfg.range_sigma_m + cfg.range_sigma_per_m * np.where(seen, rng_m, 0.0)
    noisy = rng_m + rng.standard_normal(n) * sigma
    ranges = np.where(seen, np.maximum(noisy, 0.01), 0.0)
    on_beacon = which < beacons.shape[0]
    intensity = np.where(on_beacon, rng.uniform(210.0, 255.0, n), rng.uniform(10.0, 55.0, n))
    intensity = np.where(seen, intensity, 0.0)
    t_ns = int(round(t_end_s * NS_PER_S))
    return laser_scan(t_ns, robot, [float(v) for v in ranges], [float(v) for v in intensity])


def generate(cfg: SyntheticConfig = SyntheticConfig(), field_: Field | None = None) -> SyntheticRun:
    """Drive ``cfg.robots`` for ``cfg.duration_s`` and record what their sensors and the camera report."""
    field_ = field_ or load_field()
    rng = np.random.default_rng([cfg.seed, 990])  # the generator's own stream, apart from the filter's
    dt = cfg.world_step_s
    steps = int(round(cfg.duration_s / dt))
    kidnap_step = None if cfg.kidnap_at_s is None else int(round(cfg.kidnap_at_s / dt))
    truth = {}
    for r in cfg.robots:
        x, y, yaw = start_pose(field_, r, cfg.team)
        ox, oy, oyaw = cfg.start_offset
        start = (x + ox, y + oy, float(wrap_angle(yaw + oyaw)))
        truth[r] = _drive(cfg, start, DEFAULT_WAYPOINTS[r], steps, kidnap_step)
    raw_beacons = field_.raw["beacons"]
    teams = ("blue", "green") if cfg.other_team_beacons else (cfg.team,)
    beacons = np.asarray([xy for t in teams for xy in raw_beacons[t]], dtype=np.float64)
    run = run_started(cfg.seed, cfg.team, "none", cfg.duration_s)
    out = Timeline()
    out.add(run)
    odom_every = int(round(1.0 / (cfg.odom_hz * dt)))
    scan_every = int(round(1.0 / (cfg.scan_hz * dt)))
    cam_every = int(round(1.0 / (cfg.camera_hz * dt)))
    markers = {r: int(field_.raw["robots"][r]["marker_id"]) for r in cfg.robots}
    scale_bias = {r: 1.0 + cfg.odom_scale_bias_sigma * float(rng.standard_normal()) for r in cfg.robots}
    yaw_bias = {r: cfg.odom_yaw_bias_sigma_per_m * float(rng.standard_normal()) for r in cfg.robots}
    for step in range(1, steps + 1):
        t_s = step * dt
        t_ns = int(round(t_s * NS_PER_S))
        for robot in cfg.robots:
            poses = truth[robot]
            if step % odom_every == 0:
                prev = tuple(poses[step - odom_every])
                now = tuple(poses[step])
                if kidnap_step is not None and step - odom_every < kidnap_step <= step:
                    # The wheels felt only the driving, not the move: measure from where the
                    # robot would have been had it been moved already.
                    ox, oy, oyaw = cfg.kidnap_offset
                    prev = (prev[0] + ox, prev[1] + oy, prev[2] + oyaw)
                dx, dy, dyaw = compose(inverse(prev), now)  # true body-frame increment
                d = (dx, dy, float(wrap_angle(dyaw)))
                dist = math.hypot(d[0], d[1])
                st = cfg.odom_trans_sigma_per_m * dist
                sr = cfg.odom_yaw_sigma_per_m * dist + cfg.odom_yaw_sigma_per_rad * abs(d[2])
                nx, ny, nyaw = rng.standard_normal(3)
                k = scale_bias[robot]
                mx, my = k * d[0] + st * nx, k * d[1] + st * ny
                myaw = d[2] + yaw_bias[robot] * dist + sr * nyaw
                if rng.random() < cfg.slip_rate_per_s / cfg.odom_hz:
                    gain = 1.0 + cfg.slip_gain_max * float(rng.random())
                    mx, my = mx * gain, my * gain
                if cfg.slip_burst_s is not None and cfg.slip_burst_s[0] <= t_s < cfg.slip_burst_s[1]:
                    burst = 1.0 + cfg.slip_burst_gain
                    mx, my, myaw = mx * burst, my * burst, myaw * burst
                out.add(wheel_odometry(t_ns, robot, mx, my, myaw, odom_every * dt), rank=_ODOM)
                out.add(truth_pose(t_ns, now), robot, rank=_TRUTH)
            if step % scan_every == 0:
                out.add(_scan(cfg, rng, robot, t_s, truth, beacons), robot, rank=_SCAN)
        if step % cam_every == 0:
            pub_ns = t_ns + int(round(cfg.camera_delay_s * NS_PER_S))
            seen = []
            for robot in cfg.robots:
                if rng.random() < cfg.camera_occlusion:
                    continue
                x, y, yaw = truth[robot][step]
                nx, ny, nyaw = rng.standard_normal(3)
                seen.append(
                    MarkerDetection(
                        marker_id=markers[robot], robot=robot,
                        x_m=float(x + cfg.camera_sigma_xy_m * nx), y_m=float(y + cfg.camera_sigma_xy_m * ny),
                        yaw_rad=float(wrap_angle(yaw + cfg.camera_sigma_yaw_rad * nyaw)),
                    )
                )
            det = CameraDetections(t_ns=pub_ns, frame_t_ns=t_ns, markers=seen, cakes=[])
            out.add(det, rank=_CAMERA)
    times = np.round(np.arange(steps + 1) * dt * NS_PER_S)  # integer ns, exact in float64
    truth_rows = {r: np.column_stack((times, p)) for r, p in truth.items()}
    return SyntheticRun(run=run, records=out.records(), truth=truth_rows)
