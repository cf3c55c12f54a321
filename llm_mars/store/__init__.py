"""The run catalog: SQL (DuckDB) over an incrementally updated Parquet index of the logs. See VIEWS.md."""
from .errors import QueryError, RefusedQueryError, StoreError
from .index import IndexedLog, IndexReport, index_dir_for, indexed_logs, update_index
from .query import QueryResult, check_read_only, connect, format_result, run_query, sql

__all__ = [
    "IndexReport", "IndexedLog", "QueryError", "QueryResult", "RefusedQueryError", "StoreError", "check_read_only",
    "connect", "format_result", "index_dir_for", "indexed_logs", "run_query", "sql", "update_index",
]
