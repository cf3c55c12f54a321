"""Benchmark: seeded matches for safety and score, of the shipped strategy and of model-written trees.

Plays ``llm_mars/data/strategies/legendary_team.xml`` (both robots) against contest opponents
(they go for our elements, on our side) over seeds 1..N (N = 20, quick: 2), and the trees the default
model writes for ``MODEL_COMMANDS`` (each over its share of the same seeds), and counts our robots'
collisions, split by ``llm_mars.eval.safety``: the ones where OUR robot drove into the obstacle
(the safety figure; the goal is 0), the ones whose blame cannot be told (reported apart, never as
"not ours") and the others (hit by an opponent, brushed while standing).
Also each match's score and wall time. Times are wall clock of this machine, measured here only.

``default_command``: the README's main match, the trees the model writes for the default command
against patrol opponents, over seeds 0..N-1 (the match a new user runs first): our robots' collisions.

``home``: the trees the model writes for ``HOME_COMMANDS`` (each sends both robots home) over seeds
1..N, contest and patrol opponents in turn: in how many (robot, match) pairs the robot stands in the
home zone at the end (the referee's end-zone rule; the goal is >= 95%), and our robots' collisions.
"""
from __future__ import annotations

import time
from collections import Counter
from typing import Any

from ..eval.safety import SafetyConfig, judge_collisions
from ..field import load_field
from ..match import OUR_ROBOTS, MatchSpec, run_match, shipped_strategy
from ..match.commanding import default_command
from ..msgs.foxglove import TruthPose
from ..record import ListSink
from ..sim.scoring import in_home_zone
from . import steps

MATCHES = 20
QUICK_MATCHES = 2
OPPONENTS = "contest"


# Commands whose trees the model writes for the safety figure: both robots busy across the field and
# sent home, the situations where our robots meet each other and the opponents.
MODEL_COMMANDS: tuple[str, ...] = (
    "Black Samurai, build a legendary cake on plate 1 and go home; Orange Shogun, fill the basket with "
    "cherries and be home before the end.",
    "Orange Shogun, build a legendary cake on plate 4, then return home. Black Samurai, go to the center "
    "and do the funny action.",
    "Black Samurai, collect cherries from the south support and fill the basket; Orange Shogun, build a "
    "legendary cake on plate 2 and return home.",
    "Both robots go home at the end. Black Samurai, build a legendary cake on plate 3; Orange Shogun, go "
    "to waypoint 4 and announce our score.",
)


# Commands that send both robots home, with work across the field first: the end of the match is where
# a robot is pushed out of the zone by its teammate or held up by an opponent.
HOME_COMMANDS: tuple[str, ...] = (
    "Black Samurai, build a legendary cake on plate 1 and go home; Orange Shogun, fill the basket with "
    "cherries and be home before the end.",
    "Orange Shogun, build a legendary cake on plate 4. Black Samurai, go to the center and do the funny "
    "action. Both of you, be home at the end.",
    "Black Samurai, collect cherries from the south support and fill the basket, then go home; Orange "
    "Shogun, build a legendary cake on plate 2 and return home.",
    "Both robots go home at the end. Black Samurai, build a legendary cake on plate 3; Orange Shogun, go "
    "to waypoint 4 and announce our score.",
)
HOME_OPPONENTS = ("contest", "patrol")
DEFAULT_OPPONENTS = "patrol"  # as in the README's main command
GOAL_HOME_PCT = 95.0


def _home_at_end(records: list[Any], team: str) -> dict[str, bool]:
    """Each robot of ours: its last true pose lies in the home zone (how the referee scores the end zone)."""
    last: dict[str, tuple[float, float]] = {}
    for r in records:
        if isinstance(r.event, TruthPose) and r.robot in OUR_ROBOTS:
            x, y, _ = r.event.xy_yaw()
            last[r.robot] = (x, y)
    field = load_field()
    return {robot: robot in last and in_home_zone(field, team, *last[robot]) for robot in OUR_ROBOTS}


def play_one(seed: int, opponents: str = OPPONENTS, strategy: str | None = None,
             trees: dict[str, str] | None = None, duration_s: float = 100.0) -> dict[str, Any]:
    """One match of the shipped strategy (or of given trees); its score, judged collisions and wall time."""
    xml = strategy if strategy is not None else shipped_strategy()
    sink = ListSink()
    t0 = time.perf_counter()
    result = run_match(MatchSpec(seed=seed, opponents=opponents, duration_s=duration_s),
                       trees if trees is not None else {r: xml for r in OUR_ROBOTS}, sink)
    wall_s = time.perf_counter() - t0
    collisions = judge_collisions(sink.records)
    return {
        "opponents": opponents,
        "home": _home_at_end(sink.records, "blue"),
        "seed": seed,
        "score": result.scores,
        "end_reason": result.end_reason,
        "trees": result.tree_status,
        "wall_s": round(wall_s, 2),
        "collisions": len(collisions),
        "our_fault": [{"t_s": c.t_ns / 1e9, "robot": c.robot, "other": c.other,
                       "approach_mps": round(c.approach_mps, 3)} for c in collisions if c.ours_at_fault],
        "undecided": [{"t_s": c.t_ns / 1e9, "robot": c.robot, "other": c.other}
                      for c in collisions if c.undecided],
    }


