"""What a clause read alone cannot know, taken from the clauses read before it."""
from __future__ import annotations

from llm_mars.llm.program import format_program, parse_program, Program
from llm_mars.llm.clause_context import resolve_program_references


def _resolved(*parts: tuple[str, str]) -> str:
    read = [(text, parse_program(program).items) for text, program in parts]
    return format_program(Program(tuple(it for items in resolve_program_references(read) for it in items)))


def test_a_cherry_said_without_a_plate_goes_on_the_cake_placed_last() -> None:
    assert _resolved(("Samurai, build a cake on plate 3", "black_samurai build_cake plate 3 any"),
                     ("Black Samurai, then put a cherry on it", "black_samurai cherry_on_cake plate 1")) == \
        "black_samurai build_cake plate 3 any ; black_samurai cherry_on_cake plate 3"
    # a stolen cake is placed on the plate it is brought to
    assert _resolved(("Shogun, steal their cake from plate 2 to our plate 4", "orange_shogun steal_cake opponent plate 2 plate 4"),
                     ("Samurai, a cherry on top", "black_samurai cherry_on_cake plate 1")) == \
        "orange_shogun steal_cake opponent plate 2 plate 4 ; black_samurai cherry_on_cake plate 4"


def test_a_cherry_whose_clause_names_a_plate_keeps_it() -> None:
    assert _resolved(("Samurai, build a cake on plate 3", "black_samurai build_cake plate 3 any"),
                     ("Black Samurai, a cherry on the cake on plate 2", "black_samurai cherry_on_cake plate 2")) == \
        "black_samurai build_cake plate 3 any ; black_samurai cherry_on_cake plate 2"
    # nothing placed before: the model's plate stands
    assert _resolved(("Shogun, a cherry on it", "orange_shogun cherry_on_cake plate 1")) == \
        "orange_shogun cherry_on_cake plate 1"


def test_each_robot_on_its_own_cake() -> None:
    assert _resolved(("Samurai builds on plate 1", "black_samurai build_cake plate 1 any"),
                     ("Shogun builds on plate 2", "orange_shogun build_cake plate 2 any"),
                     ("each of you puts a cherry on your own cake", "both cherry_on_cake plate 1")) == \
        ("black_samurai build_cake plate 1 any ; orange_shogun build_cake plate 2 any ; "
         "black_samurai cherry_on_cake plate 1 ; orange_shogun cherry_on_cake plate 2")


def test_cherries_collected_where_the_robot_drove() -> None:
    assert _resolved(("Shogun, drive to the north support", "orange_shogun go_to support north"),
                     ("Orange Shogun, take six cherries there", "orange_shogun collect_cherries 6")) == \
        "orange_shogun go_to support north ; orange_shogun collect_cherries support north 6"
    # driven elsewhere since: no support is guessed
    assert _resolved(("Shogun, go to the north support", "orange_shogun go_to support north"),
                     ("Orange Shogun, go home", "orange_shogun return_home"),
                     ("Orange Shogun, collect 5 cherries", "orange_shogun collect_cherries 5")) == \
        "orange_shogun go_to support north ; orange_shogun return_home ; orange_shogun collect_cherries 5"


def test_a_cherry_put_on_a_standing_cake_is_no_cake_to_build() -> None:
    assert _resolved(("Orange Shogun, put one on the cake on plate 3", "orange_shogun build_cake plate 3 any")) == \
        "orange_shogun cherry_on_cake plate 3"
    # a cake said with its cherry is both; a cake to build stays one
    assert _resolved(("Samurai, a cake on plate 2 with a cherry on top",
                      "black_samurai build_cake plate 2 any ; black_samurai cherry_on_cake plate 2")) == \
        "black_samurai build_cake plate 2 any ; black_samurai cherry_on_cake plate 2"
    assert _resolved(("Samurai, build a cake on plate 2, cherries later", "black_samurai build_cake plate 2 any")) == \
        "black_samurai build_cake plate 2 any"


