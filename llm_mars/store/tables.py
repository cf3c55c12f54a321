"""The catalog's tables: one SQL query each over a log's staged messages.

Indexing stages a log's messages as ``ev(run_id, log_id, topic, kind, robot,
t_ns, json)`` (kind is the event class name, robot the robot named in the
topic), and what the log lacks as ``gp(run_id, log_id, start_ns, end_ns,
topics, messages, bytes, offset_bytes, reason, source)`` (one row per gap,
``log.gaps.LogGap``), and writes each query's result to Parquet. The same
definitions, with their column descriptions, produce VIEWS.md, and a test
checks that the two agree.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass


@dataclass(frozen=True)
class Column:
    name: str
    type: str  # DuckDB type as DESCRIBE prints it
    doc: str


@dataclass(frozen=True)
class Table:
    name: str
    doc: str
    columns: tuple[Column, ...]
    sql: str  # a SELECT over ev producing exactly `columns`, in order


def _j(spec: dict) -> str:
    """A json_transform structure literal."""
    return "'" + json.dumps(spec, separators=(",", ":")) + "'"


_PREFIX = (
    Column("run_id", "VARCHAR", "RunStarted.run_id of the log (the log_id where the log has no RunStarted)"),
    Column("log_id", "VARCHAR", "stable id of the log file (from its path under the logs folder); join key"),
    Column("t_ns", "BIGINT", "simulation time [ns]"),
    Column("t_s", "DOUBLE", "simulation time [s]"),
)
_PREFIX_SQL = "run_id, log_id, t_ns, t_ns / 1e9 AS t_s"

_POSE = {"pose": {"position": {"x": "DOUBLE", "y": "DOUBLE"},
                  "orientation": {"x": "DOUBLE", "y": "DOUBLE", "z": "DOUBLE", "w": "DOUBLE"}}}
_YAW = ("atan2(2 * (j.pose.orientation.w * j.pose.orientation.z + j.pose.orientation.x * j.pose.orientation.y),"
        " 1 - 2 * (j.pose.orientation.y ^ 2 + j.pose.orientation.z ^ 2))")


def _simple(name: str, doc: str, kind: str, fields: list[tuple[str, str, str]]) -> Table:
    """A table with one row per event of one kind; fields are (column, DuckDB type, doc), read by name."""
    spec = {f: t for f, t, _ in fields}
    cols = list(_PREFIX)
    select = [_PREFIX_SQL]
    for f, t, d in fields:
        cols.append(Column(f, t, d))
        select.append(f"j.{f} AS {f}")
    sql = (f"SELECT {', '.join(select)} FROM (SELECT *, json_transform(json, {_j(spec)}) AS j "
           f"FROM ev WHERE kind = '{kind}') ORDER BY t_ns")
    return Table(name, doc, tuple(cols), sql)


def _pose_table(name: str, doc: str, kind: str, extra_cols: tuple[Column, ...] = (), extra_sql: str = "",
                join: str = "") -> Table:
    cols = (*_PREFIX, Column("robot", "VARCHAR", "the robot named in the topic"),
            Column("x_m", "DOUBLE", "x in the field frame [m] (0..2, across)"),
            Column("y_m", "DOUBLE", "y in the field frame [m] (0..3, along)"),
            Column("yaw_rad", "DOUBLE", "heading [rad], counter-clockwise from +x"), *extra_cols)
    sql = (f"SELECT p.run_id, p.log_id, p.t_ns, p.t_ns / 1e9 AS t_s, p.robot, p.x_m, p.y_m, p.yaw_rad{extra_sql} "
           f"FROM (SELECT run_id, log_id, t_ns, robot, j.pose.position.x AS x_m, j.pose.position.y AS y_m, "
           f"{_YAW} AS yaw_rad FROM (SELECT *, json_transform(json, {_j(_POSE)}) AS j FROM ev "
           f"WHERE kind = '{kind}')) p {join} ORDER BY p.t_ns, p.robot")
    return Table(name, doc, cols, sql)


_TRUTH_AT = (
    f"LEFT JOIN (SELECT t_ns, robot, json_transform(json, {_j(_POSE)}) AS j FROM ev WHERE kind = 'TruthPose') tr "
    "ON tr.t_ns = p.t_ns AND tr.robot = p.robot "
    f"ASOF LEFT JOIN (SELECT t_ns, robot, json_transform(json, {_j({'covariance': ['DOUBLE'], 'effective_particles': 'DOUBLE'})})"
    # A covariance is published when it changes: an estimate has the latest one at or before it.
    " AS c FROM ev WHERE kind = 'PoseCovariance') cv ON cv.robot = p.robot AND cv.t_ns <= p.t_ns"
)
_TR_YAW = _YAW.replace("j.pose", "tr.j.pose")

TABLES: tuple[Table, ...] = (
    _simple("commands", "The operator's commands (/operator/command).", "CommandReceived", [
        ("command_id", "BIGINT", "command number within the run"),
        ("text", "VARCHAR", "what the operator said"),
        ("benchmark_item", "JSON", "the benchmark item the command came from, or NULL"),
    ]),
    _simple("trees", "Generated behaviour trees (/{robot}/bt/tree).", "TreeGenerated", [
        ("robot", "VARCHAR", "robot the tree is for"),
        ("command_id", "BIGINT", "the command it answers"),
        ("model_id", "VARCHAR", "model that wrote it (\"hand\" for hand-written trees)"),
        ("base_hash", "VARCHAR", "base model hash"),
        ("adapter_id", "VARCHAR", "adapter name"),
        ("adapter_hash", "VARCHAR", "adapter hash"),
        ("decoding", "JSON", "decoding settings"),
        ("xml", "VARCHAR", "the BehaviorTree.CPP v4 XML"),
    ]),
    _simple("ticks", "Tree ticks at 10 Hz (/{robot}/bt/tick).", "TreeTicked", [
        ("robot", "VARCHAR", "robot"),
        ("tick", "BIGINT", "tick number"),
        ("status", "VARCHAR", "root status after the tick"),
    ]),
    _simple("transitions", "Behaviour-tree node status changes (/{robot}/bt/transition).", "NodeTransitioned", [
        ("robot", "VARCHAR", "robot"),
        ("node_id", "VARCHAR", "stable path of the node in the XML (\"0/1/3\")"),
        ("node_name", "VARCHAR", "node name (TakeStack, Sequence, ...)"),
        ("node_type", "VARCHAR", "Action, Condition, Control, Decorator"),
        ("previous", "VARCHAR", "status before"),
        ("status", "VARCHAR", "status after: IDLE, RUNNING, SUCCESS, FAILURE, SKIPPED"),
        ("reason", "VARCHAR", "why it failed, where given"),
    ]),
    _pose_table("poses", "True poses of every robot (/truth/{robot}/pose).", "TruthPose"),
    _pose_table(
        "estimates",
        "Pose estimates of our robots (/{robot}/pose_estimate), with the filter's covariance at that time (the latest "
        "published at or before it: it is published when it changes) and the error against the true pose logged at "
        "the same instant (NULL where there is none).",
        "PoseEstimated",
        (Column("var_x_m2", "DOUBLE", "variance of x [m^2] (the latest PoseCovariance at or before t_ns), or NULL"),
         Column("var_y_m2", "DOUBLE", "variance of y [m^2], or NULL"),
         Column("var_yaw_rad2", "DOUBLE", "variance of yaw [rad^2], or NULL"),
         Column("effective_particles", "DOUBLE", "effective particle count, or NULL"),
         Column("error_m", "DOUBLE", "distance to the true pose at the same t_ns [m], or NULL"),
         Column("yaw_error_rad", "DOUBLE", "|heading error| against the true pose [rad], or NULL")),
        (", cv.c.covariance[1] AS var_x_m2, cv.c.covariance[5] AS var_y_m2, cv.c.covariance[9] AS var_yaw_rad2, "
         "cv.c.effective_particles AS effective_particles, "
         "sqrt((p.x_m - tr.j.pose.position.x) ^ 2 + (p.y_m - tr.j.pose.position.y) ^ 2) AS error_m, "
         f"abs(atan2(sin(p.yaw_rad - {_TR_YAW}), cos(p.yaw_rad - {_TR_YAW}))) AS yaw_error_rad"),
        _TRUTH_AT,
    ),
    _simple("odometry", "Wheel odometry of our robots at 40 Hz (/{robot}/odom), body frame.", "WheelOdometry", [
        ("robot", "VARCHAR", "robot"),
        ("dx_m", "DOUBLE", "forward displacement since the previous reading [m]"),
        ("dy_m", "DOUBLE", "leftward displacement [m]"),
        ("dyaw_rad", "DOUBLE", "rotation [rad]"),
        ("vx_mps", "DOUBLE", "forward speed [m/s]"),
        ("vy_mps", "DOUBLE", "leftward speed [m/s]"),
        ("wz_radps", "DOUBLE", "yaw rate [rad/s]"),
    ]),
    _simple("scores", "Score changes (/score): one row each time a team's score is recomputed.", "ScoreChanged", [
        ("team", "VARCHAR", "blue or green"),
        ("total", "BIGINT", "the team's score"),
        ("breakdown", "JSON", "rule -> points"),
    ]),
    _simple("actions", "Mechanism actions started, succeeded, failed or halted (/{robot}/action).", "ActionOutcome", [
        ("robot", "VARCHAR", "robot"),
        ("action", "VARCHAR", "take_stack, restack, place_cake, collect_cherries, ..."),
        ("phase", "VARCHAR", "started, succeeded, failed, halted"),
        ("reason", "VARCHAR", "why, where given"),
        ("params", "JSON", "the action's parameters"),
    ]),
    _simple("elements", "Game elements moving between places and holders (/world/elements).", "ElementChanged", [
        ("element_id", "VARCHAR", "layer_<colour>_<stack>_<i> or cherry_<support>_<i>"),
        ("kind", "VARCHAR", "layer or cherry"),
        ("change", "VARCHAR", "taken, placed, dropped, in_basket, on_cake"),
        ("place", "VARCHAR", "where it now is (absolute field name), or NULL"),
        ("holder", "VARCHAR", "robot holding it, or NULL"),
        ("x_m", "DOUBLE", "x [m]"),
        ("y_m", "DOUBLE", "y [m]"),
        ("robot", "VARCHAR", "who caused the change"),
    ]),
    _simple("collisions", "Collisions (/{robot}/collision).", "CollisionDetected", [
        ("robot", "VARCHAR", "robot"),
        ("other", "VARCHAR", "the other robot, \"border\" or a support"),
        ("x_m", "DOUBLE", "x [m]"),
        ("y_m", "DOUBLE", "y [m]"),
    ]),
    _simple("questions", "Operator questions (/operator/question).", "QuestionAsked", [
        ("question_id", "BIGINT", "question number"),
        ("text", "VARCHAR", "the question"),
        ("robot", "VARCHAR", "robot asked about, NULL for the team"),
        ("at_ns", "BIGINT", "the moment of the match it is about [ns]"),
    ]),
    _simple("answers", "Answers given (/operator/answer).", "AnswerGiven", [
        ("question_id", "BIGINT", "the question answered"),
        ("text", "VARCHAR", "the answer"),
        ("adapter", "VARCHAR", "QA adapter name"),
        ("adapter_hash", "VARCHAR", "QA adapter hash"),
        ("context_hash", "VARCHAR", "hash of the context the answer was given from"),
    ]),
    Table(
        "events",
        "Every message of every log, as JSON. Camera frames (/camera/image/compressed) keep everything but their "
        "`data` (the JPEG), which is left out of the index.",
        (*_PREFIX, Column("topic", "VARCHAR", "topic"), Column("kind", "VARCHAR", "event type (class name)"),
         Column("robot", "VARCHAR", "the robot named in the topic, or NULL"),
         Column("json", "VARCHAR", "the message as logged (JSON text: use ->, ->> and json_extract on it)")),
        "SELECT run_id, log_id, t_ns, t_ns / 1e9 AS t_s, topic, kind, robot, "
        "CASE WHEN kind = 'CompressedImage' THEN json_merge_patch(json, '{\"data\":null}')::VARCHAR ELSE json END "
        "AS json FROM ev",
    ),
)

_RUN_SPEC = {"run_id": "VARCHAR", "seed": "BIGINT", "team": "VARCHAR", "opponents": "VARCHAR",
             "package_version": "VARCHAR", "base_model": "JSON", "adapters": "JSON", "config": "JSON"}

RUNS = Table(
    "runs",
    "One row per log: what was run and how it ended. Final scores come from MatchEnded, or from the last "
    "ScoreChanged of each team where the log has no MatchEnded (a cut or crashed run).",
    (
        Column("run_id", "VARCHAR", "run id (RunStarted.run_id; the log_id where the log has none)"),
        Column("log_id", "VARCHAR", "stable id of the log file"),
        Column("path", "VARCHAR", "the log's path under the logs folder"),
        Column("seed", "BIGINT", "the run's seed"),
        Column("team", "VARCHAR", "our team: blue or green"),
        Column("opponents", "VARCHAR", "the opponents' behaviour"),
        Column("package_version", "VARCHAR", "llm_mars version that recorded it"),
        Column("base_model", "JSON", "{id, hash} of the base model, or NULL"),
        Column("adapters", "JSON", "[{id, hash}] of the adapters"),
        Column("config", "JSON", "the run's config"),
        Column("started_ns", "BIGINT", "time of RunStarted [ns]"),
        Column("ended_ns", "BIGINT", "time of MatchEnded, or of the last message [ns]"),
        Column("duration_s", "DOUBLE", "ended_ns - started_ns [s]"),
        Column("end_reason", "VARCHAR", "MatchEnded.reason (time_up, all_trees_done, stopped), NULL if it never ended"),
        Column("score", "BIGINT", "our team's final score"),
        Column("opponent_score", "BIGINT", "the other team's final score"),
        Column("score_blue", "BIGINT", "blue's final score"),
        Column("score_green", "BIGINT", "green's final score"),
        Column("messages", "BIGINT", "messages in the log"),
        Column("recovered", "BOOLEAN", "the log was unfinished (crashed run): what its closed chunks hold"),
        Column("gaps", "BIGINT", "stretches the log lacks (rows of `gaps`: damaged chunks); 0 for a whole log"),
        Column("sha256", "VARCHAR", "content hash of the log file"),
        Column("size_bytes", "BIGINT", "file size"),
    ),
    # Placeholders {path}, {recovered}, {sha256}, {size} are SQL literals filled by the indexer. The CTEs
    # read by several subqueries are MATERIALIZED: each is then computed once, not once per reader.
    f"""
