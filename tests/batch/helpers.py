"""Picklable task functions and a hand-written tree source for the batch tests (workers import this)."""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from llm_mars.batch.worker import worker_cache, worker_info

SEQ = '<root BTCPP_format="4"><BehaviorTree ID="{robot}"><Sequence>{body}</Sequence></BehaviorTree></root>'

# Short matches: opponents "none", so each match ends as soon as the trees are done (a few seconds of match).
ITEMS = [
    {"id": "b1", "command": "Black Samurai, go to waypoint 3 and do the funny action.", "team": "blue",
     "opponents": "none", "seed": 3, "order": "sequence",
     "tasks": [{"type": "go_to", "robot": "black_samurai", "place": "wp_3"},
               {"type": "funny_action", "robot": "black_samurai"}]},
    {"id": "b2", "command": "Black Samurai, the funny action.", "team": "blue", "opponents": "none",
     "seed": 4, "order": "any", "tasks": [{"type": "funny_action", "robot": "black_samurai"}]},
    {"id": "b3", "command": "Orange Shogun, go to the centre.", "team": "green", "opponents": "none",
     "seed": 5, "order": "any", "tasks": [{"type": "go_to", "robot": "orange_shogun", "place": "center"}]},
]
TREES = {
    "b1": SEQ.format(robot="black_samurai", body='<GoTo place="wp_3"/><FunnyAction/>'),
    "b2": SEQ.format(robot="black_samurai", body="<FunnyAction/>"),
    "b3": SEQ.format(robot="orange_shogun", body='<GoTo place="center"/>'),
}


def write_bench(folder: Path) -> tuple[Path, Path]:
    """(bench file, trees folder) of the three short items."""
    folder.mkdir(parents=True, exist_ok=True)
    bench = folder / "bench.jsonl"
    bench.write_text("".join(json.dumps(i) + "\n" for i in ITEMS))
    trees = folder / "trees"
    trees.mkdir(exist_ok=True)
    for item_id, doc in TREES.items():
        (trees / f"{item_id}.xml").write_text(doc)
    return bench, trees


@dataclass(frozen=True)
class HandGenerator:
    """A picklable tree source, as a model would be: command -> the hand-written trees of that item."""

    def __call__(self, command: str, team: str) -> dict[str, str]:
        by_command = {i["command"]: TREES[i["id"]] for i in ITEMS}
        robot = "orange_shogun" if "Orange" in command else "black_samurai"
        return {robot: by_command[command]}


LOADS_KEY = ("test-model",)


def cached_model_probe(_: int) -> dict:
    """A task that needs 'a model': loaded on the worker's first task, reused by its later ones."""
    model = worker_cache(LOADS_KEY, lambda: {"weights": list(range(1000))})
    assert len(model["weights"]) == 1000
    return worker_info(LOADS_KEY)


def square_or_fail(x: int) -> int:
    if x == 2:
        raise ValueError(f"task input {x} is bad")
    return x * x
