"""Written commands -> clause samples: the alignment, the program forms, and the samples it refuses."""
from __future__ import annotations

from llm_mars.dataset.written_samples import Stats, align, gold_task, run_program, written_samples
from llm_mars.llm.program import Program, Task, format_program, parse_program


def _t(kind: str, robot: str = "black_samurai", **p: object) -> Task:
    return Task(robot, kind, dict(p))  # type: ignore[arg-type]


def test_gold_tasks_take_the_program_form_or_none_where_it_has_none() -> None:
    assert gold_task({"type": "build_cake", "robot": "any", "plate": "plate_2", "recipe": "legendary"}) == \
        Task("any", "build_cake", {"plate": "plate_2", "recipe": "legendary"})
    assert gold_task({"type": "take_layers", "stack": "stack_pink_3"}).params == {"stack": "stack_pink_3",
                                                                                    "color": "pink"}
    assert gold_task({"type": "estimate_score", "value": 42}).params == {"estimate": 42}
    assert gold_task({"type": "steal_cake", "to_plate": "plate_1"}).params == {"from_plate": "any",
                                                                               "to_plate": "plate_1"}
    assert gold_task({"type": "build_cake"}) is None  # no plate: the program cannot say it
    assert gold_task({"type": "fill_basket", "count": 25}) is None  # beyond the program's counts


def test_alignment_cuts_the_tasks_in_order_where_the_guesses_agree() -> None:
    cake, home, funny = _t("build_cake", plate="plate_2", recipe="any"), _t("return_home"), _t("funny_action")
    guesses = [[_t("go_to", place="wp_1")], [cake], [home, _t("wait", seconds=1)]]
    assert align(guesses, [cake, home, funny]) == [(0, 0), (0, 1), (1, 3)]  # the aside gets nothing
    assert align([[cake]], [cake, home, funny, cake, home]) is None  # more than a clause can carry


def test_run_program_writes_one_both_item_for_the_same_task_of_each_robot() -> None:
    run = [_t("return_home", "black_samurai"), _t("return_home", "orange_shogun"), _t("funny_action")]
    assert format_program(run_program(run)) == "both return_home ; black_samurai funny_action"


class _Guess:
    """A reader that writes a fixed program per clause."""

    def __init__(self, programs: dict[str, str]) -> None:
        self.programs = programs
        self.asked: list[str] = []

    def __call__(self, clause: str, team: str) -> Program:
        self.asked.append(clause)
        for key, prog in self.programs.items():
            if key in clause.lower():
                return parse_program(prog)
        return parse_program("any go_to center")


def test_written_samples_correct_the_guess_mark_asides_and_refuse_a_crossed_robot() -> None:
    items = [
        {"id": "w_2_01", "team": "blue", "command": "Samurai, radio check. Samurai, build a cake on plate 2 and "
         "go home.",
         "tasks": [{"type": "build_cake", "robot": "black_samurai", "plate": "plate_2"},
                   {"type": "return_home", "robot": "black_samurai"}]},
        # The command gives the funny action to Shogun; the clause that reaches the model names Samurai.
        {"id": "w_1_02", "team": "blue", "command": "Samurai, the funny action.",
         "tasks": [{"type": "funny_action", "robot": "orange_shogun"}]},
    ]
    read = _Guess({"radio": "black_samurai go_to waypoint 1",
                   "build": "black_samurai build_cake plate 2 any ; black_samurai wait 2",
                   "home": "black_samurai return_home", "funny": "black_samurai funny_action"})
    stats = Stats()
    samples = written_samples(items, read, stats)
    programs = {s["command"]: s["program"] for s in samples}
    assert "none" in programs.values()  # "Samurai, radio check."
    built = [p for p in programs.values() if "build_cake" in p]
    assert built and all("wait" not in p for p in built)  # the guess's extra wait is not learnt
    assert all("funny_action" not in p for p in programs.values())
    assert stats.unaligned_clauses == 1 and stats.none_samples == 1 and stats.corrected >= 1
    # without asides, the clause that gives no order teaches nothing
    quiet = written_samples(items, read, Stats(), asides=False)
    assert "none" not in {s["program"] for s in quiet}
    assert [s for s in quiet if s["program"] != "none"] == [s for s in samples if s["program"] != "none"]


def test_a_task_said_to_both_robots_is_not_learnt_as_one_robots() -> None:
    # Black's return_home is listed first, Orange's last: the run of "both of you go home" can hold only one.
    items = [{"id": "w_3_01", "team": "blue", "command": "Samurai, build a cake on plate 2. Both of you go home.",
              "tasks": [{"type": "return_home", "robot": "black_samurai"},
                        {"type": "build_cake", "robot": "black_samurai", "plate": "plate_2"},
                        {"type": "return_home", "robot": "orange_shogun"}]}]
    read = _Guess({"build": "black_samurai build_cake plate 2 any", "home": "both return_home"})
    stats = Stats()
    samples = written_samples(items, read, stats)
    assert not any(s["program"] in ("black_samurai return_home", "orange_shogun return_home") for s in samples)
    assert stats.split_both + stats.unaligned >= 1
