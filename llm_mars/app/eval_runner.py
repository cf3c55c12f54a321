"""Run a benchmark: trees per command, a match per command, grades, report.

``evaluate`` gets each item's trees (from a folder of hand-written documents or
from a generator), validates them, grades them statically, plays the match
through a ``simulate`` callable that writes the log, and grades the log.
``regrade_logs`` does the grading again from the logs alone (trees from their
TreeGenerated events), so a recorded evaluation can be re-graded with a newer
grader without re-simulating. Generation latency is wall-clock time of the
generator: it never goes into a log, it is kept in ``logs/generation.json``.
"""
from __future__ import annotations

import json
import os
import shutil
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Iterable, Mapping, Sequence

from ..eval.bench_format import BenchItem, shipped_bench_path
from .eval_files import load_bench
from ..eval.execution import ExecutionConfig, execution_report
from ..eval.grades import TaskGrade
from ..eval.report import ItemResult, summarize
from ..eval.structural import TreeParseError, grade_structural, trees_from_document, validate
from ..msgs.bt import TreeGenerated
from ..names import OUR_ROBOTS
from ..record import Record
from .eval_report import write_report

if TYPE_CHECKING:
    from ..batch.backend import Backend

# (command, team) -> {robot: BT.CPP document holding that robot's tree}
Generate = Callable[[str, str], Mapping[str, str]]
# (item, trees, log path) -> the match's records, or None to read them back from the log it wrote
Simulate = Callable[[BenchItem, Mapping[str, str], Path], "Iterable[Record] | None"]
ReadRecords = Callable[[Path], Iterable[Record]]
Validate = Callable[[str], list[str]]

GENERATION_FILE = "generation.json"


class EvalInputError(ValueError):
    """Inputs an evaluation cannot run on (no trees source, a missing folder)."""


def _progress_bar(total: int):
    """Items done and the running accuracy, on a terminal only (logs and pytest output stay clean)."""
    import sys

    from tqdm import tqdm

    return tqdm(total=total, desc="eval", unit="cmd", disable=not sys.stderr.isatty(), file=sys.stderr)


def _running(results: Sequence[ItemResult]) -> str:
    def pct(m: str) -> str:
        gs = [g for r in results for g in (getattr(r, m) or [])]
        return f"{100.0 * sum(g.passed for g in gs) / len(gs):.1f}%" if gs else "-"

    return f"structural {pct('structural')} execution {pct('execution')}"


def reference_trees_dir() -> Path:
    return shipped_bench_path().parent / "reference_trees"


def load_tree_file(path: Path) -> dict[str, str]:
    """{robot: document} from a file holding a BehaviorTree per robot (IDs black_samurai, orange_shogun)."""
    return trees_from_document(path.read_text(encoding="utf-8"))


def _default_reader(path: Path) -> Iterable[Record]:
    from ..log.reader import read_records

    return read_records(path)


def _check_trees(trees: Mapping[str, str], validate_fn: Validate) -> list[str]:
    problems: list[str] = []
    if not any(r in trees for r in OUR_ROBOTS):
        return [f"no tree for {' or '.join(OUR_ROBOTS)}"]
    for xml in dict.fromkeys(trees[r] for r in OUR_ROBOTS if r in trees):
        problems.extend(validate_fn(xml))
    return problems


def _all_failed(item: BenchItem, why: str) -> list[TaskGrade]:
    return [TaskGrade(i, t.type, False, detail=why) for i, t in enumerate(item.tasks)]


