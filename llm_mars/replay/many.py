"""Replay many logs at once: one log per task on a batch backend (llm_mars.batch).

``replay_many`` re-runs consumers over each log (``replay_consumers``);
``replay_adapters_many`` puts each log's command through new adapters and plays
the match again (``replay_with_adapters``), with the model loaded once per
worker. Results come back in the order the logs were given, whichever backend
ran them; reported paths are the driver's. When the workers do not see the
driver's disk (``backend.shared_fs`` False) each log travels to its worker as
bytes and what the replay writes comes back as bytes, written by the driver.
"""
from __future__ import annotations

import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

from .consumers import ReplayError, ReplayResult, replay_consumers

if TYPE_CHECKING:
    from ..batch.backend import Backend
    from .adapters import AdapterReplayReport


@dataclass(frozen=True)
class ReplayJob:
    log_path: str  # the driver's path: read in place, or only reported when log_bytes travel
    log_bytes: bytes | None
    consumers: tuple[str, ...]
    start_s: float | None = None
    end_s: float | None = None
    topics: tuple[str, ...] | None = None
    verify: bool = False
    out_path: str | None = None  # the driver's path of the derived log
    out_in_place: bool = True  # write out_path directly (shared disk) or send its bytes back


@dataclass(frozen=True)
class AdapterJob:
    log_path: str
    log_bytes: bytes | None
    bt_adapter: str | None
    qa_adapter: str | None
    base_model: str | None
    out_path: str | None  # the driver's path of the re-simulated match (bt adapter)
    out_in_place: bool = True


def _staged(log_path: str, log_bytes: bytes | None, tmp: Path) -> Path:
    """The log to read: in place, or its bytes written to the worker's scratch folder."""
    if log_bytes is None:
        return Path(log_path)
    local = tmp / "in" / Path(log_path).name
    local.parent.mkdir(parents=True, exist_ok=True)
    local.write_bytes(log_bytes)
    return local


def run_replay_job(job: ReplayJob) -> tuple[ReplayResult, bytes | None]:
    tmp = Path(tempfile.mkdtemp(prefix="llm-mars-replay-"))
    try:
        log = _staged(job.log_path, job.log_bytes, tmp)
        out = job.out_path if job.out_path is None or job.out_in_place else str(tmp / "out.mcap")
        result = replay_consumers(log, list(job.consumers), job.start_s, job.end_s,
                                  None if job.topics is None else list(job.topics), out, verify=job.verify,
                                  workers=1)  # one task per log already keeps the cores busy
        out_bytes = Path(out).read_bytes() if out is not None and not job.out_in_place else None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    result.log_path, result.out_path = job.log_path, job.out_path
    return result, out_bytes


def _adapter_generator(base_model: str | None, bt_adapter: str | None, qa_adapter: str | None) -> Any:
    from ..batch.worker import worker_cache
    from ..llm.generate import TreeGenerator

    return worker_cache(("adapter_generator", base_model, bt_adapter, qa_adapter),
                        lambda: TreeGenerator(base_path=base_model, bt_adapter=bt_adapter,
                                              qa_adapter=qa_adapter))


def run_adapter_job(job: AdapterJob) -> "tuple[AdapterReplayReport, bytes | None]":
    from .adapters import replay_with_adapters

    tmp = Path(tempfile.mkdtemp(prefix="llm-mars-adapters-"))
    try:
        log = _staged(job.log_path, job.log_bytes, tmp)
        out = job.out_path if job.out_path is None or job.out_in_place else str(tmp / "out.mcap")
        generator = _adapter_generator(job.base_model, job.bt_adapter, job.qa_adapter)
        report = replay_with_adapters(log, bt_adapter=job.bt_adapter, qa_adapter=job.qa_adapter,
                                      base_model=job.base_model, out=out, generator=generator)
        out_bytes = None
        if report.new is not None and not job.out_in_place:
            out_bytes = Path(report.new.log).read_bytes()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    report.old.log = job.log_path
    if report.new is not None and job.out_path is not None:
        report.new.log = job.out_path
    return report, out_bytes


