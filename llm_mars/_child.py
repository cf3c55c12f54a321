"""The environment of the package's own worker processes (the sensor worker, replay's perception workers)."""
from __future__ import annotations

import os
from pathlib import Path

PACKAGE_ROOT = str(Path(__file__).resolve().parents[1])  # the folder holding llm_mars, for the child's imports


def child_env() -> dict[str, str]:
    """This process's environment, with the package importable and numpy's OpenBLAS on one thread.

    A worker is one core's worth and calls no BLAS worth a thread; OpenBLAS would start a thread
    per core at import and spin it (0.2 s of CPU per start here, taken from the parent's core)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (PACKAGE_ROOT, env.get("PYTHONPATH")) if p)
    env["OPENBLAS_NUM_THREADS"] = "1"
    return env
