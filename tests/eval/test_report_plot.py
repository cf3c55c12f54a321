"""The accuracy plot: both measures show where they are equal, and each task count says how many commands."""
from __future__ import annotations

from pathlib import Path

from llm_mars.app.eval_report import accuracy_figure, plot
from llm_mars.eval.report import TASK_COUNTS


def _summary(items: dict[int, int]) -> dict:
    by = {str(n): {"items": items[n], "tasks": items[n] * n, "structural": 100.0, "execution": 100.0}
          for n in TASK_COUNTS}
    by["5"]["execution"] = 80.0
    return {"by_task_count": by, "average_1_6_pct": {"structural": 100.0, "execution": 96.7}}


def test_equal_measures_are_both_visible_and_each_task_count_gives_its_n(tmp_path: Path) -> None:
    items = {1: 10, 2: 10, 3: 9, 4: 10, 5: 7, 6: 12}
    fig = accuracy_figure(_summary(items))
    ax = fig.axes[0]
    lines = {ln.get_label().split()[0]: ln for ln in ax.get_lines() if ln.get_label().split()[0] in
             ("structural", "execution")}
    assert set(lines) == {"structural", "execution"}
    s, e = lines["structural"], lines["execution"]
    # Where the two are equal (every count but 5) the points are not drawn on top of each other.
    for xs, xe, ys, ye in zip(s.get_xdata(), e.get_xdata(), s.get_ydata(), e.get_ydata()):
        assert xs != xe, (xs, xe, ys, ye)
        assert round(xs) == round(xe)  # each still over its task count
    assert s.get_marker() != e.get_marker() and s.get_linestyle() != e.get_linestyle()
    labels = [t.get_text() for t in ax.get_xticklabels()]
    for n, label in zip(TASK_COUNTS, labels):
        assert label.splitlines() == [str(n), f"n={items[n]}"], labels
    assert "n:" in ax.get_xlabel()
    plot(_summary(items), tmp_path / "accuracy.png")
    assert (tmp_path / "accuracy.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_test_sets_report_counts_failures_and_names_no_item() -> None:
    from llm_mars.app.eval_report import _failure_counts

    def grade(task_type: str, passed: bool) -> dict:
        return {"type": task_type, "passed": passed}

    per_item = [
        # the tree lacks the cherry (a reading failure: both measures count it)
        {"id": "secret_1", "command": "samurai build on plate 1, cherry on it", "valid": True,
         "structural": [grade("build_cake", True), grade("cherry_on_cake", False)],
         "execution": [grade("build_cake", True), grade("cherry_on_cake", False)]},
        # the tree has the collect, the match fell short of it (the runtime's share)
        {"id": "secret_2", "command": "shogun collect ten cherries", "valid": True,
         "structural": [grade("collect_cherries", True)], "execution": [grade("collect_cherries", False)]},
    ]
    text = _failure_counts({"per_item": per_item})
    assert "| structural | cherry_on_cake | 1 |" in text and "| execution | cherry_on_cake | 1 |" in text
    assert "| execution | collect_cherries | 1 |" in text and "| execution only | collect_cherries | 1 |" in text
    assert "execution only | cherry_on_cake" not in text
    assert "secret" not in text and "samurai" not in text and "shogun" not in text
