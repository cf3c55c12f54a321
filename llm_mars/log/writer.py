"""Append typed events to an MCAP file.

Channels and schemas are registered on first use. Chunks are zstd-compressed and
closed at least every ``flush_interval_ns`` of simulation time, so a crash loses
at most that much of the match (the closed chunks are on disk and
``llm-mars log recover`` gets them back).
"""
from __future__ import annotations

import fcntl
import os
from pathlib import Path
from typing import IO

from mcap.writer import CompressionType

from .. import __version__
from ..msgs.base import NS_PER_S, Event
from ..msgs.foxglove import CompressedImage
from ..msgs.run import RunStarted
from .codec import MESSAGE_ENCODING, PROFILE, SCHEMA_ENCODING, encode, json_schema_bytes
from .errors import LogError, LogInUseError
from .lean_mcap import LeanWriter

LIBRARY = f"llm-mars {__version__}"


# Bulky topics most readers skip get chunks of their own (lean_mcap.py): camera frames (60% of a log's
# bytes) and LiDAR scans (20%). A reader of the other topics then decompresses a fifth of the file.
_CAMERA_GROUP, _SCAN_GROUP = 1, 2


def open_exclusive(path: str | os.PathLike[str]) -> IO[bytes]:
    """The file opened for writing with an exclusive lock held until it is closed: a second writer
    given the same path (two matches with one ``--out``) is refused before it truncates anything, and
    a reader can tell a log being written from one whose writer died (``being_written``)."""
    if Path(path).is_dir():
        raise LogError(str(path), "is a directory; a log is written to a file: give a file path (NAME.mcap)")
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)  # not O_TRUNC: the lock comes first
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        raise LogInUseError(str(path), "another process is writing this log; give another path") from None
    os.ftruncate(fd, 0)
    return os.fdopen(fd, "wb")


def being_written(path: str | os.PathLike[str]) -> bool:
    """Whether a writer holds the log's lock now (a match still running), as opposed to a file whose
    writer is gone (finished, or crashed and cut)."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(fd)  # closing drops the shared lock too
    return False


def chunk_group(topic: str) -> int:
    if topic == CompressedImage.TOPIC:
        return _CAMERA_GROUP
    if topic.endswith("/scan"):
        return _SCAN_GROUP
    return 0


class LogWriter:
    """``with LogWriter(path) as log: log.write(event, robot)``.

    Writes are in call order; log time is the event's simulation time. The file
    is valid (indexed, with a summary) once the context exits, even on an
    exception inside it.
    """

    def __init__(
        self,
        path: str | os.PathLike[str] | IO[bytes],
        *,
        chunk_size: int = 1024 * 1024,
        flush_interval_ns: int = NS_PER_S,
        compression: str = "zstd",
    ) -> None:
        if isinstance(path, (str, os.PathLike)):
            parent = Path(path).parent
            if parent.exists() and not parent.is_dir():
                raise LogError(str(path), f"{parent} is a file, not a folder to write the log in")
            parent.mkdir(parents=True, exist_ok=True)
            self._stream: IO[bytes] = open_exclusive(path)
            self._owns_stream = True
        else:
            self._stream = path
            self._owns_stream = False
        kind = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}[compression]
        self._mcap = LeanWriter(self._stream, chunk_size=chunk_size, compression=kind)
        self._mcap.start(profile=PROFILE, library=LIBRARY)
        self._schema_ids: dict[str, int] = {}
        self._channel_ids: dict[str, int] = {}
        self._channel_by_key: dict[tuple[type[Event], str | None], int] = {}
        self._add_message = self._mcap.add_message
        self._flush_interval_ns = flush_interval_ns
        self._next_flush_ns = flush_interval_ns
        self._closed = False
        self.count = 0

    def __enter__(self) -> LogWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _channel(self, topic: str, event_type: type[Event]) -> int:
        channel_id = self._channel_ids.get(topic)
        if channel_id is not None:
            return channel_id
        schema_id = self._schema_ids.get(event_type.SCHEMA)
        if schema_id is None:
            schema_id = self._mcap.register_schema(
                name=event_type.SCHEMA, encoding=SCHEMA_ENCODING, data=json_schema_bytes(event_type)
            )
            self._schema_ids[event_type.SCHEMA] = schema_id
        channel_id = self._mcap.register_channel(
            topic=topic, message_encoding=MESSAGE_ENCODING, schema_id=schema_id, metadata={}
        )
        self._channel_ids[topic] = channel_id
        self._mcap.set_chunk_group(channel_id, chunk_group(topic))
        return channel_id

    def write(self, event: Event, robot: str | None = None) -> None:
        """Append one event; its topic is its class's topic filled with the robot."""
        if self._closed:
            raise ValueError("write to a closed LogWriter")
        event_type = type(event)
        key = (event_type, robot or getattr(event, "robot", None))
        channel_id = self._channel_by_key.get(key)
        if channel_id is None:
            channel_id = self._channel_by_key[key] = self._channel(event.topic(robot), event_type)
        t_ns = event.stamp_ns()
        if t_ns >= self._next_flush_ns:
            # Close the chunk of the past second so it is on disk if the process dies; chunks then
            # split at whole seconds of simulation time.
            self._mcap.flush()
            self._next_flush_ns = (t_ns // self._flush_interval_ns + 1) * self._flush_interval_ns
        # sequence: the write order, by which readers merge the chunk groups' messages of equal log time
        self._add_message(channel_id, t_ns, encode(event), t_ns, self.count & 0xFFFFFFFF)
        self.count += 1
        if event_type is RunStarted:
            self._mcap.add_metadata("run", _run_metadata(event))  # type: ignore[arg-type]

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._mcap.finish()
        if self._owns_stream:
            self._stream.close()


def _run_metadata(run: RunStarted) -> dict[str, str]:
    meta = {
        "run_id": run.run_id,
        "seed": str(run.seed),
        "team": run.team,
        "opponents": run.opponents,
        "package_version": run.package_version,
    }
    if run.base_model is not None:
        meta["base_model"] = f"{run.base_model.id}@{run.base_model.hash}"
    for adapter in run.adapters:
        meta[f"adapter.{adapter.id}"] = adapter.hash
    return meta
