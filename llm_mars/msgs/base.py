"""The base of every logged event.

An event is a frozen pydantic model. Each event class has exactly one topic
(a template where the robot is part of the name, ROS style: ``/{robot}/odom``)
and one schema name. Where Foxglove has a well-known schema the class uses that
exact name and JSON layout, so Foxglove displays the channel as it is.
"""
from __future__ import annotations

from typing import ClassVar

from pydantic import BaseModel, ConfigDict

from ..names import NS_PER_S, OUR_ROBOTS, ROBOTS  # noqa: F401 (re-exported: events name their robots and times)


class Event(BaseModel):
    """An immutable record of something that happened, at simulation time."""

    model_config = ConfigDict(frozen=True, extra="forbid", defer_build=True)

    TOPIC: ClassVar[str]
    SCHEMA: ClassVar[str]

    def stamp_ns(self) -> int:
        """Simulation time of the event in integer nanoseconds (the MCAP log time)."""
        return self.t_ns  # type: ignore[attr-defined]

    def topic(self, robot: str | None = None) -> str:
        """The concrete topic: the template filled with the robot's name."""
        if "{robot}" not in self.TOPIC:
            return self.TOPIC
        name = robot or getattr(self, "robot", None)
        if name is None:
            raise ValueError(f"{type(self).__name__} needs a robot for topic {self.TOPIC}")
        return self.TOPIC.format(robot=name)


class SimEvent(Event):
    """An event of our own schema, carrying its simulation time as ``t_ns``."""

    t_ns: int
