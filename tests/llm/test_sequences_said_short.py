"""Orders chained the way operators type them: an arrow before an order, a wait after a place with no comma,
the robot after a please at the end. Each rule beside a control."""
from llm_mars.batch.eval_jobs import ModelTrees
from llm_mars.llm.decompose import split_clauses, split_command
from .said import norm


def test_an_arrow_before_an_order_is_a_then_and_before_a_place_a_to() -> None:
    assert norm("os wait 3s -> go to their plate 5 -> steal the cake -> our plate 3") == \
        "os wait 3s, then go to their plate 5, then steal the cake to our plate 3"
    assert norm("bs: steal cake their plate 1 -> our plate 4") == "bs: steal cake their plate 1 to our plate 4"


def test_a_wait_after_a_place_is_an_order_of_its_own() -> None:
    assert norm("shogun go to wp1 wait 5s then center") == "shogun go to wp1, wait 5s then center"
    trees = ModelTrees()
    said = "shogun go to wp1 wait 5s then center"
    trees(said, "blue")
    assert trees.last_program(said, "blue") == \
        "orange_shogun go_to waypoint 1 ; orange_shogun wait 5 ; orange_shogun go_to center"
    # the control: "wait" after a word that is no place is left as said
    assert norm("samurai must wait 5 seconds") == "samurai must wait 5 seconds"


def test_the_robot_after_a_please_at_the_end_of_a_sentence() -> None:
    assert split_command("go to wp2, then center pls shogun. then wait 2 secs.")[0].startswith("shogun, go to wp2")
    # the control: a please with no robot after it names none
    assert not split_command("go to wp2, then center pls.")[0].lower().startswith(("shogun", "samurai"))


def test_arrows_between_stacks_and_orders_are_thens_and_after_a_name_an_address() -> None:
    assert norm("bs: brown 1 -> yellow 1 -> pink 1 -> legendary on plate 1 -> cherry -> home") == \
        ("bs: the brown stack 1, then the yellow stack 1, then the pink stack 1, then legendary on plate 1, then put "
         "a cherry on the cake on plate 1, then go home")
    assert norm("os -> 10 cherries from the north rack -> basket") == \
        "os, collect 10 cherries from the north support to basket"
    assert norm("os -> support_blue collect 6").startswith("os, go to support_blue and collect 6")
    assert norm("samurai: pink 4 -> cake plate 4, legendary") == "samurai: the pink stack 4, then legendary cake on plate 4"


def test_stacks_said_with_their_layers_or_by_one_number() -> None:
    assert norm("samurai pls: brown stack 1 layers, yellow stack 1 layers") == \
        "samurai pls: the brown stack 1, the yellow stack 1"
    assert norm("Samurai, brown, yellow and pink stacks one, then a legendary cake on plate 1") == \
        "Samurai, the brown stack 1, the yellow stack 1, the pink stack 1, then a legendary cake on plate 1"
    # the control: stacks by their numbers each are left as said
    assert norm("take brown stack 1 and pink stack 2") == "take brown stack 1 and pink stack 2"


def test_a_bare_cherry_after_a_cake_goes_on_it() -> None:
    assert norm("samurai legendary on plate 5, then cherry") == \
        "samurai legendary on plate 5, then put a cherry on the cake on plate 5"
    # the control: with no cake said before, "cherry" is left to the model
    assert norm("shogun collect 5 cherries, then cherry") == "shogun collect 5 cherries, then cherry"


def test_layers_taken_where_the_robot_drove_are_that_stacks() -> None:
    trees = ModelTrees()
    said = "samurai go to pink stack 4 and take the layers"
    trees(said, "blue")
    assert trees.last_program(said, "blue") == "black_samurai go_to stack pink 4 ; black_samurai take_layers stack pink 4"


def test_a_list_of_places_is_a_drive_to_each() -> None:
    assert norm("shogun go wp1, wp2, wp3, wp4 then center lol") == \
        "shogun go to wp1, then wp2, then wp3, then wp4, then center lol"
    assert norm("go to wp 1, wp 2 and the center") == "go to wp 1, then wp 2, then the center"
    # the control: one place is left as said
    assert norm("bs go to wp 2, then wait") == "bs go to wp 2, then wait"


def test_a_second_robots_cherry_said_without_its_verb() -> None:
    assert norm("Samurai puts a cherry on plate 3 and Shogun on plate 4.") == \
        "Samurai puts a cherry on plate 3, and Shogun puts a cherry on plate 4."
    assert norm("Samurai puts a cherry on plate 3 and goes home.") == "Samurai puts a cherry on plate 3 and goes home."


def test_once_both_cakes_are_done_is_no_order() -> None:
    assert split_clauses("Once both cakes are in place, Black Samurai puts a cherry on plate 1") == \
        ["Black Samurai puts a cherry on plate 1"]


def test_stacks_by_their_order_and_the_last_of_a_list() -> None:
    assert norm("take the brown layers from the second sponge stack") == "take the brown stack 2"
    assert norm("bs the pink stack 3, the yellow stack 3, brown stack 1. go") == \
        "bs the pink stack 3, the yellow stack 3, the brown stack 1. go"
    assert norm("grab the yellow stack next to home. No, scratch that, yellow stack one.") == "grab the yellow stack 1."
    assert norm("grab the pink stack 3, then the yellow stack 3. No, scratch the yellow: take brown stack 4 instead, "
                "then go home.") == "grab the pink stack 3, then take brown stack 4 instead, then go home."
