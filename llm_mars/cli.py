"""``llm-mars``: one entry point, one subcommand per user job.

Each subcommand parses its options and calls one library function; everything
the CLI does is also a Python API. Library modules are imported inside the
handlers so that ``llm-mars log info`` does not pay for importing torch.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

from . import __version__
from .names import OUR_ROBOTS

EXIT_USAGE = 2


class UserError(Exception):
    """A problem with what the user asked for: printed as one line, exit code 2."""


# The model folders a command takes, checked before it imports torch (seconds): a wrong path is told at once.
_MODEL_FOLDERS = (("base_model", "config.json", "Hugging Face causal LM"),
                  ("bt_adapter", "adapter_config.json", "PEFT adapter"),
                  ("qa_adapter", "adapter_config.json", "PEFT adapter"))


def _check_model_folders(args: argparse.Namespace) -> None:
    for attr, marker, what in _MODEL_FOLDERS:
        value = getattr(args, attr, None)
        if value is None:
            continue
        option, path = "--" + attr.replace("_", "-"), Path(value)
        if not path.exists():
            raise UserError(f"{option} {value}: no such folder")
        if not path.is_dir():
            raise UserError(f"{option} {value}: is a file; give the {what} folder")
        if not (path / marker).is_file():
            raise UserError(f"{option} {value}: not a {what} folder ({marker} missing)")


def _check_out_file(option: str, value: str | None, example: str) -> None:
    """An option naming a file to write: a folder (or a file where its folder should be) is told at once,
    before a match or a model runs for nothing."""
    if value is None:
        return
    path = Path(value)
    if path.is_dir():
        raise UserError(f"{option} {value}: is a folder; give the path of the file to write "
                        f"(e.g. {path / example})")
    parent = next((p for p in path.parents if p.exists()), None)
    if parent is not None and not parent.is_dir():
        raise UserError(f"{option} {value}: {parent} is a file, not a folder")


def _print_json(obj: Any) -> None:
    print(json.dumps(obj, indent=2, sort_keys=True, default=str))


# -- log ------------------------------------------------------------------------------------------
def cmd_log_info(args: argparse.Namespace) -> int:
    from .log import log_info

    info = log_info(args.log)
    if args.json:
        _print_json(info.to_json())
        return 0
    if info.recovered and getattr(info, "being_written", False):
        print(f"{info.path}: still being written (a match in progress); showing what its closed chunks hold")
    elif info.recovered:
        print(f"{info.path}: unfinished file (crashed or cut); showing what its closed chunks hold")
    if info.damaged:
        print(f"{info.path}: damaged file: {len(info.damaged)} chunk(s) do not read; showing what the other chunks "
              f"hold (`llm-mars log recover {info.path} FIXED.mcap` keeps them and records the gaps)")
    if info.complete_until_ns is not None:  # a cut file, or the file `log recover` made of one
        print(f"complete:  every topic up to {info.complete_until_ns / 1e9:.3f} s (later, only the topics "
              "whose chunks were closed before the cut)")
    run = info.run or {}
    print(f"log:       {info.path}")
    if run:
        print(f"run:       {run.get('run_id')}  seed {run.get('seed')}  team {run.get('team')}  "
              f"opponents {run.get('opponents')}  llm-mars {run.get('package_version')}")
    start = (info.start_ns or 0) / 1e9
    end = (info.end_ns or 0) / 1e9
    print(f"messages:  {info.message_count}   time {start:.3f} s .. {end:.3f} s ({info.duration_s:.3f} s)")
    for gap in info.gaps:  # what that time range and the counts below leave out
        where = "a damaged chunk of this file" if gap in info.damaged else "skipped by log recover"
        print(f"gap:       {gap.describe()}; {where}")
        print(f"           missing topics: {', '.join(gap.topics) if gap.topics else 'unknown'}")
    width = max((len(t) for t in info.topics), default=5)
    print(f"{'topic'.ljust(width)}  {'count':>8}  schema")
    for topic, t in info.topics.items():
        print(f"{topic.ljust(width)}  {t.count:>8}  {t.schema}")
    return 0


def cmd_log_check(args: argparse.Namespace) -> int:
    from .log import check_log

    result = check_log(args.log)
    if args.json:
        _print_json(result.to_json())
    elif result.ok:
        lacks = f"; the file records {len(result.gaps)} gap(s)" if result.gaps else ""
        print(f"{result.path}: ok, {result.messages_checked} messages checked{lacks}")
    else:
        print(f"{result.path}: {result.first_problem}")
        if len(result.problems) > 1:
            print(f"({len(result.problems) - 1} more problems)")
    if not args.json:
        for note in result.notes:  # a sound file that lacks part of the match says what it lacks
            print(f"  {note}")
    return 0 if result.ok else 1


def cmd_log_recover(args: argparse.Namespace) -> int:
    from .log import recover_log

    report = recover_log(args.input, args.output)
    if args.json:
        _print_json(report.to_json())
    else:
        print(f"{args.output}: {report.summary_line()}")
    return 0


def cmd_log_export(args: argparse.Namespace) -> int:
    from .bt.btlog import export_btlogs

    for path in export_btlogs(args.log, args.btlog):  # BTError (a ValueError) names the log: exit 2
        print(path)
    return 0


# -- schemas --------------------------------------------------------------------------------------
def cmd_schemas_export(args: argparse.Namespace) -> int:
    from .log.schemas import export_schemas

    written = export_schemas(args.out)
    print(f"wrote {len(written)} schema files to {args.out}")
    return 0


# -- match ----------------------------------------------------------------------------------------
def cmd_match(args: argparse.Namespace) -> int:
    from .match import MatchSpec, load_tree_arguments, play_to_log, shipped_strategy, tree_id_warnings
    from .match.camera_ahead import start_early

    start_early()  # the camera child imports while this process imports the match and writes the trees
    _check_out_file("--out", args.out, "match.mcap")  # a folder is no log path: say so before the match runs
    if args.out and not args.force and Path(args.out).is_file() and Path(args.out).stat().st_size > 0:
        # A log named by hand is a record someone kept: another run does not replace it unasked.
        raise UserError(f"--out {args.out}: the file exists (a log of another run?); give another path, "
                        f"or --force to replace it")
    spec = MatchSpec(seed=args.seed, team=args.team, opponents=args.opponents, end_when_done=args.until_done)
    kwargs: dict[str, Any] = {}
    if args.tree and args.operator_command is not None:
        raise UserError("--tree and --command both given: run hand-written trees or a command, not both")
    if args.tree:
        trees = load_tree_arguments(args.tree)
        for warning in tree_id_warnings(trees):
            print(f"llm-mars match: warning: {warning}", file=sys.stderr)
        source = "trees " + ", ".join(args.tree)
    else:
        from .match.commanding import default_command, generate_for_match
        from .llm import default_model_available

        if args.operator_command is None and args.base_model is None and not default_model_available():
            trees = {r: shipped_strategy() for r in OUR_ROBOTS}
            source = "the shipped strategy legendary_team.xml (no default model is shipped yet)"
        else:
            from .llm.generate import CommandRefused, check_command

            text = default_command() if args.operator_command is None else args.operator_command
            try:
                check_command(text)
            except CommandRefused as e:
                raise UserError(str(e)) from None
            trees, kwargs = generate_for_match(text, args.team, base_model=args.base_model,
                                               bt_adapter=args.bt_adapter)
            source = f"command {text!r}"
    result, path = play_to_log(spec, trees, out=args.out, **kwargs)
    if args.json:
        _print_json({"log": str(path), "run_id": result.run_id, "scores": result.scores,
                     "end_reason": result.end_reason, "end_s": result.end_s, "trees": result.tree_status})
        return 0
    team, other = args.team, ("green" if args.team == "blue" else "blue")
    print(f"match {result.run_id}: {source}, seed {args.seed}, opponents {args.opponents}")
    print(f"score: {team} {result.scores[team]} - {other} {result.scores[other]}  "
          f"({result.end_reason} at {result.end_s:.1f} s)")
    for robot, status in result.tree_status.items():
        print(f"  {robot}: tree {status}")
    print(f"log: {path}")
    return 0


# -- generate -------------------------------------------------------------------------------------
def _generator(base_model: str | None, bt_adapter: str | None = None, qa_adapter: str | None = None):
    from .llm.generate import TreeGenerator, load_default_model

    if base_model is None and bt_adapter is None and qa_adapter is None:
        return load_default_model()
    return TreeGenerator(base_path=base_model, bt_adapter=bt_adapter, qa_adapter=qa_adapter)


def cmd_generate(args: argparse.Namespace) -> int:
    from .llm.generate import CommandRefused, check_command

    text, asked = args.text, None
    try:
        check_command(text)  # refuse an unusable command before paying for the model
        model = _generator(args.base_model, args.bt_adapter)
        if not args.no_clarify:
            text, asked = _clarified(model, text, args.team)
        g = model.generate(text, team=args.team)
    except CommandRefused as e:
        raise UserError(str(e)) from None
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        for robot, xml in g.trees.items():
            (out / f"{robot}.xml").write_text(xml)
        (out / "team.xml").write_text(g.document)
    if args.json:
        _print_json({"command": text, "asked": asked, "program": g.program, "tasks": g.tasks, "trees": g.trees,
                     "latency_s": g.latency_s,
                     "model_id": g.model_id, "base_hash": g.base_hash, "adapter_id": g.adapter_id,
                     "adapter_hash": g.adapter_hash, "decoding": g.decoding})
    elif not args.out:
        print(f"<!-- program: {g.program} -->")
        print(g.document)
    else:
        print(f"wrote {', '.join(f'{r}.xml' for r in g.trees)} and team.xml to {args.out} "
              f"({g.latency_s:.2f} s): {g.program}")
    return 0


def _clarified(model: Any, text: str, team: str) -> tuple[str, str | None]:
    """The command after one question back (llm/clarify.py), asked on the terminal; without one (a pipe, a
    script) the question goes to stderr and the best guess is taken."""
    from .llm.clarify import apply_answer

    asked = model.clarification(text, team)
    if asked is None:
        return text, None
    if not sys.stdin.isatty():
        print(f"[clarify] {asked.question} (no terminal to answer: taking the best guess)", file=sys.stderr)
        return text, asked.question
    try:
        answer = input(f"{asked.question} > ")
    except EOFError:
        answer = ""
    return apply_answer(text, asked, answer) or text, asked.question


# -- ask / chat -----------------------------------------------------------------------------------
def cmd_ask(args: argparse.Namespace) -> int:
    reading = None
    if args.answerer == "qa" and not args.qa_adapter and args.question.strip():
        from .app.read_ahead import start

        reading = start(args.question)  # the shipped model reads the question in a child, before the imports
    try:
        from .app.ask import ask, default_answerer

        answerer = None
        if args.answerer == "qa" and reading is None:
            answerer = default_answerer()
        if args.answerer == "reference":
            from .qa.reference import answer_from_facts

            answerer = answer_from_facts
        elif args.qa_adapter:
            answerer = _generator(args.base_model, None, args.qa_adapter).qa_answerer()
        result = ask(args.log, args.question, robot=args.robot, at_s=args.at, answerer=answerer,
                     read_ahead=reading)
    finally:
        if reading is not None:
            reading.close()  # a child still reading (the log was not found, say) is stopped
    if args.json:
        _print_json(result.__dict__)
    else:
        print(result.answer)
        where = f"{result.robot or 'team'} at {result.at_s:.1f} s" if result.at_s is not None else \
            f"{result.robot or 'team'} at the end"
        if result.query is not None:
            where = f"query: {result.query}"
        elif result.declined is not None:
            where = "declined"
        print(f"({where}; answered by {result.answerer})", file=sys.stderr)
    return 0


def cmd_chat(args: argparse.Namespace) -> int:
    from .match.chat import run_chat

    answerer = None  # the session's default
    if args.answerer == "reference":
        from .qa.reference import answer_from_facts

        answerer = answer_from_facts
    return run_chat(sys.stdin, sys.stdout, seed=args.seed, opponents=args.opponents, team=args.team,
                    logs_dir=args.logs, play_out_on_quit=args.play_out_on_quit, answerer=answerer,
                    clarify=not args.no_clarify)


# -- replay / sql / view / eval -------------------------------------------------------------------
def cmd_replay(args: argparse.Namespace) -> int:
    names = [n.strip() for n in args.consumers.split(",") if n.strip()]
    # One log here: --workers is how many processes its replay may use (perception's workers, a robot's
    # localization per process); several logs (or Ray) are spread over the workers, one replay each.
    if len(args.log) > 1 or args.backend != "local":
        from .batch.backend import BatchError, BatchTaskError
        from .replay.many import replay_adapters_many, replay_many

        try:
            return _replay_many(args, names, replay_adapters_many, replay_many)
        except (BatchError, BatchTaskError) as e:
            raise UserError(str(e)) from None
    return _replay_one(args, names)


def _replay_many(args: argparse.Namespace, names: list[str], replay_adapters_many, replay_many) -> int:
    with _backend(args) as backend:
        if args.bt_adapter or args.qa_adapter:
            reports = replay_adapters_many(args.log, backend, bt_adapter=args.bt_adapter,
                                           qa_adapter=args.qa_adapter, base_model=args.base_model,
                                           out_dir=args.out_dir)
            for log, report in zip(args.log, reports):
                print(f"== {log}")
                print(report.text())
            return 0
        results = replay_many(args.log, names, backend, start_s=args.start, end_s=args.end, topics=args.topics,
                              verify=args.verify, out_dir=args.out_dir)
    if args.json:
        _print_json([r.to_json() for r in results])
    else:
        for r in results:
            print(r.summary())
    return 1 if any(r.ok is False for r in results) else 0


def _replay_one(args: argparse.Namespace, names: list[str]) -> int:
    log = args.log[0]
    _check_out_file("--out", args.out, "replayed.mcap")
    if args.bt_adapter or args.qa_adapter:
        from .replay.adapters import replay_with_adapters

        report = replay_with_adapters(log, bt_adapter=args.bt_adapter, qa_adapter=args.qa_adapter,
                                      base_model=args.base_model, out=args.out)
        if args.json:
            _print_json(report.to_json())
        else:
            print(report.text())
        return 0
    from .replay.consumers import replay_consumers

    result = replay_consumers(log, names, start_s=args.start, end_s=args.end, topics=args.topics,
                              out_path=args.out, verify=args.verify, workers=args.workers)
    if args.json:
        _print_json(result.to_json())
    else:
        print(result.summary())
        if args.verify:
            for line in result.count_lines():
                print("  " + line)
    return 0 if result.ok is not False else 1


def cmd_sql(args: argparse.Namespace) -> int:
    from .store.errors import StoreError
    from .store.query import sql

    from .store.index import index_warnings

    try:
        print(sql(args.query, logs_dir=args.logs, fmt=args.format, timeout_s=args.timeout))
    except StoreError as e:
        raise UserError(str(e)) from None
    # A log that could not be indexed is in no view, and one read in part lacks rows: say so, or the answer is
    # silently short by them.
    for line in index_warnings(args.logs):
        print(f"llm-mars sql: warning: {line}", file=sys.stderr)
    return 0


def cmd_view(args: argparse.Namespace) -> int:
    from .viz.rerun_export import export_rerun

    info = export_rerun(args.log, args.out)
    print(f"wrote {args.out}: recording {info.get('recording_id')}, "
          f"{len(info.get('entities', []))} entities (open it with `rerun {args.out}`)")
    return 0


def _backend(args: argparse.Namespace):
    from .batch.backend import make_backend

    return make_backend(args.backend, workers=args.workers, address=args.address, shared_fs=args.shared_fs)


def cmd_eval(args: argparse.Namespace) -> int:
    from .app.eval_runner import evaluate, regrade_logs
    from .batch.backend import BatchError, BatchTaskError
    from .batch.eval_jobs import MatchSimulate, ModelTrees
    from .eval.bench_format import shipped_bench_path

    if args.qa:
        return _eval_qa(args)
    args.out = args.out or "out/eval"
    bench = args.bench or str(shipped_bench_path())
    if args.noise is not None:
        bench = str(_noisy_bench(bench, args.noise, Path(args.out)))
    try:
        if args.logs:
            summary = regrade_logs(args.logs, bench, out_dir=args.out, test_set=args.test_set)
        else:
            with _backend(args) as backend:
                if args.trees:
                    summary = evaluate(bench, args.out, trees_dir=args.trees,
                                       simulate=MatchSimulate(until_done=args.until_done), backend=backend,
                                       test_set=args.test_set)
                else:
                    trees = ModelTrees(args.base_model, args.bt_adapter)
                    summary = evaluate(bench, args.out, generator=trees,
                                       simulate=MatchSimulate(trees, until_done=args.until_done),
                                       backend=backend, test_set=args.test_set)
    except (BatchError, BatchTaskError) as e:
        raise UserError(str(e)) from None
    if args.json:
        _print_json({k: v for k, v in summary.items() if k != "items"})
    else:
        print((Path(args.out) / "report.md").read_text())
        print(f"report: {Path(args.out) / 'report.md'}, plot: {Path(args.out) / 'accuracy.png'}")
    return 0


def _noisy_bench(bench: str, seed: int, out: Path) -> Path:
    """The benchmark with one typo in each content word of every command (eval/noise.py), beside the report."""
    from .eval.noise import noisy

    out.mkdir(parents=True, exist_ok=True)
    lines = Path(bench).read_text().splitlines()
    rows = []
    for i, line in enumerate(line for line in lines if line.strip()):
        item = json.loads(line)
        item["command"] = noisy(item["command"], seed, i)
        rows.append(json.dumps(item, ensure_ascii=False))
    path = out / f"{Path(bench).stem}.noise{seed}.jsonl"
    path.write_text("\n".join(rows) + "\n")
    return path


def _given_logs(logs: str) -> list[Path]:
    """--logs: a folder's .mcap logs, or one log."""
    root = Path(logs)
    paths = sorted(root.glob("*.mcap")) if root.is_dir() else [root]
    if not paths:
        raise UserError(f"no .mcap logs in {root}")
    return paths


