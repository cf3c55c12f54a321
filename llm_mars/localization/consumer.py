"""Localization as a consumer of the log: one particle filter per robot of ours.

Reads ``/{robot}/odom`` (predict and publish), ``/{robot}/scan`` (beacon
update) and ``/camera/detections`` (marker update); publishes
``/{robot}/pose_estimate`` (foxglove PoseInFrame, frame "field") and
``/{robot}/pose_estimate/covariance`` with the estimate of an odometry
reading (40 Hz), the covariance only when the filter has changed since the
last one it published (it would repeat itself between updates).
Everything else is ignored.

The particles move in steps of a few readings, as AMCL's do (it updates its
filter only after ``update_min_d`` of travel and publishes odometry in
between): the readings compose into one increment, applied with the noise of
all of them before a beacon update, and at the latest once
``motion_update_readings`` readings wait. A camera update weighs the particles
where they are, against the marker pose brought back to their time. The
estimate published at a reading is the filter's, composed with the odometry
not yet applied; the covariance is the filter's. Moving 500 particles at every
reading was most of a replay's time.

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
from ..field import Field, load_field
from ..msgs.base import NS_PER_S, OUR_ROBOTS
from ..msgs.foxglove import LaserScan, Pose, PoseEstimated, Timestamp
from ..msgs.perception import CameraDetections, MarkerDetection
from ..msgs.run import RunStarted, Team
from ..msgs.sensors import PoseCovariance, WheelOdometry
from ..record import Record
from . import kernels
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
    # The particles move before every measurement update that uses them (a scan with beacons in it),
    # and at the latest when this many odometry readings wait: 4 readings of 25 ms = 0.1 s, the
    # LiDAR's period, at most ~5 cm of travel.
    motion_update_readings: int = 4
    # The noise of such a composed increment, times this. Moving once per 0.1 s loses the spread each
    # reading's yaw error adds as it turns the readings after it, and the set gets too narrow. Synthetic
    # 8 s drives (max over 4 seeds / mean RMS): with camera, moving at every reading 1.54 /
    # 0.52 cm, every 4th at gain 1: 1.73 / 0.55 cm, at 2: 1.48 / 0.48 cm; beacons only (green) 1.38 /
    # 0.84, 2.03 / 0.77, 1.43 / 0.58 cm.
    motion_noise_gain: float = 2.0

    def __post_init__(self) -> None:
        if self.motion_update_readings < 1:
            raise ValueError(
                f"LocalizationConfig.motion_update_readings must be >= 1, got {self.motion_update_readings}")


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
    # Odometry not yet applied to the particles: the readings' increments composed (body frame at the
    # particles' time), and how many readings that is.
    pending: Pose2 | None = None
    pending_readings: int = 0
    # The filter's estimate at the particles' time, kept fresh whenever particles or weights change
    # (also as the plain floats the published events are made of).
    mean: np.ndarray = field(default_factory=lambda: np.zeros(3))
    cov: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    n_eff: float = 0.0
    mean_pose: Pose2 = (0.0, 0.0, 0.0)
    cov_list: list[float] = field(default_factory=list)
    cov_published: bool = False  # this estimate's covariance is in the log already

    def refresh_estimate(self) -> None:
        self.mean, self.cov = pf.estimate(self.particles, self.weights)
        self.n_eff = pf.effective_sample_size(self.weights)
        self.mean_pose = (float(self.mean[0]), float(self.mean[1]), float(self.mean[2]))
        self.cov_list = self.cov.ravel().tolist()
        self.cov_published = False

    def pose_now(self) -> Pose2:
        """The estimate at the latest odometry reading: the filter's, moved by the odometry not yet applied."""
        if self.pending is None:
            return self.mean_pose
        x, y, yaw = compose(self.mean_pose, self.pending)
        return x, y, float(pf.wrap_angle(yaw))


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


