from __future__ import annotations

from llm_mars.bench import run_benches


def test_every_bench_run_reports_the_machine_speed_before_and_after() -> None:
    results = run_benches(["no_such_bench"], quick=True)
    assert results["no_such_bench"] == {"status": "not available yet"}
    machine = results["machine"]
    assert machine["cpus"] >= 1
    for when in ("speed_before", "speed_after"):
        speed = machine[when]
        assert set(speed) == {"python_ms", "numpy_ms", "jpeg_ms"}
        assert all(0.0 < v < 10_000.0 for v in speed.values()), speed
