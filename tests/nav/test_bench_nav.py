from __future__ import annotations

import json

from llm_mars.bench import nav


def test_quick_bench_reports_planning_figures_and_config() -> None:
    result = nav.run(quick=True)
    json.dumps(result)  # JSON-able, as `llm-mars bench nav --json` prints it
    for scene in result["scenes"].values():
        blocked = scene["blocked_straight_line"]
        assert blocked["pairs"] == nav.QUICK_PAIRS and blocked["found"] == nav.QUICK_PAIRS
        assert blocked["median_iterations"] > 0  # these really needed RRT*
        assert 1.0 <= blocked["median_length_ratio"] < 1.5
        assert scene["all_pairs"]["median_length_ratio"] >= 1.0
        assert blocked["p90_ms"] >= blocked["median_ms"] > 0
    assert result["config"]["planner"]["max_iterations"] == 1500
    assert result["config"]["grid"]["resolution_m"] == 0.01
