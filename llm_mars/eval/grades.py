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


def precision_pct(done: int, unasked: int) -> float | None:
    """Asked tasks done over everything done: the asked ones plus the unasked and the retracted work."""
    total = done + unasked
    return round(100.0 * done / total, 2) if total else None


MAX_CANDIDATES = 8  # per task; earliest first. Keeps the search small (tasks per item are few).
_SEARCH_BUDGET = 200_000


@dataclass(frozen=True)
class Constraints:
    """What orders the tasks of an item, besides each occurrence serving one task.

    ``sequence``: each robot's tasks are done in their listed order. ``after[i]``: the tasks
    that must be done before task i (by either robot). ``deadline[i]``: task i done by then
    (same unit as ``Occurrence.order``). ``cross_robot``: whether two robots' orders compare
    (times in a match do; positions in two trees do not, so a tree is only held to the
    orders within itself).
    """

    sequence: bool = False
    after: tuple[tuple[int, ...], ...] = ()
    deadline: tuple[int | None, ...] = ()
    cross_robot: bool = True


def _processing_order(n: int, after: Sequence[Sequence[int]]) -> list[int]:
    """Listed order, except that a task comes after the tasks it waits for (stable topological sort)."""
    preds = [set(after[i]) if i < len(after) else set() for i in range(n)]
    done: list[int] = []
    left = list(range(n))
    while left:
        for i in left:
            if preds[i] <= set(done):
                done.append(i)
                left.remove(i)
                break
        else:  # a cycle: the format forbids it; keep the listed order for what is left
            done.extend(left)
            break
    return done


def assign(
    candidates: Sequence[Sequence[Occurrence]],
    sequence: bool | Constraints,
) -> list[Occurrence | None]:
    """For each task the occurrence assigned to it (None: failed), passing as many tasks as possible.

    Under the constraints (``Constraints``; a bare bool is ``sequence``), a task's occurrence
    counts at an effective moment: its ``order``, or later while a state holds (``until``).
    That moment may not come before a task it must follow, nor after one that must follow
    it; a failed task constrains nothing.
    Ties between equally good assignments go to the first found, with candidates tried
    earliest first, so the result is deterministic.
    """
    c = sequence if isinstance(sequence, Constraints) else Constraints(sequence=bool(sequence))
    cands = [sorted(x, key=lambda o: (o.order, o.robot, str(o.key)))[:MAX_CANDIDATES] for x in candidates]
    n = len(cands)
    after = [tuple(c.after[i]) if i < len(c.after) else () for i in range(n)]
    deadline = [c.deadline[i] if i < len(c.deadline) else None for i in range(n)]
    order = _processing_order(n, after)
    best: list[Occurrence | None] = [None] * n
    best_count = -1
    chosen: list[Occurrence | None] = [None] * n
    eff: list[int | None] = [None] * n
    used: set[Hashable] = set()
    steps = 0

    def comparable(a: Occurrence, b: Occurrence) -> bool:
        return c.cross_robot or a.robot == b.robot

    def moment(i: int, occ: Occurrence) -> int | None:
        """The earliest moment occ can count for task i given the tasks decided so far; None: it can't."""
        low, high = occ.order, occ.order if occ.until is None else occ.until
        for j in after[i]:
            # A task that was not done constrains nothing (as under "sequence"): its failure is counted
            # once, not again in every task said to follow it.
            if chosen[j] is not None and comparable(occ, chosen[j]):  # type: ignore[arg-type]
                low = max(low, eff[j])  # type: ignore[type-var]
        if c.sequence:
            for k in range(n):
                o = chosen[k]
                if o is None or o.robot != occ.robot:
                    continue
                if k < i:
                    low = max(low, eff[k])  # type: ignore[type-var]
                elif k > i:
                    high = min(high, eff[k])  # type: ignore[type-var]
        for k in range(n):  # tasks decided already that wait for this one
            o = chosen[k]
            if o is not None and i in after[k] and comparable(occ, o):
                high = min(high, eff[k])  # type: ignore[type-var]
        if deadline[i] is not None:
            high = min(high, deadline[i])  # type: ignore[type-var]
        return low if low <= high else None

    def search(p: int, count: int) -> bool:
        nonlocal best, best_count, steps
        steps += 1
        if count + (n - p) <= best_count or steps > _SEARCH_BUDGET:
            return False
        if p == n:
            best, best_count = list(chosen), count
            return count == n  # perfect: stop searching
        i = order[p]
        for occ in cands[i]:
            if occ.key in used:
                continue
            at = moment(i, occ)
            if at is None:
                continue
            used.add(occ.key)
            chosen[i], eff[i] = occ, at
            done = search(p + 1, count + 1)
            used.discard(occ.key)
            chosen[i], eff[i] = None, None
            if done:
                return True
        return search(p + 1, count)

    search(0, 0)
    return best


def grades_from(
    types: Sequence[str],
    candidates: Sequence[Sequence[Occurrence]],
    sequence: bool | Constraints,
    why_not: Sequence[str],
) -> list[TaskGrade]:
    """TaskGrades from the best assignment; ``why_not[i]`` explains a failed task i."""
    return grades_and_assignment(types, candidates, sequence, why_not)[0]


def grades_and_assignment(
    types: Sequence[str],
    candidates: Sequence[Sequence[Occurrence]],
    sequence: bool | Constraints,
    why_not: Sequence[str],
) -> tuple[list[TaskGrade], list[Occurrence | None]]:
    """TaskGrades and the occurrence chosen for each task (None: failed)."""
    c = sequence if isinstance(sequence, Constraints) else Constraints(sequence=bool(sequence))
    chosen = assign(candidates, c)
    out = []
    for i, (t, occ) in enumerate(zip(types, chosen)):
        if occ is None:
            reason = why_not[i]
            if candidates[i]:
                if c.sequence or c.after or any(d is not None for d in c.deadline):
                    reason = "out of order, too late, or used by another task"
                else:
                    reason = "used by another task"
                reason += f" ({len(candidates[i])} candidate(s): {candidates[i][0].detail})"
            out.append(TaskGrade(i, t, False, detail=reason))
        else:
            out.append(TaskGrade(i, t, True, occ.robot, occ.order, occ.detail))
    return out, chosen
