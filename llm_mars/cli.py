"""``llm-mars``: one entry point, one subcommand per user job.

Each subcommand parses its options and calls one library function; everything
the CLI does is also a Python API. Library modules are imported inside the
handlers so that ``llm-mars log info`` does not pay for importing torch.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, Callable, NoReturn

from . import __version__

EXIT_USAGE = 2


class UserError(Exception):
    """A problem with what the user asked for: printed as one line, exit code 2."""


def _print_json(obj: Any) -> None:
    print(json.dumps(obj, indent=2, sort_keys=True, default=str))


def _not_landed(job: str, issue: int, what: str) -> NoReturn:
    print(f"llm-mars {job}: not available yet ({what}, issue #{issue}, has not landed)", file=sys.stderr)
    raise SystemExit(EXIT_USAGE)


# -- log ------------------------------------------------------------------------------------------
def cmd_log_info(args: argparse.Namespace) -> int:
    from .log import log_info

    info = log_info(args.log)
    if args.json:
        _print_json(info.to_json())
        return 0
    if info.recovered:
        print(f"{info.path}: unfinished file (crashed or cut); showing what its closed chunks hold")
    run = info.run or {}
    print(f"log:       {info.path}")
    if run:
        print(f"run:       {run.get('run_id')}  seed {run.get('seed')}  team {run.get('team')}  "
              f"opponents {run.get('opponents')}  llm-mars {run.get('package_version')}")
    start = (info.start_ns or 0) / 1e9
    end = (info.end_ns or 0) / 1e9
    print(f"messages:  {info.message_count}   time {start:.3f} s .. {end:.3f} s ({info.duration_s:.3f} s)")
    width = max((len(t) for t in info.topics), default=5)
    print(f"{'topic'.ljust(width)}  {'count':>8}  schema")
    for topic, t in info.topics.items():
        print(f"{topic.ljust(width)}  {t.count:>8}  {t.schema}")
    return 0


def cmd_log_check(args: argparse.Namespace) -> int:
    from .log import check_log

    result = check_log(args.log)
    if args.json:
        _print_json({"path": result.path, "ok": result.ok, "messages_checked": result.messages_checked,
                     "problems": result.problems})
    elif result.ok:
        print(f"{result.path}: ok, {result.messages_checked} messages checked")
    else:
        print(f"{result.path}: {result.first_problem}")
        if len(result.problems) > 1:
            print(f"({len(result.problems) - 1} more problems)")
    return 0 if result.ok else 1


def cmd_log_recover(args: argparse.Namespace) -> int:
    from .log import recover_log

    report = recover_log(args.input, args.output)
    if args.json:
        _print_json(report.__dict__)
    else:
        print(f"{args.output}: {report.summary_line()}")
    return 0


# -- schemas --------------------------------------------------------------------------------------
def cmd_schemas_export(args: argparse.Namespace) -> int:
    from .log.schemas import export_schemas

    written = export_schemas(args.out)
    print(f"wrote {len(written)} schema files to {args.out}")
    return 0


# -- match ----------------------------------------------------------------------------------------
def cmd_match(args: argparse.Namespace) -> int:
    try:
        from .match import run_match_cli
    except ImportError:
        _not_landed("match", 3, "the simulated match")
    return run_match_cli(args)


# -- bench ----------------------------------------------------------------------------------------
BENCHES = ("log", "sim", "bt", "loc", "nav", "llm", "replay", "sql", "eval")


def cmd_bench(args: argparse.Namespace) -> int:
    from .bench import run_benches

    names = list(BENCHES) if args.name == "all" else [args.name]
    results = run_benches(names, quick=args.quick)
    text = json.dumps(results, indent=2, sort_keys=True)
    if args.output:
        Path(args.output).parent.mkdir(parents=True, exist_ok=True)
        Path(args.output).write_text(text + "\n")
    if args.json or not args.output:
        print(text)
    return 0


def _stub(job: str, issue: int, what: str) -> Callable[[argparse.Namespace], int]:
    def handler(args: argparse.Namespace) -> int:
        _not_landed(job, issue, what)

    return handler


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="llm-mars", description="A language model runs two Eurobot robots.")
    p.add_argument("--version", action="version", version=f"llm-mars {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    m = sub.add_parser("match", help="run a match to a log")
    m.add_argument("--seed", type=int, default=0)
    m.add_argument("--opponents", default="patrol", choices=["none", "static", "patrol", "contest"])
    m.add_argument("--team", default="blue", choices=["blue", "green"])
    m.add_argument("--out", default=None, help="log path (default logs/<run id>.mcap)")
    m.add_argument("--tree", action="append", default=[], metavar="ROBOT=XML", help="a robot's tree file")
    m.add_argument("--command", dest="operator_command", default=None, help="an operator command for the model")
    m.add_argument("--base-model", default=None)
    m.add_argument("--bt-adapter", default=None)
    m.add_argument("--json", action="store_true")
    m.set_defaults(func=cmd_match)

    g = sub.add_parser("generate", help="write each robot's tree for a command")
    g.add_argument("text")
    g.add_argument("--team", default="blue", choices=["blue", "green"])
    g.add_argument("-o", "--out", default=None)
    g.add_argument("--base-model", default=None)
    g.add_argument("--bt-adapter", default=None)
    g.add_argument("--json", action="store_true")
    g.set_defaults(func=_stub("generate", 7, "the language model"))

    a = sub.add_parser("ask", help="ask a question about a recorded match")
    a.add_argument("log")
    a.add_argument("question")
    a.add_argument("--robot", default=None)
    a.add_argument("--at", type=float, default=None, help="seconds into the match")
    a.add_argument("--qa-adapter", default=None)
    a.add_argument("--json", action="store_true")
    a.set_defaults(func=_stub("ask", 8, "question answering"))

    c = sub.add_parser("chat", help="talk to the team: commands and questions")
    c.set_defaults(func=_stub("chat", 8, "dialogue"))

    r = sub.add_parser("replay", help="re-run consumers or a new adapter over a recorded log")
    r.add_argument("log")
    r.add_argument("--consumers", default="localization,qa_context,eval")
    r.add_argument("--verify", action="store_true")
    r.add_argument("--start", type=float, default=None)
    r.add_argument("--end", type=float, default=None)
    r.add_argument("--topics", nargs="*", default=None)
    r.add_argument("--bt-adapter", default=None)
    r.add_argument("--qa-adapter", default=None)
    r.add_argument("--base-model", default=None)
    r.add_argument("-o", "--out", default=None)
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=_stub("replay", 9, "replay"))

    s = sub.add_parser("sql", help="SQL (DuckDB) over every recorded run")
    s.add_argument("query")
    s.add_argument("--logs", default="logs")
    s.add_argument("--format", default="table", choices=["table", "csv", "json"])
    s.set_defaults(func=_stub("sql", 9, "SQL over runs"))

    e = sub.add_parser("eval", help="grade trees on a benchmark (by executing them)")
    e.add_argument("--bench", required=False, default=None)
    e.add_argument("--trees", default=None)
    e.add_argument("--logs", default=None)
    e.add_argument("--out", default="out/eval")
    e.add_argument("--json", action="store_true")
    e.set_defaults(func=_stub("eval", 6, "evaluation"))

    v = sub.add_parser("view", help="write a Rerun recording of a match")
    v.add_argument("log")
    v.add_argument("-o", "--out", default="match.rrd")
    v.set_defaults(func=_stub("view", 9, "the match viewer"))

    lg = sub.add_parser("log", help="inspect, check and recover logs")
    lsub = lg.add_subparsers(dest="log_command", required=True, metavar="ACTION")
    li = lsub.add_parser("info", help="run metadata, topics, counts, time range")
    li.add_argument("log")
    li.add_argument("--json", action="store_true")
    li.set_defaults(func=cmd_log_info)
    lc = lsub.add_parser("check", help="structure and schema validation of every message")
    lc.add_argument("log")
    lc.add_argument("--json", action="store_true")
    lc.set_defaults(func=cmd_log_check)
    lr = lsub.add_parser("recover", help="rewrite a crashed log as a valid indexed file")
    lr.add_argument("input")
    lr.add_argument("output")
    lr.add_argument("--json", action="store_true")
    lr.set_defaults(func=cmd_log_recover)

    t = sub.add_parser("train", help="make the dataset, train the base model and the adapters")
    t.add_argument("stage", choices=["dataset", "base", "bt", "qa"])
    t.add_argument("--out", default=None)
    t.add_argument("--minutes", type=float, default=None)
    t.add_argument("--seed", type=int, default=0)
    t.set_defaults(func=_stub("train", 7, "training"))

    b = sub.add_parser("bench", help="benchmarks, written as JSON")
    b.add_argument("name", choices=[*BENCHES, "all"])
    b.add_argument("--json", action="store_true")
    b.add_argument("-o", "--output", default=None)
    b.add_argument("--quick", action="store_true", help="small sizes (smoke test)")
    b.set_defaults(func=cmd_bench)

    sc = sub.add_parser("schemas", help="JSON Schemas of the event models")
    ssub = sc.add_subparsers(dest="schemas_command", required=True, metavar="ACTION")
    se = ssub.add_parser("export")
    se.add_argument("--out", default="schemas")
    se.set_defaults(func=cmd_schemas_export)
    return p


def main(argv: list[str] | None = None) -> int:
    from .log.errors import LogError

    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (LogError, UserError, FileNotFoundError, ValueError) as e:
        print(f"llm-mars {args.command}: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
