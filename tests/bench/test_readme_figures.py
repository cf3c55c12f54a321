"""Every figure README.md cites from a bench names a bench that exists and keys that bench writes."""
from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BENCH = ROOT / "llm_mars" / "bench"
CITED = re.compile(r"`bench (?P<name>\w+)`(?: \((?P<keys>`[\w.]+`(?:, `[\w.]+`)*)\))?")


def cited_figures(readme: str) -> list[tuple[str, list[str]]]:
    table = [line for line in readme.splitlines() if line.startswith("| ")]
    out = []
    for line in table:
        for m in CITED.finditer(line):
            keys = re.findall(r"`([\w.]+)`", m.group("keys") or "")
            out.append((m.group("name"), keys))
    return out


def missing(name: str, keys: list[str]) -> list[str]:
    """What of a citation the bench does not write: the bench itself, or a key no module of it names."""
    module = BENCH / f"{name}.py"
    if not module.exists():
        return [f"bench {name}"]
    source = module.read_text(encoding="utf-8")
    return [k for k in keys if f'"{k.split(".")[-1]}"' not in source]


def test_every_bench_readme_cites_exists_with_the_keys_it_names():
    figures = cited_figures((ROOT / "README.md").read_text(encoding="utf-8"))
    assert len(figures) >= 10 and any(keys for _, keys in figures)
    assert [(name, missing(name, keys)) for name, keys in figures if missing(name, keys)] == []


def test_a_citation_of_a_key_or_bench_that_does_not_exist_is_caught():
    assert missing("llm", ["heldout"]) == []
    assert missing("llm", ["held_out_typo"]) == ["held_out_typo"]
    assert missing("no_such_bench", []) == ["bench no_such_bench"]
    assert cited_figures("| x | 1 | `bench llm` (`a`, `b.c`) | |") == [("llm", ["a", "b.c"])]
