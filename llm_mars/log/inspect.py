"""``log info`` and ``log check``: what a log holds, and whether every message is sound."""
from __future__ import annotations

import os
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from ..msgs.registry import UnknownTopicError, type_for_topic
from .codec import DecodeError, decode
from .errors import CorruptLogError, DamagedChunkError
from .gaps import LogGap
from .reader import LogReader, scan_records


@dataclass(frozen=True)
class TopicInfo:
    schema: str
    count: int


@dataclass(frozen=True)
class LogInfo:
    path: str
    recovered: bool  # the file was unfinished; this is what its closed chunks hold
    message_count: int
    start_ns: int | None
    end_ns: int | None
    topics: dict[str, TopicInfo]
    metadata: dict[str, dict[str, str]]
    run: dict[str, Any] | None
    complete_until_ns: int | None = None  # a cut file: every topic's messages are all here up to this time
    being_written: bool = False  # unfinished because a match is still writing it (its writer holds the lock)
    # What the log lacks: the gaps `log recover` recorded in it, and (``damaged``) chunks of this file that do
    # not read, whose messages the counts and times above leave out.
    gaps: tuple[LogGap, ...] = ()
    damaged: tuple[LogGap, ...] = ()

    def to_json(self) -> dict[str, Any]:
        out = asdict(self)
        out["gaps"] = [g.model_dump() for g in self.gaps]
        out["damaged"] = [g.model_dump() for g in self.damaged]
        return out

    @property
    def duration_s(self) -> float:
        if self.start_ns is None or self.end_ns is None:
            return 0.0
        return (self.end_ns - self.start_ns) / 1e9


def log_info(path: str | os.PathLike[str]) -> LogInfo:
    """What the log holds. A finished file with damaged chunks is described by what its other chunks hold,
    and its damaged chunks are listed (``damaged``), as `log recover` would record them."""
    reader = LogReader(path)
    try:
        messages = list(reader.raw_messages())
    except DamagedChunkError:
        reader = LogReader(path, salvage=True)
        messages = list(reader.raw_messages())
    counts: dict[str, list[Any]] = {}
    start = end = None
    n = 0
    for raw in messages:
        entry = counts.setdefault(raw.topic, [raw.schema_name, 0])
        entry[1] += 1
        n += 1
        start = raw.log_time_ns if start is None else min(start, raw.log_time_ns)
        end = raw.log_time_ns if end is None else max(end, raw.log_time_ns)
    run = reader.run()
    return LogInfo(
        path=str(path),
        recovered=reader.recovered,
        being_written=reader.being_written,
        message_count=n,
        start_ns=start,
        end_ns=end,
        topics={t: TopicInfo(schema=s, count=c) for t, (s, c) in sorted(counts.items())},
        metadata=reader.metadata(),
        run=run.model_dump() if run is not None else None,
        complete_until_ns=reader.complete_until_ns(),
        gaps=reader.gaps(),
        damaged=reader.damaged,
    )


@dataclass
class CheckResult:
    """``ok``: the file is sound (structure, every message). A sound file may still lack part of the match:
    ``gaps`` (what `log recover` skipped and recorded) and ``notes`` say what, and are no problem."""

    path: str
    ok: bool
    messages_checked: int
    problems: list[str] = field(default_factory=list)
    gaps: tuple[LogGap, ...] = ()
    notes: list[str] = field(default_factory=list)

    @property
    def first_problem(self) -> str | None:
        return self.problems[0] if self.problems else None

    def to_json(self) -> dict[str, Any]:
        return {"path": self.path, "ok": self.ok, "messages_checked": self.messages_checked,
                "problems": self.problems, "gaps": [g.model_dump() for g in self.gaps], "notes": self.notes}


def check_log(path: str | os.PathLike[str], max_problems: int = 20) -> CheckResult:
    """Structure (footer, index, CRCs) and every message against its event model and schema name; and what
    a recovered file records it lacks (its gaps, where a cut file was complete up to)."""
    # salvage: a damaged chunk is named once below, and the messages of every other chunk are still checked
    reader = LogReader(path, salvage=True)
    result = CheckResult(str(path), ok=True, messages_checked=0)
    scan = reader._scan if reader._scan is not None else scan_records(Path(path))  # one scan, not two
    if reader.recovered:
        result.problems.append(f"file is unfinished (no footer/index): {reader.stopped_by()}; "
                               f"run `llm-mars log recover {path} FIXED.mcap`")
    elif scan.stopped_by is not None:
        result.problems.append(f"structure: {scan.stopped_by}")
    result.problems.extend(f"structure: {d}" for d in scan.damaged)
    if scan.damaged and not reader.recovered:
        result.problems[-1] += f"; `llm-mars log recover {path} FIXED.mcap` keeps every other chunk"
    try:
        result.gaps = reader.recorded_gaps()
        complete = None if reader.recovered else reader.complete_until_ns()
    except CorruptLogError as e:
        result.problems.append(e.problem)
        complete = None
    for gap in result.gaps:
        result.notes.append(f"gap recorded by log recover: {gap.describe()}")
    if complete is not None:
        result.notes.append(f"recovered from a cut file: every topic is complete up to {complete / 1e9:.3f} s")
    try:
        for index, raw in enumerate(reader.raw_messages()):
            result.messages_checked += 1
            where = f"message #{index} on {raw.topic} at t={raw.log_time_ns} ns"
            try:
                event_type, _ = type_for_topic(raw.topic)
            except UnknownTopicError as e:
                result.problems.append(f"{where}: {e}")
                continue
            if raw.schema_name != event_type.SCHEMA:
                result.problems.append(f"{where}: schema {raw.schema_name!r}, expected {event_type.SCHEMA!r}")
            try:
                event = decode(raw.topic, raw.data)
            except DecodeError as e:
                result.problems.append(f"{where}: {e}")
                continue
            if event.stamp_ns() != raw.log_time_ns:
                result.problems.append(f"{where}: log time differs from the event's time {event.stamp_ns()} ns")
            if len(result.problems) >= max_problems:
                break
    except CorruptLogError as e:  # a damaged chunk read through the index (the scan above named it too)
        result.problems.append(e.problem)
    result.ok = not result.problems
    return result
