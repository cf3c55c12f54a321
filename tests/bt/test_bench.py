"""The benchmark compares like with like: same node count, same steady RUNNING state."""
from __future__ import annotations

from llm_mars.bench.bt import build_ours, build_py_trees, run


def test_bench_trees_are_equivalent():
    ours, peer = build_ours(), build_py_trees()
    assert len(ours.nodes) == sum(1 for _ in peer.root.iterate()) == 199
    for _ in range(3):
        assert ours.tick_once() == "RUNNING"
        peer.tick()
        assert peer.root.status.value == "RUNNING"


def test_bench_reports_both_rates_from_one_run():
    result = run(quick=True)
    assert result["peer"] == "py_trees 2.6" and result["config"]["nodes"] == 199
    assert abs(result["ratio"] - result["ticks_per_s"] / result["peer_ticks_per_s"]) < 0.01
    assert result["ratio"] > 1.0  # the goal: faster than py_trees on the same tree (bench bt holds the figure)