def grade_item(
    item: BenchItem,
    trees: Mapping[str, str],
    records: Iterable[Record] | None,
    problems: Sequence[str] | None = None,
    validate_fn: Validate = validate,
    config: ExecutionConfig = ExecutionConfig(),
) -> ItemResult:
    """Both measures for one item. An invalid tree fails every task on both (it cannot be loaded)."""
    problems = list(_check_trees(trees, validate_fn) if problems is None else problems)
    valid = not problems
    structural = grade_structural(item, trees) if valid else _all_failed(item, "invalid tree")
    execution, extras, retracted = None, [], []
    if records is not None and valid:
        rep = execution_report(item, records, config)
        execution, extras, retracted = rep.grades, rep.extras, rep.retracted
    elif records is not None:
        execution = _all_failed(item, "invalid tree")
    return ItemResult(item.id, item.command, item.n_tasks, [t.type for t in item.tasks], valid, problems,
                      structural=structural, execution=execution, extras=extras, retracted=retracted,
                      tags=list(item.tags))


def _select(items: list[BenchItem], ids: Sequence[str] | None) -> list[BenchItem]:
    if ids is None:
        return items
    known = {i.id for i in items}
    missing = [i for i in ids if i not in known]
    if missing:
        raise EvalInputError(f"no benchmark items with id {', '.join(missing)}")
    wanted = set(ids)
    return [i for i in items if i.id in wanted]


@dataclass(frozen=True)
class ItemJob:
    """One item's work: trees (given, or from ``generator``), checks, the match, the grades.

    Picklable when its callables are (module-level functions or instances of module-level
    classes), so a backend can run it in another process or on another machine.
    ``log_dir`` None: the match is logged to a temporary folder and its bytes come back
    (workers that do not see the driver's disk); else the log is written there in place.
    """

    item: BenchItem
    trees: Mapping[str, str] | None  # None: ask the generator
    problems: list[str] | None
    generator: Generate | None
    simulate: Simulate | None
    log_dir: str | None
    read_records: ReadRecords = _default_reader
    validate_fn: Validate = validate
    config: ExecutionConfig = ExecutionConfig()
    clock: Callable[[], float] = time.perf_counter


@dataclass
class ItemDone:
    result: ItemResult
    generation: dict[str, Any]  # what logs/generation.json keeps for the item
    log_bytes: bytes | None = None  # the match log, when it came back as bytes


def run_item_job(job: ItemJob) -> ItemDone:
    """Generate (timed), check, simulate and grade one item; the same code for every backend."""
    item = job.item
    latency = None
    load_s = None
    program = None
    asked = None
    problems = job.problems
    if job.trees is not None:
        trees: Mapping[str, str] = job.trees
    else:
        # Loading the model is not generating: it is timed on its own, once per process.
        warm_up = getattr(job.generator, "warm_up", None)
        if callable(warm_up):
            t0 = job.clock()
            loaded = warm_up()
            load_s = round(job.clock() - t0, 4) if loaded else None
        t0 = job.clock()
        try:
            trees = dict(job.generator(item.command, item.team))  # type: ignore[misc]
        except Exception as e:  # a generator that fails is an invalid tree for this command, not a crash
            trees, problems = {}, [f"generator failed: {type(e).__name__}: {e}"]
        latency = round(job.clock() - t0, 4)
        last = getattr(job.generator, "last_program", None)
        program = last(item.command, item.team) if callable(last) else None
        # Evaluation takes the best guess; what `generate` would have asked back instead is counted.
        ask = getattr(job.generator, "would_ask", None)
        asked = ask(item.command, item.team) if callable(ask) else None
    if problems is None:
        problems = _check_trees(trees, job.validate_fn)
    records = None
    simulated = job.simulate is not None and not problems
    log_bytes = None
    tmp = None if job.log_dir is not None or not simulated else tempfile.mkdtemp(prefix="llm-mars-eval-")
    log_path = Path(job.log_dir if job.log_dir is not None else (tmp or ".")) / f"{item.id}.mcap"
    try:
        if simulated:
            got = job.simulate(item, trees, log_path)  # type: ignore[misc]
            records = list(got) if got is not None else list(job.read_records(log_path))
            if tmp is not None and log_path.exists():
                log_bytes = log_path.read_bytes()
        elif job.simulate is not None:
            records = []
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
    result = grade_item(item, trees, records, problems, job.validate_fn, job.config)
    result.latency_s = latency
    result.log = log_path.name if simulated else None
    result.program = program_from_records(records or []) or program
    return ItemDone(result, {"latency_s": latency, "problems": problems, "model_load_s": load_s,
                             "program": result.program, "would_ask": asked}, log_bytes)


