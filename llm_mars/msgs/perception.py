"""What the overhead camera's detectors found in a frame."""
from __future__ import annotations

from pydantic import BaseModel, ConfigDict

from .base import SimEvent


class MarkerDetection(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", defer_build=True)
    marker_id: int
    robot: str | None  # the robot that carries this marker, if known
    x_m: float
    y_m: float
    yaw_rad: float


class CakeDetection(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", defer_build=True)
    x_m: float
    y_m: float
    radius_m: float
    top_color: str  # "brown", "yellow", "pink" or "unknown"
    layers: int  # estimated number of layers (1..3)


class CameraDetections(SimEvent):
    """Detections in the camera frame taken at t_ns (exposure time, not publication)."""

    TOPIC = "/camera/detections"
    SCHEMA = "llm_mars.CameraDetections"
    frame_t_ns: int
    markers: list[MarkerDetection]
    cakes: list[CakeDetection]
