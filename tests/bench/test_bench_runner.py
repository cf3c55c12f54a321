from __future__ import annotations

from llm_mars.bench import run_benches


def test_every_bench_run_reports_the_machine_speed_before_and_after() -> None:
    results = run_benches(["no_such_bench", "another_missing"], quick=True)
    assert results["no_such_bench"]["status"] == "failed"  # in a run of several, the others still run
    assert "no_such_bench" in results["no_such_bench"]["error"]
    machine = results["machine"]
    assert machine["cpus"] >= 1
    for when in ("speed_before", "speed_after"):
        speed = machine[when]
        assert set(speed) == {"python_ms", "numpy_ms", "jpeg_ms"}
        assert all(0.0 < v < 10_000.0 for v in speed.values()), speed


def test_options_reach_only_the_bench_they_name(monkeypatch):
    import llm_mars.bench.llm as llm_bench
    import llm_mars.bench.nav as nav_bench

    seen = {}
    monkeypatch.setattr(llm_bench, "run", lambda quick=False, **kw: seen.setdefault("llm", kw) and {"ok": 1})
    monkeypatch.setattr(nav_bench, "run", lambda quick=False, **kw: seen.setdefault("nav", kw) or {"ok": 1})
    run_benches(["llm", "nav"], quick=True, options={"llm": {"seed": 7}})
    assert seen == {"llm": {"seed": 7}, "nav": {}}
