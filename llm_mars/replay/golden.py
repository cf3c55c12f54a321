"""The golden corpus: recorded logs whose consumers' outputs are pinned by hash (replay/README.md).

``replay/manifest.json``::

    {"format": 1,
     "logs": [{"log": "match_seed7.mcap",            # path relative to the manifest's folder
               "log_sha256": "<sha256 of the file>",  # the log itself must not change
               "consumers": ["localization"],         # replayed together, in this order
               "outputs": {"/black_samurai/pose_estimate": {"count": 4000, "sha256": "<...>"}, ...},
               "note": "why this log is in the corpus",
               "numpy_simd": ["AVX2", ...]}]}             # the CPU's numpy SIMD targets at recording

``verify_golden`` replays every entry and compares each derived topic's event
count and hash (sha256 over topic, log time and JSON of every derived event, in
order) with the manifest; where they differ it also replays against the
events recorded in the log, to name the first divergence. ``record_golden``
adds or refreshes an entry from a log.

The hashes are bit-exact on the CPU class they were recorded on: numpy picks its
vectorized float64 maths (sin, cos, ...) by the CPU's SIMD targets, and those differ
in the last bit between, say, an AVX2 and an AVX-512 machine. An entry records its
machine's targets, and a mismatch on another class says so (``other_cpu``).
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from ..log.digest import file_sha256
from .consumers import ReplayResult, replay_consumers
from .registry import ConsumerUnavailableError

MANIFEST_NAME = "manifest.json"
FORMAT = 1


class GoldenManifestError(ValueError):
    """A manifest that is not in the format above; the message names the file and the entry."""


@dataclass
class GoldenResult:
    log: str
    consumers: tuple[str, ...]
    ok: bool
    problems: list[str] = field(default_factory=list)
    replay: ReplayResult | None = None
    other_cpu: bool = False  # recorded on a CPU with other numpy SIMD targets (see the module doc)

    def summary_line(self) -> str:
        head = f"{self.log} [{', '.join(self.consumers)}]: "
        return head + ("ok" if self.ok else "FAILED: " + "; ".join(self.problems))


def numpy_simd() -> list[str] | None:
    """The SIMD targets numpy dispatches to on this CPU (what ``numpy.show_runtime`` calls "found")."""
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:  # a numpy without these (private) names: the entry just records nothing
        return None
    return sorted(t for t in __cpu_dispatch__ if __cpu_features__.get(t))


def load_manifest(replay_dir: str | os.PathLike[str] = "replay") -> dict[str, Any]:
    path = Path(replay_dir) / MANIFEST_NAME
    if not path.exists():
        return {"format": FORMAT, "logs": []}
    try:
        doc = json.loads(path.read_text())
    except ValueError as e:
        raise GoldenManifestError(f"{path}: not JSON: {e}") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT or not isinstance(doc.get("logs"), list):
        raise GoldenManifestError(f"{path}: expected {{\"format\": {FORMAT}, \"logs\": [...]}}")
    for i, entry in enumerate(doc["logs"]):
        missing = [k for k in ("log", "log_sha256", "consumers", "outputs") if k not in entry]
        if missing:
            raise GoldenManifestError(f"{path}: logs[{i}] lacks {', '.join(missing)}")
    return doc


def _save_manifest(replay_dir: Path, doc: dict[str, Any]) -> None:
    doc["logs"].sort(key=lambda e: (e["log"], e["consumers"]))
    tmp = replay_dir / (MANIFEST_NAME + ".tmp")
    tmp.write_text(json.dumps(doc, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, replay_dir / MANIFEST_NAME)


def _outputs(result: ReplayResult) -> dict[str, dict[str, Any]]:
    return {t: {"count": result.derived_counts[t], "sha256": result.derived_hashes[t]} for t in result.derived_counts}


def record_golden(log_path: str | os.PathLike[str], consumers: Sequence[str],
                  replay_dir: str | os.PathLike[str] = "replay", note: str = "") -> dict[str, Any]:
    """Replay ``consumers`` over a log in ``replay_dir`` and pin their outputs in the manifest (adds or replaces)."""
    root = Path(replay_dir)
    log = Path(log_path)
    try:
        rel = log.resolve().relative_to(root.resolve()).as_posix()
    except ValueError:
        raise GoldenManifestError(f"{log}: a golden log must be inside {root} (copy it there first)") from None
    result = replay_consumers(log, list(consumers))
    entry = {"log": rel, "log_sha256": file_sha256(log), "consumers": list(consumers), "outputs": _outputs(result),
             "note": note, "numpy_simd": numpy_simd()}
    doc = load_manifest(root)
    doc["logs"] = [e for e in doc["logs"] if not (e["log"] == rel and e["consumers"] == list(consumers))] + [entry]
    root.mkdir(parents=True, exist_ok=True)
    _save_manifest(root, doc)
    return entry


def verify_golden(replay_dir: str | os.PathLike[str] = "replay") -> list[GoldenResult]:
    """One result per manifest entry: does replaying its consumers still give the pinned outputs?"""
    root = Path(replay_dir)
    results: list[GoldenResult] = []
    for entry in load_manifest(root)["logs"]:
        names = tuple(entry["consumers"])
        res = GoldenResult(entry["log"], names, ok=False)
        results.append(res)
        log = root / entry["log"]
        if not log.exists():
            res.problems.append(f"log {log} is missing")
            continue
        digest = file_sha256(log)
        if digest != entry["log_sha256"]:
            res.problems.append(f"the log changed (sha256 {digest[:12]}..., manifest {entry['log_sha256'][:12]}...)")
            continue
        try:
            replay = replay_consumers(log, list(names), verify=True)
        except ConsumerUnavailableError as e:
            res.problems.append(str(e))
            continue
        res.replay = replay
        got, want = _outputs(replay), entry["outputs"]
        for topic in sorted(set(got) | set(want)):
            g, w = got.get(topic), want.get(topic)
            if g is None:
                res.problems.append(f"{topic}: pinned {w['count']} events, the replay derived none")
            elif w is None:
                res.problems.append(f"{topic}: the replay derived {g['count']} events on a topic that is not pinned")
            elif g["count"] != w["count"]:
                res.problems.append(f"{topic}: {g['count']} events derived, {w['count']} pinned")
            elif g["sha256"] != w["sha256"]:
                res.problems.append(f"{topic}: same count ({g['count']}), different content")
        if res.problems and replay.divergence is not None:
            res.problems.append("first divergence from the log's recorded events: " + replay.divergence.message())
        here, there = numpy_simd(), entry.get("numpy_simd")
        if res.problems and there is not None and here is not None and here != there:
            res.other_cpu = True
            res.problems.append(f"recorded on a CPU with numpy SIMD targets {there}, replayed on one with {here}: "
                                "numpy's vectorized float64 maths differs in the last bit between them")
        res.ok = not res.problems
    return results