def test_a_basket_filled_with_them_holds_what_was_collected() -> None:
    assert _resolved(("Samurai, collect 3 cherries from the south support", "black_samurai collect_cherries support south 3"),
                     ("Black Samurai, put them in the basket", "black_samurai fill_basket")) == \
        "black_samurai collect_cherries support south 3 ; black_samurai fill_basket 3"
    # a count said stands; a robot that collected nothing (or said no count) fills with what it holds
    assert _resolved(("Samurai, collect 3 cherries", "black_samurai collect_cherries 3"),
                     ("Black Samurai, put 2 in the basket", "black_samurai fill_basket 2")) == \
        "black_samurai collect_cherries 3 ; black_samurai fill_basket 2"
    assert _resolved(("Samurai, collect cherries", "black_samurai collect_cherries"),
                     ("Orange Shogun, fill the basket", "orange_shogun fill_basket")) == \
        "black_samurai collect_cherries ; orange_shogun fill_basket"


def test_a_cherry_said_alone_after_a_cake_is_a_cherry_on_it() -> None:
    assert _resolved(("Samurai, legendary on plate 3", "black_samurai build_cake plate 3 legendary"),
                     ("Black Samurai, then cherry", "black_samurai go_to basket")) == \
        "black_samurai build_cake plate 3 legendary ; black_samurai cherry_on_cake plate 3"
    # cherries to gather are no cherry on a cake
    assert _resolved(("Samurai, legendary on plate 3", "black_samurai build_cake plate 3 legendary"),
                     ("Black Samurai, then grab cherries from the north support",
                      "black_samurai collect_cherries support north")) == \
        "black_samurai build_cake plate 3 legendary ; black_samurai collect_cherries support north"


def test_another_robot_too_repeats_the_orders_just_said() -> None:
    assert _resolved(("bs home b4 90", "black_samurai return_home"), ("os too", "orange_shogun wait 1")) == \
        "black_samurai return_home ; orange_shogun return_home"


def test_one_on_another_plate_is_the_cake_said_before() -> None:
    assert _resolved(("Samurai builds a legendary cake on plate 2", "black_samurai build_cake plate 2 legendary"),
                     ("Shogun builds one on plate 4", "orange_shogun build_cake plate 4 any")) == \
        "black_samurai build_cake plate 2 legendary ; orange_shogun build_cake plate 4 legendary"
    # a recipe said for it stands
    assert _resolved(("Samurai builds a legendary cake on plate 2", "black_samurai build_cake plate 2 legendary"),
                     ("Shogun builds one of any layers on plate 4", "orange_shogun build_cake plate 4 any")) == \
        "black_samurai build_cake plate 2 legendary ; orange_shogun build_cake plate 4 any"


def test_a_cherry_on_each_or_both_goes_on_every_cake_placed() -> None:
    assert _resolved(("Samurai, steal from their plate 1 to our plate 2", "black_samurai steal_cake opponent plate 1 plate 2"),
                     ("Black Samurai, then the same from their plate 2 to our plate 3",
                      "black_samurai steal_cake opponent plate 2 plate 3"),
                     ("Shogun, put a cherry on each of those cakes", "orange_shogun cherry_on_cake plate 3")) == \
        ("black_samurai steal_cake opponent plate 1 plate 2 ; black_samurai steal_cake opponent plate 2 plate 3 ; "
         "orange_shogun cherry_on_cake plate 2 ; orange_shogun cherry_on_cake plate 3")
    # one cake placed: "each" is that one
    assert _resolved(("Build a cake on plate 3", "any build_cake plate 3 any"),
                     ("Then put a cherry on each", "any cherry_on_cake plate 1")) == \
        "any build_cake plate 3 any ; any cherry_on_cake plate 3"


def test_a_cake_said_on_a_plate_without_a_verb_is_built_there() -> None:
    assert _resolved(("bs, cake plate 3", "black_samurai go_to plate 3")) == "black_samurai build_cake plate 3 any"
    # a drive said is a drive
    assert _resolved(("bs, go to the cake on plate 3", "black_samurai go_to plate 3")) == "black_samurai go_to plate 3"


