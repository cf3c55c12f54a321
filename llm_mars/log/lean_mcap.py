"""mcap's Writer with a lean ``add_message``: the same bytes on disk, a fraction of the Python.

mcap 1.6's ``Writer.add_message`` builds a ``Message`` record object and writes it
field by field through ``RecordBuilder`` (six struct packs and two seeks), about
20 us a message; a 100 s match logs ~27,000 messages, so that was most of the
logging cost. Here a message is one packed header and its payload, appended to
the chunk in progress, with the same statistics, chunk times and message index
mcap keeps, and each chunk's message index is packed in one go. Everything else (schemas, channels, chunk compression, summary) is
mcap's own code.

This reaches into the Writer's private state (``_Writer__*``); ``LeanWriter``
checks at construction that it is there and falls back to mcap's own
``add_message`` otherwise, and tests/log compares the bytes with mcap's.
"""
from __future__ import annotations

import struct
from typing import Any

from mcap.opcode import Opcode
from mcap.records import MessageIndex
from mcap.writer import Writer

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


_PRIVATE = ("_Writer__statistics", "_Writer__chunk_builder", "_Writer__chunk_size", "_Writer__finalize_chunk")


class LeanWriter(Writer):
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._lean = all(hasattr(self, name) for name in _PRIVATE) and self._Writer__chunk_builder is not None
        if self._lean:
            self._chunk_limit = self._Writer__chunk_size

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

        chunk = self._Writer__chunk_builder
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
            self._Writer__finalize_chunk()
