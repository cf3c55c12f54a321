"""Monte Carlo localization of one robot on the Eurobot table (PythonRobotics style).

The filter is a set of small functions over a particle array ``(N, 3)`` of
``(x_m, y_m, yaw_rad)`` in the field frame and normalized weights ``(N,)``:

- ``motion_model``: move every particle by the wheel-odometry increment
  (body frame) with noise proportional to the motion.
- ``select_beacon_beams`` / ``cluster_beacon_beams``: turn a LiDAR scan into
  beacon observations (range to the beacon's centre, bearing).
- ``beacon_log_likelihood`` / ``camera_log_likelihood``: how well each particle
  explains the observations (Gaussian, with an outlier floor so that a
  reflective thing that is not a known beacon, or a wrong marker, cannot wipe
  the particle set out).
- ``systematic_resample``: filterpy's systematic resampling, drawing its one
  offset from our generator.
- ``estimate``: weighted mean and covariance.

Per-particle arithmetic runs in compiled loops (``kernels``: numpy calls on
500 particles cost more in dispatch than in work); the random draws are made
here, from the caller's generator. No function reads a clock or the global
RNG. Parameters live in ``ParticleFilterConfig``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import kernels

TWO_PI = 2.0 * math.pi
_NO_SLIP = np.empty(0)  # motion_model's slip draws when none is made


@dataclass(frozen=True)
class ParticleFilterConfig:
    """Filter parameters. Noise figures are a little wider than the sensors' own (see the
    sensor-realism note): a filter that is more confident than its sensors collapses."""

    n_particles: int = 500
    # Initial spread around the start pose.
    init_sigma_xy_m: float = 0.04  # a robot put on its plate by hand is off by a few cm
    init_sigma_yaw_rad: float = 0.05
    # Odometry noise, as standard deviations per increment.
    odom_trans_sigma_per_m: float = 0.03  # of the distance travelled [m/m] (sensors: 1-2 %)
    # [rad/m]: drift of ~1 deg/m plus the yaw noise of 2 % per-wheel encoder noise on a
    # 0.12 m wheel base (~0.1 rad/m at 25 ms readings).
    odom_yaw_sigma_per_m: float = 0.1
    odom_yaw_sigma_per_rad: float = 0.03  # of the rotation [rad/rad]
    odom_floor_sigma_m: float = 0.0004  # per increment, keeps the set diverse at rest [m]
    odom_floor_sigma_rad: float = 0.0004  # [rad]
    # Wheel slip (pushing against a robot, hard acceleration): the wheels report more motion than
    # the robot made, by up to all of it. This fraction of the particles takes, each reading, only
    # a uniform random part of the increment, so that after a slip some particles are where the
    # robot really is and the next beacon update can pick them (a mixture motion model).
    odom_slip_fraction: float = 0.05
    # LiDAR beacons.
    beacon_min_intensity: float = 200.0  # returns at or above are retroreflective
    beacon_radius_m: float = 0.05  # beacons are 0.1 m cylinders; the return comes from the surface
    scan_min_range_m: float = 0.15
    scan_max_range_m: float = 8.0
    cluster_max_gap_beams: int = 1  # a lost beam inside a beacon's run does not split it
    cluster_max_range_jump_m: float = 0.15  # a range jump this large starts a new cluster
    cluster_extra_width_beams: float = 2.5  # clusters wider than the beacon's span + this are not beacons
    # Clusters narrower than the span - this are a beacon partly hidden (by a robot): its centre is off.
    cluster_missing_width_beams: float = 2.5
    beacon_range_sigma_m: float = 0.015  # + beacon_range_sigma_per_m * range
    beacon_range_sigma_per_m: float = 0.01
    beacon_bearing_sigma_rad: float = 0.012
    beacon_outlier_sigmas: float = 3.5  # log-likelihood floor per observation, in sigmas
    beacon_gate_m: float = 0.4  # sightings this far from every known beacon are not ours
    scan_period_s: float = 0.1  # beams are taken in index order over this time, ending at the stamp
    deskew: bool = True
    # Camera markers (pose of our robot from the overhead camera).
    # The simulator's markers are off by ~3 mm (rms) at exposure, the synthetic generator's by
    # 1 cm / 0.02 rad; moving the pose 100 ms forward on odometry adds a few mm more.
    camera_sigma_xy_m: float = 0.015
    camera_sigma_yaw_rad: float = 0.04
    camera_outlier_sigmas: float = 3.5
    # Resampling.
    resample_ess_ratio: float = 0.5  # resample when N_eff < ratio * N
    # Roughening after resampling (Gordon et al. 1993): jitter of K * spread * N^(-1/3) per
    # dimension, so that copies of one particle part and the set can still move toward the truth.
    roughening_k: float = 0.2
    # How much odometry history is kept to move delayed observations to the present.
    history_s: float = 0.5

    def __post_init__(self) -> None:
        if self.n_particles < 2:
            raise ValueError(f"ParticleFilterConfig.n_particles must be >= 2, got {self.n_particles}")
        if not 0.0 < self.resample_ess_ratio <= 1.0:
            raise ValueError(
                f"ParticleFilterConfig.resample_ess_ratio must be in (0, 1], got {self.resample_ess_ratio}"
            )
        if not 0.0 <= self.odom_slip_fraction < 1.0:
            raise ValueError(
                f"ParticleFilterConfig.odom_slip_fraction must be in [0, 1), got {self.odom_slip_fraction}"
            )


class BeaconObservations(NamedTuple):
    """Beacon sightings of one scan, in the robot frame at the filter's time."""

    range_m: np.ndarray  # (M,) distance to the beacon's centre
    bearing_rad: np.ndarray  # (M,) counter-clockwise from the robot's forward axis


