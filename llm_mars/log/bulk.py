"""Bulk, undecoded read of a log's messages for indexing.

Indexing hands message JSON to DuckDB as it is, so it needs topic, log time and
bytes only. mcap's Python reader builds an object per record (about 120k
messages/s here); reading each chunk once and walking its records with
``struct`` is about 8x faster, which is what keeps indexing 100 match logs
within its budget. This reads finished, indexed files only; anything else
(an unfinished log, an unexpected layout) goes through ``LogReader``, which
recovers what can be recovered. Nothing here decodes an event: typed access
stays in ``llm_mars.log``.
"""
from __future__ import annotations

import operator
import os
import struct
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from mcap.reader import make_reader
from mcap.records import ChunkIndex
from mcap.summary import Summary

from .errors import DamagedChunkError
from .gaps import LogGap
from .reader import LogReader

_OP_MESSAGE = 0x05
_OP_MESSAGE_INDEX = 0x07
_U16 = struct.Struct("<H").unpack_from
_U64 = struct.Struct("<Q").unpack_from
_U32 = struct.Struct("<I").unpack_from
_MSG_HEAD = struct.Struct("<HIQQ").unpack_from  # channel id, sequence, log time, publish time
_MSG_HEAD_SIZE = 2 + 4 + 8 + 8


@dataclass
class RawBatch:
    """A log's messages in log-time order (equal times in write order) unless read unordered, as parallel
    lists."""

    topics: list[str]  # per message
    log_times_ns: list[int]
    data: list[bytes]
    recovered: bool  # read by LogReader's scan of an unfinished file
    schema_of: dict[str, str] | None = None  # topic -> schema name (the fast scan fills it)


def write_order(times: list[int], sequences: list[int]) -> list[int] | None:
    """The permutation that puts messages read chunk by chunk in log-time order, equal times in write order
    (``sequence``; 0 in logs from before chunk groups, whose file order is the write order); None where
    they already are (sorting is stable, so file order breaks the remaining ties)."""
    keys = [t << 32 | s for t, s in zip(times, sequences)]  # one int per message: compared in C
    if not any(map(operator.gt, keys, keys[1:])):
        return None
    return sorted(range(len(keys)), key=keys.__getitem__)


def _decompress(compression: str, data: bytes, size: int) -> bytes:
    if compression == "":
        return data
    if compression == "zstd":
        import zstandard

        return zstandard.ZstdDecompressor().decompress(data, max_output_size=size)
    if compression == "lz4":
        import lz4.frame

        return lz4.frame.decompress(data)
    raise ValueError(f"unknown chunk compression {compression!r}")


def _fast_scan(path: Path, wanted: set[str] | None = None, summary: Summary | None = None,
               ordered: bool = True, damaged: dict[int, LogGap] | None = None) -> RawBatch | None:
    """Read the chunks through the summary's chunk index, keeping the messages of the ``wanted`` topics
    (None: all); None where the file does not allow it. ``summary``: the file's, if already read.
    A chunk holding none of them is skipped. ``ordered=False``: in file order (chunk groups one after
    another), for a reader to which order means nothing. A damaged chunk raises DamagedChunkError, or,
    given ``damaged``, is put there (its offset -> the gap it leaves) and the other chunks are read."""
    with open(path, "rb") as f:
        if summary is None:
            try:
                summary = make_reader(f).get_summary()
            except Exception:
                return None
        if summary is None or not summary.chunk_indexes:
            return None
        channel_topic = {cid: ch.topic for cid, ch in summary.channels.items()}
        schema_of = {ch.topic: (summary.schemas[ch.schema_id].name if ch.schema_id in summary.schemas else "")
                     for ch in summary.channels.values()}
        keep = {cid for cid, t in channel_topic.items() if wanted is None or t in wanted}
        if not keep:
            return RawBatch([], [], [], recovered=False, schema_of=schema_of)
        # A few topics of many (a QA context, one consumer): the chunk's message index says where their
        # messages are, so the other ~80% of the records are never walked.
        by_index = len(keep) < len(channel_topic)
        topics: list[str] = []
        times: list[int] = []
        sequences: list[int] = []
        data: list[bytes] = []
        for index in sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset):
            if by_index and index.message_index_offsets and not keep & index.message_index_offsets.keys():
                continue  # a chunk of none of the wanted channels (camera frames, scans): never decompressed
            indexed = by_index and bool(index.message_index_offsets)
            f.seek(index.chunk_start_offset)
            body = f.read(index.chunk_length + (index.message_index_length if indexed else 0))
            if len(body) < index.chunk_length:
                return None
            try:
                buf = _chunk_records(path, index.chunk_start_offset, body)
            except DamagedChunkError as e:
                if damaged is None:
                    raise
                damaged[index.chunk_start_offset] = gap_of_chunk(f, index, channel_topic, e.reason)
                continue
            if indexed:
                offsets = _wanted_offsets(body, index, keep)
                if offsets is None:
                    return None
                for offset in offsets:
                    length = _U64(buf, offset + 1)[0]
                    content = offset + 9
                    channel_id, sequence, log_time, _ = _MSG_HEAD(buf, content)
                    topics.append(channel_topic[channel_id])
                    times.append(log_time)
                    sequences.append(sequence)
                    data.append(buf[content + _MSG_HEAD_SIZE : content + length])
                continue
            pos, end = 0, len(buf)
            while pos < end:
                length = _U64(buf, pos + 1)[0]
                content = pos + 9
                if buf[pos] == _OP_MESSAGE:
                    channel_id, sequence, log_time, _ = _MSG_HEAD(buf, content)
                    if channel_id in keep:
                        topics.append(channel_topic[channel_id])
                        times.append(log_time)
                        sequences.append(sequence)
                        data.append(buf[content + _MSG_HEAD_SIZE : content + length])
                    elif channel_id not in channel_topic:
                        return None
                pos = content + length
    order = write_order(times, sequences) if ordered else None
    if order is not None:
        topics, times, data = [topics[i] for i in order], [times[i] for i in order], [data[i] for i in order]
    return RawBatch(topics, times, data, recovered=False, schema_of=schema_of)


