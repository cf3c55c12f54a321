"""What can go wrong with the catalog; each message says what and where."""
from __future__ import annotations


class StoreError(Exception):
    """The logs folder or its index cannot be used as it stands."""


class RefusedQueryError(StoreError):
    """A query that is not a single read-only statement; the message names the statement refused."""


class QueryError(StoreError):
    """DuckDB could not run a (read-only) query: a syntax error, an unknown column, ..."""
