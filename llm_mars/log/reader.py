"""Read typed events back from an MCAP log.

A finished file is read through its index. A file whose writer never finished
(a crash, a cut copy) has no footer, and mcap's seeking reader yields nothing
there; then the reader falls back to scanning records from the start and keeps
every message of every chunk that was closed, and says so (``recovered``).
"""
from __future__ import annotations

import io
import os
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, BinaryIO, Callable, Iterable, Iterator

from mcap.data_stream import ReadDataStream
from mcap.exceptions import EndOfFile
from mcap.opcode import Opcode
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Message, MessageIndex, Metadata, Schema
from mcap.stream_reader import CRCValidationError, StreamReader, breakup_chunk
from mcap.summary import Summary

from ..msgs.run import RunStarted
from ..record import Record
from .codec import DecodeError, decode, decode_metadata
from .errors import CorruptLogError, EmptyLogError, LogNotFoundError, NotALogError
from .gaps import LogGap
from .writer import being_written, chunk_group

if TYPE_CHECKING:
    from .bulk import RawBatch

MCAP_MAGIC = b"\x89MCAP0\r\n"
RECOVERED_METADATA = "recovered"  # written by `log recover` into the file it makes of a cut one
GAP_METADATA = LogGap.NAME  # one per chunk `log recover` skipped, in the file it writes (gaps.LogGap)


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
    ran_out: bool = False  # it ended because the bytes did (a record cut by the end of the file)
    gaps: list[LogGap] = field(default_factory=list)  # chunks skipped: their CRC or compression is broken
    last_chunk_end_ns: dict[int, int] = field(default_factory=dict)  # chunk group -> its last whole chunk's end
    by_index: int = 0  # chunks past where the scan stopped, read where the file's summary says they are

    @property
    def damaged(self) -> list[str]:
        """The chunks skipped, one line each."""
        return [f"chunk of messages at {g.span()} is damaged ({g.reason}); skipped: "
                f"{g.messages if g.messages is not None else 'an unknown number of'} messages on "
                f"{len(g.topics) or 'unknown'} topics, {g.bytes} bytes at byte {g.offset}" for g in self.gaps]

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
    if head != MCAP_MAGIC and size < len(MCAP_MAGIC) and MCAP_MAGIC.startswith(head):
        raise CorruptLogError(str(path), f"cut short: the file is {size} bytes, not even the MCAP magic it "
                                         "starts with; no complete chunk, nothing to read or recover")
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
    seen: set[int] = set()  # where the chunks read (or found damaged) start
    lost: list[tuple[Chunk, int, str, dict[int, int]]] = []  # damaged: chunk, offset, why, channel -> messages
    pending: dict[int, int] | None = None  # the last damaged chunk's counts, while its message index follows
    orphans: list[Message] = []  # messages on channels not (yet) known
    with open(path, "rb") as f:
        try:
            reader = StreamReader(f, emit_chunks=True, validate_crcs=True, record_size_limit=1 << 30)
            for outer in reader.records:
                if isinstance(outer, MessageIndex):  # after its chunk: of a damaged one, what it held
                    if pending is not None:
                        pending[outer.channel_id] = len(outer.records)
                    continue
                pending = None
                if isinstance(outer, Chunk):
                    offset = _record_start(reader, outer)
                    seen.add(offset)
                    try:
                        inner = breakup_chunk(outer, validate_crc=True)
                    except Exception as e:  # CRCValidationError, zstd/lz4 errors, a cut inner record
                        pending = {}
                        lost.append((outer, offset, _damage(e), pending))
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
                        else:  # its channel record was in a chunk that did not read: the summary may have it
                            orphans.append(record)
                    elif isinstance(record, Metadata):
                        scan.metadata.append(record)
                if group is not None:  # a chunk of messages (of one group: LogWriter never mixes them)
                    end = outer.message_end_time
                    scan.last_chunk_end_ns[group] = max(scan.last_chunk_end_ns.get(group, end), end)
        except Exception as e:  # a cut file ends in any of struct.error, EndOfFile, McapError...
            scan.stopped_by = _describe(e)
            scan.ran_out = isinstance(e, (EndOfFile, struct.error))
        if scan.stopped_by is not None and _has_footer(path):
            _read_the_rest(f, scan, seen)
    scan.messages.extend(m for m in orphans if m.channel_id in scan.channels)
    topic_of = {cid: ch.topic for cid, ch in scan.channels.items()}  # the summary's channels included
    for chunk, offset, reason, counts in lost:
        scan.gaps.append(LogGap(
            start_ns=chunk.message_start_time, end_ns=chunk.message_end_time,
            topics=sorted({topic_of[c] for c in counts if c in topic_of}),
            channel_ids=sorted(c for c in counts if c not in topic_of),
            messages=sum(counts.values()) if counts else None, bytes=_chunk_size(chunk), offset=offset,
            reason=reason))
    scan.gaps.sort(key=lambda g: (g.start_ns, g.offset))
    return scan


