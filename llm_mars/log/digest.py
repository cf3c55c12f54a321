"""A log file's content hash: what the SQL index and the golden corpus recognise a log by."""
from __future__ import annotations

import hashlib
import os


def file_sha256(path: str | os.PathLike[str]) -> str:
    """Hex sha256 of the file's bytes. ``hashlib.file_digest`` reads into one reused buffer, with no
    new bytes object per block read: the index hashes every log it is shown."""
    with open(path, "rb") as f:
        return hashlib.file_digest(f, "sha256").hexdigest()
