"""Grades of tasks, and the matching of tasks to what the tree or the match shows.

Both measures work the same way: each task has candidate occurrences (a node of
a tree, or something that happened in the match), each occurrence can serve one
task only (two "take a brown stack" tasks need two takes), and under order
"sequence" each robot's occurrences must come in the listed order of its tasks.
The grade is the assignment that passes the most tasks.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Hashable, Literal, Sequence

Measure = Literal["structural", "execution"]


@dataclass(frozen=True)
class Occurrence:
    """Something that accomplishes a task: by whom, when (DFS index or t_ns), and its identity."""

    robot: str
    order: int  # structural: position in the tree's execution order; execution: completion t_ns
    key: Hashable  # two tasks cannot both use the occurrence with this key
    detail: str = ""
    # A state that holds from ``order`` until ``until`` (the robot is home from then to the end): under
    # "sequence" it may count at any moment in between, e.g. after a task it was already home for.
    until: int | None = None


@dataclass(frozen=True)
class TaskGrade:
    index: int  # the task's position in the item
    type: str
    passed: bool
    robot: str | None = None  # who accomplished it
    order: int | None = None
    detail: str = ""  # what accomplished it, or why nothing did

    def to_json(self) -> dict[str, object]:
        return {"index": self.index, "type": self.type, "passed": self.passed, "robot": self.robot,
                "order": self.order, "detail": self.detail}


MAX_CANDIDATES = 8  # per task; earliest first. Keeps the search small (tasks per item are few).
_SEARCH_BUDGET = 200_000


def assign(
    candidates: Sequence[Sequence[Occurrence]],
    sequence: bool,
) -> list[Occurrence | None]:
    """For each task the occurrence assigned to it (None: failed), passing as many tasks as possible.

    Tasks are taken in listed order. Under ``sequence`` a robot's chosen occurrences must
    have non-decreasing ``order`` in that listed order; a failed task constrains nothing.
    Ties between equally good assignments go to the first found, with candidates tried
    earliest first, so the result is deterministic.
    """
    cands = [sorted(c, key=lambda o: (o.order, o.robot, str(o.key)))[:MAX_CANDIDATES] for c in candidates]
    n = len(cands)
    best: list[Occurrence | None] = [None] * n
    best_count = -1
    chosen: list[Occurrence | None] = [None] * n
    used: set[Hashable] = set()
    last: dict[str, int] = {}
    steps = 0

    def search(i: int, count: int) -> bool:
        nonlocal best, best_count, steps
        steps += 1
        if count + (n - i) <= best_count or steps > _SEARCH_BUDGET:
            return False
        if i == n:
            best, best_count = list(chosen), count
            return count == n  # perfect: stop searching
        for occ in cands[i]:
            if occ.key in used:
                continue
            at = occ.order
            if sequence and at < last.get(occ.robot, -1):
                if occ.until is None or last[occ.robot] > occ.until:
                    continue
                at = last[occ.robot]  # the state still held then
            prev = last.get(occ.robot)
            used.add(occ.key)
            chosen[i] = occ
            if sequence:
                last[occ.robot] = at
            done = search(i + 1, count + 1)
            used.discard(occ.key)
            chosen[i] = None
            if sequence:
                if prev is None:
                    last.pop(occ.robot, None)
                else:
                    last[occ.robot] = prev
            if done:
                return True
        return search(i + 1, count)

    search(0, 0)
    return best


def grades_from(
    types: Sequence[str],
    candidates: Sequence[Sequence[Occurrence]],
    sequence: bool,
    why_not: Sequence[str],
) -> list[TaskGrade]:
    """TaskGrades from the best assignment; ``why_not[i]`` explains a failed task i."""
    chosen = assign(candidates, sequence)
    out = []
    for i, (t, occ) in enumerate(zip(types, chosen)):
        if occ is None:
            reason = why_not[i]
            if candidates[i]:
                reason = "out of order or used by another task" if sequence else "used by another task"
                reason += f" ({len(candidates[i])} candidate(s): {candidates[i][0].detail})"
            out.append(TaskGrade(i, t, False, detail=reason))
        else:
            out.append(TaskGrade(i, t, True, occ.robot, occ.order, occ.detail))
    return out
