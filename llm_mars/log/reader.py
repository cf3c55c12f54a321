"""Read typed events back from an MCAP log.

A finished file is read through its index. A file whose writer never finished
(a crash, a cut copy) has no footer, and mcap's seeking reader yields nothing
there; then the reader falls back to scanning records from the start and keeps
every message of every chunk that was closed, and says so (``recovered``).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Iterable, Iterator

from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Message, Metadata, Schema
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap.summary import Summary

from ..msgs.registry import UnknownTopicError, type_for_topic
from ..msgs.run import RunStarted
from .codec import DecodeError, decode
from .errors import CorruptLogError, EmptyLogError, LogNotFoundError, NotALogError
from .record import Record
from .writer import being_written, chunk_group

if TYPE_CHECKING:
    from .bulk import RawBatch

MCAP_MAGIC = b"\x89MCAP0\r\n"
RECOVERED_METADATA = "recovered"  # written by `log recover` into the file it makes of a cut one


@dataclass(frozen=True)
class RawMessage:
    topic: str
    schema_name: str
    log_time_ns: int
    data: bytes
    sequence: int = 0  # the write order (LogWriter), by which chunk groups' messages of equal time merge


@dataclass
class _Scan:
    """What a record-by-record scan of an unfinished file got back."""

    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    metadata: list[Metadata] = field(default_factory=list)
    stopped_by: str | None = None  # why the scan ended early
    damaged: list[str] = field(default_factory=list)  # chunks skipped: their CRC or compression is broken
    last_chunk_end_ns: dict[int, int] = field(default_factory=dict)  # chunk group -> its last whole chunk's end

    @property
    def complete_until_ns(self) -> int | None:
        """The log time up to which (inclusive) every chunk group's messages are all here.

        LogWriter closes each group's chunk at every second of simulation time, group after
        group, so a cut file loses each group's open chunk and the chunks after the cut: the
        groups' last chunks end at different times (a cut between a second's chunk of events
        and its chunk of camera frames keeps that second's detections, not their frames). Up
        to the earliest of their ends, nothing is missing."""
        return min(self.last_chunk_end_ns.values()) if self.last_chunk_end_ns else None


def _check_file(path: Path) -> None:
    if not path.exists():
        raise LogNotFoundError(str(path), "no such file")
    if path.is_dir():
        raise NotALogError(str(path), "is a directory, not an MCAP log")
    size = path.stat().st_size
    if size == 0:
        raise EmptyLogError(str(path), "empty file (0 bytes), not an MCAP log")
    with open(path, "rb") as f:
        head = f.read(len(MCAP_MAGIC))
    if head != MCAP_MAGIC:
        raise NotALogError(str(path), f"not an MCAP file (starts with {head[:8]!r}, expected the MCAP magic)")


def _has_footer(path: Path) -> bool:
    with open(path, "rb") as f:
        f.seek(0, os.SEEK_END)
        if f.tell() < 2 * len(MCAP_MAGIC):
            return False
        f.seek(-len(MCAP_MAGIC), os.SEEK_END)
        return f.read(len(MCAP_MAGIC)) == MCAP_MAGIC


def scan_records(path: Path) -> _Scan:
    """Read records from the start until the file ends or stops making sense.

    A chunk whose bytes are damaged (CRC mismatch, broken compression) but whose record
    framing is intact is skipped and listed in ``damaged``; the scan goes on with the next
    record, so one bad chunk does not cost every later second of the match.
    """
    scan = _Scan()
    with open(path, "rb") as f:
        try:
            reader = StreamReader(f, emit_chunks=True, validate_crcs=True, record_size_limit=1 << 30)
            for outer in reader.records:
                if isinstance(outer, Chunk):
                    try:
                        inner = breakup_chunk(outer, validate_crc=True)
                    except Exception as e:  # CRCValidationError, zstd/lz4 errors, a cut inner record
                        scan.damaged.append(f"chunk of messages at {outer.message_start_time / 1e9:.3f}.."
                                            f"{outer.message_end_time / 1e9:.3f} s is damaged ({_describe(e)}); "
                                            "skipped")
                        continue
                else:
                    inner = [outer]
                group = None
                for record in inner:
                    if isinstance(record, Schema):
                        scan.schemas[record.id] = record
                    elif isinstance(record, Channel):
                        scan.channels[record.id] = record
                    elif isinstance(record, Message):
                        if record.channel_id in scan.channels:
                            scan.messages.append(record)
                            if group is None:
                                group = chunk_group(scan.channels[record.channel_id].topic)
                    elif isinstance(record, Metadata):
                        scan.metadata.append(record)
                if group is not None:  # a chunk of messages (of one group: LogWriter never mixes them)
                    end = outer.message_end_time
                    scan.last_chunk_end_ns[group] = max(scan.last_chunk_end_ns.get(group, end), end)
        except Exception as e:  # a cut file ends in any of struct.error, EndOfFile, McapError...
            scan.stopped_by = _describe(e)
    return scan


def _describe(e: Exception) -> str:
    return f"{type(e).__name__}: {e}" if str(e) else type(e).__name__


class LogReader:
    """A log on disk. ``recovered`` is True when the file was not finished and was scanned instead;
    ``being_written`` when that is because a writer is still at it (a match in progress)."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        _check_file(self.path)
        self.recovered = not _has_footer(self.path)
        # Unfinished because a match is still writing it (its writer holds the lock), not because it died.
        self.being_written = self.recovered and being_written(self.path)
        self._scan: _Scan | None = None
        self.summary: Summary | None = None  # a finished file's summary (read once: every read uses it)
        if not self.recovered:
            try:
                with open(self.path, "rb") as f:
                    self.summary = make_reader(f).get_summary()
            except Exception:
                self.recovered = True
        if self.recovered:
            self._scan = scan_records(self.path)
            if not self._scan.messages and not self._scan.channels:
                raise CorruptLogError(
                    str(self.path), f"unfinished MCAP file with no complete chunk ({self._scan.stopped_by})"
                )

    # -- raw access (recover and check use it) ---------------------------------------------
    def raw_messages(self, topics: Iterable[str] | None = None) -> Iterator[RawMessage]:
        """Messages undecoded: in log-time order (equal times in write order) where the fast scan reads the
        file, else in file order (``in_order`` sorts them)."""
        wanted = set(topics) if topics is not None else None
        if self._scan is not None:
            for m in self._scan.messages:
                ch = self._scan.channels[m.channel_id]
                if wanted is None or ch.topic in wanted:
                    schema = self._scan.schemas.get(ch.schema_id)
                    yield RawMessage(ch.topic, schema.name if schema else "", m.log_time, m.data, m.sequence)
            return
        batch = self._fast_scan(wanted)
        if batch is not None:
            schema_of = batch.schema_of or {}
            for topic, t, data in zip(batch.topics, batch.log_times_ns, batch.data):
                yield RawMessage(topic, schema_of.get(topic, ""), t, data)
            return
        yield from self._mcap_messages(wanted)

    def _fast_scan(self, wanted: set[str] | None, ordered: bool = True) -> RawBatch | None:
        from .bulk import _fast_scan

        # Chunks walked with struct (CRCs checked): mcap's reader builds an object per record of every
        # topic, ~8x slower, and a QA context or a consumer reads a few topics of a 27 MB log.
        return _fast_scan(self.path, wanted, self.summary, ordered)

    def _mcap_messages(self, wanted: set[str] | None) -> Iterator[RawMessage]:
        with open(self.path, "rb") as f:
            try:
                # CRCs checked: a damaged chunk is an error here, not garbage handed to the decoder.
                for schema, channel, message in make_reader(f, validate_crcs=True).iter_messages(
                    topics=list(wanted) if wanted is not None else None, log_time_order=False
                ):
                    yield RawMessage(channel.topic, schema.name if schema else "", message.log_time, message.data,
                                     message.sequence)
            except Exception as e:
                raise CorruptLogError(str(self.path), f"damaged chunk ({_describe(e)}); `llm-mars log recover` "
                                      "keeps every other chunk") from None

    def metadata(self) -> dict[str, dict[str, str]]:
        if self._scan is not None:
            return {m.name: dict(m.metadata) for m in self._scan.metadata}
        with open(self.path, "rb") as f:
            return {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}

    def stopped_by(self) -> str | None:
        return self._scan.stopped_by if self._scan is not None else None

    def last_log_time_ns(self) -> int | None:
        """The log time of the file's last message (None: it has none)."""
        if self._scan is not None:
            return max((m.log_time for m in self._scan.messages), default=None)
        stats = self.summary.statistics if self.summary is not None else None
        return stats.message_end_time if stats is not None and stats.message_count else None

    def complete_until_ns(self) -> int | None:
        """For a cut file, the log time up to which no message is missing (``_Scan``); for the file `log
        recover` made of one, the same time, from its metadata; None for a file that was finished whole."""
        if self._scan is not None:
            return self._scan.complete_until_ns
        recovered = self.metadata().get(RECOVERED_METADATA)
        return int(recovered["complete_until_ns"]) if recovered and "complete_until_ns" in recovered else None

    # -- typed access -------------------------------------------------------------------------
    def records(
        self,
        topics: Iterable[str] | None = None,
        start_ns: int | None = None,
        end_ns: int | None = None,
        keep: Callable[[str, int], bool] | None = None,
    ) -> list[Record]:
        """Typed events in log-time order (ties in write order), filtered by topic and [start, end), and by
        ``keep(topic, log_time_ns)`` (asked in write order, before a message is decoded)."""
        out: list[Record] = []
        batch = self.in_order(topics)
        for topic, t, data in zip(batch.topics, batch.log_times_ns, batch.data):
            if start_ns is not None and t < start_ns:
                continue
            if end_ns is not None and t >= end_ns:
                continue
            if keep is not None and not keep(topic, t):
                continue
            try:
                out.append(Record(topic, t, decode(topic, data)))
            except DecodeError as e:
                raise CorruptLogError(str(self.path), f"message at t={t} ns: {e}") from None
        return out

    def in_order(self, topics: Iterable[str] | None = None, ordered: bool = True) -> RawBatch:
        """The messages (of ``topics``), undecoded, in log-time order, equal times in write order: chunk
        groups (camera frames, scans) interleave in the file, and messages carry their write order.
        ``ordered=False``: a finished file's in file order, for a reader to which order means nothing."""
        from .bulk import RawBatch, write_order

        wanted = set(topics) if topics is not None else None
        if self._scan is None:
            batch = self._fast_scan(wanted, ordered)
            if batch is not None:
                return batch
        raws = list(self.raw_messages(wanted) if self._scan is not None else self._mcap_messages(wanted))
        order = write_order([r.log_time_ns for r in raws], [r.sequence for r in raws])
        if order is not None:
            raws = [raws[i] for i in order]
        return RawBatch([r.topic for r in raws], [r.log_time_ns for r in raws], [r.data for r in raws],
                        recovered=self.recovered)

    def run(self) -> RunStarted | None:
        """The run's RunStarted event, if the log has one."""
        for record in self.records(topics=[RunStarted.TOPIC]):
            assert isinstance(record.event, RunStarted)
            return record.event
        return None

    def topics(self) -> list[str]:
        seen: dict[str, None] = {}
        for raw in self.raw_messages():
            seen.setdefault(raw.topic, None)
        return list(seen)


def read_records(
    path: str | os.PathLike[str],
    topics: Iterable[str] | None = None,
    start_ns: int | None = None,
    end_ns: int | None = None,
) -> list[Record]:
    return LogReader(path).records(topics, start_ns, end_ns)


def known_topic(topic: str) -> bool:
    try:
        type_for_topic(topic)
        return True
    except UnknownTopicError:
        return False