def wrap_angle(a: np.ndarray | float) -> np.ndarray | float:
    """Wrap to [-pi, pi] (arrays or floats); rint, not a float modulo, which costs more.

    A Python float takes Python's round (half to even, like rint): numpy's call overhead on a scalar
    would outweigh the arithmetic."""
    if type(a) is float:
        return a - TWO_PI * round(a * (1.0 / TWO_PI))
    return a - TWO_PI * np.rint(a * (1.0 / TWO_PI))


def initial_particles(
    pose: tuple[float, float, float], config: ParticleFilterConfig, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Particles spread around a known pose, equal weights."""
    n = config.n_particles
    noise = rng.standard_normal((n, 3))  # (N, 3)
    scale = np.array([config.init_sigma_xy_m, config.init_sigma_xy_m, config.init_sigma_yaw_rad])
    particles = np.asarray(pose, dtype=np.float64) + noise * scale
    particles[:, 2] = wrap_angle(particles[:, 2])
    return particles, np.full(n, 1.0 / n)


def motion_model(
    particles: np.ndarray,
    dx_m: float,
    dy_m: float,
    dyaw_rad: float,
    config: ParticleFilterConfig,
    rng: np.random.Generator,
    readings: int = 1,
    noise_gain: float = 1.0,
) -> np.ndarray:
    """Apply a body-frame odometry increment to every particle, each with its own noise.

    The increment is rotated into the field frame at the mid-increment heading
    (second-order accurate for an arc). A ``odom_slip_fraction`` of the particles,
    drawn anew each call, moves by only a uniform random part of the increment
    (the wheels slipped).
    ``readings``: how many odometry readings the increment composes. The noise
    figures are per reading; an increment of ``n`` readings gets ``n`` times the
    sigma of its average reading, i.e. noise in proportion to the motion (as
    AMCL's odometry model), plus ``n`` floors. ``noise_gain`` multiplies all of it.
    The slip draw is skipped at rest, so that a robot standing still costs no extra."""
    if readings < 1:
        raise ValueError(f"motion_model: readings must be >= 1, got {readings}")
    n = particles.shape[0]
    per = 1.0 / readings
    dist_m = math.hypot(dx_m, dy_m) * per
    spread = readings * noise_gain
    sigma_t = (config.odom_trans_sigma_per_m * dist_m + config.odom_floor_sigma_m) * spread
    sigma_r = (
        config.odom_yaw_sigma_per_m * dist_m
        + config.odom_yaw_sigma_per_rad * abs(dyaw_rad) * per
        + config.odom_floor_sigma_rad
    ) * spread
    noise = rng.standard_normal((n, 3))  # (N, 3)
    slip_u = _NO_SLIP
    if config.odom_slip_fraction > 0.0 and (dist_m > 0.0 or dyaw_rad != 0.0):
        slip_u = rng.random(n)  # (N,) u < f: slipped, keep the part u / f in [0, 1) of the reported motion
    return kernels.move(particles, noise, slip_u, dx_m, dy_m, dyaw_rad, sigma_t, sigma_r, config.odom_slip_fraction)


def select_beacon_beams(
    ranges_m: np.ndarray, intensities: np.ndarray, config: ParticleFilterConfig
) -> np.ndarray:
    """Indices of the retroreflective returns in a foxglove LaserScan (range 0 = no return)."""
    if intensities.shape != ranges_m.shape:
        raise ValueError(f"LaserScan has {ranges_m.shape[0]} ranges but {intensities.shape[0]} intensities")
    return kernels.bright_beams(ranges_m, intensities, config.beacon_min_intensity, config.scan_min_range_m,
                                config.scan_max_range_m)


def cluster_beacon_beams(
    idx: np.ndarray,
    range_m: np.ndarray,
    bearing_rad: np.ndarray,
    n_beams: int,
    beam_step_rad: float,
    config: ParticleFilterConfig,
) -> BeaconObservations:
    """Beacon observations from the bright beams ``idx`` of a scan of ``n_beams``.

    ``range_m``/``bearing_rad`` are the beams' returns, already moved to a common
    viewpoint (the robot now) if the scan was deskewed. Neighbouring beams form a
    cluster. A return at angle ``phi`` from the cluster's centre line, at range r on
    the surface of a cylinder of radius R, comes from a centre at distance
    ``r cos(phi) + sqrt(R^2 - (r sin(phi))^2)`` (the near side of the circle); the
    cluster's range is the mean of that over its beams, its bearing the mean bearing.
    Clusters much wider than a beacon's angular span are dropped (not a beacon), and
    so are much narrower ones: a beacon partly hidden behind a robot, whose visible
    part puts the centre's bearing off by up to the beacon's angular radius (several
    degrees near by), which would pull the filter off by centimetres. (A return in
    front of the cluster's edge is no sign of that: the table border stands in front
    of every beacon.)
    Neighbouring means: at most ``cluster_max_gap_beams`` lost beams apart and no range jump over
    ``cluster_max_range_jump_m``; the scan is a circle, so a beacon straddling beam 0 is one cluster.
    One compiled loop (``kernels.cluster_beams``)."""
    out = kernels.cluster_beams(
        np.asarray(idx, dtype=np.int64), range_m, bearing_rad, n_beams, beam_step_rad, config.cluster_max_gap_beams,
        config.cluster_max_range_jump_m, config.beacon_radius_m, config.cluster_extra_width_beams,
        config.cluster_missing_width_beams)
    return BeaconObservations(out[0], out[1])


def gate_observations(
    poses: np.ndarray, obs: BeaconObservations, beacons_xy: np.ndarray, config: ParticleFilterConfig
) -> BeaconObservations:
    """Drop sightings that land farther than ``beacon_gate_m`` from every known beacon.

    ``poses`` is one pose ``(3,)`` or several ``(P, 3)``: a sighting is kept if it
    lands near a beacon seen from any of them. Such a sighting (the other team's
    beacon, a reflective robot) is at the outlier floor for every particle, so it
    changes no weight, but it would lower the average likelihood that recovery
    watches. Seen from the mean pose alone, a filter that has diverged by more than
    the gate would drop exactly the sightings that could bring it back: the consumer
    also passes the camera's pose of the robot, where it has one."""
    if obs.range_m.size == 0:
        return obs
    p = np.atleast_2d(np.asarray(poses, dtype=np.float64))  # (P, 3)
    keep = kernels.gate(p, obs.range_m, obs.bearing_rad, beacons_xy, config.beacon_gate_m)
    return BeaconObservations(obs.range_m[keep], obs.bearing_rad[keep])


def beacon_log_likelihood(
    particles: np.ndarray,
    range_m: np.ndarray,
    bearing_rad: np.ndarray,
    beacons_xy: np.ndarray,
    config: ParticleFilterConfig,
) -> np.ndarray:
    """Log-likelihood of M beacon observations for every particle, ``(N,)``.

    Each particle associates each observation with the known beacon that explains
    it best (nearest in Mahalanobis distance); an observation no beacon explains
    within ``beacon_outlier_sigmas`` counts as an outlier of constant likelihood.
    One compiled loop over particles (``kernels``)."""
    if range_m.size == 0:
        return np.zeros(particles.shape[0])
    return kernels.beacon_log_likelihood(
        particles, range_m, bearing_rad, beacons_xy, config.beacon_range_sigma_m,
        config.beacon_range_sigma_per_m, config.beacon_bearing_sigma_rad, config.beacon_outlier_sigmas)


def camera_log_likelihood(
    particles: np.ndarray, pose: tuple[float, float, float], config: ParticleFilterConfig
) -> np.ndarray:
    """Log-likelihood of a camera marker pose of this robot (already moved to the present)."""
    return kernels.camera_log_likelihood(
        particles, float(pose[0]), float(pose[1]), float(pose[2]),
        config.camera_sigma_xy_m, config.camera_sigma_yaw_rad, config.camera_outlier_sigmas)


def reweight(weights: np.ndarray, log_likelihood: np.ndarray) -> np.ndarray:
    """Bayes' rule in the log domain (stable when every likelihood is tiny)."""
    return kernels.reweight(weights, log_likelihood)


def effective_sample_size(weights: np.ndarray) -> float:
    return float(1.0 / kernels.sum_of_squares(weights))


def systematic_resample(weights: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Indices of the resampled particles: ``filterpy.monte_carlo.systematic_resample``.

    Same algorithm (N strata, one random offset, index i = first j with
    ``(u + i)/N < cumsum(w)[j]``), but the offset comes from our generator: filterpy's
    draws from numpy's global RNG, which a deterministic consumer must not touch.
    filterpy's loop, compiled (``kernels.systematic_indexes``); a test checks it gives
    filterpy's indices for the same offset."""
    return kernels.systematic_indexes(weights, rng.random())


def roughen(particles: np.ndarray, config: ParticleFilterConfig, rng: np.random.Generator) -> np.ndarray:
    """Jitter a freshly resampled set in proportion to its own spread."""
    if config.roughening_k <= 0.0:
        return particles
    return kernels.roughen(particles, rng.standard_normal(particles.shape), config.roughening_k)


def estimate(particles: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Weighted mean pose (circular mean for yaw) and its 3x3 covariance."""
    # Two calls: a kernel returning both as a tuple costs twice as much (boxing the tuple).
    mean = kernels.weighted_mean(particles, weights)
    return mean, kernels.weighted_covariance(particles, weights, mean)
