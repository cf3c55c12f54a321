"""A trip home or a drive is kept only where its clause says one."""
from __future__ import annotations

from llm_mars.llm.grounding import unsaid_dropped
from llm_mars.llm.program import format_program, parse_program, Program


def _kept(text: str, program: str) -> str:
    return format_program(Program(unsaid_dropped(text, parse_program(program).items)))


def test_a_trip_home_the_clause_does_not_say_is_dropped() -> None:
    assert _kept("Black Samurai, then put a cherry on the cake on plate 2",
                 "black_samurai cherry_on_cake plate 2 ; black_samurai return_home") == \
        "black_samurai cherry_on_cake plate 2"
    assert _kept("Samurai, put a cherry on it and go back home",
                 "black_samurai cherry_on_cake plate 2 ; black_samurai return_home") == \
        "black_samurai cherry_on_cake plate 2 ; black_samurai return_home"


def test_a_drive_is_kept_where_the_clause_moves_or_names_a_waypoint() -> None:
    assert _kept("os the yellow stack 4", "orange_shogun go_to stack yellow 4 ; orange_shogun take_layers stack yellow 4") \
        == "orange_shogun take_layers stack yellow 4"
    assert _kept("Shogun, drive to the north support and take 6 cherries",
                 "orange_shogun go_to support north ; orange_shogun collect_cherries support north 6") == \
        "orange_shogun go_to support north ; orange_shogun collect_cherries support north 6"
    assert _kept("bs wp1 then wp2", "black_samurai go_to waypoint 1 ; black_samurai go_to waypoint 2") == \
        "black_samurai go_to waypoint 1 ; black_samurai go_to waypoint 2"


def test_a_clause_whose_every_task_is_unsaid_keeps_its_reading() -> None:
    # nothing better is known: the model's reading stands rather than an empty order
    assert _kept("Black Samurai, then cherry", "black_samurai go_to basket") == "black_samurai go_to basket"


def test_cherries_waits_and_cakes_the_clause_does_not_say_are_dropped() -> None:
    assert _kept("Black Samurai, build a 2-layer cake on plate 5",
                 "black_samurai build_cake plate 2 any ; black_samurai build_cake plate 5 any") == \
        "black_samurai build_cake plate 5 any"
    assert _kept("Black Samurai, build cakes on plates 1 and 2",
                 "black_samurai build_cake plate 1 any ; black_samurai build_cake plate 2 any") == \
        "black_samurai build_cake plate 1 any ; black_samurai build_cake plate 2 any"
    assert _kept("Shogun, take the pink stack 3", "orange_shogun take_layers stack pink 3 ; orange_shogun collect_cherries") \
        == "orange_shogun take_layers stack pink 3"
    assert _kept("Shogun, take the pink stack 3 and wait 5 s",
                 "orange_shogun take_layers stack pink 3 ; orange_shogun wait 5") == \
        "orange_shogun take_layers stack pink 3 ; orange_shogun wait 5"
    assert _kept("bs fill the basket with 8 cherries", "black_samurai fill_basket 8 ; black_samurai wait 8") == \
        "black_samurai fill_basket 8"


def test_a_drive_said_without_a_verb_to_a_place_no_other_task_goes_to_stays() -> None:
    assert _kept("Orange Shogun, then the north support, wait 2 s",
                 "orange_shogun go_to support north ; orange_shogun wait 2") == \
        "orange_shogun go_to support north ; orange_shogun wait 2"
    # cherries collected there, with no support written, come from it: the drive is the collection's
    assert _kept("Orange Shogun, then the north support, 2 cherries",
                 "orange_shogun go_to support north ; orange_shogun collect_cherries 2") == \
        "orange_shogun collect_cherries support north 2"


def test_a_drive_to_a_place_the_clause_never_names_is_dropped() -> None:
    assert _kept("ok both of you listen up", "both go_to stack pink 4") == "none"  # the empty program
    assert _kept("Samurai, first the pink stack, then plate 3",
                 "black_samurai go_to stack pink 1 ; black_samurai go_to plate 3") == \
        "black_samurai go_to stack pink 1 ; black_samurai go_to plate 3"
    # beside a task it said, a drive to a place it does not name goes
    assert _kept("Samurai, announce 40 points", "black_samurai go_to opponent plate 3 ; black_samurai estimate_score 40") \
        == "black_samurai estimate_score 40"


def test_one_thing_said_and_written_as_two_tasks_side_by_side_is_one() -> None:
    assert _kept("shogun get cherries from the north support, ten pls",
                 "orange_shogun collect_cherries support north ; orange_shogun collect_cherries 10") == \
        "orange_shogun collect_cherries support north 10"
    assert _kept("samurai make a cake on plate 5, any layers", "black_samurai build_cake plate 5 any ; "
                 "black_samurai build_cake plate 5 legendary") == "black_samurai build_cake plate 5 any"
    assert _kept("samurai a legendary cake on plate 5", "black_samurai build_cake plate 5 any ; "
                 "black_samurai build_cake plate 5 legendary") == "black_samurai build_cake plate 5 legendary"
    # two things: other values, or said twice
    assert _kept("samurai cakes on plate 5 and 4", "black_samurai build_cake plate 5 any ; "
                 "black_samurai build_cake plate 4 any") == "black_samurai build_cake plate 5 any ; black_samurai build_cake plate 4 any"
    assert _kept("shogun take 3 cherries from the north rack, then 3 more", "orange_shogun collect_cherries support north 3 ; "
                 "orange_shogun collect_cherries support north 3") == \
        "orange_shogun collect_cherries support north 3 ; orange_shogun collect_cherries support north 3"


def test_a_cherry_written_twice_on_one_cake_is_one() -> None:
    assert _kept("samurai put a cherry on the cake on plate 2",
                 "black_samurai cherry_on_cake plate 2 ; black_samurai cherry_on_cake plate 2") == \
        "black_samurai cherry_on_cake plate 2"
    assert _kept("samurai put a cherry on the cakes on plates 2 and 3",
                 "black_samurai cherry_on_cake plate 2 ; black_samurai cherry_on_cake plate 3") == \
        "black_samurai cherry_on_cake plate 2 ; black_samurai cherry_on_cake plate 3"


def test_the_one_support_or_plate_a_clause_names_is_the_one_written() -> None:
    assert _kept("We're green today. Shogun, go to the blue support, collect 4 cherries from the blue support",
                 "orange_shogun go_to support green ; orange_shogun collect_cherries support blue 4") == \
        "orange_shogun go_to support blue ; orange_shogun collect_cherries support blue 4"
    assert _kept("bs steal the cake on their plate 4 to our plate 2",
                 "black_samurai steal_cake opponent plate 1 plate 4") == "black_samurai steal_cake opponent plate 4 plate 2"
    assert _kept("Samurai, put a cherry on the cake on plate 3", "black_samurai cherry_on_cake plate 1") == \
        "black_samurai cherry_on_cake plate 3"
    # the controls: a clause that names two supports, or another task of the kind with the plate said, leaves it
    assert _kept("go to the north support, then 5 from the south one",
                 "black_samurai go_to support north ; black_samurai collect_cherries support south 5") == \
        "black_samurai go_to support north ; black_samurai collect_cherries support south 5"
    assert _kept("build a two-layer cake on plate 5",
                 "black_samurai build_cake plate 5 any ; black_samurai build_cake plate 2 any") == \
        "black_samurai build_cake plate 5 any"