def test_the_plate_a_robot_started_on_is_its_start_plate() -> None:
    assert _resolved(("Orange Shogun, build a cake on the plate you started from", "orange_shogun build_cake plate 2 any"),
                     ("and put a cherry on it", "orange_shogun cherry_on_cake plate 1")) == \
        "orange_shogun build_cake plate 3 any ; orange_shogun cherry_on_cake plate 3"
    assert _resolved(("samurai, bring their cake to the plate shogun started on",
                      "black_samurai steal_cake any plate 1")) == "black_samurai steal_cake any plate 3"
    assert _resolved(("shogun build a cake on ur own plate", "orange_shogun build_cake plate 1 legendary")) == \
        "orange_shogun build_cake plate 3 legendary"
    assert _resolved(("Black Samurai, a cake on your plate", "black_samurai build_cake plate 2 any")) == \
        "black_samurai build_cake plate 5 any"
    # "drive back to where you started": Shogun's start is no home
    assert _resolved(("shogun, then drive back to where u started", "orange_shogun return_home")) == \
        "orange_shogun go_to plate 3"
    assert _resolved(("samurai, then drive back to where u started", "black_samurai return_home")) == \
        "black_samurai return_home"
    # a plate said by number stands; a robot not known keeps the model's plate
    assert _resolved(("shogun, build on plate 4, where you started", "orange_shogun build_cake plate 4 any")) == \
        "orange_shogun build_cake plate 4 any"
    assert _resolved(("build a cake on your plate", "any build_cake plate 2 any")) == "any build_cake plate 2 any"


def test_a_drive_to_a_stack_is_no_take_unless_a_take_is_said() -> None:
    assert _resolved(("samurai goto the yellow stack 3 n sit there", "black_samurai take_layers stack yellow 3")) == \
        "black_samurai go_to stack yellow 3"
    assert _resolved(("shogun, go to stack pink 3 please", "orange_shogun take_layers stack pink 3")) == \
        "orange_shogun go_to stack pink 3"
    # (with a take said, the drive there and the take)
    assert _resolved(("samurai go to the yellow stack 3 and grab its layers",
                      "black_samurai take_layers stack yellow 3")) == \
        "black_samurai go_to stack yellow 3 ; black_samurai take_layers stack yellow 3"


def test_another_one_on_a_plate_is_the_cake_before_it_again() -> None:
    assert _resolved(("Shogun, build a legendary cake on plate 3", "orange_shogun build_cake plate 3 legendary"),
                     ("then another one on plate 4", "orange_shogun go_to plate 4 ; orange_shogun go_to plate 4")) == \
        "orange_shogun build_cake plate 3 legendary ; orange_shogun build_cake plate 4 legendary"
    # said with a drive, it is a drive
    assert _resolved(("Shogun, build a cake on plate 3", "orange_shogun build_cake plate 3 any"),
                     ("then drive to another one on plate 4", "orange_shogun go_to plate 4")) == \
        "orange_shogun build_cake plate 3 any ; orange_shogun go_to plate 4"


def test_a_cherry_put_on_the_other_robots_cake_goes_on_the_cake_it_placed() -> None:
    assert _resolved(("shogun build a cake on plate 4", "orange_shogun build_cake plate 4 any"),
                     ("samurai grab 1 cherry from the south support n put it on shogun cake when its there",
                      "black_samurai collect_cherries support south 1")) == \
        "orange_shogun build_cake plate 4 any ; black_samurai collect_cherries support south 1 ; " \
        "black_samurai cherry_on_cake plate 4"
    # no cake of that robot said before: nothing is added
    assert _resolved(("samurai grab 1 cherry n put it on shogun's cake", "black_samurai collect_cherries 1")) == \
        "black_samurai collect_cherries 1"


def test_once_the_other_robots_cake_is_there_keeps_the_order_with_its_robot() -> None:
    from llm_mars.llm.normalize import normalize_command

    assert normalize_command("samurai once shoguns cake is on plate 2 put a cherry on it").text == \
        "samurai once the cake is on plate 2 put a cherry on the cake on plate 2"
