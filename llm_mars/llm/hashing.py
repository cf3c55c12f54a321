"""Hashes of model and adapter folders (no torch, no transformers: ``ask`` checks them cold)."""
from __future__ import annotations

import hashlib
from pathlib import Path


def folder_hash(path: str | Path) -> str:
    """sha256 (first 16 hex) over a model/adapter folder's weight and config files, in name order."""
    h = hashlib.sha256()
    root = Path(path)
    for f in sorted(root.iterdir()):
        if f.suffix in (".safetensors", ".json") and f.name != "train_info.json":
            h.update(f.name.encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]
