"""``sql(query)``: read-only SQL over the runs in a logs folder.

The connection is in memory, with views over the index's Parquet files; it can
read files under the index only (``enable_external_access`` off,
``allowed_directories`` the index, configuration locked). Before a query runs,
DuckDB's own parser checks that it is one read-only statement: anything else is
refused with the statement named.
"""
from __future__ import annotations

import csv
import datetime as dt
import decimal
import io
import json
import os
import shutil
import threading
import time
from dataclasses import dataclass
from typing import Any, Literal

import duckdb

from .errors import QueryError, RefusedQueryError, StoreError
from .index import index_dir_for, update_index
from .tables import ALL_TABLES

Format = Literal["table", "csv", "json"]
FORMATS: tuple[str, ...] = ("table", "csv", "json")
READ_ONLY_FORMS = "SELECT, WITH ... SELECT, FROM, VALUES, DESCRIBE, SHOW, SUMMARIZE, EXPLAIN"


def _keyword(statement_text: str) -> str:
    """The statement's leading keyword(s), as a reader would name it ("COPY ... TO", "INSTALL")."""
    words = statement_text.strip().split()
    if not words:
        return "empty"
    first = words[0].upper().rstrip(";")
    if first == "COPY":
        upper = [w.upper() for w in words]
        return "COPY ... TO" if "TO" in upper else ("COPY ... FROM" if "FROM" in upper else "COPY")
    if first in ("CREATE", "DROP", "ALTER") and len(words) > 1:
        second = words[1].upper()
        if second in ("OR", "TEMP", "TEMPORARY", "UNIQUE") and len(words) > 2:
            return f"{first} {' '.join(w.upper() for w in words[1:3])}"
        return f"{first} {second}"
    return first


def check_read_only(query: str) -> str:
    """The query's single statement, if it is read-only; raises RefusedQueryError (or QueryError) otherwise."""
    if not isinstance(query, str):
        raise QueryError(f"the query must be text, got {type(query).__name__}")
    try:
        query.encode("utf-8")
    except UnicodeEncodeError as e:  # undecodable bytes from argv (surrogateescape): DuckDB raises TypeError
        raise QueryError(f"the query is not valid UTF-8 text (undecodable byte at character {e.start})") from None
    try:
        statements = duckdb.extract_statements(query)
    except duckdb.Error as e:
        raise QueryError(f"the query does not parse: {e}") from None
    if not statements:
        raise RefusedQueryError("empty query: give one read-only statement (" + READ_ONLY_FORMS + ")")
    if len(statements) > 1:
        names = ", ".join(_keyword(s.query) for s in statements)
        raise RefusedQueryError(f"{len(statements)} statements given ({names}); run one read-only statement at a time")
    statement = statements[0]
    kind = statement.type
    if kind == duckdb.StatementType.SELECT:
        return statement.query
    if kind == duckdb.StatementType.EXPLAIN:
        # EXPLAIN ANALYZE runs its statement: only the explanation of a read-only statement is allowed.
        words = statement.query.strip().split(None, 2)
        rest = " ".join(words[2:] if len(words) > 1 and words[1].upper() == "ANALYZE" else words[1:])
        check_read_only(rest)
        return statement.query
    raise RefusedQueryError(
        f"{_keyword(statement.query)} statement refused ({kind.name.lower()}): the run catalog is read-only; "
        f"use one of {READ_ONLY_FORMS}"
    )


def connect(logs_dir: str | os.PathLike[str] = "logs", *, update: bool = True) -> duckdb.DuckDBPyConnection:
    """A read-only connection with one view per table (VIEWS.md); indexes new or changed logs first if ``update``."""
    if update:
        update_index(logs_dir)
    tables_dir = (index_dir_for(logs_dir) / "tables").resolve()
    if not tables_dir.is_dir():
        raise StoreError(f"{logs_dir}: no index yet (run `llm-mars sql` without --no-update, or update_index)")
    con = duckdb.connect(":memory:")
    # DuckDB may read and write its spill directory whatever allowed_directories says; by default that
    # is ".tmp" in the working directory, which would let a query read the files there.
    spill = index_dir_for(logs_dir).resolve() / "spill"
    spill.mkdir(parents=True, exist_ok=True)
    con.execute("SET temp_directory = ?", [str(spill)])
    con.execute("SET allowed_directories = ?", [[str(tables_dir) + os.sep]])
    con.execute("SET enable_external_access = false")
    for table in ALL_TABLES:
        glob = str(tables_dir / table.name / "*.parquet").replace("'", "''")
        con.execute(f"CREATE VIEW {table.name} AS SELECT * FROM read_parquet('{glob}')")
    con.execute("SET lock_configuration = true")
    return con


