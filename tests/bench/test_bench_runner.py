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


def test_the_home_bench_counts_a_robot_home_only_where_its_last_true_pose_is_in_the_zone():
    from llm_mars.bench.matches import _home_at_end
    from llm_mars.msgs.foxglove import Pose, Timestamp, TruthPose
    from llm_mars.record import make_record

    def at(t_s: float, robot: str, x: float, y: float):
        return make_record(TruthPose(timestamp=Timestamp.from_ns(int(t_s * 1e9)), frame_id="field",
                                     pose=Pose.planar(x, y, 0.0)), robot)

    # Blue's home plate is the north-west corner (0.225, 2.775); the samurai leaves it at the end.
    records = [at(1, "black_samurai", 0.2, 2.8), at(99, "black_samurai", 1.0, 1.5),
               at(1, "orange_shogun", 1.0, 1.5), at(99, "orange_shogun", 0.45, 2.55)]
    assert _home_at_end(records, "blue") == {"black_samurai": False, "orange_shogun": True}
    assert _home_at_end(records[:2], "blue") == {"black_samurai": False, "orange_shogun": False}  # never seen
