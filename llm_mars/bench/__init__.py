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
    """Each bench's figures under its name. One bench run alone raises its errors; in a run of several
    (``bench all``) a bench that fails is recorded as ``{"status": "failed", "error": ...}`` and the
    others still run, so one missing prerequisite (e.g. no shipped model) does not cost every figure."""
    results: dict[str, Any] = {"machine": machine()}
    for name in names:
        try:
            module = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as e:
            if e.name != f"{__name__}.{name}":
                raise
            results[name] = {"status": "not available yet"}
            continue
        try:
            results[name] = module.run(quick=quick)
        except Exception as e:
            if len(names) == 1:
                raise
            results[name] = {"status": "failed", "error": f"{type(e).__name__}: {e}"}
    return results


def failed_benches(results: dict[str, Any]) -> list[str]:
    """Names of the benches of a ``run_benches`` result that failed."""
    return [name for name, r in results.items() if isinstance(r, dict) and r.get("status") == "failed"]
