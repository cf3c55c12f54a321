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
import time
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

from ..log.record import Record
from ..msgs.bt import TreeGenerated
from .bench_format import TEAM_ROBOTS, BenchItem, load_bench, shipped_bench_path
from .execution import ExecutionConfig, grade_execution
from .grades import TaskGrade
from .report import ItemResult, summarize, write_report
from .structural import TreeParseError, grade_structural, trees_from_document, validate

# (command, team) -> {robot: BT.CPP document holding that robot's tree}
Generate = Callable[[str, str], Mapping[str, str]]
# (item, trees, log path) -> the match's records, or None to read them back from the log it wrote
Simulate = Callable[[BenchItem, Mapping[str, str], Path], "Iterable[Record] | None"]
ReadRecords = Callable[[Path], Iterable[Record]]
Validate = Callable[[str], list[str]]

GENERATION_FILE = "generation.json"


class EvalInputError(ValueError):
    """Inputs an evaluation cannot run on (no trees source, a missing folder)."""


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
    if not any(r in trees for r in TEAM_ROBOTS):
        return [f"no tree for {' or '.join(TEAM_ROBOTS)}"]
    for xml in dict.fromkeys(trees[r] for r in TEAM_ROBOTS if r in trees):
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
    execution = None
    if records is not None:
        execution = grade_execution(item, records, config) if valid else _all_failed(item, "invalid tree")
    return ItemResult(item.id, item.command, item.n_tasks, [t.type for t in item.tasks], valid, problems,
                      structural=structural, execution=execution)


def _select(items: list[BenchItem], ids: Sequence[str] | None) -> list[BenchItem]:
    if ids is None:
        return items
    known = {i.id for i in items}
    missing = [i for i in ids if i not in known]
    if missing:
        raise EvalInputError(f"no benchmark items with id {', '.join(missing)}")
    wanted = set(ids)
    return [i for i in items if i.id in wanted]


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
) -> dict[str, Any]:
    """Evaluate a benchmark; writes logs/, summary.json, report.md and accuracy.png to out_dir.

    Trees come from ``trees_dir`` (``<id>.xml`` each; a missing file is an invalid tree)
    or from ``generator``. Without ``simulate`` only the structural measure is computed.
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
    generation: dict[str, Any] = {}
    results: list[ItemResult] = []
    for item in items:
        latency = None
        problems: list[str] | None = None
        trees: Mapping[str, str]
        if trees_dir is not None:
            path = Path(trees_dir) / f"{item.id}.xml"
            try:
                trees = load_tree_file(path) if path.exists() else {}
            except TreeParseError as e:
                trees, problems = {}, [f"{path.name}: {e}"]
            if not path.exists():
                problems = [f"no tree file {path.name}"]
        else:
            t0 = clock()
            try:
                trees = dict(generator(item.command, item.team))  # type: ignore[misc]
            except Exception as e:  # a generator that fails is an invalid tree for this command, not a crash
                trees, problems = {}, [f"generator failed: {type(e).__name__}: {e}"]
            latency = round(clock() - t0, 4)
        if problems is None:
            problems = _check_trees(trees, validate_fn)
        records = None
        log_path = logs / f"{item.id}.mcap"
        if simulate is not None and not problems:
            got = simulate(item, trees, log_path)
            records = list(got) if got is not None else list(read_records(log_path))
        elif simulate is not None:
            records = []
        result = grade_item(item, trees, records, problems, validate_fn, config)
        result.latency_s = latency
        result.log = log_path.name if (simulate is not None and not problems) else None
        results.append(result)
        generation[item.id] = {"latency_s": latency, "problems": problems}
    (logs / GENERATION_FILE).write_text(json.dumps(generation, indent=1, sort_keys=True) + "\n")
    source = str(trees_dir) if trees_dir is not None else "generator"
    summary = summarize(results, bench=str(bench_path), source=source)
    write_report(summary, out)
    return summary


def trees_from_records(records: Iterable[Record]) -> dict[str, str]:
    """The last TreeGenerated document per robot of ours."""
    trees: dict[str, str] = {}
    for r in records:
        if isinstance(r.event, TreeGenerated) and r.event.robot in TEAM_ROBOTS:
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
        res.latency_s = meta.get("latency_s")
        results.append(res)
    summary = summarize(results, bench=str(bench_path), source=f"logs {logs}")
    if out_dir is not None:
        write_report(summary, Path(out_dir))
    return summary


def reference_tree_ids() -> list[str]:
    return sorted(p.stem for p in reference_trees_dir().glob("*.xml"))


def check_reference_trees(
    out_dir: str | os.PathLike[str],
    simulate: Simulate | None = None,
    read_records: ReadRecords = _default_reader,
) -> dict[str, Any]:
    """The shipped benchmark's items that have reference trees, evaluated with those trees.

    With the match runner as ``simulate`` this checks that both measures reach 100%
    (``summary["overall_pct"]``).
    """
    return evaluate(shipped_bench_path(), out_dir, trees_dir=reference_trees_dir(), simulate=simulate,
                    ids=reference_tree_ids(), read_records=read_records)
