"""``log info`` and ``log check``: what a log holds, and whether every message is sound."""
from __future__ import annotations

import os
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from ..msgs.registry import UnknownTopicError, type_for_topic
from .codec import DecodeError, decode
from .errors import CorruptLogError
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

    def to_json(self) -> dict[str, Any]:
        return asdict(self)

    @property
    def duration_s(self) -> float:
        if self.start_ns is None or self.end_ns is None:
            return 0.0
        return (self.end_ns - self.start_ns) / 1e9


def log_info(path: str | os.PathLike[str]) -> LogInfo:
    reader = LogReader(path)
    counts: dict[str, list[Any]] = {}
    start = end = None
    n = 0
    for raw in reader.raw_messages():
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
    )


@dataclass
class CheckResult:
    path: str
    ok: bool
    messages_checked: int
    problems: list[str] = field(default_factory=list)

    @property
    def first_problem(self) -> str | None:
        return self.problems[0] if self.problems else None


def check_log(path: str | os.PathLike[str], max_problems: int = 20) -> CheckResult:
    """Structure (footer, index, CRCs) and every message against its event model and schema name."""
    reader = LogReader(path)
    result = CheckResult(str(path), ok=True, messages_checked=0)
    scan = reader._scan if reader._scan is not None else scan_records(Path(path))  # one scan, not two
    if reader.recovered:
        result.problems.append(f"file is unfinished (no footer/index): {reader.stopped_by()}; "
                               "run `llm-mars log recover`")
    elif scan.stopped_by is not None:
        result.problems.append(f"structure: {scan.stopped_by}")
    result.problems.extend(f"structure: {d}" for d in scan.damaged)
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
