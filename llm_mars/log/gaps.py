"""What a log lacks: the stretches a damaged file does not hold."""
from __future__ import annotations

from typing import ClassVar

from pydantic import BaseModel, ConfigDict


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
