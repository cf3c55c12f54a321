"""Every event type the pipeline records, and how a topic names its type.

Add a new event class here: the log, the schema export and the drift test all
read this one list.
"""
from __future__ import annotations

import re
from functools import lru_cache

from .base import Event
from .bt import NodeTransitioned, TreeGenerated, TreeTicked
from .foxglove import (
    CompressedImage,
    FrameTransform,
    LaserScan,
    LogLine,
    PathPlanned,
    PoseEstimated,
    SceneUpdate,
    TruthPose,
)
from .operator import AnswerGiven, CommandReceived, QuestionAsked
from .perception import CameraDetections
from .run import MatchEnded, RunStarted, ScoreChanged
from .sensors import PoseCovariance, WheelOdometry
from .world import ActionOutcome, CollisionDetected, ElementChanged

EVENT_TYPES: tuple[type[Event], ...] = (
    RunStarted,
    CommandReceived,
    TreeGenerated,
    TreeTicked,
    NodeTransitioned,
    WheelOdometry,
    LaserScan,
    CompressedImage,
    CameraDetections,
    PoseEstimated,
    PoseCovariance,
    TruthPose,
    PathPlanned,
    FrameTransform,
    SceneUpdate,
    LogLine,
    ElementChanged,
    ActionOutcome,
    CollisionDetected,
    ScoreChanged,
    QuestionAsked,
    AnswerGiven,
    MatchEnded,
)

_ROBOT_RE = r"(?P<robot>[a-z][a-z0-9_]*)"


def _pattern(template: str) -> re.Pattern[str]:
    return re.compile("^" + re.escape(template).replace(re.escape("{robot}"), _ROBOT_RE) + "$")


_PATTERNS: tuple[tuple[re.Pattern[str], type[Event]], ...] = tuple((_pattern(t.TOPIC), t) for t in EVENT_TYPES)


class UnknownTopicError(ValueError):
    pass


@lru_cache(maxsize=4096)  # a log has a few dozen topics and its readers ask once per message
def type_for_topic(topic: str) -> tuple[type[Event], str | None]:
    """The event type recorded on a topic, and the robot named in the topic (or None)."""
    for pattern, event_type in _PATTERNS:
        m = pattern.match(topic)
        if m:
            return event_type, m.groupdict().get("robot")
    raise UnknownTopicError(f"no event type is recorded on topic {topic!r}")
