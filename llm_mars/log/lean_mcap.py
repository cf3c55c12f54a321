"""mcap's Writer with a lean ``add_message``: the same bytes on disk, a fraction of the Python.

mcap 1.6's ``Writer.add_message`` builds a ``Message`` record object and writes it
field by field through ``RecordBuilder`` (six struct packs and two seeks), about
20 us a message; a 100 s match logs ~27,000 messages, so that was most of the
logging cost. Here a message is one packed header and its payload, appended to
the chunk in progress, with the same statistics, chunk times and message index
mcap keeps, and each chunk's message index is packed in one go. Everything else (schemas, channels, chunk compression, summary) is
mcap's own code, except that zstd chunks are compressed at level 1 (mcap uses the
library default, 3): on a match log (mostly base64 JPEG) that is 2.5x faster to
write for a file 7% larger (48 MB of chunks: 0.55 s -> 0.21 s to compress,
26.5 -> 28.4 MB; reading is about as fast), and every MCAP reader decodes it the same.

Chunk groups: a channel can be put in a group of its own (``set_chunk_group``),
whose messages go to chunks of that group only, closed when they fill up or at
``flush``. A log's camera frames are 60% of its bytes and LiDAR scans 20%, and
most readers want neither (a QA context, localization): with them in chunks of
their own, those readers skip those chunks, never decompressing them (the chunk
index lists the channels a chunk holds). Chunks of different groups then cover
the same time; MCAP allows that, and readers merge messages by log time (ties by
``sequence``, which LogWriter sets to the write order). Each group's first chunk
repeats the schema and channel records of its channels, so a scan of a cut file
knows them wherever it starts reading.

This reaches into the Writer's private state (``_Writer__*``); ``LeanWriter``
checks at construction that it is there and falls back to mcap's own
``add_message`` otherwise (one group), and tests/log compares the bytes with mcap's.
"""
from __future__ import annotations

import struct
import zlib
from typing import Any

import zstandard
from mcap._chunk_builder import ChunkBuilder
from mcap.opcode import Opcode
from mcap.records import Chunk, ChunkIndex, MessageIndex
from mcap.writer import CompressionType, IndexType, Writer

# opcode, record length, channel id, sequence, log time, publish time (then the payload)
_MESSAGE_HEADER = struct.Struct("<BQHIQQ")
_MESSAGE_FIXED = _MESSAGE_HEADER.size - 9  # record length = this + payload (opcode and length excluded)


class _LeanMessageIndex(MessageIndex):
    """A chunk's message index written with one pack for all its entries (mcap packs two per message)."""

    def write(self, stream: Any) -> None:
        stream.start_record(Opcode.MESSAGE_INDEX)
        stream.write2(self.channel_id)
        stream.write4(len(self.records) * 16)
        stream.write(struct.pack(f"<{2 * len(self.records)}Q", *(v for entry in self.records for v in entry)))
        stream.finish_record()


_PRIVATE = ("_Writer__statistics", "_Writer__chunk_builder", "_Writer__chunk_size", "_Writer__finalize_chunk",
            "_Writer__flush", "_Writer__stream", "_Writer__record_builder", "_Writer__chunk_indices",
            "_Writer__compression", "_Writer__enable_crcs", "_Writer__index_types", "_Writer__channels",
            "_Writer__schemas")
ZSTD_LEVEL = 1


