"""A logged event with its envelope (topic and log time), where events go, and what a log lacks (gaps)."""
from __future__ import annotations

from typing import ClassVar, NamedTuple, Protocol

from pydantic import BaseModel, ConfigDict

from ..msgs.base import Event


class Record(NamedTuple):
    topic: str
    log_time_ns: int
    event: Event

    @property
    def robot(self) -> str | None:
        """The robot named in the topic, if any (``/black_samurai/odom`` -> black_samurai)."""
        from ..msgs.registry import type_for_topic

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


class LogGap(BaseModel):
    """A stretch of a log that is not in the file: the messages of a damaged chunk that ``llm-mars log
    recover`` skipped, or that a reader of the damaged file found unreadable.

    Written into the file ``log recover`` makes as one MCAP metadata record named ``gap``
    (``codec.encode_metadata``): not a message, so it is in no topic's timeline and every fold over the
    events reads the file as before; readers ask for it (``LogReader.gaps``). Times are log (simulation)
    times in integer nanoseconds, both ends included: the first and the last message the chunk held."""

    model_config = ConfigDict(frozen=True, extra="forbid", defer_build=True)

    NAME: ClassVar[str] = "gap"  # the metadata record's name
    SCHEMA: ClassVar[str] = "llm_mars.LogGap"

    start_ns: int
    end_ns: int
    topics: list[str]  # the topics whose messages were in it, sorted (empty where no channel is known)
    channel_ids: list[int] = []  # the source file's ids of channels whose topic is unknown (no channel record)
    messages: int | None = None  # how many messages (the chunk's message index; None: not known)
    bytes: int  # the chunk record's size in the source file
    offset: int  # where the chunk record starts in the source file
    reason: str  # why it could not be read: "CRC mismatch", the decompressor's error

    def span(self) -> str:
        return f"{self.start_ns / 1e9:.3f}..{self.end_ns / 1e9:.3f} s"

    def describe(self) -> str:
        """One line: when, what, how much, why."""
        what = (f"{len(self.topics)} topic{'s' if len(self.topics) != 1 else ''}" if self.topics
                else "topics unknown")
        if self.channel_ids:
            what += f" and {len(self.channel_ids)} unknown channel{'s' if len(self.channel_ids) != 1 else ''}"
        lost = f"{self.messages} messages, " if self.messages is not None else ""
        return (f"{self.span()} ({self.start_ns}..{self.end_ns} ns): {lost}{what}, {self.bytes} bytes "
                f"at byte {self.offset} ({self.reason})")
