"""`llm-mars bench all`: one bench that fails (a missing model, say) does not cost the other figures."""
from __future__ import annotations

import types

import pytest

import llm_mars.bench as bench


def _fake_modules(monkeypatch: pytest.MonkeyPatch) -> None:
    def good(quick: bool = False) -> dict:
        return {"ours_per_s": 10.0, "peer_per_s": 5.0, "quick": quick}

    def bad(quick: bool = False) -> dict:
        raise FileNotFoundError("no model at llm_mars/data/model/base (config.json missing)")

    modules = {f"{bench.__name__}.good": types.SimpleNamespace(run=good),
               f"{bench.__name__}.bad": types.SimpleNamespace(run=bad)}
    real = bench.importlib.import_module

    def fake_import(name: str):  # noqa: ANN202
        return modules[name] if name in modules else real(name)

    monkeypatch.setattr(bench.importlib, "import_module", fake_import)


def test_a_failing_bench_is_recorded_and_the_others_still_run(monkeypatch: pytest.MonkeyPatch) -> None:
    _fake_modules(monkeypatch)
    results = bench.run_benches(["bad", "good", "no_such_bench"], quick=True)
    assert results["good"] == {"ours_per_s": 10.0, "peer_per_s": 5.0, "quick": True}
    assert results["bad"]["status"] == "failed" and "no model at" in results["bad"]["error"]
    assert results["no_such_bench"]["status"] == "failed"
    assert bench.failed_benches(results) == ["bad", "no_such_bench"]
    assert results["machine"]["cpus"] >= 1


def test_a_bench_run_alone_raises_its_error(monkeypatch: pytest.MonkeyPatch) -> None:
    _fake_modules(monkeypatch)
    with pytest.raises(FileNotFoundError, match="no model at"):
        bench.run_benches(["bad"])