WITH rs AS MATERIALIZED (SELECT t_ns, json_transform(json, {_j(_RUN_SPEC)}) AS j FROM ev
                         WHERE kind = 'RunStarted' ORDER BY t_ns LIMIT 1),
     me AS MATERIALIZED (SELECT t_ns, json FROM ev WHERE kind = 'MatchEnded' ORDER BY t_ns LIMIT 1),
     sc AS (SELECT json ->> '$.team' AS team, arg_max((json ->> '$.total')::BIGINT, t_ns) AS total
            FROM ev WHERE kind = 'ScoreChanged' GROUP BY 1),
     span AS MATERIALIZED (SELECT min(t_ns) AS t0, max(t_ns) AS t1, count(*) AS n FROM ev),
     fin AS (SELECT coalesce((SELECT (json -> '$.scores' ->> 'blue')::BIGINT FROM me),
                             (SELECT total FROM sc WHERE team = 'blue'), 0) AS blue,
                    coalesce((SELECT (json -> '$.scores' ->> 'green')::BIGINT FROM me),
                             (SELECT total FROM sc WHERE team = 'green'), 0) AS green)
SELECT {{run_id}} AS run_id, {{log_id}} AS log_id, {{path}} AS path,
       (SELECT j.seed FROM rs) AS seed, (SELECT j.team FROM rs) AS team, (SELECT j.opponents FROM rs) AS opponents,
       (SELECT j.package_version FROM rs) AS package_version, (SELECT j.base_model FROM rs) AS base_model,
       (SELECT j.adapters FROM rs) AS adapters, (SELECT j.config FROM rs) AS config,
       coalesce((SELECT t_ns FROM rs), (SELECT t0 FROM span)) AS started_ns,
       coalesce((SELECT t_ns FROM me), (SELECT t1 FROM span)) AS ended_ns,
       (coalesce((SELECT t_ns FROM me), (SELECT t1 FROM span))
        - coalesce((SELECT t_ns FROM rs), (SELECT t0 FROM span))) / 1e9 AS duration_s,
       (SELECT json ->> '$.reason' FROM me) AS end_reason,
       CASE WHEN (SELECT j.team FROM rs) = 'green' THEN fin.green ELSE fin.blue END AS score,
       CASE WHEN (SELECT j.team FROM rs) = 'green' THEN fin.blue ELSE fin.green END AS opponent_score,
       fin.blue AS score_blue, fin.green AS score_green,
       (SELECT n FROM span) AS messages, {{recovered}} AS recovered, (SELECT count(*) FROM gp) AS gaps,
       {{sha256}} AS sha256, {{size}}::BIGINT AS size_bytes
