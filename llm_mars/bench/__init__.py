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
from typing import Any, Iterable, Iterator, TypeVar

T = TypeVar("T")


def machine() -> dict[str, Any]:
    return {
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
    }


def speed_reference() -> dict[str, float]:
    """How fast this machine is now, on a fixed piece of each kind of work the benches time (best of 5, ms):
    Python bytecode, small numpy operations, one JPEG encode of a camera-sized frame.

    A shared machine's speed drifts over minutes, enough to hide or fake a change of the code: read
    against these, two runs' figures tell the code's change from the machine's. Taken before and after
    the benches."""
    import time

    import cv2
    import numpy as np

    frame = np.random.default_rng(0).integers(0, 256, (600, 800, 3), dtype=np.uint8)
    a, b = np.arange(500.0), np.ones(500)

    def python_work() -> None:
        total = 0
        for i in range(200_000):
            total += i * i

    def numpy_work() -> None:
        for _ in range(2_000):
            np.add(a, b)

    def jpeg_work() -> None:
        cv2.imencode(".jpg", frame, [cv2.IMWRITE_JPEG_QUALITY, 85])

    def best_ms(work: Any) -> float:
        times = []
        for _ in range(5):
            t = time.perf_counter()
            work()
            times.append(time.perf_counter() - t)
        return round(min(times) * 1e3, 2)

    return {"python_ms": best_ms(python_work), "numpy_ms": best_ms(numpy_work), "jpeg_ms": best_ms(jpeg_work)}


def steps(items: Iterable[T], desc: str, total: int | None = None) -> Iterator[T]:
    """``items`` with a progress bar on stderr (a bench runs for minutes): shown on a terminal only,
    so ``--json`` output and logs stay clean; never part of a figure."""
    from tqdm import tqdm

    return iter(tqdm(items, desc=desc, total=total, leave=False, file=sys.stderr, disable=None))


def run_benches(names: list[str], quick: bool = False, options: dict[str, dict[str, Any]] | None = None
                ) -> dict[str, Any]:
    """Each bench's figures under its name. One bench run alone raises its errors; in a run of several
    (``bench all``) a bench that fails is recorded as ``{"status": "failed", "error": ...}`` and the
    others still run, so one missing prerequisite (e.g. no shipped model) does not cost every figure."""
    results: dict[str, Any] = {"machine": {**machine(), "speed_before": speed_reference()}}
    for name in steps(names, "benches") if len(names) > 1 else names:
        try:
            module = importlib.import_module(f"{__name__}.{name}")
            results[name] = module.run(quick=quick, **(options or {}).get(name, {}))
        except Exception as e:
            if len(names) == 1:
                raise
            results[name] = {"status": "failed", "error": f"{type(e).__name__}: {e}"}
    results["machine"]["speed_after"] = speed_reference()
    return results


def failed_benches(results: dict[str, Any]) -> list[str]:
    """Names of the benches of a ``run_benches`` result that failed."""
    return [name for name, r in results.items() if isinstance(r, dict) and r.get("status") == "failed"]


def summary_text(results: dict[str, Any], width: int = 110) -> str:
    """A ``run_benches`` result as text to read: one line per figure (nested keys joined by dots), each
    bench under its name, the machine last. ``--json`` prints the figures whole."""
    lines: list[str] = []
    for name, figures in results.items():
        if name == "machine":
            continue
        lines.append(name)
        rows = list(_flatten(figures)) if isinstance(figures, dict) else [("", _cell(figures))]
        key_width = min(max((len(k) for k, _ in rows), default=0), 48)
        for key, value in rows:
            line = f"  {key.ljust(key_width)}  {value}"
            lines.append(line if len(line) <= width else line[: width - 3] + "...")
    m = results.get("machine", {})
    speed = "; ".join(f"speed {when.split('_')[1]}: " + ", ".join(f"{k.removesuffix('_ms')} {v} ms"
                                                                 for k, v in m[when].items())
                      for when in ("speed_before", "speed_after") if isinstance(m.get(when), dict))
    lines.append(f"machine: {m.get('cpus')} CPUs, {m.get('processor')}, python {m.get('python')}"
                 + (f"; {speed}" if speed else ""))
    return "\n".join(lines)


def _flatten(d: dict[str, Any], prefix: str = "", depth: int = 0) -> Iterator[tuple[str, str]]:
    for key, value in d.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict) and value and depth < 3:
            yield from _flatten(value, path + ".", depth + 1)
        else:
            yield path, _cell(value)


def _cell(value: Any) -> str:
    if isinstance(value, bool) or value is None:
        return str(value).lower() if isinstance(value, bool) else "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (list, tuple)):
        if all(not isinstance(v, (dict, list, tuple)) for v in value):
            shown = ", ".join(_cell(v) for v in value[:8])
            return shown + (f", ... ({len(value)} in all)" if len(value) > 8 else "")
        return f"[{len(value)} entries: see --json]"
    if isinstance(value, dict):
        return "{...}: see --json" if value else "{}"
    return " ".join(str(value).split())