def _chunk_size(chunk: Chunk) -> int:
    """The chunk record's size in the file: opcode and length, then its fields."""
    return 9 + 8 + 8 + 8 + 4 + 4 + len(chunk.compression.encode()) + 8 + len(chunk.data)


def _record_start(reader: StreamReader, chunk: Chunk) -> int:
    """Where the chunk the stream reader just read starts in the file (it counts the bytes it read)."""
    stream = getattr(reader, "_stream", None)
    count = getattr(stream, "count", None)
    return count - _chunk_size(chunk) if isinstance(count, int) else -1


def _read_the_rest(f: BinaryIO, scan: _Scan, seen: set[int]) -> None:
    """A finished file whose records stopped making sense part way (a damaged record's length): its
    summary, if it reads, says where every chunk is. The chunks the scan did not reach are read there,
    and those that do not read become gaps."""
    from .bulk import gap_of_chunk

    try:
        f.seek(0)
        summary = make_reader(f).get_summary()
    except Exception:
        return
    if summary is None:
        return
    for cid, schema in summary.schemas.items():
        scan.schemas.setdefault(cid, schema)
    for cid, channel in summary.channels.items():
        scan.channels.setdefault(cid, channel)
    topic_of = {cid: ch.topic for cid, ch in scan.channels.items()}
    for index in sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset):
        if index.chunk_start_offset in seen:
            continue
        f.seek(index.chunk_start_offset)
        body = f.read(index.chunk_length)
        try:
            if len(body) < index.chunk_length or body[0] != Opcode.CHUNK:
                raise ValueError("no chunk record where the chunk index says")
            # Its fields after the opcode and length (the index knows the length: a damaged one does not
            # matter); the CRC of what they decompress to says whether the chunk is sound.
            chunk = Chunk.read(ReadDataStream(io.BytesIO(body[9:])))
            inner = breakup_chunk(chunk, validate_crc=True)
        except Exception as e:
            scan.gaps.append(gap_of_chunk(f, index, topic_of, _damage(e)))
            continue
        scan.by_index += 1
        group = None
        for record in inner:
            if isinstance(record, Message) and record.channel_id in scan.channels:
                scan.messages.append(record)
                group = chunk_group(scan.channels[record.channel_id].topic) if group is None else group
        if group is not None:
            scan.last_chunk_end_ns[group] = max(scan.last_chunk_end_ns.get(group, index.message_end_time),
                                                index.message_end_time)
    try:
        f.seek(0)
        indexed = list(make_reader(f).iter_metadata())
    except Exception:  # a damaged metadata record: those the scan read are kept
        return
    have = [(m.name, m.metadata) for m in scan.metadata]
    scan.metadata.extend(m for m in indexed if (m.name, m.metadata) not in have)


def _nothing_readable(path: Path, scan: _Scan, in_progress: bool) -> str:
    """Why an unfinished file holds nothing: a match just started, a file cut before its first chunk
    closed, or bytes after the magic that are no MCAP records."""
    if in_progress:
        return ("still being written and no complete chunk yet (a match closes its first after one second "
                "of play); try again in a moment")
    if scan.ran_out:
        return (f"cut short: the file ends at byte {path.stat().st_size} with no complete chunk, so it holds no "
                "messages (`llm-mars log recover` keeps only complete chunks: nothing to recover)")
    return (f"not a readable MCAP log: no complete chunk, and its records stop making sense near the start "
            f"({scan.stopped_by})")


def _damage(e: Exception) -> str:
    """Why a chunk did not read, worded as the fast scan words it (bulk.py)."""
    return "CRC mismatch" if isinstance(e, CRCValidationError) else _describe(e)


