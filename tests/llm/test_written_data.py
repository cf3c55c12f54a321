"""The commands written by people for training: well formed, and never a benchmark's command."""
from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

from llm_mars.app.eval_files import load_bench

DATA = Path(__file__).resolve().parents[2] / "llm_mars" / "data"


def _words(command: str) -> str:
    return re.sub(r"\W+", " ", command.lower()).strip()


def test_every_written_file_loads_with_fifteen_commands_per_task_count():
    files = sorted((DATA / "train").glob("written_*.jsonl"))
    assert len(files) == 16
    for f in files:
        items = load_bench(f)
        assert Counter(i.n_tasks for i in items) == {n: 15 for n in range(1, 7)}, f.name


def test_no_training_command_is_a_benchmark_command():
    train = {_words(i.command) for f in (DATA / "train").glob("written_*.jsonl") for i in load_bench(f)}
    benches = [f for f in (DATA / "bench").glob("*.jsonl") if not f.name.startswith("qa_")]
    assert {f.name for f in benches} >= {"blind120.jsonl", "dev144.jsonl", "dev90.jsonl", "dev90b.jsonl", "dev90c.jsonl",
                                          "dev90d.jsonl", "dev90e.jsonl", "dev90f.jsonl", "dev90g.jsonl",
                                          "dev90h.jsonl", "dev90i.jsonl", "dev90k.jsonl", "dev90l.jsonl", "dev90m.jsonl",
                                          "dev90n.jsonl", "dev90o.jsonl",
                                          "dev90p.jsonl", "dev90q.jsonl", "dev90r.jsonl", "opdev90.jsonl",
                                          "seed60.jsonl"}
    shared = [(f.name, i.id) for f in benches for i in load_bench(f) if _words(i.command) in train]
    assert shared == []
    ids = [i.id for f in (DATA / "train").glob("written_*.jsonl") for i in load_bench(f)]
    assert len(ids) == len(set(ids)) == 1440
