"""Rewrite a crashed (unfinished) or damaged log as a valid, indexed MCAP file.

What could not be kept is written into the new file, so that it never reads as whole: a cut file's
``recovered`` metadata says up to when every topic is complete, and each damaged chunk skipped is a
``gap`` metadata record (gaps.LogGap: its topics, its time range, how many messages and bytes).
MCAP metadata rather than a message on a topic: a gap is about the file, not an event of the match,
so the timeline every consumer folds stays the one the match logged, and any MCAP reader lists it.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mcap.writer import CompressionType, Writer

from .codec import PROFILE, encode_metadata
from .gaps import LogGap
from .reader import GAP_METADATA, RECOVERED_METADATA, LogReader, scan_records
from .writer import LIBRARY


@dataclass(frozen=True)
class RecoverReport:
    source: str
    output: str
    was_finished: bool
    messages_kept: int
    channels: int
    last_log_time_ns: int | None
    stopped_by: str | None  # what ended the scan of the source, if it ended early
    damaged_chunks: tuple[str, ...] = ()  # chunks of the source that were skipped (bad CRC or compression)
    gaps: tuple[LogGap, ...] = ()  # what they held, as recorded in the output (one `gap` metadata record each)
    chunks_by_index: int = 0  # chunks past a damaged record, read where the source's summary says they are

    def summary_line(self) -> str:
        last = f"{self.last_log_time_ns / 1e9:.3f} s" if self.last_log_time_ns is not None else "none"
        state = "finished file, copied" if self.was_finished else "unfinished file, recovered"
        if self.damaged_chunks:
            state = ("finished" if self.was_finished else "unfinished") + \
                f" file with {len(self.damaged_chunks)} damaged chunk(s) skipped, recovered"
        elif self.was_finished and self.stopped_by is not None and self.chunks_by_index:
            state = "finished file with a damaged record, its chunks read through the file's index, recovered"
        elif self.was_finished and self.stopped_by is not None:
            state = "finished file cut short by a damaged record, recovered"
        line = f"{state}: kept {self.messages_kept} messages on {self.channels} channels, last at {last}"
        if self.was_finished and self.stopped_by is not None:
            line += f"; reading stopped at {self.stopped_by}"
        for gap in self.gaps:
            line += f"\n  gap recorded: {gap.describe()}"
        return line

    def to_json(self) -> dict[str, Any]:
        return {**self.__dict__, "gaps": [g.model_dump() for g in self.gaps]}


def recover_log(source: str | os.PathLike[str], output: str | os.PathLike[str]) -> RecoverReport:
    """Keep every message of every closed chunk of ``source`` and write them, indexed, to ``output``."""
    reader = LogReader(source)  # raises a clear LogError for missing, empty and foreign files
    scan = scan_records(Path(source))
    out = Path(output)
    if out.resolve() == Path(source).resolve():
        raise ValueError(f"{output}: recover writes a new file; give an output path other than the input")
    if out.is_dir():
        raise ValueError(f"{output}: is a directory; give the path of the file to write")
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "wb") as f:
        writer = Writer(f, compression=CompressionType.ZSTD)
        writer.start(profile=PROFILE, library=LIBRARY)
        schema_ids: dict[int, int] = {}
        channel_ids: dict[int, int] = {}
        for old_id, schema in scan.schemas.items():
            schema_ids[old_id] = writer.register_schema(schema.name, schema.encoding, schema.data)
        for old_id, channel in scan.channels.items():
            channel_ids[old_id] = writer.register_channel(
                channel.topic, channel.message_encoding, schema_ids.get(channel.schema_id, 0), dict(channel.metadata)
            )
        last: int | None = None
        for m in scan.messages:
            writer.add_message(channel_ids[m.channel_id], m.log_time, m.data, m.publish_time, m.sequence)
            last = m.log_time if last is None else max(last, m.log_time)
        for meta in scan.metadata:  # a recovered source's own gap records are kept with the rest
            writer.add_metadata(meta.name, dict(meta.metadata))
        for gap in scan.gaps:
            writer.add_metadata(GAP_METADATA, encode_metadata(gap))
        if reader.recovered and scan.complete_until_ns is not None:
            # The rewritten file is whole, but what it holds past this time is not (some topics' chunks were
            # lost with the cut): readers that need every topic (replay) stop here, as on the cut file.
            writer.add_metadata(RECOVERED_METADATA, {"complete_until_ns": str(scan.complete_until_ns),
                                                     "stopped_by": scan.stopped_by or ""})
        writer.finish()
    return RecoverReport(
        source=str(source),
        output=str(output),
        was_finished=not reader.recovered,
        messages_kept=len(scan.messages),
        channels=len(scan.channels),
        last_log_time_ns=last,
        stopped_by=scan.stopped_by,
        damaged_chunks=tuple(scan.damaged),
        gaps=tuple(scan.gaps),
        chunks_by_index=scan.by_index,
    )
