"""Run catalog: indexing 100 match logs (goal <= 30 s), a typical query (<= 200 ms), a no-op re-index (<= 1 s).

Logs are real 100 s matches recorded by the match runner (``bench.match_log``: about
27 MB and 45k messages each, camera JPEGs and LiDAR scans included). Two distinct
matches are recorded and copied to make the hundred: indexing cost does not depend
on the content being distinct, and playing 100 matches would dominate the benchmark.
Recording is not part of any figure. Indexing is timed in wall clock and in CPU time
(this process and its worker processes): on a shared machine the second says what
the indexer costs, the first what the others left of the cores.
"""
from __future__ import annotations

import os
import resource
import shutil
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from .match_log import record_match
from ..store.index import update_index
from ..store.query import connect, sql
from . import steps

GOALS = {"index_100_logs_s": 30.0, "typical_query_ms": 200.0, "noop_reindex_s": 1.0}

QUERIES = {
    "final_scores": "SELECT run_id, seed, team, score, opponent_score FROM runs ORDER BY score DESC LIMIT 10",
    "estimate_error_per_robot": "SELECT robot, avg(error_m) AS mean_m, max(error_m) AS max_m FROM estimates "
                                "GROUP BY robot",
    "failures_by_node": "SELECT node_name, reason, count(*) AS n FROM transitions WHERE status = 'FAILURE' "
                        "GROUP BY ALL ORDER BY n DESC",
    "score_timeline_one_run": "SELECT t_s, team, total FROM scores WHERE log_id = (SELECT min(log_id) FROM runs) "
                              "ORDER BY t_ns",
    "events_per_topic": "SELECT topic, count(*) FROM events GROUP BY topic ORDER BY 2 DESC",
}


def _median_ms(fn, n: int) -> float:
    times = []
    for _ in range(n):
        t = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times)


def _cpu_s() -> float:
    """CPU seconds of this process and of its children that have ended (the index workers)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def run(quick: bool = False) -> dict[str, Any]:
    n_logs = 10 if quick else 100
    distinct = 1 if quick else 2
    match_s = 5.0 if quick else 100.0
    repeats = 5 if quick else 9
    result: dict[str, Any] = {"config": {"logs": n_logs, "distinct_matches": distinct, "match_s": match_s,
                                         "query_repeats": repeats, "cpu_count": os.cpu_count()},
                              "goals": GOALS}
    with tempfile.TemporaryDirectory() as d:
        root = Path(d) / "logs"
        sources = [record_match(Path(d) / f"src{i}.mcap", match_s, seed=i + 1)
                   for i in steps(range(distinct), "recording matches")]
        root.mkdir(parents=True)
        for i in range(n_logs):
            shutil.copy(sources[i % distinct], root / f"match_{i:03d}.mcap")
        size = sum(p.stat().st_size for p in root.glob("*.mcap"))
        result["logs_mb"] = size / 1e6
        cpu = _cpu_s()
        first = update_index(root)
        result["index_s"] = first.seconds
        result["index_cpu_s"] = _cpu_s() - cpu
        result["index_per_log_s"] = first.seconds / n_logs
        noop = update_index(root)
        result["noop_reindex_s"] = noop.seconds
        (root / "match_000.mcap").unlink()
        shutil.copy(sources[1 % distinct], root / "match_000.mcap")
        one = update_index(root)
        result["one_changed_reindex_s"] = one.seconds
        index_bytes = sum(p.stat().st_size for p in (root / ".llm_mars_index").rglob("*") if p.is_file())
        result["index_mb"] = index_bytes / 1e6
        con = connect(root, update=False)
        result["index_messages"] = con.execute("SELECT sum(messages) FROM runs").fetchone()[0]
        result["query_ms_open_connection"] = {name: _median_ms(lambda q=q: con.execute(q).fetchall(), repeats)
                                              for name, q in QUERIES.items()}
        con.close()
        # What a user waits for: connect, no-op index check, parse check, run, format.
        result["query_ms_end_to_end"] = {name: _median_ms(lambda q=q: sql(q, root), repeats)
                                         for name, q in QUERIES.items()}
    typical = statistics.median(result["query_ms_end_to_end"].values())
    result["typical_query_ms"] = typical
    result["meets_goals"] = {
        "index_100_logs_s": result["index_s"] * (100 / n_logs) <= GOALS["index_100_logs_s"],
        "typical_query_ms": typical <= GOALS["typical_query_ms"],
        "noop_reindex_s": result["noop_reindex_s"] <= GOALS["noop_reindex_s"],
    }
    return result
