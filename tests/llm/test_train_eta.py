"""A training run's progress bar follows its time budget: its ETA is what is left of `--minutes`, not the
time the step budget (thousands of steps) would take."""
from __future__ import annotations

from llm_mars import training as train


def test_steps_in_budget_follow_the_pace() -> None:
    assert train._steps_in_budget(100, 0.1, 0.5, 5000) == 500
    assert train._steps_in_budget(100, 0.1, 60.0, 5000) == 5000  # the step budget ends it first
    assert train._steps_in_budget(100, 0.0, 0.5, 5000) == 5000
    assert train._steps_in_budget(100, 1.0, 0.5, 5000) == 100  # never fewer than done
