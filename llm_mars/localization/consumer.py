"""Localization as a consumer of the log: one particle filter per robot of ours.

Reads ``/{robot}/odom`` (predict, then publish), ``/{robot}/scan`` (beacon
update) and ``/camera/detections`` (marker update); publishes
``/{robot}/pose_estimate`` (foxglove PoseInFrame, frame "field") and
``/{robot}/pose_estimate/covariance`` once per odometry reading (40 Hz).
Everything else is ignored.

When the observations stop fitting (wheels slipping against an opponent for
seconds, a robot pushed aside) the filter re-seeds part of its particle set
around the camera's marker pose of the robot (``recovery``: augmented MCL with
sensor resetting), so that it cannot stay lost.

The fold owns its state: ``step`` updates the state it is given and returns it
(copying 500 particles per record would cost more than the filter), so a state
passed to ``step`` must not be used again. Replaying the same records from
``initial`` gives bit-identical estimates: each robot's filter draws from its own
child of ``default_rng([seed, STAGE_ID])``, so one robot's records never shift
the other's random stream.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..consumers import Emitted
from ..log.record import Record
from ..msgs.base import NS_PER_S, OUR_ROBOTS
from ..msgs.foxglove import LaserScan, Pose, PoseEstimated, Timestamp
from ..msgs.perception import CameraDetections
from ..msgs.run import RunStarted, Team
from ..msgs.sensors import PoseCovariance, WheelOdometry
from ..sim.field import Field, load_field
from . import particle_filter as pf
from . import recovery as rc
from .odom_history import OdometryHistory, Pose2, compose, inverse

STAGE_ID = 4  # localization's stream in default_rng([seed, STAGE_ID])
FRAME_ID = "field"


class LocalizationError(ValueError):
    """A record the filter cannot use as it stands (time going backwards, a malformed scan)."""


@dataclass(frozen=True)
class LocalizationConfig:
    filter: pf.ParticleFilterConfig = pf.ParticleFilterConfig()
    recovery: rc.RecoveryConfig = rc.RecoveryConfig()
    robots: tuple[str, ...] = OUR_ROBOTS  # whose pose is estimated
    use_beacons: bool = True
    use_camera: bool = True
    # The other team's beacons are retroreflective too if the table carries them; the
    # outlier floor copes with unknown reflectors either way.
    include_other_team_beacons: bool = False
    odom_period_s: float = 0.025  # assumed span of the very first odometry increment


def start_pose(field_: Field, robot: str, team: Team) -> Pose2:
    """A robot's start pose: its start plate's centre and its start heading.

    field.json gives the heading for blue; green's is mirrored about x = 1 (yaw -> pi - yaw)."""
    spec = field_.raw["robots"].get(robot)
    if spec is None:
        known = sorted(field_.raw["robots"])
        raise LocalizationError(f"robot {robot!r} is not in field.json 'robots' (known: {known})")
    x, y = field_.position(f"plate_{int(spec['start_plate'])}", team)
    yaw = float(spec["start_yaw_rad"])
    if team == "green":
        yaw = math.pi - yaw
    return x, y, float(pf.wrap_angle(yaw))


@dataclass
class RobotFilter:
    particles: np.ndarray  # (N, 3) x_m, y_m, yaw_rad in the field frame
    weights: np.ndarray  # (N,)
    rng: np.random.Generator
    history: OdometryHistory
    last_odom_t_ns: int | None = None
    resamples: int = 0
    beacon_updates: int = 0
    camera_updates: int = 0
    # Recovery: likelihood averages per sensor, the camera gate's run of misses, and the latest
    # camera pose of this robot carried forward with every odometry reading since (so it is at
    # the filter's time), to re-seed from at scans; with the exposure time it was taken at.
    beacon_fit: rc.LikelihoodAverages = field(default_factory=rc.LikelihoodAverages)
    camera_fit: rc.LikelihoodAverages = field(default_factory=rc.LikelihoodAverages)
    gate_misses: int = 0
    camera_pose_now: Pose2 | None = None
    camera_pose_t_ns: int = 0
    injections: int = 0  # how many times particles were re-seeded
    injected: int = 0  # particles re-seeded in all


