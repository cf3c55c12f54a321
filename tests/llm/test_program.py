from __future__ import annotations

import pytest

from llm_mars.llm.program import ProgramError, Task, allocate_any, format_program, parse_program, tokenize_words


def test_program_round_trips_through_text() -> None:
    text = ("black_samurai : take_layers stack brown 1 ; build_cake plate 2 legendary | orange_shogun : "
            "retry 3 ( collect_cherries support north 10 ) ; fill_basket ; if_time_left 20 ( return_home ) "
            "| any : fallback ( take_layers pink ; take_layers yellow )")
    prog = parse_program(text)
    assert format_program(prog) == text
    tasks = prog.tasks()
    assert [t.type for t in tasks] == ["take_layers", "build_cake", "collect_cherries", "fill_basket", "return_home",
                                       "take_layers", "take_layers"]
    assert tasks[0].params == {"stack": "stack_brown_1", "color": "brown"}
    assert tasks[2].params == {"support": "support_north", "count": 10}


def test_digit_tokens_merge_into_numbers() -> None:
    prog = parse_program(tokenize_words("orange_shogun : wait 15 ; estimate_score 120"))
    assert [t.params for t in prog.tasks()] == [{"seconds": 15}, {"estimate": 120}]


@pytest.mark.parametrize("bad, what", [
    ("black_samurai : build_cake plate 7 any", "out of range"),
    ("black_samurai : dance", "expected"),
    ("orange_shogun : return_home | black_samurai : return_home", "order"),
    ("black_samurai : fallback ( return_home )", "two alternatives"),
    ("black_samurai : " + " ; ".join(["return_home"] * 9), "at most 8"),
    ("black_samurai : retry 2 ( wait 1 ; wait 2 ; wait 3 ; wait 4 )", "at most 3"),
])
def test_bad_programs_raise_with_reason(bad: str, what: str) -> None:
    with pytest.raises(ProgramError, match=what):
        parse_program(bad)


def test_any_tasks_go_to_the_robot_with_fewer_tasks_ties_to_black_samurai() -> None:
    prog = parse_program("black_samurai : return_home ; funny_action | any : wait 2 ; wait 3 ; wait 4")
    out = allocate_any(prog)
    assert [(t.robot, t.params.get("seconds")) for t in out.tasks()] == [
        ("black_samurai", None), ("black_samurai", None), ("black_samurai", 4),
        ("orange_shogun", 2), ("orange_shogun", 3)]


def test_eval_form_is_flat_and_drops_ungraded_fields() -> None:
    assert Task("any", "estimate_score", {"estimate": 50}).as_eval() == {"type": "estimate_score", "robot": "any"}
    assert Task("black_samurai", "go_to", {"place": "wp_2"}).as_eval() == {"type": "go_to", "robot": "black_samurai",
                                                                          "place": "wp_2"}