def _estimate_events(robot: str, t_ns: int, f: RobotFilter) -> Emitted:
    """The events of an odometry reading: the estimate, and the covariance if it is new. The pose is
    validated from plain dicts in one call: building its five nested models one by one cost as much
    as the filter's step."""
    x, y, yaw = f.pose_now()
    estimate = PoseEstimated(
        timestamp={"sec": t_ns // NS_PER_S, "nsec": t_ns % NS_PER_S}, frame_id=FRAME_ID,
        pose={"position": {"x": x, "y": y, "z": 0.0},
              "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2.0), "w": math.cos(yaw / 2.0)}})
    if f.cov_published:
        return [(estimate, robot)]
    f.cov_published = True
    covariance = PoseCovariance(t_ns=t_ns, robot=robot, covariance=f.cov_list, effective_particles=f.n_eff)
    return [(estimate, robot), (covariance, robot)]


def _beacon_scan(pose: Pose2, beacons_xy: np.ndarray, t_ns: int, cfg: pf.ParticleFilterConfig,
                 n_beams: int = 360) -> LaserScan:
    """A scan from ``pose`` (laser at the robot's centre) that sees every beacon: the beams across each
    beacon's width return its distance, brightly; the others nothing (``warm_up``)."""
    ranges, intensities = [0.0] * n_beams, [0.0] * n_beams
    step = 2.0 * math.pi / n_beams
    for bx, by in beacons_xy:
        d = math.hypot(bx - pose[0], by - pose[1])
        bearing = math.atan2(by - pose[1], bx - pose[0]) - pose[2]
        half = math.asin(min(1.0, cfg.beacon_radius_m / d))
        for i in range(n_beams):
            if abs(float(pf.wrap_angle(i * step - bearing))) < half:
                ranges[i], intensities[i] = d - cfg.beacon_radius_m, 1000.0
    return LaserScan(timestamp=Timestamp.from_ns(t_ns), frame_id="laser", pose=Pose.planar(0.0, 0.0, 0.0),
                     start_angle=0.0, end_angle=step * (n_beams - 1), ranges=ranges, intensities=intensities)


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

    def __init__(self, config: LocalizationConfig | None = None, field_: Field | None = None,
                 robot: str | None = None) -> None:
        """``robot``: estimate that robot's pose only (one of ``config.robots``; see ``parts``)."""
        self.config = config or LocalizationConfig()
        self.field = field_ or load_field()
        if robot is not None and robot not in self.config.robots:
            raise ValueError(f"LocalizationConsumer: robot {robot!r} is not one of {self.config.robots}")
        self.robot = robot
        if robot is not None:
            self.input_topics = tuple(t.replace("{robot}", robot) for t in self.input_topics)
            self.derived_topics = tuple(t.replace("{robot}", robot) for t in self.derived_topics)

    def parts(self) -> list[LocalizationConsumer]:
        """One consumer per robot (``replay.split`` folds them side by side): a robot's filter reads its own
        odometry and scans and its own marker, and draws from its own child stream, so the parts
        together emit what this consumer does."""
        if self.robot is not None:
            return [self]
        return [LocalizationConsumer(self.config, self.field, robot) for robot in self.config.robots]

    def warm_up(self) -> None:
        """Load the compiled kernels now (numba compiles or loads each at its first call) by folding a
        made-up second through a throwaway state: odometry, scans that see the beacons, a marker.
        A replay that folds the robots in forked children (``replay.split``) calls it first, so that
        each child does not load them again; a test checks a real fold then loads nothing."""
        run = RunStarted(t_ns=0, run_id="warm-up", seed=0, team="blue", opponents="none", config={},
                         package_version="")
        state = self.initial(run)
        robot = self.robot or self.config.robots[0]
        cfg, step_ns, speed = self.config.filter, int(self.config.odom_period_s * NS_PER_S), 0.2
        x0, y0, yaw0 = state.filters[robot].mean_pose
        for k in range(1, 41):
            t = k * step_ns
            odom = WheelOdometry(t_ns=t, robot=robot, dx_m=speed * self.config.odom_period_s, dy_m=0.0, dyaw_rad=0.0,
                                 vx_mps=speed, vy_mps=0.0, wz_radps=0.0)
            state, _ = self.step(state, Record(odom.topic(robot), t, odom))
            pose = (x0 + math.cos(yaw0) * speed * t / NS_PER_S, y0 + math.sin(yaw0) * speed * t / NS_PER_S, yaw0)
            if k % 4 == 0:
                scan = _beacon_scan(pose, state.beacons_xy, t, cfg)
                state, _ = self.step(state, Record(scan.topic(robot), t, scan))
            if k % 8 == 0:  # a marker off by 30 cm: the gate and the re-seeding run too
                marker_id = next(m for m, r in state.marker_robot.items() if r == robot)
                marker = MarkerDetection(marker_id=marker_id, robot=robot, x_m=pose[0] + 0.3 * (k % 16 == 0),
                                         y_m=pose[1], yaw_rad=pose[2])
                det = CameraDetections(t_ns=t, frame_t_ns=t - step_ns, markers=[marker], cakes=[])
                state, _ = self.step(state, Record(det.topic(None), t, det))

    def initial(self, run: RunStarted) -> LocalizationState:
        cfg = self.config
        children = np.random.default_rng([run.seed, STAGE_ID]).spawn(len(cfg.robots))
        horizon_ns = int(cfg.filter.history_s * NS_PER_S)
        filters: dict[str, RobotFilter] = {}
        for robot, rng in zip(cfg.robots, children):
            if self.robot is not None and robot != self.robot:
                continue  # its child stream is still spawned: a part's robot draws what it draws in the whole
            start = start_pose(self.field, robot, run.team)
            particles, weights = pf.initial_particles(start, cfg.filter, rng)
            filters[robot] = f = RobotFilter(particles, weights, rng, OdometryHistory(horizon_ns))
            f.refresh_estimate()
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
        first_span_ns = int(self.config.odom_period_s * NS_PER_S)
        t_start = f.last_odom_t_ns if f.last_odom_t_ns is not None else odom.t_ns - first_span_ns
        if odom.t_ns <= t_start:
            raise LocalizationError(
                f"/{odom.robot}/odom went back in time: reading at {odom.t_ns} ns after one at {t_start} ns"
            )
        # An increment of 25 ms turns far less than half a turn: a reading of -2 pi + e is a turn of e.
        dyaw = float(pf.wrap_angle(odom.dyaw_rad))
        increment = (odom.dx_m, odom.dy_m, dyaw)
        f.history.append(t_start, odom.t_ns, increment)
        f.last_odom_t_ns = odom.t_ns
        if f.camera_pose_now is not None:
            if odom.t_ns - f.camera_pose_t_ns > f.history.horizon_ns:
                f.camera_pose_now = None  # too old to re-seed from: odometry drift and slip add up
            else:
                f.camera_pose_now = compose(f.camera_pose_now, increment)
        if f.pending_readings >= self.config.motion_update_readings:
            self._move_particles(f)  # no measurement came for that long: move them now
        f.pending = increment if f.pending is None else compose(f.pending, increment)
        f.pending_readings += 1
        return _estimate_events(odom.robot, odom.t_ns, f)

    def _move_particles(self, f: RobotFilter, refresh: bool = True) -> None:
        """Apply the odometry not yet applied (the particles are then at the latest reading's time).

        ``refresh=False``: a measurement update follows at once, which refreshes the estimate."""
        if f.pending is None:
            return
        dx, dy, dyaw = f.pending
        f.particles = pf.motion_model(f.particles, dx, dy, float(pf.wrap_angle(dyaw)), self.config.filter, f.rng,
                                      readings=f.pending_readings, noise_gain=self.config.motion_noise_gain)
        f.pending, f.pending_readings = None, 0
        if refresh:
            f.refresh_estimate()

    def _on_scan(self, state: LocalizationState, f: RobotFilter, scan: LaserScan, topic: str) -> None:
        cfg = self.config.filter
        ranges = np.asarray(scan.ranges, dtype=np.float64)
        intensities = np.asarray(scan.intensities, dtype=np.float64)
        n = ranges.shape[0]
        if intensities.shape[0] != n or n < 2:
            raise LocalizationError(
                f"{topic}: need >= 2 beams and one intensity per range, got {n} and {intensities.shape[0]}"
            )
        sightings = self._sightings(f, scan, ranges, intensities)
        if sightings.shape[1] == 0:
            return
        obs = pf.BeaconObservations(sightings[0], sightings[1])
        # Gated from the estimate now (where the beams were brought), before the particles move there.
        seed = f.camera_pose_now
        mean = f.pose_now()
        obs = pf.gate_observations(mean if seed is None else np.array((mean, seed)), obs, state.beacons_xy, cfg)
        if obs.range_m.size == 0:
            return
        self._move_particles(f, refresh=False)
        ll = pf.beacon_log_likelihood(f.particles, obs.range_m, obs.bearing_rad, state.beacons_xy, cfg)
        # Re-seed at scans on any sign of trouble: the beacons then weigh the camera's hypotheses
        # against the old set, so a wrong marker pose only costs particles.
        watch = [f.beacon_fit, f.camera_fit]
        if self._recover(f, ll, obs.range_m.size, f.beacon_fit, watch, seed, gate_fired=False):
            ll = pf.beacon_log_likelihood(f.particles, obs.range_m, obs.bearing_rad, state.beacons_xy, cfg)
        f.weights = pf.reweight(f.weights, ll)
        f.beacon_updates += 1
        _maybe_resample(f, cfg)
        f.refresh_estimate()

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

    def _sightings(self, f: RobotFilter, scan: LaserScan, ranges: np.ndarray, intensities: np.ndarray) -> np.ndarray:
        """The scan's beacon sightings from the robot's centre at the filter's time, ``(2, M)`` range and bearing
        (``kernels.beacon_sightings``: ``select_beacon_beams``, deskew, mount, ``cluster_beacon_beams``).

        Two moves: from the laser's mount (``scan.pose``, identity on our robots) to the
        robot's centre, and (deskew) from where the robot was when each beam was taken
        to where it is now. The scan turns for 0.1 s while the robot moves up to 8 cm:
        without the second a beacon seen at the start of the turn is off by that much."""
        cfg = self.config.filter
        mount = scan.pose
        h = f.history
        return kernels.beacon_sightings(
            ranges, intensities, scan.start_angle, scan.end_angle, scan.stamp_ns(), mount.position.x,
            mount.position.y, mount.orientation.yaw(), cfg.deskew, cfg.scan_period_s, *h.arrays(),
            cfg.beacon_min_intensity, cfg.scan_min_range_m, cfg.scan_max_range_m, cfg.cluster_max_gap_beams,
            cfg.cluster_max_range_jump_m, cfg.beacon_radius_m, cfg.cluster_extra_width_beams,
            cfg.cluster_missing_width_beams)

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
            # The particles may be a few readings behind (odometry not yet applied): weigh them against
            # the marker pose at their own time rather than move them now.
            at_particles = now if f.pending is None else compose(now, inverse(f.pending))
            gate_fired = False
            if self.config.recovery.enabled:
                if rc.camera_innovation_chi2(f.mean, f.cov, at_particles, cfg) > self.config.recovery.gate_chi2:
                    f.gate_misses += 1
                else:
                    f.gate_misses = 0
                gate_fired = f.gate_misses >= self.config.recovery.gate_after
            ll = pf.camera_log_likelihood(f.particles, at_particles, cfg)
            # Here the camera weighs its own hypotheses, so one stray marker pose must not re-seed:
            # only the gate (several in a row) does, or, with no beacons to wait for, the averages.
            watch = [] if self.config.use_beacons else [f.camera_fit]
            if self._recover(f, ll, 1, f.camera_fit, watch, at_particles, gate_fired):
                ll = pf.camera_log_likelihood(f.particles, at_particles, cfg)
            f.weights = pf.reweight(f.weights, ll)
            f.camera_updates += 1
            _maybe_resample(f, cfg)
            f.refresh_estimate()
