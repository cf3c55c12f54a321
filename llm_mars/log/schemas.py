"""Export the JSON Schemas of every event type and typed metadata record to schemas/
(``llm-mars schemas export``).

The files are generated, never edited: a test regenerates them in memory and
fails when a model and its file drift apart.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

from ..msgs.registry import EVENT_TYPES
from .codec import metadata_types, schema_documents


def schema_files() -> dict[str, str]:
    """File name -> content, exactly as ``export_schemas`` writes them."""
    files = {f"{name}.json": json.dumps(doc, indent=2, sort_keys=True) + "\n" for name, doc in schema_documents().items()}
    topics = {t.TOPIC: {"schema": t.SCHEMA, "event": t.__name__} for t in EVENT_TYPES}
    files["topics.json"] = json.dumps(topics, indent=2, sort_keys=True) + "\n"
    # Metadata records by name (MCAP metadata: a map of strings; codec.encode_metadata writes each field).
    metadata = {t.NAME: {"schema": t.SCHEMA, "model": t.__name__}  # type: ignore[attr-defined]
                for t in metadata_types()}
    files["metadata.json"] = json.dumps(metadata, indent=2, sort_keys=True) + "\n"
    return files


def export_schemas(out_dir: str | os.PathLike[str] = "schemas") -> list[Path]:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, content in sorted(schema_files().items()):
        path = out / name
        path.write_text(content)
        written.append(path)
    return written