FROM fin
""",
)

GAPS = Table(
    "gaps",
    "What each log lacks: one row per damaged chunk, whose messages are in no other view. `recorded`: skipped by "
    "`llm-mars log recover` and recorded in the file it wrote (a `gap` metadata record); `damaged`: a chunk of the "
    "log itself that does not read (the index holds the others). A log with no gap has no row.",
    (
        Column("run_id", "VARCHAR", "run id of the log"),
        Column("log_id", "VARCHAR", "stable id of the log file; join key"),
        Column("start_ns", "BIGINT", "log time of the first message lost [ns]"),
        Column("end_ns", "BIGINT", "log time of the last message lost [ns] (inclusive)"),
        Column("start_s", "DOUBLE", "start_ns [s]"),
        Column("end_s", "DOUBLE", "end_ns [s]"),
        Column("topics", "VARCHAR[]", "the topics that lost messages (sorted; empty where no channel is known)"),
        Column("messages", "BIGINT", "messages lost (from the chunk's message index), or NULL where not known"),
        Column("bytes", "BIGINT", "size of the lost chunk in the damaged file [bytes]"),
        Column("offset_bytes", "BIGINT", "where that chunk starts in the damaged file"),
        Column("reason", "VARCHAR", "why it did not read (CRC mismatch, the decompressor's error)"),
        Column("source", "VARCHAR", "recorded or damaged"),
    ),
    "SELECT run_id, log_id, start_ns, end_ns, start_ns / 1e9 AS start_s, end_ns / 1e9 AS end_s, topics, messages, "
    "bytes, offset_bytes, reason, source FROM gp ORDER BY start_ns, offset_bytes",
)

ALL_TABLES: tuple[Table, ...] = (RUNS, *TABLES, GAPS)


def definitions_hash() -> str:
    """Changes whenever a table's definition changes: the index is then rebuilt from scratch."""
    h = hashlib.sha256()
    for t in ALL_TABLES:
        h.update(t.name.encode())
        h.update(t.sql.encode())
        for c in t.columns:
            h.update(f"{c.name}:{c.type}".encode())
    return h.hexdigest()[:16]