@dataclass
class LocalizationState:
    team: Team
    beacons_xy: np.ndarray  # (B, 2)
    marker_robot: dict[int, str]  # marker id -> robot of ours
    filters: dict[str, RobotFilter] = field(default_factory=dict)


def _beacons(field_: Field, team: Team, both: bool) -> np.ndarray:
    raw = field_.raw["beacons"]
    teams = ("blue", "green") if both else (team,)
    return np.asarray([xy for t in teams for xy in raw[t]], dtype=np.float64)


def _maybe_resample(f: RobotFilter, cfg: pf.ParticleFilterConfig) -> None:
    if pf.effective_sample_size(f.weights) < cfg.resample_ess_ratio * f.weights.shape[0]:
        idx = pf.systematic_resample(f.weights, f.rng)
        f.particles = pf.roughen(f.particles[idx], cfg, f.rng)
        f.weights = np.full(f.weights.shape[0], 1.0 / f.weights.shape[0])
        f.resamples += 1


class LocalizationConsumer:
    name = "localization"
    derived_topics: tuple[str, ...] = (PoseEstimated.TOPIC, PoseCovariance.TOPIC)
    # What ``step`` reads: a replay decodes only these (camera frames and true poses are most of a log).
    input_topics: tuple[str, ...] = (WheelOdometry.TOPIC, LaserScan.TOPIC, CameraDetections.TOPIC)

    def __init__(self, config: LocalizationConfig | None = None, field_: Field | None = None) -> None:
        self.config = config or LocalizationConfig()
        self.field = field_ or load_field()

    def initial(self, run: RunStarted) -> LocalizationState:
        cfg = self.config
        children = np.random.default_rng([run.seed, STAGE_ID]).spawn(len(cfg.robots))
        horizon_ns = int(cfg.filter.history_s * NS_PER_S)
        filters: dict[str, RobotFilter] = {}
        for robot, rng in zip(cfg.robots, children):
            start = start_pose(self.field, robot, run.team)
            particles, weights = pf.initial_particles(start, cfg.filter, rng)
            filters[robot] = RobotFilter(particles, weights, rng, OdometryHistory(horizon_ns))
        markers = {int(self.field.raw["robots"][r]["marker_id"]): r for r in cfg.robots}
        beacons = _beacons(self.field, run.team, cfg.include_other_team_beacons)
        return LocalizationState(team=run.team, beacons_xy=beacons, marker_robot=markers, filters=filters)

    def step(self, state: LocalizationState, record: Record) -> tuple[LocalizationState, Emitted]:
        event = record.event
        if isinstance(event, WheelOdometry):
            f = state.filters.get(event.robot)
            if f is None:
                return state, []
            return state, self._on_odometry(f, event)
        if isinstance(event, LaserScan) and self.config.use_beacons:
            f = state.filters.get(record.robot or "")
            if f is not None:
                self._on_scan(state, f, event, record.topic)
            return state, []
        if isinstance(event, CameraDetections) and self.config.use_camera:
            self._on_camera(state, event)
        return state, []

    # -- handlers ---------------------------------------------------------------------------------

    def _on_odometry(self, f: RobotFilter, odom: WheelOdometry) -> Emitted:
        cfg = self.config.filter
        first_span_ns = int(self.config.odom_period_s * NS_PER_S)
        t_start = f.last_odom_t_ns if f.last_odom_t_ns is not None else odom.t_ns - first_span_ns
        if odom.t_ns <= t_start:
            raise LocalizationError(
                f"/{odom.robot}/odom went back in time: reading at {odom.t_ns} ns after one at {t_start} ns"
            )
        # An increment of 25 ms turns far less than half a turn: a reading of -2 pi + e is a turn of e.
        dyaw = float(pf.wrap_angle(odom.dyaw_rad))
        f.particles = pf.motion_model(f.particles, odom.dx_m, odom.dy_m, dyaw, cfg, f.rng)
        f.history.append(t_start, odom.t_ns, (odom.dx_m, odom.dy_m, dyaw))
        f.last_odom_t_ns = odom.t_ns
        if f.camera_pose_now is not None:
            if odom.t_ns - f.camera_pose_t_ns > f.history.horizon_ns:
                f.camera_pose_now = None  # too old to re-seed from: odometry drift and slip add up
            else:
                f.camera_pose_now = compose(f.camera_pose_now, (odom.dx_m, odom.dy_m, dyaw))
        mean, cov = pf.estimate(f.particles, f.weights)
        stamp = Timestamp.from_ns(odom.t_ns)
        planar = Pose.planar(float(mean[0]), float(mean[1]), float(mean[2]))
        pose = PoseEstimated(timestamp=stamp, frame_id=FRAME_ID, pose=planar)
        covariance = PoseCovariance(
            t_ns=odom.t_ns,
            robot=odom.robot,
            covariance=cov.ravel().tolist(),
            effective_particles=pf.effective_sample_size(f.weights),
        )
        return [(pose, odom.robot), (covariance, odom.robot)]

    def _on_scan(self, state: LocalizationState, f: RobotFilter, scan: LaserScan, topic: str) -> None:
        cfg = self.config.filter
        ranges = np.asarray(scan.ranges, dtype=np.float64)
        intensities = np.asarray(scan.intensities, dtype=np.float64)
        n = ranges.shape[0]
        if intensities.shape[0] != n or n < 2:
            raise LocalizationError(
                f"{topic}: need >= 2 beams and one intensity per range, got {n} and {intensities.shape[0]}"
            )
        idx = pf.select_beacon_beams(ranges, intensities, cfg)
        if idx.size == 0:
            return
        step_rad = (scan.end_angle - scan.start_angle) / (n - 1)
        r = ranges[idx]
        b = scan.start_angle + idx * step_rad
        r, b = self._to_robot_now(f, scan, idx, n, r, b)
        obs = pf.cluster_beacon_beams(idx, r, b, n, step_rad, cfg)
        seed = f.camera_pose_now
        mean = pf.estimate_mean(f.particles, f.weights)
        obs = pf.gate_observations(mean if seed is None else np.vstack((mean, seed)), obs, state.beacons_xy, cfg)
        if obs.range_m.size == 0:
            return
        ll = pf.beacon_log_likelihood(f.particles, obs.range_m, obs.bearing_rad, state.beacons_xy, cfg)
        # Re-seed at scans on any sign of trouble: the beacons then weigh the camera's hypotheses
        # against the old set, so a wrong marker pose only costs particles.
        watch = [f.beacon_fit, f.camera_fit]
        if self._recover(f, ll, obs.range_m.size, f.beacon_fit, watch, seed, gate_fired=False):
            ll = pf.beacon_log_likelihood(f.particles, obs.range_m, obs.bearing_rad, state.beacons_xy, cfg)
        f.weights = pf.reweight(f.weights, ll)
        f.beacon_updates += 1
        _maybe_resample(f, cfg)

    def _recover(
        self,
        f: RobotFilter,
        ll: np.ndarray,
        n_obs: int,
        fit: rc.LikelihoodAverages,
        watch: list[rc.LikelihoodAverages],
        seed: Pose2 | None,
        gate_fired: bool,
    ) -> bool:
        """Track how well the set explains this measurement (``fit``); re-seed around ``seed`` if the
        averages in ``watch`` say it lost track, or the camera gate fired.

        Returns whether particles were replaced (their likelihood must then be recomputed)."""
        cfg = self.config.recovery
        if not cfg.enabled:
            return False
        fit.update(rc.average_likelihood(f.weights, ll, n_obs), cfg)
        if seed is None:
            return False
        fraction = rc.injection_fraction(watch, gate_fired, cfg)
        k = rc.inject(f.particles, f.weights, seed, fraction, cfg, f.rng)
        if k == 0:
            return False
        f.injections += 1
        f.injected += k
        if gate_fired:
            f.gate_misses = 0
        # The averages saw the lost set; start the short one afresh so that one bad stretch
        # does not keep re-seeding after the set has been repaired.
        f.beacon_fit.w_fast = f.beacon_fit.w_slow
        f.camera_fit.w_fast = f.camera_fit.w_slow
        return True

    def _to_robot_now(
        self, f: RobotFilter, scan: LaserScan, idx: np.ndarray, n: int, r: np.ndarray, b: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Beam returns as seen from the robot's centre at the filter's time (range, bearing).

        Two moves: from the laser's mount (``scan.pose``, identity on our robots) to the
        robot's centre, and (deskew) from where the robot was when each beam was taken
        to where it is now. The scan turns for 0.1 s while the robot moves up to 8 cm:
        without the second a beacon seen at the start of the turn is off by that much."""
        mount = scan.pose
        mx, my, myaw = mount.position.x, mount.position.y, mount.orientation.yaw()
        if self.config.filter.deskew:
            ages_ns = np.round(pf.beam_ages_s(idx, n, self.config.filter) * NS_PER_S).astype(np.int64)
            then = f.history.poses_at(scan.stamp_ns() - ages_ns)  # (K, 3) body-then in body-now
            then = np.where(np.isnan(then), 0.0, then)  # no memory yet: take the beam as if taken now
        else:
            then = np.zeros((idx.size, 3))
        if mx or my or myaw:
            c, s = np.cos(then[:, 2]), np.sin(then[:, 2])
            x, y = then[:, 0] + c * mx - s * my, then[:, 1] + s * mx + c * my
            then = np.column_stack((x, y, then[:, 2] + myaw))
        a = then[:, 2] + b
        hx = then[:, 0] + r * np.cos(a)
        hy = then[:, 1] + r * np.sin(a)
        return np.hypot(hx, hy), np.arctan2(hy, hx)

    def _on_camera(self, state: LocalizationState, det: CameraDetections) -> None:
        cfg = self.config.filter
        for marker in det.markers:
            robot = state.marker_robot.get(marker.marker_id)
            f = state.filters.get(robot) if robot is not None else None
            if f is None:
                continue
            then = f.history.pose_at(det.frame_t_ns)
            if then is None:
                continue  # older than the odometry memory: cannot be brought to the present
            # Field pose now = marker pose at exposure (+) body-now seen from body-then.
            now = compose((marker.x_m, marker.y_m, marker.yaw_rad), inverse(then))
            f.camera_pose_now, f.camera_pose_t_ns = now, det.frame_t_ns
            gate_fired = False
            if self.config.recovery.enabled:
                mean, cov = pf.estimate(f.particles, f.weights)
                if rc.camera_innovation_chi2(mean, cov, now, cfg) > self.config.recovery.gate_chi2:
                    f.gate_misses += 1
                else:
                    f.gate_misses = 0
                gate_fired = f.gate_misses >= self.config.recovery.gate_after
            ll = pf.camera_log_likelihood(f.particles, now, cfg)
            # Here the camera weighs its own hypotheses, so one stray marker pose must not re-seed:
            # only the gate (several in a row) does, or, with no beacons to wait for, the averages.
            watch = [] if self.config.use_beacons else [f.camera_fit]
            if self._recover(f, ll, 1, f.camera_fit, watch, now, gate_fired):
                ll = pf.camera_log_likelihood(f.particles, now, cfg)
            f.weights = pf.reweight(f.weights, ll)
            f.camera_updates += 1
            _maybe_resample(f, cfg)