def _describe(e: Exception) -> str:
    return f"{type(e).__name__}: {e}" if str(e) else type(e).__name__


class LogReader:
    """A log on disk. ``recovered`` is True when the file was not finished and was scanned instead;
    ``being_written`` when that is because a writer is still at it (a match in progress).

    A finished file with a damaged chunk raises DamagedChunkError where a read meets that chunk, unless
    read with ``salvage=True``: then the chunk is skipped and its gap kept (``damaged``, ``gaps``), as
    `log info` and the SQL index read it. `log recover` writes the gaps it skipped into the file it
    makes; ``gaps`` returns those too."""

    def __init__(self, path: str | os.PathLike[str], *, salvage: bool = False) -> None:
        self.path = Path(path)
        _check_file(self.path)
        self.recovered = not _has_footer(self.path)
        # Unfinished because a match is still writing it (its writer holds the lock), not because it died.
        self.being_written = self.recovered and being_written(self.path)
        self.salvage = salvage
        self._damaged: dict[int, LogGap] = {}  # chunks of this file that did not read (salvage): offset -> gap
        self._scan: _Scan | None = None
        self._metadata: list[Metadata] | None = None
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
                raise CorruptLogError(str(self.path), _nothing_readable(self.path, self._scan, self.being_written))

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
        if self._scan is not None:  # salvage: the file is read record by record now
            yield from self.raw_messages(wanted)
            return
        yield from self._mcap_messages(wanted)

    def _fast_scan(self, wanted: set[str] | None, ordered: bool = True) -> RawBatch | None:
        from .bulk import _fast_scan

        # Chunks walked with struct (CRCs checked): mcap's reader builds an object per record of every
        # topic, and a QA context or a consumer reads a few topics of a log that camera frames fill.
        batch = _fast_scan(self.path, wanted, self.summary, ordered, self._damaged if self.salvage else None)
        if batch is None and self.salvage:
            # A layout the fast scan does not take: salvage by scanning records (it skips damaged chunks).
            self._scan = scan_records(self.path)
        return batch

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
                raise CorruptLogError(str(self.path), f"damaged chunk ({_describe(e)}); `llm-mars log recover "
                                      f"{self.path} FIXED.mcap` keeps every other chunk") from None

    def _metadata_records(self) -> list[Metadata]:
        if self._scan is not None:
            return list(self._scan.metadata)
        if self._metadata is None:  # read once: the notes of ask and replay each look at it
            with open(self.path, "rb") as f:
                try:
                    self._metadata = list(make_reader(f).iter_metadata())
                except Exception as e:  # a damaged metadata record or index
                    raise CorruptLogError(str(self.path), f"damaged metadata ({_describe(e)})") from None
        return self._metadata

    def metadata(self) -> dict[str, dict[str, str]]:
        """Metadata records by name; the gap records (several, one name) are ``gaps``."""
        return {m.name: dict(m.metadata) for m in self._metadata_records() if m.name != GAP_METADATA}

    @property
    def damaged(self) -> tuple[LogGap, ...]:
        """Chunks of this very file that did not read (so far: a salvage read finds them as it goes)."""
        found = list(self._scan.gaps) if self._scan is not None else list(self._damaged.values())
        return tuple(sorted(found, key=lambda g: (g.start_ns, g.offset)))

    def recorded_gaps(self) -> tuple[LogGap, ...]:
        """The gaps recorded in the file: what `log recover` skipped when it wrote it."""
        out = []
        for m in self._metadata_records():
            if m.name == GAP_METADATA:
                try:
                    out.append(decode_metadata(LogGap, dict(m.metadata), f"{self.path}: metadata {m.name!r}"))
                except DecodeError as e:
                    raise CorruptLogError(str(self.path), str(e).split(": ", 1)[-1]) from None
        return tuple(sorted(out, key=lambda g: (g.start_ns, g.offset)))

    def gaps(self) -> tuple[LogGap, ...]:
        """Every stretch the log lacks: the gaps recorded in it, and the damaged chunks found in it."""
        return tuple(sorted((*self.recorded_gaps(), *self.damaged), key=lambda g: (g.start_ns, g.offset)))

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
        if self._scan is not None and self.recovered:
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
