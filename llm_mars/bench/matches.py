"""Benchmark: the shipped strategy in seeded matches, for safety and score.

Plays ``llm_mars/data/strategies/legendary_team.xml`` (both robots) against contest opponents
(they go for our elements, on our side) over seeds 1..N (N = 20, quick: 2) and counts our robots'
collisions, split by ``llm_mars.eval.safety``: the ones where OUR robot drove into the obstacle
(the safety figure; the goal is 0) and the others (hit by an opponent, brushed while standing).
Also each match's score and wall time. Times are wall clock of this machine, measured here only.
"""
from __future__ import annotations

import time
from collections import Counter
from typing import Any

from ..eval.safety import SafetyConfig, judge_collisions
from ..log.record import ListSink
from ..match import OUR_ROBOTS, MatchSpec, run_match, shipped_strategy
from . import steps

MATCHES = 20
QUICK_MATCHES = 2
OPPONENTS = "contest"


def play_one(seed: int, opponents: str = OPPONENTS, strategy: str | None = None) -> dict[str, Any]:
    """One match of the shipped strategy; its score, judged collisions and wall time."""
    xml = strategy if strategy is not None else shipped_strategy()
    sink = ListSink()
    t0 = time.perf_counter()
    result = run_match(MatchSpec(seed=seed, opponents=opponents), {r: xml for r in OUR_ROBOTS}, sink)
    wall_s = time.perf_counter() - t0
    collisions = judge_collisions(sink.records)
    return {
        "seed": seed,
        "score": result.scores,
        "end_reason": result.end_reason,
        "trees": result.tree_status,
        "wall_s": round(wall_s, 2),
        "collisions": len(collisions),
        "our_fault": [{"t_s": c.t_ns / 1e9, "robot": c.robot, "other": c.other,
                       "approach_mps": round(c.approach_mps, 3)} for c in collisions if c.ours_at_fault],
    }


def safety(n: int, opponents: str = OPPONENTS) -> dict[str, Any]:
    """Seeds 1..n: our robots' collisions (all, and those where our robot moved into the obstacle)."""
    matches = [play_one(seed, opponents) for seed in steps(range(1, n + 1), f"matches vs {opponents}")]
    fault = [c for m in matches for c in m["our_fault"]]
    team = "blue"
    return {
        "matches": n,
        "our_fault_collisions": len(fault),
        "our_fault_by_obstacle": dict(sorted(Counter(
            c["other"] if c["other"] in ("border",) or c["other"].startswith("support") else
            ("teammate" if c["other"] in OUR_ROBOTS else "opponent") for c in fault).items())),
        "all_collisions_of_ours": sum(m["collisions"] for m in matches),
        "scores": [m["score"][team] for m in matches],
        "mean_score": round(sum(m["score"][team] for m in matches) / n, 2),
        "wall_s_per_match": round(sum(m["wall_s"] for m in matches) / n, 2),
        "per_match": matches,
    }


def run(quick: bool = False) -> dict[str, Any]:
    n = QUICK_MATCHES if quick else MATCHES
    out = safety(n)
    out["goal_our_fault_collisions"] = 0
    out["config"] = {"matches": n, "seeds": [1, n], "opponents": OPPONENTS, "strategy": "legendary_team.xml",
                     "team": "blue", "safety": SafetyConfig().__dict__}
    return out