@dataclass(frozen=True)
class QueryResult:
    columns: list[str]
    types: list[str]
    rows: list[tuple[Any, ...]]


DEFAULT_TIMEOUT_S = 60.0  # a query over a hundred logs takes well under a second


def run_query(query: str, logs_dir: str | os.PathLike[str] = "logs", *, update: bool = True,
              con: duckdb.DuckDBPyConnection | None = None, timeout_s: float = DEFAULT_TIMEOUT_S) -> QueryResult:
    statement = check_read_only(query)
    own = con is None
    con = con or connect(logs_dir, update=update)
    try:
        rows, description = _bounded(con, statement, timeout_s)
        return QueryResult([d[0] for d in description], [str(d[1]) for d in description], rows)
    finally:
        if own:
            con.close()


def _bounded(con: duckdb.DuckDBPyConnection, statement: str, timeout_s: float) -> tuple[list[tuple[Any, ...]], list]:
    """Run a statement in a worker thread, interrupted after ``timeout_s`` or on Ctrl-C: DuckDB holds no
    Python lock while it works, so the main thread stays free to stop it (an unbounded recursive CTE,
    a range of a trillion rows)."""
    out: dict[str, Any] = {}

    def work() -> None:
        try:
            cursor = con.execute(statement)
            out["rows"], out["description"] = cursor.fetchall(), cursor.description or []
        except duckdb.Error as e:
            out["error"] = e

    worker = threading.Thread(target=work, name="llm-mars-sql", daemon=True)
    worker.start()
    deadline = time.monotonic() + timeout_s
    try:
        while worker.is_alive():
            worker.join(0.05)
            if worker.is_alive() and time.monotonic() > deadline:
                con.interrupt()
                worker.join()
                raise QueryError(f"the query ran longer than {timeout_s:g} s and was stopped "
                                 f"(--timeout SECONDS allows more)")
    except KeyboardInterrupt:
        con.interrupt()
        worker.join()
        raise
    if "error" in out:
        e = out["error"]
        raise QueryError(f"{type(e).__name__}: {e}") from None
    return out["rows"], out["description"]


def _jsonable(value: Any) -> Any:
    if isinstance(value, (dt.datetime, dt.date, dt.time)):
        return value.isoformat()
    if isinstance(value, dt.timedelta):
        return value.total_seconds()
    if isinstance(value, decimal.Decimal):
        return float(value)
    if isinstance(value, (bytes, bytearray, memoryview)):
        return bytes(value).hex()
    if isinstance(value, (set, frozenset)):
        return sorted(value)
    return str(value)


def _json_value(value: Any, type_name: str) -> Any:
    if type_name == "JSON" and isinstance(value, str):
        try:
            return json.loads(value)
        except ValueError:
            return value
    return value


def format_result(result: QueryResult, fmt: str = "table", *, max_rows: int = 200, width: int | None = None) -> str:
    if fmt == "json":
        records = [{c: _json_value(v, t) for c, t, v in zip(result.columns, result.types, row)} for row in result.rows]
        return json.dumps(records, default=_jsonable, ensure_ascii=False, indent=1)
    if fmt == "csv":
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(result.columns)
        for row in result.rows:
            writer.writerow(["" if v is None else (json.dumps(v, default=_jsonable) if isinstance(v, (dict, list))
                                                   else v) for v in row])
        return buf.getvalue()
    if fmt != "table":
        raise ValueError(f"unknown format {fmt!r}; use one of {', '.join(FORMATS)}")
    from rich.console import Console
    from rich.table import Table

    table = Table(show_lines=False, header_style="bold")
    for name, type_name in zip(result.columns, result.types):
        table.add_column(f"{name}\n{type_name.lower()}", overflow="fold")
    for row in result.rows[:max_rows]:
        table.add_row(*("NULL" if v is None else str(v) for v in row))
    buf = io.StringIO()
    console = Console(file=buf, width=width or shutil.get_terminal_size((160, 40)).columns, color_system=None,
                      force_terminal=False, highlight=False)
    console.print(table)
    shown = min(len(result.rows), max_rows)
    footer = f"{len(result.rows)} row{'s' if len(result.rows) != 1 else ''}"
    if shown < len(result.rows):
        footer += f" ({shown} shown; use --format csv or json for all)"
    return buf.getvalue() + footer + "\n"


def sql(query: str, logs_dir: str | os.PathLike[str] = "logs", fmt: str = "table", *, update: bool = True,
        max_rows: int = 200, timeout_s: float = DEFAULT_TIMEOUT_S) -> str:
    """Run one read-only SQL statement over the runs in ``logs_dir``; the result as a table, CSV or JSON."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown format {fmt!r}; use one of {', '.join(FORMATS)}")
    return format_result(run_query(query, logs_dir, update=update, timeout_s=timeout_s), fmt, max_rows=max_rows)
