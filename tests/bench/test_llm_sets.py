"""bench llm's per-set figures: each benchmark file graded with its role, a missing one reported as None."""
from __future__ import annotations

import json

from llm_mars.bench.llm import benchmark_sets


def test_each_set_is_graded_with_its_role_and_a_missing_one_is_none(tmp_path) -> None:
    items = [{"id": "a", "command": "Black Samurai, go home.", "tasks": [{"type": "return_home", "robot": "black_samurai"}]},
             {"id": "b", "command": "Orange Shogun, do the funny action.",
              "tasks": [{"type": "funny_action", "robot": "orange_shogun"}]}]
    (tmp_path / "tiny.jsonl").write_text("".join(json.dumps(i) + "\n" for i in items))
    out = benchmark_sets((("tiny", "test"), ("absent", "development")), folder=tmp_path)
    assert out["absent"] is None
    tiny = out["tiny"]
    assert tiny["role"] == "test" and tiny["items"] == 2 and tiny["tasks"] == 2
    assert tiny["structural_by_task_count"]["1"] == 100.0 and tiny["valid_tree_rate_pct"] == 100.0
