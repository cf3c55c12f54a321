"""A logged event with its envelope (topic and log time), and where events go.

Every layer that makes or folds events speaks in these (the simulator writes to a sink, a consumer
steps over records); none of them needs the MCAP store for it, so they sit below ``log``.
"""
from __future__ import annotations

from typing import NamedTuple, Protocol

from .msgs.base import Event


class Record(NamedTuple):
    topic: str
    log_time_ns: int
    event: Event

    @property
    def robot(self) -> str | None:
        """The robot named in the topic, if any (``/black_samurai/odom`` -> black_samurai)."""
        from .msgs.registry import type_for_topic

        return type_for_topic(self.topic)[1]


def make_record(event: Event, robot: str | None = None) -> Record:
    return Record(event.topic(robot), event.stamp_ns(), event)


class EventSink(Protocol):
    """Anything events can be appended to: the MCAP writer, a list in a test."""

    def write(self, event: Event, robot: str | None = None) -> None: ...


class ListSink:
    """Keeps records in memory, in write order (tests, live consumers)."""

    def __init__(self) -> None:
        self.records: list[Record] = []

    def write(self, event: Event, robot: str | None = None) -> None:
        self.records.append(make_record(event, robot))

    def events(self, event_type: type[Event] | None = None) -> list[Event]:
        return [r.event for r in self.records if event_type is None or isinstance(r.event, event_type)]


class TeeSink:
    """Writes every event to each of its sinks, in order (a match's records kept in memory and in its log)."""

    def __init__(self, *sinks: EventSink) -> None:
        self.sinks = sinks

    def write(self, event: Event, robot: str | None = None) -> None:
        for sink in self.sinks:
            sink.write(event, robot)