def _hand_trees(trees_dir: Path, item: BenchItem) -> tuple[dict[str, str], list[str] | None]:
    path = trees_dir / f"{item.id}.xml"
    if not path.exists():
        return {}, [f"no tree file {path.name}"]
    try:
        return load_tree_file(path), None
    except TreeParseError as e:
        return {}, [f"{path.name}: {e}"]


def evaluate(
    bench_path: str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    *,
    trees_dir: str | os.PathLike[str] | None = None,
    generator: Generate | None = None,
    simulate: Simulate | None = None,
    ids: Sequence[str] | None = None,
    read_records: ReadRecords = _default_reader,
    validate_fn: Validate = validate,
    config: ExecutionConfig = ExecutionConfig(),
    clock: Callable[[], float] = time.perf_counter,
    backend: "Backend | None" = None,
    test_set: bool = False,
) -> dict[str, Any]:
    """Evaluate a benchmark; writes logs/, summary.json, report.md and accuracy.png to out_dir.

    Trees come from ``trees_dir`` (``<id>.xml`` each; a missing file is an invalid tree)
    or from ``generator``. Without ``simulate`` only the structural measure is computed.
    ``backend`` (llm_mars.batch) runs the items as parallel tasks, one item per task;
    ``generator`` and ``simulate`` must then be picklable (llm_mars.batch.eval_jobs has
    the model's and the match's). Whatever ran them, the logs and the report are the
    same, item by item, in benchmark order; only generation latencies (wall clock) differ.
    Returns the JSON summary.
    """
    if (trees_dir is None) == (generator is None):
        raise EvalInputError("give exactly one source of trees: trees_dir or generator")
    if trees_dir is not None and not Path(trees_dir).is_dir():
        raise EvalInputError(f"trees folder {trees_dir} does not exist")
    items = _select(load_bench(bench_path), ids)
    out = Path(out_dir)
    logs = out / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    # Workers that see this disk write logs in place; others send them back as bytes.
    log_dir = str(logs) if backend is None else str(logs.resolve()) if backend.shared_fs else None
    jobs = []
    for item in items:
        trees, problems = _hand_trees(Path(trees_dir), item) if trees_dir is not None else (None, None)
        jobs.append(ItemJob(item, trees, problems, generator, simulate, log_dir, read_records, validate_fn,
                            config, clock))
    if backend is None:
        done: Iterable[ItemDone] = (run_item_job(j) for j in jobs)
    else:
        done = backend.imap(run_item_job, jobs, desc="eval")
    generation: dict[str, Any] = {}
    results: list[ItemResult] = []
    bar = _progress_bar(len(items))
    for item, d in zip(items, done):
        if d.log_bytes is not None:
            (logs / f"{item.id}.mcap").write_bytes(d.log_bytes)
        results.append(d.result)
        generation[item.id] = d.generation
        bar.update(1)
        bar.set_postfix_str(_running(results))
    bar.close()
    (logs / GENERATION_FILE).write_text(json.dumps(generation, indent=1, sort_keys=True) + "\n")
    source = str(trees_dir) if trees_dir is not None else "generator"
    summary = summarize(results, bench=shown_path(bench_path), source=source, test_set=test_set)
    loads = [g["model_load_s"] for g in generation.values() if g.get("model_load_s") is not None]
    summary["model_load_s"] = max(loads) if loads else None
    if generator is not None:
        summary["clarification"] = clarification_summary(generation.values())
    write_report(summary, out)
    return summary


