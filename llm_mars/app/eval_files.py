"""The files the evaluation's folds read: benchmark files, blind question files and a log's records.

eval/ parses and grades what it is given; opening the files is here. ``python -m llm_mars.app.eval_files
FILE...`` checks benchmark files and counts their items.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from ..eval.bench_format import BenchItem, parse_bench
from ..eval.qa_blind import parse_items
from ..eval.qa_truth import TRUTH_TOPICS
from ..log.reader import LogReader
from ..record import Record


def load_bench(path: str | os.PathLike[str]) -> list[BenchItem]:
    """All items of a JSONL benchmark file, in file order (``bench_format.parse_bench``)."""
    p = Path(path)
    return parse_bench(p.read_text(encoding="utf-8"), str(p))


def load_items(path: str | Path) -> list[dict[str, Any]]:
    """The items of a blind question file; raises ValueError naming the line of a bad one."""
    return parse_items(Path(path).read_text(), str(path))


def read_truth_records(path: str | os.PathLike[str]) -> list[Record]:
    """The records of a log that ``qa_truth.truth`` reads (its topics only: no scans, images or odometry)."""
    return LogReader(path).records(topics=list(TRUTH_TOPICS))


if __name__ == "__main__":
    import sys

    from ..eval.bench_format import BenchFormatError

    for arg in sys.argv[1:]:
        try:
            loaded = load_bench(arg)
        except (BenchFormatError, OSError) as e:
            print(e, file=sys.stderr)
            raise SystemExit(2) from None
        counts: dict[int, int] = {}
        for it in loaded:
            counts[it.n_tasks] = counts.get(it.n_tasks, 0) + 1
        print(f"{arg}: {len(loaded)} items ok; by task count: "
              + ", ".join(f"{k}: {v}" for k, v in sorted(counts.items())))
