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
                                          "dev90p.jsonl", "dev90q.jsonl", "dev90r.jsonl", "dev120c.jsonl",
                                          "dev120d.jsonl", "dev120e.jsonl", "dev120f.jsonl", "opdev90.jsonl",
                                          "seed60.jsonl"}
    shared = [(f.name, i.id) for f in benches for i in load_bench(f) if _words(i.command) in train]
    assert shared == []
    ids = [i.id for f in (DATA / "train").glob("written_*.jsonl") for i in load_bench(f)]
    assert len(ids) == len(set(ids)) == 1440


_BY_OUR_CORNER = re.compile(r"\b(pink|icing|yellow|cream)\b[^.,;:\n]{0,30}?\b(?:by|beside|next to|near|nearest)\s+"
                            r"(?:to\s+)?(?:the\s+|our\s+)*(?:basket|home)\b", re.I)
_COLOUR = {"pink": "pink", "icing": "pink", "yellow": "yellow", "cream": "yellow"}
_NUMBER_WORDS = {3: ("3", "three", "third"), 4: ("4", "four", "fourth")}


def test_a_stack_told_by_our_basket_or_home_is_the_one_on_our_side():
    """Stacks have absolute names (field.json): for green, the pink and yellow stacks by our basket and home
    are stack_pink_4 and stack_yellow_4, not blue's 3s. A label naming the other side's stack of that colour
    must come from a number the command says."""
    files = [*(DATA / "train").glob("written_*.jsonl"),
             *(f for f in (DATA / "bench").glob("*.jsonl") if f.name != "blind120.jsonl" and not f.name.startswith("qa_"))]
    checked, wrong = 0, []
    for f in files:
        for item in load_bench(f):
            colours = {_COLOUR[m.group(1).lower()] for m in _BY_OUR_CORNER.finditer(item.command)}
            if not colours:
                continue
            other = 4 if item.team == "blue" else 3
            said = any(re.search(rf"\b{w}\b", item.command, re.I) for w in _NUMBER_WORDS[other])
            stacks = {t.stack for t in (*item.tasks, *item.retracted) if getattr(t, "stack", None)}
            checked += 1
            wrong += [(f.name, item.id, s) for c in colours for s in stacks if s == f"stack_{c}_{other}" and not said]
    assert checked >= 40
    assert wrong == []


def test_the_stack_check_catches_a_blue_side_label_for_green():
    item = {"command": "shogun grab the pink layers by the basket", "team": "green"}
    colours = {_COLOUR[m.group(1).lower()] for m in _BY_OUR_CORNER.finditer(item["command"])}
    assert colours == {"pink"}
    assert not _BY_OUR_CORNER.search("take pink stack 3, then go to the basket and fill it")
