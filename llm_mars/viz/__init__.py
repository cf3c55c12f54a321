"""Viewers: Rerun export of a match log (rerun_export.py) and a Foxglove layout for the MCAP (README.md)."""
from __future__ import annotations

from importlib import resources
from pathlib import Path


def foxglove_layout_path() -> Path:
    """The Foxglove layout shipped with the package (Layouts -> Import from file)."""
    return Path(str(resources.files("llm_mars.viz").joinpath("foxglove_layout.json")))