class LeanWriter(Writer):
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._lean = all(hasattr(self, name) for name in _PRIVATE) and self._Writer__chunk_builder is not None
        if self._lean:
            self._chunk_limit = self._Writer__chunk_size
            self._zstd = zstandard.ZstdCompressor(level=ZSTD_LEVEL)
            self._builders: list[ChunkBuilder] = [self._Writer__chunk_builder]  # per group; 0: mcap's own
            self._group_of: dict[int, int] = {}  # channel id -> group, where not 0

    def set_chunk_group(self, channel_id: int, group: int) -> None:
        """Write the channel's messages to chunks of ``group`` (0: the chunks of every other channel).
        Without the lean path (mcap's private state changed) there is one group: this does nothing."""
        if not self._lean or group == 0:
            return
        while len(self._builders) <= group:
            self._builders.append(ChunkBuilder())
        self._group_of[channel_id] = group
        builder, channel = self._builders[group], self._Writer__channels[channel_id]
        builder.add_schema(self._Writer__schemas[channel.schema_id])
        builder.add_channel(channel)

    def flush(self) -> None:
        self._finalize_groups()
        super().flush()

    def finish(self) -> None:
        self._finalize_groups()
        super().finish()

    def _finalize_groups(self) -> None:
        if self._lean:
            for builder in self._builders:  # in group order: the chunks of a second always in one order
                self._finalize_group(builder)

    def _finalize_group(self, builder: ChunkBuilder) -> None:
        main = self._Writer__chunk_builder
        self._Writer__chunk_builder = builder  # mcap's chunk writing, pointed at this group's builder
        try:
            self._Writer__finalize_chunk()
        finally:
            self._Writer__chunk_builder = main

    def add_message(self, channel_id: int, log_time: int, data: bytes, publish_time: int, sequence: int = 0) -> None:
        if not self._lean:
            return super().add_message(channel_id, log_time, data, publish_time, sequence)
        stats = self._Writer__statistics
        if stats.message_count == 0 or log_time < stats.message_start_time:
            stats.message_start_time = log_time
        if log_time > stats.message_end_time:
            stats.message_end_time = log_time
        stats.channel_message_counts[channel_id] += 1
        stats.message_count += 1

        chunk = self._builders[self._group_of.get(channel_id, 0)]
        if chunk.num_messages == 0 or log_time < chunk.message_start_time:
            chunk.message_start_time = log_time
        if log_time > chunk.message_end_time:
            chunk.message_end_time = log_time
        index = chunk.message_indices.get(channel_id)
        if index is None:
            index = chunk.message_indices[channel_id] = _LeanMessageIndex(channel_id=channel_id, records=[])
        buffer = chunk.record_writer._buffer  # replaced at each chunk's end: look it up per message
        offset = buffer.tell()
        index.records.append((log_time, offset))
        chunk.num_messages += 1
        buffer.write(_MESSAGE_HEADER.pack(Opcode.MESSAGE, _MESSAGE_FIXED + len(data), channel_id, sequence,
                                          log_time, publish_time))
        buffer.write(data)
        if buffer.tell() > self._chunk_limit:
            self._finalize_group(chunk)

    def _Writer__finalize_chunk(self) -> None:  # noqa: N802 (mcap's private method, by its mangled name)
        """mcap's ``__finalize_chunk`` with the zstd level set (the records written are the same)."""
        if not self._lean or self._Writer__compression != CompressionType.ZSTD:
            return Writer._Writer__finalize_chunk(self)  # type: ignore[attr-defined]
        builder = self._Writer__chunk_builder
        if builder.num_messages == 0:
            return
        self._Writer__statistics.chunk_count += 1
        data = builder.end()
        compressed = self._zstd.compress(data)
        start, end = builder.message_start_time, builder.message_end_time
        chunk = Chunk(compression="zstd", data=compressed, message_start_time=start, message_end_time=end,
                      uncompressed_crc=zlib.crc32(data) if self._Writer__enable_crcs else 0,
                      uncompressed_size=len(data))
        records, stream = self._Writer__record_builder, self._Writer__stream
        self._Writer__flush()
        chunk_start = stream.tell()
        chunk.write(records)
        chunk_index = ChunkIndex(message_start_time=start, message_end_time=end, chunk_start_offset=chunk_start,
                                 chunk_length=records.count, message_index_offsets={}, message_index_length=0,
                                 compression="zstd", compressed_size=len(compressed), uncompressed_size=len(data))
        self._Writer__flush()
        index_start = stream.tell()
        if self._Writer__index_types & IndexType.MESSAGE:
            for channel_id, index in builder.message_indices.items():
                chunk_index.message_index_offsets[channel_id] = index_start + records.count
                index.write(records)
        chunk_index.message_index_length = records.count
        self._Writer__flush()
        self._Writer__chunk_indices.append(chunk_index)
        builder.reset()