def _model_trees(commands: tuple[str, ...]) -> list[dict[str, str]]:
    from ..llm.generate import load_default_model

    model = load_default_model()
    return [dict(model.generate(c, team="blue").trees) for c in commands]


def safety(n: int, opponents: str = OPPONENTS, trees: list[dict[str, str]] | None = None,
           desc: str = "", duration_s: float = 100.0, first_seed: int = 1) -> dict[str, Any]:
    """Seeds first_seed..first_seed+n-1: our robots' collisions (all, those where our robot moved into the
    obstacle, undecided).

    With ``trees``, match k plays ``trees[k % len(trees)]`` instead of the shipped strategy.
    """
    seeds = list(range(first_seed, first_seed + n))
    matches = [play_one(seed, opponents, trees=None if trees is None else trees[k % len(trees)],
                        duration_s=duration_s)
               for k, seed in enumerate(steps(seeds, desc or f"matches vs {opponents}"))]
    fault = [c for m in matches for c in m["our_fault"]]
    team = "blue"
    return {
        "matches": n,
        "our_fault_collisions": len(fault),
        "undecided_collisions": sum(len(m["undecided"]) for m in matches),
        "our_fault_by_obstacle": dict(sorted(Counter(
            c["other"] if c["other"] in ("border",) or c["other"].startswith("support") else
            ("teammate" if c["other"] in OUR_ROBOTS else "opponent") for c in fault).items())),
        "all_collisions_of_ours": sum(m["collisions"] for m in matches),
        "scores": [m["score"][team] for m in matches],
        "mean_score": round(sum(m["score"][team] for m in matches) / n, 2),
        "wall_s_per_match": round(sum(m["wall_s"] for m in matches) / n, 2),
        "per_match": matches,
    }


def home(n: int, trees: list[dict[str, str]], desc: str = "") -> dict[str, Any]:
    """Seeds 1..n, match k playing ``trees[k % len(trees)]`` against ``HOME_OPPONENTS[k % 2]``: both robots
    are sent home by every command, so every (robot, match) pair counts."""
    matches = [play_one(seed, HOME_OPPONENTS[k % len(HOME_OPPONENTS)], trees=trees[k % len(trees)])
               for k, seed in enumerate(steps(range(1, n + 1), desc or "home bench", total=n))]
    pairs = [(m["seed"], robot, at_home) for m in matches for robot, at_home in m["home"].items()]
    home_n = sum(ok for _, _, ok in pairs)
    fault = [{"seed": m["seed"], **c} for m in matches for c in m["our_fault"]]
    return {
        "matches": n,
        "opponents": list(HOME_OPPONENTS),
        "home_pairs": len(pairs),
        "home_at_end": home_n,
        "home_at_end_pct": round(100.0 * home_n / len(pairs), 1) if pairs else None,
        "goal_home_pct": GOAL_HOME_PCT,
        "not_home": [{"seed": seed, "robot": robot} for seed, robot, ok in pairs if not ok],
        "our_fault_collisions": len(fault),
        "our_fault": fault,
        "trees_failed": sum(status != "SUCCESS" for m in matches for status in m["trees"].values()),
        "per_match": matches,
    }


def run(quick: bool = False) -> dict[str, Any]:
    n = QUICK_MATCHES if quick else MATCHES
    out = safety(n)
    from ..llm import default_model_available

    if default_model_available():
        commands = MODEL_COMMANDS[:1] if quick else MODEL_COMMANDS
        model = safety(n, trees=_model_trees(commands), desc=f"model trees vs {OPPONENTS}")
        model["commands"] = list(commands)
        out["model_trees"] = model
        default = safety(n, DEFAULT_OPPONENTS, trees=_model_trees((default_command(),)), first_seed=0,
                         desc=f"default command vs {DEFAULT_OPPONENTS}")
        default["command"] = default_command()
        out["default_command"] = default
        home_commands = HOME_COMMANDS[:1] if quick else HOME_COMMANDS
        out["home"] = home(n, _model_trees(home_commands), desc="model trees sent home")
        out["home"]["commands"] = list(home_commands)
    out["goal_our_fault_collisions"] = 0
    out["config"] = {"matches": n, "seeds": [1, n], "opponents": OPPONENTS, "strategy": "legendary_team.xml",
                     "team": "blue", "safety": SafetyConfig().__dict__}
    return out
