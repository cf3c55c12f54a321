"""Commands written by people (benchmark format) -> clause-level training samples for the bt adapter.

The generator's commands are templates; operators write otherwise. Commands written blind by
people, each with its task list, teach the adapter their phrasings, but the adapter reads a
command one clause at a time (decompose.py), after the normaliser, the corrections and
references, and with a recipe cut out (recipes.py). So each written command goes through that
same front end (``clauses``), and its tasks are aligned to the clauses it yields:

1. each clause is read by the current adapter (``read``), which gives a guess at its tasks;
2. the command's tasks, in their order, are cut into consecutive runs, one per clause (a run may
   be empty: an aside), choosing the cut that agrees best with those guesses (``align``: a
   dynamic programme over clauses x tasks);
3. an alignment whose runs agree too little with the guesses is dropped (the command's order and
   its clauses' order differ, or the clause split is wrong): a wrong pairing would teach the
   adapter noise;
4. a clause with an empty run whose guess asks for nothing the command asks for is an aside, and
   becomes a sample whose program is ``none``;
5. each clause with a non-empty run becomes a sample: the clause, and the run as a program (two
   equal tasks of both robots said in one clause are one ``both`` item), kept only when the
   clause's own per-command grammar admits that program (else no decoding could write it, and
   the fault is the front end's, counted in ``Stats.inadmissible``).

Pure apart from the adapter passed in: the same commands and adapter give the same samples.
"""
from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from ..llm.decompose import robots_named
from ..llm.ebnf import grammar
from ..llm.generate import CommandRefused, check_command, sentence_parts
from ..llm.grammar import command_values, program_ebnf, program_model_text
from ..llm.normalize import normalize_command
from ..llm.coverage import command_cues, missing
from ..llm.program import MAX_ITEMS, NONE, Program, Task, format_program
from ..names import OUR_ROBOTS

# Words of an order in a clause the alignment left empty: the order was likely aligned elsewhere (a correction,
# a task said twice), so the clause is no sure aside.
_TASK_WORDS = re.compile(r"\d|\b(?:cherr\w*|cheer\w*|cakes?|take|put|grab|build|collect|steal|fill|layers?|"
                         r"stacks?|plates?|do|make)\b", re.I)
_BOTH = re.compile(r"\b(?:both|you two|u two|each of (?:you|u)|all of (?:you|u)|everyone|everybody|the team)\b",
                   re.I)
Reader = Callable[[str, str], Program]  # (clause, team) -> the adapter's program for it
MAX_RUN = 4  # tasks one clause may carry ("build cakes on plates 1, 2 and 3 and put cherries on them")
# Agreement an alignment needs: of its tasks, at most this share may have no task of their type in the
# adapter's guess for their clause (those are what the samples correct; more means a wrong pairing).
MAX_UNANCHORED = 0.34


def gold_task(task: Mapping[str, object]) -> Task | None:
    """A benchmark task (eval format) as the program's task, or None where the program has no form for it
    (a cake or a steal with no plate of ours, a go_to or wait with nothing to fill it)."""
    kind, robot = str(task["type"]), str(task.get("robot", "any"))
    p: dict[str, str | int] = {}
    get = task.get
    if kind == "take_layers":
        if get("stack"):
            p["stack"] = str(get("stack"))
            p["color"] = str(get("stack")).split("_")[1]
        elif get("color"):
            p["color"] = str(get("color"))
        else:
            return None
    elif kind == "build_cake":
        if not get("plate"):
            return None
        p["plate"] = str(get("plate"))
        p["recipe"] = "legendary" if get("recipe") == "legendary" else "any"
    elif kind == "cherry_on_cake":
        if not get("plate"):
            return None
        p["plate"] = str(get("plate"))
    elif kind == "collect_cherries":
        if get("support"):
            p["support"] = str(get("support"))
        if get("count") is not None:
            p["count"] = int(get("count"))  # type: ignore[call-overload]
    elif kind == "fill_basket":
        if get("count") is not None:
            if not 1 <= int(get("count")) <= 10:  # type: ignore[call-overload]
                return None
            p["count"] = int(get("count"))  # type: ignore[call-overload]
    elif kind == "steal_cake":
        if not get("to_plate"):
            return None
        p["from_plate"] = str(get("from_plate") or "any")
        p["to_plate"] = str(get("to_plate"))
    elif kind == "go_to":
        p["place"] = str(get("place"))
    elif kind == "estimate_score":
        if get("value") is not None:
            p["estimate"] = int(get("value"))  # type: ignore[call-overload]
    elif kind == "wait":
        if get("seconds") is None:
            return None
        p["seconds"] = int(round(float(get("seconds"))))  # type: ignore[arg-type]
    elif kind not in ("return_home", "funny_action"):
        return None
    return Task(robot, kind, p)


