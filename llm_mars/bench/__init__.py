"""``llm-mars bench NAME``: each figure next to its peer, measured in the same run.

Every bench module exposes ``run(quick: bool = False) -> dict``. Wall-clock time
is read here, and only here and in the other bench modules: nothing measured
goes into a log.
"""
from __future__ import annotations

import importlib
import os
import platform
import sys
from typing import Any


def machine() -> dict[str, Any]:
    return {
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
    }


def run_benches(names: list[str], quick: bool = False) -> dict[str, Any]:
    results: dict[str, Any] = {"machine": machine()}
    for name in names:
        try:
            module = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as e:
            if e.name != f"{__name__}.{name}":
                raise
            results[name] = {"status": "not available yet"}
            continue
        results[name] = module.run(quick=quick)
    return results
