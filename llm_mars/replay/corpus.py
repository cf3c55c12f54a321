"""Record the golden corpus in replay/: short real matches whose consumer outputs CI must reproduce.

``python -m llm_mars.replay.corpus [replay_dir]`` (re)records them; run it when a change to the
simulator or a consumer is intended, and commit the new logs and manifest with that change.
"""
from __future__ import annotations

import sys
from pathlib import Path

from ..match import MatchSpec, play_to_log, shipped_strategy
from ..names import OUR_ROBOTS
from .golden import record_golden

CONSUMERS = ("perception", "localization")

SHORT_TREE = """<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <Sequence>
      <GoTo place="wp_3"/>
      <FunnyAction/>
    </Sequence>
  </BehaviorTree>
</root>"""

# (file name, spec, trees, note): a few seconds each keeps the corpus to a few MB (camera frames dominate).
GOLDEN = (
    ("team_patrol_seed1.mcap", MatchSpec(seed=1, opponents="patrol", duration_s=6.0),
     lambda: {r: shipped_strategy() for r in OUR_ROBOTS},
     "shipped two-robot strategy, patrol opponents, first 6 s"),
    ("goto_funny_seed2.mcap", MatchSpec(seed=2, opponents="none", end_when_done=True),
     lambda: {"black_samurai": SHORT_TREE},
     "Black Samurai drives to wp_3 and does the funny action; ends when its tree is done"),
)


def record_corpus(replay_dir: str | Path = "replay") -> list[dict]:
    root = Path(replay_dir)
    entries = []
    for name, spec, trees, note in GOLDEN:
        _, path = play_to_log(spec, trees(), out=root / name)
        entries.append(record_golden(path, CONSUMERS, root, note))
    return entries


if __name__ == "__main__":
    for entry in record_corpus(*(sys.argv[1:2] or [])):
        print(entry["log"], {t: o["count"] for t, o in entry["outputs"].items()})