def clauses(command: str, team: str) -> list[str]:
    """The parts of a command the adapter reads, in order, as ``TreeGenerator.generate`` cuts them."""
    out = []
    for parts, _ in sentence_parts(normalize_command(command, team).text):
        for part in parts:
            try:
                check_command(part)
            except CommandRefused:
                continue
            out.append(part)
    return out


def _agreement(guess: Sequence[Task], run: Sequence[Task]) -> float:
    """How well a run of the command's tasks fits the adapter's guess for a clause: a point per task whose
    type the guess has, another when its values too, less half a point per task of difference in number."""
    score, left = 0.0, list(guess)
    for t in run:
        same = [g for g in left if g.type == t.type]
        if same:
            best = max(same, key=lambda g: g.params == t.params)
            score += 1.0 + (best.params == t.params)
            left.remove(best)
    return score - 0.5 * abs(len(guess) - len(run))


def align(guesses: Sequence[Sequence[Task]], tasks: Sequence[Task]) -> list[tuple[int, int]] | None:
    """The best cut of ``tasks`` into consecutive runs, one (start, end) per clause, or None when none fits
    (more tasks than the clauses can carry)."""
    n, m = len(guesses), len(tasks)
    neg = float("-inf")
    best = [[neg] * (m + 1) for _ in range(n + 1)]
    back = [[0] * (m + 1) for _ in range(n + 1)]
    best[0][0] = 0.0
    for i in range(1, n + 1):
        for j in range(m + 1):
            for k in range(0, min(MAX_RUN, j) + 1):
                prev = best[i - 1][j - k]
                if prev == neg:
                    continue
                s = prev + _agreement(guesses[i - 1], tasks[j - k:j])
                if s > best[i][j]:
                    best[i][j], back[i][j] = s, k
    if best[n][m] == neg:
        return None
    runs, j = [], m
    for i in range(n, 0, -1):
        k = back[i][j]
        runs.append((j - k, j))
        j -= k
    return runs[::-1]


def run_program(run: Sequence[Task]) -> Program:
    """A clause's tasks as program items: a task said for both robots at once is one ``both`` item."""
    items: list[tuple[str, Task]] = []
    for t in run:
        prev = items[-1] if items else None
        if prev is not None and prev[1].type == t.type and prev[1].params == t.params \
                and {prev[0], t.robot} == set(OUR_ROBOTS):
            items[-1] = ("both", prev[1])
            continue
        items.append((t.robot, t))
    return Program(tuple(items))


def _twin_elsewhere(task: object, tasks: Sequence[Task | None], a: int, b: int) -> bool:
    """Whether the other robot's same task (type and values) is among the command's tasks outside [a, b)."""
    if not isinstance(task, Task):
        return False
    return any(t is not None and t.type == task.type and t.params == task.params and t.robot != task.robot
               and t.robot in OUR_ROBOTS for i, t in enumerate(tasks) if not a <= i < b)


def _without_basket_counts(program: Program) -> Program:
    """The program with its baskets filled by whatever was collected ("put them in the basket": the count
    was said in another clause, where this clause's grammar cannot see it; the robot fills what it holds)."""
    return Program(tuple((who, Task(it.robot, it.type, {}) if isinstance(it, Task) and it.type == "fill_basket"
                          else it) for who, it in program.items))


def admissible(program: Program, clause: str, team: str) -> bool:
    """Whether the clause's own per-command grammar can write the program."""
    g = grammar(program_ebnf(command_values(clause, team)))
    state = g.consume(g.start(), program_model_text(format_program(program)))
    return None in state