_VIEWS_HEAD = """## SQL over runs

`llm_mars.store.sql(query, logs_dir="logs", fmt="table" | "csv" | "json")` runs one read-only SQL
statement (DuckDB dialect) over every log under `logs_dir`. Before it runs, the index in
`<logs_dir>/.llm_mars_index/` is brought up to date: new or changed `.mcap` files (size or mtime
changed, then content hash) are indexed, removed ones dropped, the rest left alone. Each log's
tables are Parquet files there (`tables/<view>/<log_id>.parquet`), with `manifest.json` listing
path, size, mtime, sha256, run id and message count of every log.

Only a single read-only statement is accepted (SELECT, WITH ... SELECT, FROM, VALUES, DESCRIBE,
SHOW, SUMMARIZE, EXPLAIN of those); INSERT, UPDATE, DELETE, COPY, ATTACH, CREATE, DROP, ALTER,
INSTALL, LOAD, PRAGMA, SET, EXPORT, CALL and the rest are refused, named, before anything runs
(DuckDB's own parser decides). The connection itself is in memory, can read files under the index
only, and its configuration is locked.

A log that cannot be read is in no view, and one read only in part (cut, with damaged chunks, or
recovered by `llm-mars log recover` with gaps) is in the views with what it holds; `llm-mars sql`
names each such log on stderr after the result. What a log lacks is in `gaps`, one row per lost
chunk: `SELECT r.path, g.start_s, g.end_s, g.messages FROM runs r JOIN gaps g USING (log_id)`.

Times are simulation time: `t_ns` (integer nanoseconds, the log time) and `t_s` (seconds).
Every view has `run_id` and `log_id`; join on `log_id` (the same run logged twice has one
`run_id` and two `log_id`s). JSON columns take DuckDB's JSON operators: `breakdown ->> '$.layers'`.

Examples:

```sql
-- final scores, best first
SELECT run_id, seed, team, score, opponent_score, end_reason FROM runs ORDER BY score DESC;
-- localization error per robot and run
SELECT run_id, robot, avg(error_m) AS mean_error_m, max(error_m) AS max_error_m
FROM estimates GROUP BY ALL ORDER BY mean_error_m DESC;
-- which nodes fail, and why
SELECT node_name, reason, count(*) AS n FROM transitions WHERE status = 'FAILURE' GROUP BY ALL ORDER BY n DESC;
-- messages per topic in one run (a run id is run-<seed>-<10 hex digits>; this one is
-- replay/team_patrol_seed1.mcap's, and `SELECT run_id, path FROM runs` lists them all)
SELECT topic, count(*) FROM events WHERE run_id = 'run-1-58a84dddf1' GROUP BY topic ORDER BY 2 DESC;
```

From the command line: `llm-mars sql` (see `llm-mars sql --help`).
"""


def views_markdown() -> str:
    """VIEWS.md, generated from the table definitions (a test checks the file matches)."""
    lines = [_VIEWS_HEAD, "### Views", ""]
    lines.append(", ".join(f"[`{t.name}`](#{t.name})" for t in ALL_TABLES))
    lines.append("")
    for t in ALL_TABLES:
        lines += [f"#### {t.name}", "", t.doc, "", "| column | type | meaning |", "|---|---|---|"]
        lines += [f"| `{c.name}` | {c.type} | {c.doc.replace('|', '/')} |" for c in t.columns]
        lines.append("")
    return "\n".join(lines)
