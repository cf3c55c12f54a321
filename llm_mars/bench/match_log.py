"""Real match logs for the benches: the match runner with every sensor, not a synthetic stand-in.

The shipped strategy for both robots against patrol opponents, with a benchmark item's
command (so that the execution grader has something to grade). A 100 s match is about
27 MB: camera JPEGs at 5 Hz are most of it, LiDAR scans at 10 Hz per robot the next.
"""
from __future__ import annotations

from pathlib import Path

BENCH_ITEM = "t1_02"  # "Build one legendary cake on plate 3."


def record_match(path: Path, match_s: float = 100.0, seed: int = 1) -> Path:
    from ..app.eval_files import load_bench
    from ..eval.bench_format import shipped_bench_path
    from ..match import OUR_ROBOTS, MatchSpec, play_to_log, shipped_strategy

    item = next(i for i in load_bench(shipped_bench_path()) if i.id == BENCH_ITEM)
    xml = shipped_strategy()
    spec = MatchSpec(seed=seed, opponents="patrol", duration_s=match_s)
    _, out = play_to_log(spec, {r: xml for r in OUR_ROBOTS}, out=path, command=item.command,
                         benchmark_item=item.to_json())
    return out
