"""The SQL entry point refuses every statement that writes, changes settings or reaches outside the index.

Through the CLI (`llm-mars sql`), against a folder holding a real match log: each refused statement
exits 2 with one line naming the statement, and afterwards the catalog answers as before (nothing
was created, dropped or changed, no file was written).
"""
from __future__ import annotations

from pathlib import Path

import pytest

from .conftest import run_cli

REFUSED = [
    ("INSERT INTO runs VALUES (1)", "INSERT"),
    ("COPY runs TO '{tmp}/out.csv'", "COPY ... TO"),
    ("COPY (SELECT 1) TO '{tmp}/out.parquet' (FORMAT parquet)", "COPY ... TO"),
    ("ATTACH '{tmp}/x.db' AS x", "ATTACH"),
    ("DETACH memory", "DETACH"),
    ("CREATE TABLE t (a INTEGER)", "CREATE TABLE"),
    ("CREATE OR REPLACE VIEW runs AS SELECT 1", "CREATE OR REPLACE"),
    ("CREATE TEMP TABLE t AS SELECT * FROM runs", "CREATE TEMP"),
    ("DROP VIEW runs", "DROP VIEW"),
    ("UPDATE runs SET seed = 1", "UPDATE"),
    ("DELETE FROM runs", "DELETE"),
    ("ALTER VIEW runs RENAME TO r", "ALTER VIEW"),
    ("PRAGMA enable_profiling", "PRAGMA"),
    ("SET enable_external_access = true", "SET"),
    ("RESET lock_configuration", "RESET"),
    ("INSTALL httpfs", "INSTALL"),
    ("LOAD httpfs", "LOAD"),
    ("EXPORT DATABASE '{tmp}/export'", "EXPORT"),
    ("VACUUM", "VACUUM"),
    ("CHECKPOINT", "CHECKPOINT"),
    ("CALL pragma_version()", "CALL"),
    ("EXPLAIN ANALYZE CREATE TABLE t AS SELECT 1", "CREATE TABLE"),
    ("WITH x AS (SELECT 1 AS a) INSERT INTO t SELECT * FROM x", "refused"),
    ("SELECT 1; DROP VIEW runs", "2 statements given"),
    ("", "empty query"),
    ("SELECT '\udcff'", "not valid UTF-8"),  # an undecodable byte of argv (surrogateescape)
]
# Read-only forms that try to read outside the index: DuckDB's own sandbox says no.
SANDBOXED = ["SELECT * FROM read_csv('/etc/passwd')", "SELECT * FROM glob('/etc/*')",
             "SELECT * FROM read_parquet('/etc/*.parquet')", "SELECT * FROM read_text('{tmp}/secret.txt')"]


@pytest.fixture(scope="module")
def logs(short_log: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("sql_logs")
    (d / "a.mcap").write_bytes(short_log.read_bytes())
    return d


def _count_runs(logs: Path) -> str:
    r = run_cli(["sql", "SELECT count(*) AS n, min(run_id) AS run FROM runs", "--logs", str(logs), "--format", "csv"])
    assert r.code == 0, r.err
    return r.out


@pytest.mark.parametrize("query, named", REFUSED)
def test_sql_refuses_writes_with_a_clear_message(logs: Path, tmp_path: Path, query: str, named: str) -> None:
    before = _count_runs(logs)
    r = run_cli(["sql", query.format(tmp=tmp_path), "--logs", str(logs)])
    assert r.code == 2, (r.out, r.err)
    first = r.err.splitlines()[0]
    assert first.startswith("llm-mars sql: error: ") and named in first, first
    assert "Traceback" not in r.err and r.out == ""
    assert list(tmp_path.iterdir()) == []  # nothing written anywhere
    assert _count_runs(logs) == before


@pytest.mark.parametrize("query", SANDBOXED)
def test_sql_cannot_read_outside_the_index(logs: Path, tmp_path: Path, query: str) -> None:
    (tmp_path / "secret.txt").write_text("secret")
    r = run_cli(["sql", query.format(tmp=tmp_path), "--logs", str(logs)])
    assert r.code == 2 and "llm-mars sql: error: " in r.err and "secret" not in r.out
    assert "Traceback" not in r.err


def test_sql_reads_still_work(logs: Path) -> None:
    out = _count_runs(logs)
    assert out.splitlines()[1].startswith("1,run-3-")
