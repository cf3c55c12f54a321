from __future__ import annotations

import pytest

from llm_mars.llm.program import ProgramError, Task, allocate_any, format_program, parse_program, tokenize_words


def test_program_round_trips_through_text() -> None:
    text = ("black_samurai take_layers stack brown 1 ; orange_shogun retry 3 ( collect_cherries support north 10 ) ; "
            "black_samurai build_cake plate 2 legendary ; orange_shogun fill_basket ; "
            "orange_shogun if_time_left 20 ( return_home ) ; any fallback ( take_layers pink ; take_layers yellow ) ; "
            "both funny_action ; any collect_cherries")
    prog = parse_program(text)
    assert format_program(prog) == text
    tasks = prog.tasks()
    assert [(t.robot, t.type) for t in tasks] == [
        ("black_samurai", "take_layers"), ("orange_shogun", "collect_cherries"), ("black_samurai", "build_cake"),
        ("orange_shogun", "fill_basket"), ("orange_shogun", "return_home"), ("any", "take_layers"),
        ("any", "take_layers"), ("black_samurai", "funny_action"), ("orange_shogun", "funny_action"),
        ("any", "collect_cherries")]
    assert tasks[0].params == {"stack": "stack_brown_1", "color": "brown"}
    assert tasks[1].params == {"support": "support_north", "count": 10}
    assert tasks[-1].params == {}


def test_digit_tokens_merge_into_numbers() -> None:
    prog = parse_program(tokenize_words("orange_shogun wait 15 ; black_samurai estimate_score 120"))
    assert [t.params for t in prog.tasks()] == [{"seconds": 15}, {"estimate": 120}]


@pytest.mark.parametrize("bad, what", [
    ("black_samurai build_cake plate 7 any", "out of range"),
    ("black_samurai dance", "expected"),
    ("return_home", "expected black_samurai"),
    ("black_samurai fallback ( return_home )", "two alternatives"),
    (" ; ".join(["black_samurai return_home"] * 17), "at most 16"),
    ("black_samurai retry 2 ( wait 1 ; wait 2 ; wait 3 ; wait 4 )", "at most 3"),
])
def test_bad_programs_raise_with_reason(bad: str, what: str) -> None:
    with pytest.raises(ProgramError, match=what):
        parse_program(bad)


def test_any_tasks_go_to_the_robot_with_fewer_tasks_ties_to_black_samurai() -> None:
    prog = parse_program("any wait 2 ; black_samurai return_home ; any wait 3 ; black_samurai funny_action ; "
                         "any wait 4 ; any wait 5 ; both go_to center")
    out = allocate_any(prog)
    # named tasks first: bs 2 (+1 both), os 0 (+1 both); then any items in order to the one with fewer
    assert [(r, it.params.get("seconds")) for r, it in out.items] == [
        ("orange_shogun", 2), ("black_samurai", None), ("orange_shogun", 3), ("black_samurai", None),
        ("black_samurai", 4), ("orange_shogun", 5), ("black_samurai", None), ("orange_shogun", None)]


def test_eval_form_is_flat_and_drops_ungraded_fields() -> None:
    assert Task("any", "estimate_score", {"estimate": 50}).as_eval() == {"type": "estimate_score", "robot": "any"}
    assert Task("black_samurai", "go_to", {"place": "wp_2"}).as_eval() == {"type": "go_to", "robot": "black_samurai",
                                                                          "place": "wp_2"}


def test_an_any_task_goes_to_the_robot_an_earlier_task_left_what_it_needs():
    from llm_mars.llm.program import allocate_any, parse_program

    def robots(text: str) -> list[str]:
        return [who for who, _ in allocate_any(parse_program(text)).items]

    # Balanced when nothing ties them ...
    assert robots("any build_cake plate 2 any ; any funny_action") == ["black_samurai", "orange_shogun"]
    # ... but the cherry goes on the cake with the robot that built it, the basket with the collector.
    assert robots("any build_cake plate 2 any ; any cherry_on_cake plate 2") == ["black_samurai"] * 2
    assert robots("orange_shogun collect_cherries support south 5 ; any fill_basket 5") == ["orange_shogun"] * 2
    assert robots("any take_layers brown ; any build_cake plate 1 any") == ["black_samurai"] * 2
    # A cherry for another plate is not tied to that builder.
    assert robots("any build_cake plate 2 any ; any cherry_on_cake plate 4") == ["black_samurai", "orange_shogun"]


def test_a_take_written_twice_is_written_once():
    from llm_mars.llm.program import drop_repeated_takes, format_program, parse_program

    def once(text: str) -> str:
        return format_program(drop_repeated_takes(parse_program(text)))

    assert once("orange_shogun take_layers stack pink 2 ; orange_shogun take_layers stack pink 2") == \
        "orange_shogun take_layers stack pink 2"
    assert once("orange_shogun take_layers yellow ; orange_shogun take_layers stack yellow 2") == \
        "orange_shogun take_layers stack yellow 2"
    # Two stacks of one colour, two robots, or another task between: all kept.
    for kept in ("orange_shogun take_layers stack pink 2 ; orange_shogun take_layers stack pink 4",
                 "orange_shogun take_layers pink ; black_samurai take_layers pink",
                 "orange_shogun take_layers pink ; orange_shogun wait 2 ; orange_shogun take_layers pink"):
        assert once(kept) == kept


def test_none_is_the_program_of_a_clause_without_an_order() -> None:
    from llm_mars.llm.ebnf import grammar
    from llm_mars.llm.grammar import command_values, program_ebnf, program_model_text

    assert parse_program("none").items == () and format_program(parse_program("none")) == "none"
    with pytest.raises(ProgramError):
        parse_program("none ; black_samurai return_home")  # none is a whole program, never an item
    g = grammar(program_ebnf(command_values("Samurai, radio check.")))
    assert None in g.consume(g.start(), program_model_text("none"))
    assert not g.consume(g.start(), program_model_text("none ; black_samurai return_home"))
