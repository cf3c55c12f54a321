"""The catalog's index: Parquet tables per log, kept next to the logs and updated incrementally.

Layout under ``<logs>/.llm_mars_index/``::

    manifest.json                     path -> size, mtime, sha256, log_id, run_id, ...
    tables/<table>/<log_id>.parquet   one file per log and table (tables.py)
    tables/<table>/_empty.parquet     no rows: fixes the schema when no log has been indexed

A log is re-indexed only when its size or mtime changed *and* its content hash
changed; logs that disappeared are dropped; a change to any table definition
rebuilds everything. Files are written under a temporary name and renamed, and
the manifest last, so an interrupted run leaves a consistent index (files the
manifest does not know are removed on the next run).
"""
from __future__ import annotations

import fcntl
import hashlib
import json
import multiprocessing
import os
import shutil
import time
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Iterator

import duckdb
import numpy as np
import pyarrow as pa

from ..log.digest import file_sha256
from ..log.errors import LogError
from ..msgs.registry import UnknownTopicError, type_for_topic
from ..msgs.run import RunStarted
from .errors import StoreError
from ..log.bulk import RawBatch
from ..log.gaps import LogGap
from ..log.reader import LogReader
from .tables import ALL_TABLES, RUNS, definitions_hash

INDEX_DIRNAME = ".llm_mars_index"
MANIFEST_NAME = "manifest.json"
FORMAT = 1
EMPTY_NAME = "_empty"


@dataclass(frozen=True)
class IndexedLog:
    path: str  # relative to the logs folder, "/"-separated
    log_id: str
    size: int
    mtime_ns: int
    sha256: str
    run_id: str | None
    messages: int
    recovered: bool
    error: str | None = None  # not indexed: why (the log is retried once it changes)
    gaps: int = 0  # rows of the gaps view: damaged chunks skipped or recorded
    partial: str | None = None  # indexed, but the log lacks part of its match: what (sql warns with it)


@dataclass
class IndexReport:
    logs_dir: str
    index_dir: str
    added: list[str] = field(default_factory=list)
    updated: list[str] = field(default_factory=list)
    removed: list[str] = field(default_factory=list)
    unchanged: int = 0
    failed: dict[str, str] = field(default_factory=dict)  # path -> why it could not be indexed
    rebuilt: bool = False  # the index was started afresh (first run, or table definitions changed)
    seconds: float = 0.0

    def to_json(self) -> dict[str, Any]:
        return asdict(self)

    def summary_line(self) -> str:
        parts = [f"{len(self.added)} added", f"{len(self.updated)} updated", f"{len(self.removed)} removed",
                 f"{self.unchanged} unchanged"]
        if self.failed:
            parts.append(f"{len(self.failed)} failed")
        return f"index {self.index_dir}: " + ", ".join(parts) + f" ({self.seconds:.2f} s)"


def index_dir_for(logs_dir: str | os.PathLike[str]) -> Path:
    return Path(logs_dir) / INDEX_DIRNAME


def log_id_for(relpath: str) -> str:
    """Stable per path, so a changed log replaces its own files."""
    return hashlib.sha256(relpath.encode()).hexdigest()[:16]


def _literal(value: Any) -> str:
    if value is None:
        return "NULL"
    if isinstance(value, bool):
        return "TRUE" if value else "FALSE"
    if isinstance(value, int):
        return str(value)
    return "'" + str(value).replace("'", "''") + "'"