def _eval_qa_blind(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from .app.qa_blind_eval import record_blind_logs, write_blind_report
    from .app.eval_files import load_items, read_truth_records
    from .eval.qa_blind import AnswerOut, evaluate_blind

    items = load_items(args.bench)
    out = Path(args.out or f"out/eval-qa/{Path(args.bench).stem}")
    if args.logs:
        paths = _given_logs(args.logs)
    else:
        print(f"recording the blind-question matches into {out.parent / 'blind-logs'} (reused when there)",
              file=sys.stderr)
        paths = record_blind_logs(out.parent / "blind-logs")
    logs = [(p.name, read_truth_records(p)) for p in paths]
    if args.answerer == "typed":
        from .qa.answer import reply
        from .qa.timeline import fold_timeline

        timelines = {name: fold_timeline(records) for name, records in logs}

        def answer(name: str, question: str) -> AnswerOut:
            r = reply(question, timelines[name])
            return AnswerOut(r.text, r.query)
    else:
        from .app.ask import ask, default_answerer
        from .qa.reference import REFERENCE

        fn = REFERENCE if args.answerer == "reference" else default_answerer()
        by_name = {p.name: p for p in paths}

        def answer(name: str, question: str) -> AnswerOut:
            return AnswerOut(ask(by_name[name], question, answerer=fn).answer)
    bar = tqdm(total=len(items) * len(logs), desc="answers", disable=not sys.stderr.isatty())
    result = evaluate_blind(items, logs, answer, progress=lambda i, n: bar.update(1))
    bar.close()
    report = write_blind_report(result, out, args.test_set, Path(args.bench).name)
    return _show_report(report, {k: v for k, v in result.items() if k != "wrong"}, args.json)


def _show_report(report: Path, figures: dict[str, Any], as_json: bool) -> int:
    """A QA evaluation's figures as JSON, or its report and where it was written."""
    if as_json:
        _print_json(figures)
    else:
        print(report.read_text())
        print(f"report: {report}")
    return 0


def _eval_qa(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    if args.bench:
        return _eval_qa_blind(args)

    from .app.qa_eval import HELD_OUT, QAEvalConfig, evaluate_qa, record_eval_logs, write_report
    from .qa.reference import REFERENCE

    out = Path(args.out or "out/eval-qa")
    if args.logs:
        logs = _given_logs(args.logs)
    else:
        print(f"recording the evaluation matches into {out / 'logs'} (reused when there)", file=sys.stderr)
        logs = record_eval_logs(out / "logs")
    if args.answerer == "reference":
        answerer = REFERENCE
    elif args.qa_adapter is None:
        from .app.ask import default_answerer

        answerer = default_answerer()  # the shipped qa adapter (its ONNX export when it matches)
    else:
        answerer = _generator(args.base_model, None, args.qa_adapter).qa_answerer()
    families = HELD_OUT
    if args.families:
        families = tuple(f.strip().upper() for f in args.families.split(",") if f.strip())
        unknown = [f for f in families if f not in HELD_OUT]
        if unknown or not families:
            raise UserError(f"--families: {', '.join(unknown) or 'none given'}; the held-out families are "
                            f"{', '.join(HELD_OUT)}")
    bar = tqdm(total=args.questions, desc="questions", disable=not sys.stderr.isatty())
    result = evaluate_qa(answerer, logs, QAEvalConfig(n_questions=args.questions, seed=args.seed, families=families),
                         progress=lambda i, n: bar.update(1))
    bar.close()
    report = write_report(result, out)
    return _show_report(report, {k: v for k, v in result.items() if k != "errors"}, args.json)


# -- train ----------------------------------------------------------------------------------------
def cmd_train(args: argparse.Namespace) -> int:
    from . import training as train

    out = args.out or {"dataset": "out/dataset", "base": "out/model/base", "bt": "out/model/bt",
                       "qa": "out/model/qa"}[args.stage]
    minutes = args.minutes
    if args.stage == "dataset":
        info = train.build_dataset(out, seed=args.seed)
    elif args.stage == "base":
        info = train.train_base(train.BaseTrainConfig(out_dir=out, max_minutes=minutes or 30.0, seed=args.seed))
    else:
        base = args.base_model or "out/model/base"
        if not Path(base, "config.json").is_file():
            raise UserError(_no_base_message(base, args.stage))
        if args.stage == "bt":
            info = train.continue_bt(base, out, init_adapter=args.bt_adapter, max_minutes=minutes or 5.0,
                                     seed=args.seed, written=tuple(args.written or ()))
        else:
            info = train.train_qa(base, out, max_minutes=minutes or 5.0, seed=args.seed)
    _print_json(info)
    return 0


def _no_base_message(base: str, stage: str) -> str:
    """What to do without a base model to train an adapter on: the shipped one, where installed, or train one."""
    from .llm import default_model_available, default_model_dir

    if default_model_available():
        shipped = default_model_dir() / "base"
        try:
            shipped = shipped.relative_to(Path.cwd())
        except ValueError:
            pass
        return (f"no base model at {base}: the shipped base is {shipped} (`llm-mars train {stage} --base-model "
                f"{shipped}`), or run `llm-mars train base` to train one there")
    return f"no base model at {base}: run `llm-mars train base` to train one there, or give --base-model FOLDER"


# -- bench ----------------------------------------------------------------------------------------
BENCHES = ("log", "sim", "live", "bt", "loc", "nav", "matches", "llm", "replay", "sql", "eval", "reference")


def cmd_bench(args: argparse.Namespace) -> int:
    from .bench import failed_benches, run_benches, summary_text

    _check_out_file("--output", args.output, "bench.json")
    names = list(BENCHES) if args.name == "all" else [args.name]
    if args.seed is not None and "llm" not in names:
        raise UserError("--seed is the data seed of the llm bench's held-out phrasings: give it with `bench llm`")
    options = {"llm": {"seed": args.seed}} if args.seed is not None else {}
    results = run_benches(names, quick=args.quick, options=options)
    text = json.dumps(results, indent=2, sort_keys=True)
    if args.output:
        Path(args.output).parent.mkdir(parents=True, exist_ok=True)
        Path(args.output).write_text(text + "\n")
    if args.json:
        print(text)
    else:  # to read: the figures as lines (--json prints them whole, -o writes them whole)
        print(summary_text(results))
        print(f"figures as JSON: {args.output}" if args.output else "(--json prints the figures as JSON)")
    failed = failed_benches(results)
    if failed:  # the figures that ran are printed; the run still says it did not all work
        print(f"benches failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


def _add_backend_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--backend", default="local", choices=["local", "ray"], help="where the matches run")
    p.add_argument("--workers", type=int, default=None, help="local processes (default: all CPUs; 1: in-process)")
    p.add_argument("--address", default=None, help="Ray cluster address HOST:6379 (default: a private local Ray)")
    p.add_argument("--shared-fs", action="store_true", help="workers see the driver's disk: they write logs in place")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="llm-mars", description="A language model runs two Eurobot robots.")
    p.add_argument("--version", action="version", version=f"llm-mars {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    m = sub.add_parser("match", help="run a match to a log")
    m.add_argument("--seed", type=int, default=0)
    m.add_argument("--opponents", default="patrol", choices=["none", "static", "patrol", "contest"])
    m.add_argument("--team", default="blue", choices=["blue", "green"])
    m.add_argument("--out", default=None, metavar="FILE.mcap",
                   help="the log file to write (a file path, not a folder; default logs/<run id>.mcap)")
    m.add_argument("--force", action="store_true", help="replace the --out file if it exists")
    m.add_argument("--tree", action="append", default=[], metavar="ROBOT=XML", help="a robot's tree file")
    m.add_argument("--command", dest="operator_command", default=None, help="an operator command for the model")
    m.add_argument("--base-model", default=None)
    m.add_argument("--bt-adapter", default=None)
    m.add_argument("--until-done", action="store_true",
                   help="without opponents, end once every tree is done (default: the full 100 s)")
    m.add_argument("--json", action="store_true")
    m.set_defaults(func=cmd_match)

    g = sub.add_parser("generate", help="write each robot's tree for a command")
    g.add_argument("text")
    g.add_argument("--team", default="blue", choices=["blue", "green"])
    g.add_argument("-o", "--out", default=None)
    g.add_argument("--base-model", default=None)
    g.add_argument("--bt-adapter", default=None)
    g.add_argument("--json", action="store_true")
    g.add_argument("--no-clarify", action="store_true",
                   help="never ask back about an unknown word or place: take the best guess")
    g.set_defaults(func=cmd_generate)

    a = sub.add_parser("ask", help="ask a question about a recorded match")
    a.add_argument("log")
    a.add_argument("question")
    a.add_argument("--robot", default=None)
    a.add_argument("--at", type=float, default=None, help="seconds into the match")
    a.add_argument("--qa-adapter", default=None)
    a.add_argument("--base-model", default=None, help="with --qa-adapter: the base it was trained on")
    a.add_argument("--answerer", default="typed", choices=["typed", "qa", "reference"],
                   help="typed (default): the question is read into a typed query (measure, kind, subject, "
                        "time) executed over the log's events, or declined with the reason; qa: the language "
                        "model's qa adapter reads it into one of the closed list of context queries; "
                        "reference: the keyword parser of that list reads it")
    a.add_argument("--json", action="store_true")
    a.set_defaults(func=cmd_ask)

    c = sub.add_parser("chat", help="talk to the team: commands and questions")
    c.add_argument("--seed", type=int, default=0)
    c.add_argument("--opponents", default="patrol", choices=["none", "static", "patrol", "contest"])
    c.add_argument("--team", default="blue", choices=["blue", "green"])
    c.add_argument("--logs", default="logs")
    c.add_argument("--play-out-on-quit", action="store_true",
                   help="quitting plays the match in progress out to its end (default: it is stopped there)")
    c.add_argument("--answerer", default=None, choices=["qa", "reference"],
                   help="who answers questions (default: the qa adapter when the shipped model has one, "
                        "else the reference answerer)")
    c.add_argument("--no-clarify", action="store_true",
                   help="never ask back about an unknown word or place: take the best guess")
    c.set_defaults(func=cmd_chat)

    r = sub.add_parser("replay", help="re-run consumers or a new adapter over a recorded log")
    r.add_argument("log", nargs="+")
    r.add_argument("--consumers", default="perception,localization",
                   help="comma-separated: perception, localization, dead_reckoning, qa_context, eval")
    r.add_argument("--verify", action="store_true")
    r.add_argument("--start", type=float, default=None)
    r.add_argument("--end", type=float, default=None)
    r.add_argument("--topics", nargs="*", default=None)
    r.add_argument("--bt-adapter", default=None)
    r.add_argument("--qa-adapter", default=None)
    r.add_argument("--base-model", default=None)
    r.add_argument("-o", "--out", default=None)
    r.add_argument("--out-dir", default=None, help="with several logs: where derived logs go")
    r.add_argument("--json", action="store_true")
    _add_backend_options(r)
    r.set_defaults(func=cmd_replay)

    s = sub.add_parser("sql", help="SQL (DuckDB) over every recorded run")
    s.add_argument("query")
    s.add_argument("--logs", default="logs")
    s.add_argument("--format", default="table", choices=["table", "csv", "json"])
    s.add_argument("--timeout", type=float, default=60.0, metavar="SECONDS",
                   help="stop a query that runs longer (default 60; Ctrl-C stops one too)")
    s.set_defaults(func=cmd_sql)

    e = sub.add_parser("eval", help="grade trees on a benchmark (by executing them)")
    e.add_argument("--bench", required=False, default=None)
    e.add_argument("--noise", type=int, default=None, metavar="SEED",
                   help="one seeded typo in each content word of every command (written beside the report)")
    e.add_argument("--trees", default=None)
    e.add_argument("--logs", default=None)
    e.add_argument("--out", default=None, help="report folder (default out/eval, with --qa out/eval-qa)")
    e.add_argument("--json", action="store_true")
    e.add_argument("--base-model", default=None)
    e.add_argument("--bt-adapter", default=None)
    e.add_argument("--until-done", action="store_true",
                   help="end matches without opponents once the trees are done (default: every match 100 s)")
    e.add_argument("--test-set", action="store_true",
                   help="a frozen test set: the report counts failures by type instead of listing items")
    e.add_argument("--qa", action="store_true",
                   help="grade answers to held-out questions about the logs in --logs (a folder or one log; "
                        "default: record the evaluation matches) instead of trees")
    e.add_argument("--answerer", default="typed", choices=["typed", "qa", "reference"],
                   help="with --qa: who answers (typed: the default answerer of ask)")
    e.add_argument("--qa-adapter", default=None, help="with --qa: a qa adapter folder (default: the shipped one)")
    e.add_argument("--questions", type=int, default=400, help="with --qa: how many questions")
    e.add_argument("--seed", type=int, default=0, help="with --qa: which questions")
    e.add_argument("--families", default=None,
                   help="with --qa: held-out families to draw from, e.g. C,D,E (default: all of them)")
    _add_backend_options(e)
    e.set_defaults(func=cmd_eval)

    v = sub.add_parser("view", help="write a Rerun recording of a match")
    v.add_argument("log")
    v.add_argument("-o", "--out", default="match.rrd")
    v.set_defaults(func=cmd_view)

    lg = sub.add_parser("log", help="inspect, check, recover and export logs")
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
    lx = lsub.add_parser("export", help="write each robot's tree and node transitions as a Groot2 .btlog")
    lx.add_argument("log")
    lx.add_argument("--btlog", required=True, metavar="DIR",
                    help="folder for <robot>.btlog (BT.CPP 4.10's FileLogger2 format; Groot2: File > Load log)")
    lx.set_defaults(func=cmd_log_export)

    t = sub.add_parser("train", help="make the dataset, train the base model and the adapters")
    t.add_argument("stage", choices=["dataset", "base", "bt", "qa"])
    t.add_argument("--out", default=None)
    t.add_argument("--minutes", type=float, default=None,
                   help="time budget (default: base 30, bt and qa 5); the progress bar's ETA follows it")
    t.add_argument("--seed", type=int, default=0)
    t.add_argument("--base-model", default=None, help="base model folder for bt/qa (default out/model/base)")
    t.add_argument("--bt-adapter", default=None, metavar="DIR",
                   help="bt: continue training this adapter folder (default: a fresh LoRA)")
    t.add_argument("--written", nargs="+", default=None, metavar="FILE.jsonl",
                   help="bt: also learn from these commands written by people (benchmark format), read clause by "
                        "clause (llm_mars/data/train/ holds 1440 such commands)")
    t.set_defaults(func=cmd_train)

    b = sub.add_parser("bench", help="benchmarks: each figure beside its peer (a summary; --json for JSON)")
    b.add_argument("name", choices=[*BENCHES, "all"])
    b.add_argument("--json", action="store_true", help="print the figures as JSON instead of the summary")
    b.add_argument("-o", "--output", default=None, metavar="FILE.json", help="also write the figures as JSON")
    b.add_argument("--quick", action="store_true", help="small sizes (smoke test)")
    b.add_argument("--seed", type=int, default=None, metavar="N",
                   help="llm: the data seed of the generated held-out phrasings (default 123)")
    b.set_defaults(func=cmd_bench)

    sc = sub.add_parser("schemas", help="JSON Schemas of the event models")
    ssub = sc.add_subparsers(dest="schemas_command", required=True, metavar="ACTION")
    se = ssub.add_parser("export", help="write one JSON Schema file per event model")
    se.add_argument("--out", default="schemas", metavar="DIR", help="folder to write them to (default schemas/)")
    se.set_defaults(func=cmd_schemas_export)
    return p


def main(argv: list[str] | None = None) -> int:
    from .log.errors import LogError

    args = build_parser().parse_args(argv)
    try:
        _check_model_folders(args)
        code = int(args.func(args) or 0)
        sys.stdout.flush()  # a reader that left shows here, not in the interpreter's last flush
        return code
    except BrokenPipeError:
        # Whoever read the output left (`llm-mars sql ... | head`): stop quietly, as Unix tools do. stdout
        # goes to devnull so that the interpreter's last flush of it does not fail again (Python's docs).
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 128 + 13  # killed by SIGPIPE, as a shell reports it
    except (LogError, UserError, OSError, ValueError) as e:
        print(f"llm-mars {args.command}: error: {e}", file=sys.stderr)
        if getattr(args, "json", False):  # a script reading --json gets the error as JSON too
            _print_json({"error": str(e), "command": args.command, "exit_code": EXIT_USAGE})
        return EXIT_USAGE
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
