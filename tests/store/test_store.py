"""SQL over runs: the index updates incrementally, the views hold what the logs say, writes are refused."""
from __future__ import annotations

import csv
import io
import json
import os
import shutil
from pathlib import Path

import duckdb
import pytest

from llm_mars.log import LogReader
from llm_mars.msgs import MatchEnded
from llm_mars.synthetic.match_log import SyntheticMatchConfig, write_synthetic_match
from llm_mars.store import (
    QueryError, RefusedQueryError, StoreError, check_read_only, connect, indexed_logs, run_query, sql, update_index,
)
from llm_mars.store.tables import ALL_TABLES, views_markdown

SHORT = dict(duration_s=2.0, truth_hz=10.0, tick_hz=5.0)


def _match(path: Path, seed: int, team: str = "blue") -> Path:
    return write_synthetic_match(path, SyntheticMatchConfig(seed=seed, team=team, run_id=f"run-{seed}", **SHORT))


@pytest.fixture(scope="module")
def template_logs(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("templates")
    _match(root / "a.mcap", 1)
    _match(root / "b.mcap", 2, "green")
    _match(root / "c.mcap", 3)
    return root


@pytest.fixture
def logs(tmp_path, template_logs) -> Path:
    root = tmp_path / "logs"
    (root / "sub").mkdir(parents=True)
    shutil.copy(template_logs / "a.mcap", root / "a.mcap")
    shutil.copy(template_logs / "b.mcap", root / "b.mcap")
    shutil.copy(template_logs / "c.mcap", root / "sub" / "c.mcap")
    return root


def _rows(query: str, logs: Path, update: bool = True) -> list[tuple]:
    return run_query(query, logs, update=update).rows


def test_runs_view_has_one_row_per_log_with_final_scores(logs):
    rows = _rows("SELECT path, run_id, seed, team, score, opponent_score, score_blue, score_green, duration_s, "
                 "end_reason, recovered FROM runs ORDER BY path", logs)
    ended = {p: LogReader(logs / p).records(topics=[MatchEnded.TOPIC])[0].event for p in ("a.mcap", "b.mcap")}
    assert [r[:4] for r in rows] == [("a.mcap", "run-1", 1, "blue"), ("b.mcap", "run-2", 2, "green"),
                                     ("sub/c.mcap", "run-3", 3, "blue")]
    a, b = rows[0], rows[1]
    assert (a[6], a[7]) == (ended["a.mcap"].scores["blue"], ended["a.mcap"].scores["green"])
    assert (a[4], a[5]) == (a[6], a[7])  # blue: our score is blue's
    assert (b[4], b[5]) == (b[7], b[6])  # green: our score is green's
    assert all(r[8] == 2.0 and r[9] == "time_up" and r[10] is False for r in rows)


def test_typed_views_match_the_log(logs):
    records = LogReader(logs / "a.mcap").records()
    n = lambda topic_prefix: sum(1 for r in records if r.topic.startswith(topic_prefix))  # noqa: E731
    counts = dict(_rows("SELECT 'poses', count(*) FROM poses WHERE run_id = 'run-1' UNION ALL "
                        "SELECT 'estimates', count(*) FROM estimates WHERE run_id = 'run-1' UNION ALL "
                        "SELECT 'events', count(*) FROM events WHERE run_id = 'run-1' UNION ALL "
                        "SELECT 'transitions', count(*) FROM transitions WHERE run_id = 'run-1'", logs))
    assert counts["poses"] == n("/truth/")
    assert counts["estimates"] == sum(1 for r in records if r.topic.endswith("/pose_estimate"))
    assert counts["events"] == len(records)
    assert counts["transitions"] == sum(1 for r in records if r.topic.endswith("/bt/transition"))
    truth = next(r for r in records if r.topic == "/truth/black_samurai/pose" and r.log_time_ns == 500_000_000)
    x, y, yaw = truth.event.xy_yaw()
    got = _rows("SELECT x_m, y_m, yaw_rad FROM poses WHERE run_id = 'run-1' AND robot = 'black_samurai' "
                "AND t_ns = 500000000", logs, update=False)
    assert got == [(pytest.approx(x), pytest.approx(y), pytest.approx(yaw))]


def test_estimate_error_is_the_distance_to_the_truth_at_the_same_instant(logs):
    records = LogReader(logs / "a.mcap").records()
    est = next(r for r in records if r.topic == "/orange_shogun/pose_estimate" and r.log_time_ns == 1_000_000_000)
    tru = next(r for r in records if r.topic == "/truth/orange_shogun/pose" and r.log_time_ns == 1_000_000_000)
    (ex, ey, _), (tx, ty, _) = est.event.xy_yaw(), tru.event.xy_yaw()
    got = _rows("SELECT error_m FROM estimates WHERE run_id = 'run-1' AND robot = 'orange_shogun' "
                "AND t_ns = 1000000000", logs)
    assert got == [(pytest.approx(((ex - tx) ** 2 + (ey - ty) ** 2) ** 0.5),)]
    # Truth is logged at 10 Hz here, estimates at 40 Hz: in between there is nothing to compare with.
    assert _rows("SELECT count(*) FROM estimates WHERE run_id = 'run-1' AND error_m IS NULL", logs,
                 update=False) == [(2 * 60,)]


def test_index_updates_only_what_changed(logs, template_logs):
    first = update_index(logs)
    assert sorted(first.added) == ["a.mcap", "b.mcap", "sub/c.mcap"] and first.rebuilt
    again = update_index(logs)
    assert (again.added, again.updated, again.removed, again.unchanged) == ([], [], [], 3)
    os.utime(logs / "a.mcap", ns=(1, 1))  # touched, same content: not re-indexed
    assert update_index(logs).unchanged == 3
    assert next(e for e in indexed_logs(logs) if e.path == "a.mcap").mtime_ns == 1  # remembered: not hashed again
    _match(logs / "b.mcap", 22, "blue")  # rewritten
    (logs / "sub" / "c.mcap").unlink()
    shutil.copy(template_logs / "c.mcap", logs / "d.mcap")
    report = update_index(logs)
    assert (report.added, report.updated, report.removed, report.unchanged) == (["d.mcap"], ["b.mcap"],
                                                                                ["sub/c.mcap"], 1)
    assert _rows("SELECT path, seed FROM runs ORDER BY path", logs, update=False) == [
        ("a.mcap", 1), ("b.mcap", 22), ("d.mcap", 3)]
    assert _rows("SELECT count(DISTINCT log_id) FROM events", logs, update=False) == [(3,)]
    assert sorted(e.path for e in indexed_logs(logs)) == ["a.mcap", "b.mcap", "d.mcap"]


def test_a_bad_file_is_reported_and_the_rest_indexed(logs):
    (logs / "junk.mcap").write_text("not a log")
    report = update_index(logs)
    assert list(report.failed) == ["junk.mcap"] and "not an MCAP file" in report.failed["junk.mcap"]
    assert _rows("SELECT count(*) FROM runs", logs, update=False) == [(3,)]
    assert update_index(logs).failed == {}  # not retried until it changes


def test_an_unfinished_log_is_indexed_as_recovered(logs):
    data = (logs / "a.mcap").read_bytes()
    (logs / "cut.mcap").write_bytes(data[: len(data) * 2 // 3])
    rows = _rows("SELECT recovered, end_reason, messages > 0, duration_s < 2.0 FROM runs WHERE path = 'cut.mcap'", logs)
    assert rows == [(True, None, True, True)]


def test_an_empty_logs_folder_has_empty_views(tmp_path):
    assert _rows("SELECT count(*) FROM runs", tmp_path) == [(0,)]
    assert [c for c, _ in _describe("estimates", tmp_path)][:4] == ["run_id", "log_id", "t_ns", "t_s"]
    with pytest.raises(StoreError, match="no such logs folder"):
        sql("SELECT 1", tmp_path / "missing")


def _describe(view: str, logs: Path) -> list[tuple[str, str]]:
    return [(r[0], r[1]) for r in _rows(f"DESCRIBE {view}", logs, update=False)]


def test_views_have_the_documented_columns_and_views_md_is_current(logs):
    update_index(logs)
    for table in ALL_TABLES:
        assert _describe(table.name, logs) == [(c.name, c.type) for c in table.columns], table.name
    doc = (Path(__file__).resolve().parents[2] / "llm_mars" / "store" / "VIEWS.md").read_text()
    assert doc == views_markdown(), "VIEWS.md is generated: write views_markdown() to it"


@pytest.mark.parametrize("statement, named", [
    ("INSERT INTO runs VALUES (1)", "INSERT"),
    ("UPDATE runs SET seed = 1", "UPDATE"),
    ("DELETE FROM runs", "DELETE"),
    ("COPY runs TO 'out.csv'", "COPY ... TO"),
    ("ATTACH 'x.db'", "ATTACH"),
    ("CREATE TABLE t AS SELECT 1", "CREATE TABLE"),
    ("DROP VIEW runs", "DROP VIEW"),
    ("ALTER VIEW runs RENAME TO r", "ALTER VIEW"),
    ("INSTALL httpfs", "INSTALL"),
    ("LOAD httpfs", "LOAD"),
    ("PRAGMA version", "PRAGMA"),
    ("SET threads = 1", "SET"),
    ("EXPORT DATABASE 'dump'", "EXPORT"),
    ("CALL pragma_version()", "CALL"),
    ("EXPLAIN ANALYZE DELETE FROM runs", "DELETE"),
])
def test_statements_that_are_not_read_only_are_refused_by_name(statement, named):
    with pytest.raises(RefusedQueryError, match=rf"^{named} statement refused"):
        check_read_only(statement)


def test_read_only_forms_are_accepted_and_only_one_statement(logs):
    for q in ("SELECT 1", "WITH a AS (SELECT 1 AS x) SELECT x FROM a", "FROM runs", "VALUES (1)", "DESCRIBE runs",
              "SHOW TABLES", "SUMMARIZE scores", "EXPLAIN SELECT * FROM runs"):
        assert check_read_only(q)
    with pytest.raises(RefusedQueryError, match="2 statements given"):
        check_read_only("SELECT 1; DROP VIEW runs")
    with pytest.raises(QueryError, match="does not parse"):
        sql("SELEC 1", logs)


def test_the_connection_cannot_touch_files_outside_the_index(logs, tmp_path):
    outside = tmp_path / "secret.csv"
    outside.write_text("a\n1\n")
    with pytest.raises(QueryError, match="disabled by configuration"):
        sql(f"SELECT * FROM read_csv('{outside}')", logs)
    con = connect(logs)
    with pytest.raises(duckdb.Error, match="locked"):
        con.execute("SET enable_external_access = true")
    con.close()


def test_the_working_directory_spill_folder_is_not_readable(logs, tmp_path, monkeypatch):
    # DuckDB's default spill folder is ".tmp" in the working directory, which it may always read.
    monkeypatch.chdir(tmp_path)
    (tmp_path / ".tmp").mkdir()
    (tmp_path / ".tmp" / "secret.txt").write_text("secret")
    for query in ("SELECT * FROM read_text('.tmp/secret.txt')", f"SELECT * FROM glob('{tmp_path}/.tmp/*')"):
        with pytest.raises(QueryError, match="disabled by configuration"):
            sql(query, logs)
    assert "1" in sql("SELECT 1 AS one", logs)  # the control


def test_a_query_that_runs_too_long_is_stopped(logs):
    with pytest.raises(QueryError, match="ran longer than 0.5 s"):
        sql("SELECT count(*) FROM range(1000000000000)", logs, timeout_s=0.5)
    with pytest.raises(QueryError, match="ran longer"):
        sql("WITH RECURSIVE t(n) AS (SELECT 1 UNION ALL SELECT n + 1 FROM t) SELECT count(*) FROM t", logs,
            timeout_s=0.5)
    assert "3" in sql("SELECT count(*) FROM range(3)", logs, timeout_s=0.5)  # a quick one is not


def test_formats(logs):
    text = sql("SELECT path, score FROM runs ORDER BY path", logs, "table")
    assert "path" in text and "a.mcap" in text and text.rstrip().endswith("3 rows")
    rows = list(csv.reader(io.StringIO(sql("SELECT path, seed FROM runs ORDER BY path", logs, "csv"))))
    assert rows == [["path", "seed"], ["a.mcap", "1"], ["b.mcap", "2"], ["sub/c.mcap", "3"]]
    records = json.loads(sql("SELECT team, total, breakdown FROM scores WHERE run_id = 'run-1' ORDER BY t_ns, team "
                             "LIMIT 1", logs, "json"))
    assert set(records[0]) == {"team", "total", "breakdown"} and isinstance(records[0]["breakdown"], dict)
    with pytest.raises(ValueError, match="unknown format 'xml'"):
        sql("SELECT 1", logs, "xml")
