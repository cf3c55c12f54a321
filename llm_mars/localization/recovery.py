"""Recovery from divergence: augmented MCL with sensor resetting from the camera's marker pose.

A particle filter that has lost its robot (wheels slipping against an opponent
for seconds, a robot pushed aside: a kidnapping) cannot find it again by itself:
every particle sits where no observation can be explained, every likelihood is at
the outlier floor, the weights stay flat and nothing pulls the set back. Two
remedies from the literature, combined:

- Augmented MCL (Thrun, Burgard, Fox, *Probabilistic Robotics*, table 8.3): keep a
  short-term and a long-term average of the measurement likelihood, ``w_fast`` and
  ``w_slow``; while the short one is well below the long one the observations have
  stopped fitting, and a fraction ``1 - w_fast / w_slow`` of the particles is
  replaced by fresh hypotheses.
- Sensor resetting (Lenser & Veloso 2000): the fresh hypotheses are drawn around a
  pose the sensors give directly, here the overhead camera's marker pose of this
  robot moved to the present with the odometry history, not uniformly over the
  table. They replace the particles of lowest weight, and the measurement that
  follows weighs old and new alike, so a wrong marker pose costs nothing lasting:
  its particles do not explain the beacons and die at the next resampling.

The averages alone can miss a divergence that sets in slowly (``w_slow`` follows
it down), so a second trigger gates the camera pose against the estimate: a
squared Mahalanobis distance (estimate covariance + camera noise) above
``gate_chi2`` for ``gate_after`` detections in a row forces ``gate_fraction``.

Likelihoods are compared per observation (the mean log-likelihood of a scan's M
sightings), so a scan of three beacons and one of a single beacon are on the same
scale; camera and beacons keep separate averages since their scales differ.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kernels
from . import particle_filter as pf


@dataclass(frozen=True)
class RecoveryConfig:
    enabled: bool = True
    # Smoothing of the average likelihood per update (beacons 10 Hz, camera 5 Hz): w_fast
    # follows within a few updates, w_slow over ~10 s. Thrun: alpha_slow << alpha_fast.
    alpha_fast: float = 0.3
    alpha_slow: float = 0.01
    # 1 - w_fast / w_slow below this is noise of a healthy filter, not a sign of divergence.
    min_fraction: float = 0.2
    max_fraction: float = 0.5  # never replace more than this share of the set at once
    # Innovation gate on the camera pose (3 dof: x, y, yaw). 16.3 is chi2(3) at 99.9 %.
    gate_chi2: float = 16.3
    gate_after: int = 3  # consecutive detections beyond the gate (0.6 s at 5 Hz)
    gate_fraction: float = 0.5
    # Spread of the injected particles around the camera pose: the camera's own noise.
    inject_sigma_xy_m: float = 0.01
    inject_sigma_yaw_rad: float = 0.03

    def __post_init__(self) -> None:
        for name in ("alpha_fast", "alpha_slow"):
            if not 0.0 < getattr(self, name) <= 1.0:
                raise ValueError(f"RecoveryConfig.{name} must be in (0, 1], got {getattr(self, name)}")
        if self.alpha_slow >= self.alpha_fast:
            raise ValueError(
                f"RecoveryConfig.alpha_slow ({self.alpha_slow}) must be below alpha_fast ({self.alpha_fast})"
            )
        for name in ("min_fraction", "max_fraction", "gate_fraction"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"RecoveryConfig.{name} must be in [0, 1], got {getattr(self, name)}")
        if self.gate_after < 1:
            raise ValueError(f"RecoveryConfig.gate_after must be >= 1, got {self.gate_after}")


@dataclass
class LikelihoodAverages:
    """Thrun's ``w_slow``/``w_fast`` of one sensor; 0 until the first update."""

    w_slow: float = 0.0
    w_fast: float = 0.0

    def update(self, w_avg: float, config: RecoveryConfig) -> None:
        if self.w_slow == 0.0:  # first measurement: both start at it (no false alarm at the start)
            self.w_slow = self.w_fast = w_avg
            return
        self.w_slow += config.alpha_slow * (w_avg - self.w_slow)
        self.w_fast += config.alpha_fast * (w_avg - self.w_fast)

    def deficit(self) -> float:
        """``1 - w_fast / w_slow`` clipped at 0: how much worse the observations fit lately."""
        if self.w_slow <= 0.0:
            return 0.0
        return max(0.0, 1.0 - self.w_fast / self.w_slow)


def average_likelihood(weights: np.ndarray, log_likelihood: np.ndarray, n_obs: int) -> float:
    """The set's predictive likelihood per observation: ``sum_i w_i * exp(ll_i / M)``.

    The log-likelihoods are 0 for a perfect fit (the filter's likelihoods are
    unnormalized Gaussians), so this is in (0, 1]."""
    return float(kernels.average_likelihood(weights, log_likelihood, 1.0 / max(n_obs, 1)))


def injection_fraction(
    averages: list[LikelihoodAverages], gate_fired: bool, config: RecoveryConfig
) -> float:
    """The share of the particle set to replace now (0 when the filter is healthy)."""
    p = max((a.deficit() for a in averages), default=0.0)
    p = p if p >= config.min_fraction else 0.0
    if gate_fired:
        p = max(p, config.gate_fraction)
    return min(p, config.max_fraction)


def camera_innovation_chi2(
    mean: np.ndarray, cov: np.ndarray, pose: tuple[float, float, float], config: pf.ParticleFilterConfig
) -> float:
    """Squared Mahalanobis distance of a camera pose from the estimate (x, y, yaw)."""
    d = np.array([pose[0] - mean[0], pose[1] - mean[1], float(pf.wrap_angle(float(pose[2] - mean[2])))])
    s = cov.copy()
    s[0, 0] += config.camera_sigma_xy_m**2
    s[1, 1] += config.camera_sigma_xy_m**2
    s[2, 2] += config.camera_sigma_yaw_rad**2
    # The estimate's covariance plus the sensor's noise is positive definite: Cholesky, no inverse.
    return float(kernels.mahalanobis2_3(d, s))


def inject(
    particles: np.ndarray,
    weights: np.ndarray,
    pose: tuple[float, float, float],
    fraction: float,
    config: RecoveryConfig,
    rng: np.random.Generator,
) -> int:
    """Replace the ``fraction`` of lowest-weight particles by draws around ``pose``; returns how many.

    In place. The new particles get the mean weight of the set, so the measurement
    that follows decides between them and the old ones on the evidence alone."""
    n = particles.shape[0]
    k = int(math.floor(fraction * n + 0.5))
    if k <= 0:
        return 0
    worst = np.argsort(weights, kind="stable")[:k]  # stable: ties broken by index, the same every run
    noise = rng.standard_normal((k, 3))  # (K, 3)
    scale = np.array([config.inject_sigma_xy_m, config.inject_sigma_xy_m, config.inject_sigma_yaw_rad])
    fresh = np.asarray(pose, dtype=np.float64) + noise * scale
    fresh[:, 2] = pf.wrap_angle(fresh[:, 2])
    particles[worst] = fresh
    weights[worst] = 1.0 / n
    weights /= weights.sum()
    return k
