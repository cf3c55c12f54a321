"""Event models: everything the pipeline records. See registry.EVENT_TYPES."""
from .base import NS_PER_S, OUR_ROBOTS, ROBOTS, Event, SimEvent
from .bt import NodeTransitioned, TreeGenerated, TreeTicked
from .foxglove import (
    CompressedImage,
    FrameTransform,
    LaserScan,
    LogLine,
    PathPlanned,
    Pose,
    PoseEstimated,
    Quaternion,
    SceneUpdate,
    Timestamp,
    TruthPose,
    Vector3,
)
from .operator import AnswerGiven, CommandReceived, QuestionAsked
from .perception import CakeDetection, CameraDetections, MarkerDetection
from .registry import EVENT_TYPES, UnknownTopicError, type_for_topic
from .run import MatchEnded, ModelRef, RunStarted, ScoreChanged
from .sensors import PoseCovariance, WheelOdometry
from .world import ActionOutcome, CollisionDetected, ElementChanged

__all__ = [name for name in dir() if not name.startswith("_")]
