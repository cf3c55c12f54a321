"""`llm-mars bench NAME` prints a line per figure to read; `--json` prints the figures as JSON, `-o` writes them."""
from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import pytest

from llm_mars.bench import summary_text

RESULTS = {
    "machine": {"cpus": 2, "processor": "x86_64", "python": "3.11.7", "platform": "Linux",
                "speed_before": {"python_ms": 11.1, "numpy_ms": 1.39, "jpeg_ms": 3.82},
                "speed_after": {"python_ms": 11.35, "numpy_ms": 1.39, "jpeg_ms": 3.2}},
    "bt": {"ticks_per_s": 6066.4, "peer": "py_trees 2.6", "ratio": 6.912345, "ok": True,
           "config": {"nodes": 199, "quick": True}, "by_seed": [1.5, 2.25, 3.0], "rows": [{"a": 1}, {"a": 2}]},
}


def _cli(argv: list[str], monkeypatch: pytest.MonkeyPatch) -> str:
    import llm_mars.bench as bench
    from llm_mars.cli import main

    monkeypatch.setattr(bench, "run_benches", lambda names, quick=False, options=None: json.loads(json.dumps(RESULTS)))
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    return out.getvalue()


def test_bench_without_json_prints_a_summary_to_read(monkeypatch: pytest.MonkeyPatch) -> None:
    out = _cli(["bench", "bt", "--quick"], monkeypatch)
    with pytest.raises(json.JSONDecodeError):
        json.loads(out)
    lines = out.splitlines()
    assert lines[0] == "bt"
    assert any(line.split() == ["ratio", "6.912"] for line in lines), out
    assert any(line.split() == ["config.nodes", "199"] for line in lines), out
    assert any(line.split() == ["by_seed", "1.5,", "2.25,", "3"] for line in lines), out
    assert any(line.split()[0] == "rows" and "--json" in line for line in lines), out
    assert any(line.startswith("machine: 2 CPUs") and "python 11.1 ms" in line for line in lines), out
    assert "--json" in lines[-1]


def test_bench_json_prints_the_figures_and_output_writes_them(monkeypatch: pytest.MonkeyPatch,
                                                               tmp_path: Path) -> None:
    assert json.loads(_cli(["bench", "bt", "--json"], monkeypatch)) == RESULTS
    out = _cli(["bench", "bt", "-o", str(tmp_path / "b.json")], monkeypatch)
    assert json.loads((tmp_path / "b.json").read_text()) == RESULTS
    assert out.startswith("bt\n") and str(tmp_path / "b.json") in out.splitlines()[-1]


def test_a_failed_bench_reads_as_its_status_and_error() -> None:
    text = summary_text({"machine": {}, "sql": {"status": "failed", "error": "ValueError: no logs"}})
    assert "status  failed" in text and "error   ValueError: no logs" in text