def clarification_summary(generation: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """How many commands ``generate`` would have asked about before reading (evaluation reads on),
    by what it would have asked."""
    kinds = [g.get("would_ask") for g in generation]
    asked = [k for k in kinds if k]
    by_kind: dict[str, int] = {}
    for k in asked:
        by_kind[k] = by_kind.get(k, 0) + 1
    return {"would_ask": len(asked), "commands": len(kinds),
            "would_ask_pct": round(100.0 * len(asked) / len(kinds), 2) if kinds else None,
            "by_kind": dict(sorted(by_kind.items()))}


def shown_path(path: str | os.PathLike[str]) -> str:
    """A benchmark file as a report names it: a shipped one by its place in the package
    (``llm_mars/data/bench/seed60.jsonl``), so a report says nothing of the machine it ran on."""
    p = Path(path)
    package = Path(__file__).resolve().parents[1]
    try:
        return str(p.resolve().relative_to(package.parent))
    except ValueError:
        return str(path)


def program_from_records(records: Iterable[Record]) -> str | None:
    """The task program the model wrote for the trees of a match (None: trees given by hand)."""
    for r in records:
        if isinstance(r.event, TreeGenerated) and r.event.robot in OUR_ROBOTS:
            program = r.event.decoding.get("program")
            if isinstance(program, str):
                return program
    return None


def trees_from_records(records: Iterable[Record]) -> dict[str, str]:
    """The last TreeGenerated document per robot of ours."""
    trees: dict[str, str] = {}
    for r in records:
        if isinstance(r.event, TreeGenerated) and r.event.robot in OUR_ROBOTS:
            trees[r.event.robot] = r.event.xml
    return trees


def regrade_logs(
    logs_dir: str | os.PathLike[str],
    bench_path: str | os.PathLike[str],
    out_dir: str | os.PathLike[str] | None = None,
    *,
    ids: Sequence[str] | None = None,
    read_records: ReadRecords = _default_reader,
    validate_fn: Validate = validate,
    config: ExecutionConfig = ExecutionConfig(),
    test_set: bool = False,
) -> dict[str, Any]:
    """Grade recorded runs again from their logs (``<id>.mcap``) alone; writes the report when out_dir is given.

    An item without a log counts as an invalid tree (the evaluation did not simulate it).
    """
    logs = Path(logs_dir)
    if not logs.is_dir():
        raise EvalInputError(f"logs folder {logs} does not exist")
    gen_file = logs / GENERATION_FILE
    generation = json.loads(gen_file.read_text()) if gen_file.exists() else {}
    results = []
    for item in _select(load_bench(bench_path), ids):
        path = logs / f"{item.id}.mcap"
        meta = generation.get(item.id, {})
        if not path.exists():
            why = meta.get("problems") or [f"no log {path.name}"]
            res = grade_item(item, {}, [], why, validate_fn, config)
        else:
            records = list(read_records(path))
            res = grade_item(item, trees_from_records(records), records, None, validate_fn, config)
            res.log = path.name
            res.program = program_from_records(records)
        res.latency_s = meta.get("latency_s")
        results.append(res)
    summary = summarize(results, bench=shown_path(bench_path), source=f"logs {logs}", test_set=test_set)
    if out_dir is not None:
        write_report(summary, Path(out_dir))
    return summary


def reference_tree_ids() -> list[str]:
    return sorted(p.stem for p in reference_trees_dir().glob("*.xml"))


def check_reference_trees(
    out_dir: str | os.PathLike[str],
    simulate: Simulate | None = None,
    read_records: ReadRecords = _default_reader,
    ids: Sequence[str] | None = None,
    backend: "Backend | None" = None,
) -> dict[str, Any]:
    """The shipped benchmark's items that have reference trees, evaluated with those trees.

    With the match runner as ``simulate`` this checks that both measures reach 100%
    (``summary["overall_pct"]``).
    """
    return evaluate(shipped_bench_path(), out_dir, trees_dir=reference_trees_dir(), simulate=simulate,
                    ids=reference_tree_ids() if ids is None else ids, read_records=read_records, backend=backend)
