"""What can be wrong with a file given as a log. Each error names the file."""
from __future__ import annotations


class LogError(Exception):
    """A file that cannot be read as an LLM-MARS log; the message says why."""

    def __init__(self, path: str, problem: str) -> None:
        super().__init__(f"{path}: {problem}")
        self.path = path
        self.problem = problem


class LogNotFoundError(LogError):
    pass


class NotALogError(LogError):
    """Not an MCAP file at all (a text file, an image, random bytes)."""


class EmptyLogError(LogError):
    pass


class CorruptLogError(LogError):
    """An MCAP file whose records or messages do not decode."""


class LogInUseError(LogError):
    """A log another process is writing: a second writer is refused, and nothing is truncated."""


class DamagedChunkError(CorruptLogError):
    """A chunk whose bytes do not decompress or fail their CRC: its messages cannot be read, the others can."""

    def __init__(self, path: str, offset: int, reason: str) -> None:
        super().__init__(path, f"damaged chunk at byte {offset} ({reason}); `llm-mars log recover {path} "
                               "FIXED.mcap` keeps every other chunk and records the gap")
        self.offset = offset
        self.reason = reason