def _out_paths(logs: Sequence[str], out_dir: str | os.PathLike[str] | None, suffix: str) -> list[str | None]:
    if out_dir is None:
        return [None] * len(logs)
    names = [Path(p).stem + suffix for p in logs]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ReplayError(f"two logs would write the same output in {out_dir}: {', '.join(dup)} "
                          "(logs of the same name from different folders); replay them separately")
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    return [str(Path(out_dir).resolve() / n) for n in names]


def _check_logs(logs: Sequence[str | os.PathLike[str]]) -> list[str]:
    if not logs:
        raise ReplayError("no log given: name at least one .mcap file")
    missing = [str(p) for p in logs if not Path(p).is_file()]
    if missing:
        raise ReplayError(f"no such log: {', '.join(missing)}")
    return [str(Path(p).resolve()) for p in logs]


def replay_many(
    logs: Sequence[str | os.PathLike[str]],
    consumer_names: Sequence[str],
    backend: "Backend | None" = None,
    *,
    start_s: float | None = None,
    end_s: float | None = None,
    topics: Sequence[str] | None = None,
    verify: bool = False,
    out_dir: str | os.PathLike[str] | None = None,
) -> list[ReplayResult]:
    """``replay_consumers`` over every log, one task per log; derived logs go to ``out_dir/<stem>.mcap``."""
    if not consumer_names:
        raise ReplayError("no consumer named: give at least one (e.g. localization)")
    paths = _check_logs(logs)
    outs = _out_paths(paths, out_dir, ".mcap")
    if out_dir is not None and Path(out_dir).resolve() in {Path(p).parent for p in paths}:
        raise ReplayError(f"out_dir {out_dir} holds the logs being replayed: give another folder")
    shared = backend is None or backend.shared_fs
    jobs = [ReplayJob(p, None if shared else Path(p).read_bytes(), tuple(consumer_names), start_s, end_s,
                      None if topics is None else tuple(topics), verify, o, shared)
            for p, o in zip(paths, outs)]
    done = _run(backend, run_replay_job, jobs, "replay")
    results = [_land(r, b, j.out_path) for (r, b), j in zip(done, jobs)]
    for result, given in zip(results, logs):
        result.log_path = str(given)  # as the caller named it, as replay_consumers reports it
    return results


def replay_adapters_many(
    logs: Sequence[str | os.PathLike[str]],
    backend: "Backend | None" = None,
    *,
    bt_adapter: str | None = None,
    qa_adapter: str | None = None,
    base_model: str | None = None,
    out_dir: str | os.PathLike[str] | None = None,
) -> "list[AdapterReplayReport]":
    """``replay_with_adapters`` over every log; re-simulated matches go to ``out_dir/<stem>.replay.mcap``
    (default: next to each log, as for one log)."""
    if bt_adapter is None and qa_adapter is None:
        raise ReplayError("replay_adapters_many: give a bt_adapter, a qa_adapter or both")
    paths = _check_logs(logs)
    outs = _out_paths(paths, out_dir, ".replay.mcap") if out_dir is not None else \
        [str(Path(p).with_suffix(".replay.mcap")) for p in paths]
    if bt_adapter is None:
        outs = [None] * len(paths)
    shared = backend is None or backend.shared_fs
    jobs = [AdapterJob(p, None if shared else Path(p).read_bytes(), bt_adapter, qa_adapter, base_model, o,
                       shared) for p, o in zip(paths, outs)]
    done = _run(backend, run_adapter_job, jobs, "adapters")
    reports = [_land(r, b, j.out_path) for (r, b), j in zip(done, jobs)]
    for report, given in zip(reports, logs):
        report.old.log = str(given)
    return reports


def _run(backend: "Backend | None", fn: Any, jobs: list[Any], desc: str) -> Any:
    from ..batch.backend import run_all

    return run_all(backend, fn, jobs, desc)


def _land(result: Any, out_bytes: bytes | None, out_path: str | None) -> Any:
    """The driver writes what came back as bytes where it asked for it."""
    if out_bytes is not None and out_path is not None:
        Path(out_path).parent.mkdir(parents=True, exist_ok=True)
        Path(out_path).write_bytes(out_bytes)
    return result