def _chunk_records(path: Path, offset: int, body: bytes) -> bytes:
    """The decompressed records of the chunk record at the start of ``body`` (CRC checked)."""
    # Chunk record: opcode u8, length u64, then message start/end u64, uncompressed size u64,
    # uncompressed crc u32, compression (u32 length + utf-8), records (u64 length + bytes).
    base = 9
    size = _U64(body, base + 16)[0]
    crc = _U32(body, base + 24)[0]
    name_len = _U32(body, base + 28)[0]
    compression = body[base + 32 : base + 32 + name_len].decode(errors="replace")
    records_len = _U64(body, base + 32 + name_len)[0]
    start = base + 40 + name_len
    try:
        buf = _decompress(compression, body[start : start + records_len], size)
    except Exception as e:  # zstd/lz4 errors on damaged bytes
        raise DamagedChunkError(str(path), offset, f"{type(e).__name__}: {e}" if str(e) else type(e).__name__) \
            from None
    if crc != 0 and zlib.crc32(buf) != crc:
        # The index path of LogReader checks CRCs too: garbage never reaches the catalog.
        raise DamagedChunkError(str(path), offset, "CRC mismatch")
    return buf


def gap_of_chunk(f: BinaryIO, index: ChunkIndex, channel_topic: dict[int, str], reason: str) -> LogGap:
    """The gap a damaged chunk leaves, from its chunk index (times, channels, size; these are in the
    summary, not in the damaged bytes) and the message index records after it (how many messages)."""
    topics = sorted({channel_topic[c] for c in index.message_index_offsets if c in channel_topic})
    unknown = sorted(c for c in index.message_index_offsets if c not in channel_topic)
    return LogGap(start_ns=index.message_start_time, end_ns=index.message_end_time, topics=topics,
                  channel_ids=unknown, messages=_indexed_count(f, index), bytes=index.chunk_length,
                  offset=index.chunk_start_offset, reason=reason)


def _indexed_count(f: BinaryIO, index: ChunkIndex) -> int | None:
    """How many messages the chunk's message index records count (None: they are not readable)."""
    if not index.message_index_offsets or index.message_index_length <= 0:
        return None
    f.seek(index.chunk_start_offset + index.chunk_length)
    body = f.read(index.message_index_length)
    n, pos = 0, 0
    while pos < len(body):
        # Message index record: opcode u8, length u64, channel id u16, records (u32 byte length, then pairs).
        if pos + 15 > len(body) or body[pos] != _OP_MESSAGE_INDEX:
            return None
        length = _U64(body, pos + 1)[0]
        n += _U32(body, pos + 11)[0] // 16
        pos += 9 + length
    return n if pos == len(body) else None


def _wanted_offsets(body: bytes, index: ChunkIndex, keep: set[int]) -> list[int] | None:
    """Offsets in the chunk's records of the messages of channels ``keep``, in file order, from the
    message index records after the chunk (None: they are not where the chunk index says)."""
    offsets: list[int] = []
    for channel_id, at in index.message_index_offsets.items():
        if channel_id not in keep:
            continue
        pos = at - index.chunk_start_offset
        # Message index record: opcode u8, length u64, channel id u16, records (u32 byte length, then
        # (log time u64, offset u64) pairs).
        if pos + 15 > len(body) or body[pos] != _OP_MESSAGE_INDEX or _U16(body, pos + 9)[0] != channel_id:
            return None
        n = _U32(body, pos + 11)[0] // 16
        offsets.extend(struct.unpack_from(f"<{2 * n}Q", body, pos + 15)[1::2])
    offsets.sort()
    return offsets


def scan_messages(path: str | os.PathLike[str], topics: set[str] | None = None, ordered: bool = True) -> RawBatch:
    """Every message of a log (of ``topics`` only, if given), undecoded, in log-time order (``ordered=False``:
    a finished file's in file order, for a reader to which order means nothing, as a SQL table). Raises the
    log module's LogError for files that are not logs."""
    reader = LogReader(path)  # the checks (missing, empty, foreign, unfinished) live there
    return reader.in_order(topics, ordered)
