"""A training run's progress bar follows its time budget: its ETA is what is left of `--minutes`, not the
time the step budget (thousands of steps) would take."""
from __future__ import annotations

from pathlib import Path

from tqdm import tqdm

from llm_mars.llm import train


def test_steps_in_budget_follow_the_pace() -> None:
    assert train._steps_in_budget(100, 0.1, 0.5, 5000) == 500
    assert train._steps_in_budget(100, 0.1, 60.0, 5000) == 5000  # the step budget ends it first
    assert train._steps_in_budget(100, 0.0, 0.5, 5000) == 5000
    assert train._steps_in_budget(100, 1.0, 0.5, 5000) == 100  # never fewer than done


def test_the_bar_eta_follows_the_minutes_budget(tiny_model: dict[str, Path], tmp_path: Path,
                                                monkeypatch) -> None:
    seen: list[tuple[float, int, int]] = []  # (elapsed s, steps done, the bar's total)

    class Recording(tqdm):
        def update(self, n: float | None = 1) -> bool | None:
            out = super().update(n)
            seen.append((self.format_dict["elapsed"], int(self.n), int(self.total)))  # since the bar began
            return out

    monkeypatch.setattr(train, "tqdm", Recording)
    budget_s = 3.0
    info = train.train_qa(str(tiny_model["base"]), str(tmp_path / "qa"), max_minutes=budget_s / 60,
                          max_steps=5000, n_samples=40, batch_size=8)
    assert 0 < int(info["steps"]) < 5000  # the minutes ended it
    late = [(t, n, total) for t, n, total in seen if t > 0.5 and n >= 20]
    assert late, seen[-3:]
    for t, n, total in late:
        eta = (total - n) / (n / t)
        assert t + eta < 1.5 * budget_s, (t, n, total, eta)  # before: thousands of steps, minutes of ETA
