"""Sensor readings of our own schema (Foxglove ones live in foxglove.py)."""
from __future__ import annotations

from .base import SimEvent


class WheelOdometry(SimEvent):
    """Body-frame displacement measured by the wheel encoders since the previous reading."""

    TOPIC = "/{robot}/odom"
    SCHEMA = "llm_mars.WheelOdometry"
    robot: str
    dx_m: float  # forward, body frame [m]
    dy_m: float  # left, body frame [m]
    dyaw_rad: float  # [rad]
    vx_mps: float
    vy_mps: float
    wz_radps: float


class PoseCovariance(SimEvent):
    """The uncertainty of the pose estimates on /{robot}/pose_estimate from this time on.

    Published with an estimate (same time) when the filter has changed since the last one; the
    estimates in between have this covariance (the filter's at its last update)."""

    TOPIC = "/{robot}/pose_estimate/covariance"
    SCHEMA = "llm_mars.PoseCovariance"
    robot: str
    covariance: list[float]  # row-major 3x3 over (x [m], y [m], yaw [rad])
    effective_particles: float
