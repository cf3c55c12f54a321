"""Foxglove well-known schemas (JSON layout), used where Foxglove has one.

Field names and nesting follow foxglove-sdk's schemas/jsonschema exactly:
timestamps are {"sec", "nsec"}, CompressedImage.data is base64, Log.level is 1..5.
"""
from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field

from .base import NS_PER_S, Event


class _Plain(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", defer_build=True)


class Timestamp(_Plain):
    sec: int
    nsec: int

    @classmethod
    def from_ns(cls, t_ns: int) -> Timestamp:
        return cls(sec=t_ns // NS_PER_S, nsec=t_ns % NS_PER_S)

    def to_ns(self) -> int:
        return self.sec * NS_PER_S + self.nsec


class Vector3(_Plain):
    x: float
    y: float
    z: float


class Quaternion(_Plain):
    x: float
    y: float
    z: float
    w: float

    @classmethod
    def from_yaw(cls, yaw_rad: float) -> Quaternion:
        return cls(x=0.0, y=0.0, z=math.sin(yaw_rad / 2.0), w=math.cos(yaw_rad / 2.0))

    def yaw(self) -> float:
        return math.atan2(2.0 * (self.w * self.z + self.x * self.y), 1.0 - 2.0 * (self.y**2 + self.z**2))


class Pose(_Plain):
    position: Vector3
    orientation: Quaternion

    @classmethod
    def planar(cls, x_m: float, y_m: float, yaw_rad: float) -> Pose:
        return cls(position=Vector3(x=x_m, y=y_m, z=0.0), orientation=Quaternion.from_yaw(yaw_rad))


class StampedFoxglove(Event):
    """A Foxglove message: its time is the ``timestamp`` field."""

    timestamp: Timestamp

    def stamp_ns(self) -> int:
        return self.timestamp.to_ns()


class PoseInFrameBase(StampedFoxglove):
    SCHEMA = "foxglove.PoseInFrame"
    frame_id: str
    pose: Pose

    def xy_yaw(self) -> tuple[float, float, float]:
        p = self.pose
        return p.position.x, p.position.y, p.orientation.yaw()


class PoseEstimated(PoseInFrameBase):
    """The robot's own estimate of its pose (localization output), in the field frame."""

    TOPIC = "/{robot}/pose_estimate"


class TruthPose(PoseInFrameBase):
    """Ground truth, for evaluation and viewers only: robots never read it."""

    TOPIC = "/truth/{robot}/pose"


class PathPlanned(StampedFoxglove):
    """The navigator's current plan (foxglove.PosesInFrame), written whenever it re-plans."""

    TOPIC = "/{robot}/nav/path"
    SCHEMA = "foxglove.PosesInFrame"
    frame_id: str
    poses: list[Pose]


class LaserScan(StampedFoxglove):
    TOPIC = "/{robot}/scan"
    SCHEMA = "foxglove.LaserScan"
    frame_id: str
    pose: Pose
    start_angle: float
    end_angle: float
    ranges: list[float]
    intensities: list[float]


class CompressedImage(StampedFoxglove):
    TOPIC = "/camera/image/compressed"
    SCHEMA = "foxglove.CompressedImage"
    frame_id: str
    # base64 of the JPEG bytes; the schema says so, and Foxglove's image panel decodes it as bytes
    data: str = Field(json_schema_extra={"contentEncoding": "base64"})
    format: str  # "jpeg"


class FrameTransform(StampedFoxglove):
    TOPIC = "/tf"
    SCHEMA = "foxglove.FrameTransform"
    parent_frame_id: str
    child_frame_id: str
    translation: Vector3
    rotation: Quaternion


class LogLine(StampedFoxglove):
    """A human-readable line (Foxglove Log panel): level 1 DEBUG .. 5 FATAL."""

    TOPIC = "/rosout"
    SCHEMA = "foxglove.Log"
    level: int
    message: str
    name: str
    file: str
    line: int


class Color(_Plain):
    r: float
    g: float
    b: float
    a: float


class CubePrimitive(_Plain):
    pose: Pose
    size: Vector3
    color: Color


class CylinderPrimitive(_Plain):
    pose: Pose
    size: Vector3
    bottom_scale: float
    top_scale: float
    color: Color


class TextPrimitive(_Plain):
    pose: Pose
    billboard: bool
    font_size: float
    scale_invariant: bool
    color: Color
    text: str


class Duration(_Plain):
    sec: int
    nsec: int


class KeyValuePair(_Plain):
    key: str
    value: str


class SceneEntity(_Plain):
    timestamp: Timestamp
    frame_id: str
    id: str
    lifetime: Duration
    frame_locked: bool
    metadata: list[KeyValuePair]
    arrows: list[dict]
    cubes: list[CubePrimitive]
    spheres: list[dict]
    cylinders: list[CylinderPrimitive]
    lines: list[dict]
    triangles: list[dict]
    texts: list[TextPrimitive]
    models: list[dict]


class SceneEntityDeletion(_Plain):
    timestamp: Timestamp
    type: int  # 0 MATCHING_ID, 1 ALL
    id: str


class SceneUpdate(Event):
    """The field and its game elements as a Foxglove 3D scene."""

    TOPIC = "/world/scene"
    SCHEMA = "foxglove.SceneUpdate"
    deletions: list[SceneEntityDeletion]
    entities: list[SceneEntity]

    def stamp_ns(self) -> int:
        if self.entities:
            return self.entities[0].timestamp.to_ns()
        if self.deletions:
            return self.deletions[0].timestamp.to_ns()
        return 0