@dataclass
class Stats:
    commands: int = 0
    aligned: int = 0  # commands whose alignment was kept
    unrepresentable: int = 0  # commands with a task the program has no form for
    unaligned: int = 0  # commands whose runs agreed too little with the adapter's guesses
    unaligned_clauses: int = 0  # clauses addressed to one robot whose run holds the other's tasks
    split_both: int = 0  # clauses said to both robots whose run holds one robot's half of a task for both
    inadmissible: int = 0  # clause samples the clause's grammar cannot write
    samples: int = 0
    none_samples: int = 0  # asides, written as the program ``none``
    corrected: int = 0  # samples whose program differs from the adapter's guess
    by_source: dict[str, int] = field(default_factory=dict)


def written_samples(items: Iterable[Mapping[str, object]], read: Reader, stats: Stats | None = None,
                    asides: bool = True) -> list[dict[str, object]]:
    """Clause-level samples ({"command", "team", "program", "source"}) from benchmark items; ``asides``:
    with the clauses that give no order, as the program ``none``."""
    stats = stats if stats is not None else Stats()
    out: list[dict[str, object]] = []
    for item in items:
        stats.commands += 1
        team = str(item.get("team", "blue"))
        tasks = [gold_task(t) for t in item["tasks"]]  # type: ignore[union-attr]
        if not tasks or any(t is None for t in tasks):
            stats.unrepresentable += 1
            continue
        parts = clauses(str(item["command"]), team)
        if not parts:
            stats.unaligned += 1
            continue
        guesses = [read(part, team).tasks() for part in parts]
        runs = align(guesses, tasks)  # type: ignore[arg-type]
        if runs is None:
            stats.unaligned += 1
            continue
        unanchored = sum(1 for (a, b), guess in zip(runs, guesses) for t in tasks[a:b]
                         if not any(g.type == t.type for g in guess))  # type: ignore[union-attr]
        if unanchored > MAX_UNANCHORED * len(tasks):
            stats.unaligned += 1
            continue
        stats.aligned += 1
        said = {t.type for t in tasks}  # type: ignore[union-attr]
        for part, (a, b), guess in zip(parts, runs, guesses):
            if a == b:
                # A clause given none of the command's tasks whose guess is of types the command never asks
                # for is an aside ("Samurai, radio check.", "thats all from me"): its program is ``none``.
                # One with a plain cue is left out: decoding never writes ``none`` there (coverage.py).
                if asides and guess and not {g.type for g in guess} & said and \
                        not any(missing(command_cues(part), [])) and not _TASK_WORDS.search(part):
                    stats.none_samples += 1
                    out.append({"command": part, "team": team, "program": NONE,
                                "source": str(item.get("id", "")).split("_")[0]})
                continue
            prog = run_program(tasks[a:b])  # type: ignore[arg-type]
            if not admissible(prog, part, team):
                prog = _without_basket_counts(prog)
            named = robots_named(part)
            # A clause addressed to one robot whose tasks are the other's: a correction the front end did not
            # read ("Samurai, the funny action. No, give it to Shogun."), not a reading to learn.
            if len(named) == 1 and any(who in OUR_ROBOTS and who not in named for who, _ in prog.items):
                stats.unaligned_clauses += 1
                continue
            # "Both of you, home at the end" given only one robot's return_home, its twin listed elsewhere in the
            # command's tasks (a run is consecutive): learnt as it stands, it would teach that "both" is one robot.
            if _BOTH.search(part) and any(who in OUR_ROBOTS and _twin_elsewhere(it, tasks, a, b)
                                          for who, it in prog.items):
                stats.split_both += 1
                continue
            if len(prog.items) > MAX_ITEMS or not admissible(prog, part, team):
                stats.inadmissible += 1
                continue
            text = format_program(prog)
            stats.samples += 1
            stats.corrected += text != format_program(run_program(guess))
            source = str(item.get("id", "")).split("_")[0]
            stats.by_source[source] = stats.by_source.get(source, 0) + 1
            out.append({"command": part, "team": team, "program": text, "source": source})
    return out