@contextmanager
def _locked(index_dir: Path) -> Iterator[None]:
    """One indexer at a time per logs folder (two `sql` calls at once would race on the files)."""
    with open(index_dir / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def _load_manifest(index_dir: Path) -> dict[str, IndexedLog] | None:
    path = index_dir / MANIFEST_NAME
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if doc.get("format") != FORMAT or doc.get("definitions") != definitions_hash():
        return None
    try:
        return {entry["path"]: IndexedLog(**entry) for entry in doc["logs"]}
    except (KeyError, TypeError):
        return None


def _write_manifest(index_dir: Path, logs: dict[str, IndexedLog]) -> None:
    doc = {"format": FORMAT, "definitions": definitions_hash(),
           "logs": [asdict(logs[p]) for p in sorted(logs)]}
    tmp = index_dir / (MANIFEST_NAME + ".tmp")
    tmp.write_text(json.dumps(doc, indent=1) + "\n")
    os.replace(tmp, index_dir / MANIFEST_NAME)


def _find_logs(logs_dir: Path, index_dir: Path) -> dict[str, Path]:
    found: dict[str, Path] = {}
    for path in logs_dir.rglob("*.mcap"):
        if index_dir in path.parents or not path.is_file():
            continue
        found[path.relative_to(logs_dir).as_posix()] = path
    return dict(sorted(found.items()))


_KIND_ROBOT_CACHE: dict[str, tuple[str | None, str | None]] = {}


def _kind_robot(topic: str) -> tuple[str | None, str | None]:
    hit = _KIND_ROBOT_CACHE.get(topic)
    if hit is None:
        try:
            event_type, robot = type_for_topic(topic)
            hit = (event_type.__name__, robot)
        except UnknownTopicError:
            hit = (None, None)
        _KIND_ROBOT_CACHE[topic] = hit
    return hit


_IMAGE_DATA = b'"data":"'


def _without_image_data(data: bytes) -> bytes:
    """A camera frame's JSON with its JPEG (base64, no quotes inside) cut down to ``"data":null``.

    The events table leaves the JPEG out anyway (json_merge_patch with null removes the key, as it
    removes this null): cutting it here spares DuckDB parsing 40 kB of base64 per frame, which was
    most of the cost of indexing a real match. Anything unexpected is left whole for DuckDB. The
    base64 is scanned once, for its closing quote; only the short rest is searched for a second key."""
    start = data.find(_IMAGE_DATA)
    if start < 0:
        return data
    end = data.find(b'"', start + len(_IMAGE_DATA))
    if end < 0 or data.find(_IMAGE_DATA, end) >= 0:
        return data
    return data[:start] + b'"data":null' + data[end + 1 :]


def _stage(batch: RawBatch) -> pa.Table:
    """The messages as an Arrow table ``(topic, kind, robot, t_ns, json)``, built column by column:
    kind and robot are looked up once per topic and spread by the topics' dictionary indices (a
    loop over 45k messages in Python was most of the staging)."""
    topics = pa.array(batch.topics, pa.string()).dictionary_encode()
    names = topics.dictionary.to_pylist()
    kind_robot = [_kind_robot(t) for t in names]
    indices = topics.indices
    data = batch.data
    images = [i for i, (kind, _) in enumerate(kind_robot) if kind == "CompressedImage"]
    if images:
        data = list(data)  # the caller's batch stays as it was read
        at = np.flatnonzero(np.isin(indices.to_numpy(zero_copy_only=False), images))
        for i in at.tolist():
            data[i] = _without_image_data(data[i])
    return pa.table({
        "topic": topics.dictionary.take(indices),
        "kind": pa.array([k for k, _ in kind_robot], pa.string()).take(indices),
        "robot": pa.array([r for _, r in kind_robot], pa.string()).take(indices),
        "t_ns": pa.array(batch.log_times_ns, pa.int64()),
        "json": pa.array(data, pa.binary()).view(pa.string()),  # our encoder writes UTF-8 JSON
    })


_EMPTY_STAGE = pa.table({"topic": pa.array([], pa.string()), "kind": pa.array([], pa.string()),
                         "robot": pa.array([], pa.string()), "t_ns": pa.array([], pa.int64()),
                         "json": pa.array([], pa.string())})


def _stage_gaps(gaps: list[tuple[LogGap, str]]) -> pa.Table:
    """The log's gaps (each with its source: recorded or damaged) as the Arrow table ``gp`` is made of."""
    return pa.table({
        "start_ns": pa.array([g.start_ns for g, _ in gaps], pa.int64()),
        "end_ns": pa.array([g.end_ns for g, _ in gaps], pa.int64()),
        "topics": pa.array([list(g.topics) for g, _ in gaps], pa.list_(pa.string())),
        "messages": pa.array([g.messages for g, _ in gaps], pa.int64()),
        "bytes": pa.array([g.bytes for g, _ in gaps], pa.int64()),
        "offset_bytes": pa.array([g.offset for g, _ in gaps], pa.int64()),
        "reason": pa.array([g.reason for g, _ in gaps], pa.string()),
        "source": pa.array([source for _, source in gaps], pa.string()),
    })


def partial_reason(reader: LogReader, gaps: list[tuple[LogGap, str]]) -> str | None:
    """Why a log's rows are not its whole match, in a few words (None: they are)."""
    parts = []
    if reader.being_written:
        parts.append("still being written (what its closed chunks hold so far)")
    elif reader.recovered:
        complete = reader.complete_until_ns()
        parts.append("unfinished file (crashed or cut): what its closed chunks hold"
                     + (f", every topic up to {complete / 1e9:.3f} s" if complete is not None else ""))
    else:
        complete = reader.complete_until_ns()
        if complete is not None:
            parts.append(f"recovered from a cut file: every topic complete up to {complete / 1e9:.3f} s only")
    for source, what in (("damaged", "damaged chunk(s) not indexed"),
                         ("recorded", "gap(s) recorded by log recover")):
        mine = [g for g, s in gaps if s == source]
        if mine:
            spans = ", ".join(g.span() for g in mine)
            counts = [g.messages for g in mine]
            lost = f", {sum(counts)} messages" if None not in counts else ""  # type: ignore[arg-type]
            parts.append(f"{len(mine)} {what} ({spans}{lost}; see the gaps view)")
    return "; ".join(parts) or None


def _run_id(batch: RawBatch) -> str | None:
    for topic, data in zip(batch.topics, batch.data):
        if topic == RunStarted.TOPIC:
            try:
                return str(json.loads(data)["run_id"])
            except (ValueError, KeyError):
                return None
    return None


class _Writer:
    """Writes one log's tables with a single in-memory DuckDB connection."""

    def __init__(self, tables_dir: Path) -> None:
        self.tables_dir = tables_dir
        self.con = duckdb.connect(":memory:")
        threads = os.environ.get("LLM_MARS_INDEX_THREADS")
        if threads:
            self.con.execute(f"SET threads = {int(threads)}")

    def close(self) -> None:
        self.con.close()

    def _copy(self, select: str, dest: Path) -> None:
        tmp = dest.with_name(dest.name + ".tmp")
        # zstd level 1: a third faster than the default 3 on a match's JSON, and no larger.
        self.con.execute(f"COPY ({select}) TO {_literal(str(tmp))} (FORMAT parquet, COMPRESSION zstd, "
                         "COMPRESSION_LEVEL 1)")
        os.replace(tmp, dest)

    def _stage_view(self, stage: pa.Table, run_id: str | None, log_id: str, gaps: pa.Table) -> None:
        self.con.register("ev_raw", stage)
        self.con.register("gp_raw", gaps)
        self.con.execute(
            f"CREATE OR REPLACE TEMP VIEW ev AS SELECT {_literal(run_id)}::VARCHAR AS run_id, "
            f"{_literal(log_id)}::VARCHAR AS log_id, topic, kind, robot, t_ns, json FROM ev_raw"
        )
        self.con.execute(
            f"CREATE OR REPLACE TEMP VIEW gp AS SELECT {_literal(run_id)}::VARCHAR AS run_id, "
            f"{_literal(log_id)}::VARCHAR AS log_id, * FROM gp_raw"
        )

    def ensure_empty(self) -> None:
        missing = [t for t in ALL_TABLES if not (self.tables_dir / t.name / f"{EMPTY_NAME}.parquet").exists()]
        if not missing:
            return
        self._stage_view(_EMPTY_STAGE, None, "", _stage_gaps([]))
        for table in missing:
            (self.tables_dir / table.name).mkdir(parents=True, exist_ok=True)
            self._copy(f"SELECT * FROM ({self._sql(table, None)}) LIMIT 0",
                       self.tables_dir / table.name / f"{EMPTY_NAME}.parquet")

    def _sql(self, table: Any, entry: IndexedLog | None) -> str:
        if table is not RUNS:
            return table.sql
        sql = table.sql
        values = {"run_id": entry.run_id or entry.log_id, "log_id": entry.log_id, "path": entry.path,
                  "recovered": entry.recovered, "sha256": entry.sha256, "size": entry.size} if entry else {}
        for key in ("run_id", "log_id", "path", "recovered", "sha256", "size"):
            sql = sql.replace("{" + key + "}", _literal(values.get(key)))
        return sql

    def write_log(self, batch: RawBatch, entry: IndexedLog, gaps: list[tuple[LogGap, str]]) -> None:
        self._stage_view(_stage(batch), entry.run_id or entry.log_id, entry.log_id, _stage_gaps(gaps))
        for table in ALL_TABLES:
            self._copy(self._sql(table, entry), self.tables_dir / table.name / f"{entry.log_id}.parquet")
        self.con.unregister("ev_raw")
        self.con.unregister("gp_raw")


def _remove_log_files(tables_dir: Path, log_id: str) -> None:
    for table in ALL_TABLES:
        (tables_dir / table.name / f"{log_id}.parquet").unlink(missing_ok=True)


def _remove_strays(tables_dir: Path, known_ids: set[str]) -> None:
    for table in ALL_TABLES:
        folder = tables_dir / table.name
        if not folder.is_dir():
            continue
        for path in folder.iterdir():
            stem = path.name.split(".", 1)[0]
            if path.name.endswith(".tmp") or (stem != EMPTY_NAME and stem not in known_ids):
                path.unlink(missing_ok=True)


def _has_empties(tables_dir: Path) -> bool:
    return all((tables_dir / t.name / f"{EMPTY_NAME}.parquet").exists() for t in ALL_TABLES)


_WORKER_WRITER: _Writer | None = None


_Job = tuple[str, str, int, int, str, str]  # relative path, path, size, mtime, the indexed copy's sha256 ("": none), tables


def _index_one(job: _Job) -> tuple[IndexedLog, bool]:
    """Index one log (in this process or a worker): (its entry, whether it is only touched).

    The digest is taken here, so that the workers hash their logs in parallel (hashing 100 logs of
    27 MB in the parent took 4 s before the first was indexed). A log with the digest of its indexed
    copy was only touched: its tables stay. One that cannot be read comes back with its error."""
    global _WORKER_WRITER
    rel, path, size, mtime_ns, indexed_sha, tables_dir = job
    log_id = log_id_for(rel)
    digest = file_sha256(Path(path))
    if digest == indexed_sha:
        return IndexedLog(rel, log_id, size, mtime_ns, digest, None, 0, False), True
    _remove_log_files(Path(tables_dir), log_id)  # a changed log: its old tables go, even if it cannot be read now
    try:
        # salvage: a damaged chunk is left out (a row of the gaps view), the log's other chunks are indexed
        reader = LogReader(path, salvage=True)
        batch = reader.in_order(None, ordered=False)  # rows of a table: their order means nothing
        gaps = sorted([(g, "recorded") for g in reader.recorded_gaps()]
                      + [(g, "damaged") for g in reader.damaged], key=lambda gs: (gs[0].start_ns, gs[0].offset))
        partial = partial_reason(reader, gaps)
    except LogError as e:
        return IndexedLog(rel, log_id, size, mtime_ns, digest, None, 0, False, error=e.problem), False
    if _WORKER_WRITER is None or str(_WORKER_WRITER.tables_dir) != tables_dir:
        _WORKER_WRITER = _Writer(Path(tables_dir))
    entry = IndexedLog(rel, log_id, size, mtime_ns, digest, _run_id(batch), len(batch.topics), batch.recovered,
                       gaps=len(gaps), partial=partial)
    try:
        _WORKER_WRITER.write_log(batch, entry, gaps)
    except (duckdb.Error, ValueError) as e:  # ValueError: UnicodeDecodeError of non-UTF-8 bytes
        # Messages that are not the JSON of our events (a foreign or damaged file): the log is left out,
        # with the reason, like a file that is not a log; its half-written tables go with it.
        _WORKER_WRITER.close()
        _WORKER_WRITER = None
        _remove_log_files(Path(tables_dir), log_id)
        reason = str(e).splitlines()[0] if str(e) else type(e).__name__
        return IndexedLog(rel, log_id, size, mtime_ns, digest, None, 0, False, error=f"not indexed: {reason}"), False
    return entry, False


def _run_jobs(jobs: list[_Job], workers: int | None) -> list[tuple[IndexedLog, bool]]:
    """Logs are independent: with several, one process per core writes them (each DuckDB on one thread)."""
    global _WORKER_WRITER
    n = min(workers or os.cpu_count() or 1, len(jobs))
    if n <= 1 or len(jobs) < 4:
        try:
            return [_index_one(job) for job in jobs]
        finally:
            if _WORKER_WRITER is not None:
                _WORKER_WRITER.close()
                _WORKER_WRITER = None
    ctx = multiprocessing.get_context("fork")  # workers inherit the imports: no start-up cost per worker
    with ctx.Pool(n, initializer=_single_threaded) as pool:
        # One log per task: logs cost about the same, and chunks of several left one worker idle at the end.
        return pool.map(_index_one, jobs, chunksize=1)


def _indexed_sha(old: IndexedLog | None, st: os.stat_result) -> str:
    """The digest a log must have to be only touched: its indexed copy's, if the size is the same."""
    return old.sha256 if old is not None and old.size == st.st_size else ""


def _single_threaded() -> None:
    global _WORKER_WRITER
    _WORKER_WRITER = None
    os.environ["LLM_MARS_INDEX_THREADS"] = "1"


def update_index(logs_dir: str | os.PathLike[str] = "logs", *, rebuild: bool = False,
                 workers: int | None = None) -> IndexReport:
    """Bring the index of ``logs_dir`` up to date with the ``*.mcap`` files under it (recursively).

    ``workers``: processes indexing logs in parallel (default: one per core; 1 for none).
    """
    started = time.perf_counter()
    root = Path(logs_dir)
    if not root.exists():
        raise StoreError(f"{root}: no such logs folder")
    if not root.is_dir():
        raise StoreError(f"{root}: not a folder (give the folder that holds the .mcap logs)")
    index_dir = index_dir_for(root)
    tables_dir = index_dir / "tables"
    index_dir.mkdir(exist_ok=True)
    report = IndexReport(logs_dir=str(root), index_dir=str(index_dir))
    with _locked(index_dir):
        known = None if rebuild else _load_manifest(index_dir)
        if known is None:
            report.rebuilt = True
            shutil.rmtree(tables_dir, ignore_errors=True)
            known = {}
        found = _find_logs(root, index_dir)
        todo: list[tuple[str, Path, os.stat_result]] = []
        logs: dict[str, IndexedLog] = {}
        for rel, path in found.items():
            st = path.stat()
            old = known.get(rel)
            if old is not None and old.size == st.st_size and old.mtime_ns == st.st_mtime_ns:
                logs[rel] = old
                report.unchanged += 1
                continue
            todo.append((rel, path, st))
        for rel in sorted(set(known) - set(found)):
            _remove_log_files(tables_dir, known[rel].log_id)
            report.removed.append(rel)
        # What may still be needed: the known logs, also those only touched since (their digests tell).
        _remove_strays(tables_dir, {entry.log_id for entry in known.values() if entry.path in found})
        if todo or report.removed or report.rebuilt or not _has_empties(tables_dir):
            writer = _Writer(tables_dir)
            try:
                writer.ensure_empty()
            finally:
                writer.close()
            jobs = [(rel, str(path), st.st_size, st.st_mtime_ns, _indexed_sha(known.get(rel), st), str(tables_dir))
                    for rel, path, st in todo]
            for entry, touched in _run_jobs(jobs, workers):
                if touched:  # touched, not changed: the indexed copy with its new mtime
                    logs[entry.path] = IndexedLog(**{**asdict(known[entry.path]), "mtime_ns": entry.mtime_ns})
                    report.unchanged += 1
                    continue
                logs[entry.path] = entry
                if entry.error is not None:
                    report.failed[entry.path] = entry.error
                else:
                    (report.updated if entry.path in known else report.added).append(entry.path)
            _write_manifest(index_dir, logs)  # something changed, or a touched log has a new mtime
        report.seconds = time.perf_counter() - started
    return report


def indexed_logs(logs_dir: str | os.PathLike[str] = "logs") -> list[IndexedLog]:
    """What the index holds now (empty when there is no index yet)."""
    return list((_load_manifest(index_dir_for(logs_dir)) or {}).values())


def index_warnings(logs_dir: str | os.PathLike[str] = "logs") -> list[str]:
    """One line per log of the folder whose rows are not its whole match: left out of the views (it cannot
    be read), or in them only in part (cut, damaged chunks, gaps recorded by log recover). A query's
    answer is silently short by those logs' rows otherwise."""
    lines = []
    for entry in sorted(indexed_logs(logs_dir), key=lambda e: e.path):
        if entry.error is not None:
            lines.append(f"{entry.path} is not in the views: {entry.error}")
        elif entry.partial is not None:
            lines.append(f"{entry.path} is in the views only in part: {entry.partial}")
    return lines
