"""Cakes said over a list of plates the way operators type one, plates named by the edge or corner they are on,
a steal's destination said after a comma, and tasks at one plate that the model gave both robots. Each rule
beside a control."""
from llm_mars.batch.eval_jobs import ModelTrees
from llm_mars.llm.corrections import resolve_corrections
from llm_mars.llm.decompose import split_clauses
from llm_mars.llm.grammar import typed_numbers
from llm_mars.llm.grounding import unsaid_dropped
from llm_mars.llm.program import Task
from .said import norm


def test_a_plate_list_typed_without_commas_or_with_the_noun_twice_is_one_list() -> None:
    assert norm("shogun build 3 cakes, plates 1 2 and 3") == "shogun build 3 cakes on plates 1, 2 and 3"
    assert norm("os build 2 cakes, plate 3 n plate 1") == "os build 2 cakes on plates 3 and 1"
    assert norm("cakes on 1 and 2, legendary both") == "legendary cakes on plates 1 and 2"
    # the controls: a list already said in full, and two plates of a steal, are left as said
    assert norm("build cakes on plates 1, 2 and 3") == "build cakes on plates 1, 2 and 3"
    assert norm("steal from their plate 3 and plate 1") == "steal from their plate 3 and plate 1"


def test_a_size_said_after_a_list_of_cakes_is_no_cake_of_its_own() -> None:
    said = "os build 2 cakes on plates 3 and 1, 2 layers each"
    assert norm(said) == "os build 2 cakes on plates 3 and 1"
    trees = ModelTrees()
    trees(said, "blue")
    assert trees.last_program(said, "blue") == \
        "orange_shogun build_cake plate 3 any ; orange_shogun build_cake plate 1 any"
    # the control: a size with its colours says the recipe and stays
    assert norm("cakes on plates 3 and 1, 2 layers each, brown then pink") == \
        "cakes on plates 3 and 1, 2 layers each, brown then pink"


def test_a_layer_count_is_a_number_of_its_own_kind() -> None:
    # "2 layers" after a plate list is a size, not the list's next plate
    assert typed_numbers("cakes on plates 3 and 1, 2 layers each") == {"plate": frozenset({1, 3}),
                                                                       "layer": frozenset({2})}
    assert typed_numbers("a 3-layer cake on plate 2")["layer"] == frozenset({3})
    # the control: a listed plate takes the kind of the plate before it
    assert typed_numbers("cakes on plates 3 and 1, 2") == {"plate": frozenset({1, 2, 3})}


def test_a_correction_of_one_plate_of_a_list_replaces_that_plate_alone() -> None:
    assert resolve_corrections("os build 2 cakes on plates 3 and 1. uh actually not plate 1, plate 2.")[0] == \
        "os build 2 cakes on plates 3 and 2."
    assert resolve_corrections("os build a cake on plate 1. actually not plate 1, plate 2.")[0] == \
        "os build a cake on plate 2."
    # the control: a correction that does not say which plate it takes back replaces the list said last
    assert resolve_corrections("cakes on plates 1 and 3, no wait plates 2 and 4")[0] == "cakes on plates 2 and 4"


def test_a_plate_by_the_edge_or_the_corner_it_is_on() -> None:
    assert norm("bring it to our plate on the east edge") == "bring it to our plate 4"
    assert norm("bring it to our plate on the east edge", "green") == "bring it to our plate 3"
    assert norm("build a legendary cake on the south edge plate") == "build a legendary cake on our plate 1"
    assert norm("a cake on the plate at the east edge") == "a cake on our plate 4"
    assert norm("steal the cake from the plate on the east edge") == "steal the cake from their plate 3"
    assert norm("stack them on the corner plate south east") == "stack them on our plate 2"
    assert norm("build a cake on our south corner plate") == "build a cake on our plate 2"
    # the control: an edge with two plates off its corners names none ("west": plate 3 and ... only 3 is off the
    # corners, but the north edge holds plate 5 alone, a corner one)
    assert norm("a cake on our plate on the north edge") == "a cake on our plate 5"
    assert norm("a cake on the plate by the wall") == "a cake on the plate by the wall"


def test_a_steals_destination_said_after_a_comma_is_the_steals() -> None:
    assert norm("samurai steal from their plate 2, put it on our 1") == \
        "samurai steal from their plate 2 and put it on our plate 1"
    trees = ModelTrees()
    said = "os steal the cake off their plate 5, drop it on plate 4 n stick a cherry on it"
    trees(said, "blue")
    assert trees.last_program(said, "blue") == \
        "orange_shogun steal_cake opponent plate 5 plate 4 ; orange_shogun cherry_on_cake plate 4"
    # the control: an order of its own after the comma stays one
    assert norm("samurai steal from their plate 2, go home") == "samurai steal from their plate 2, go home"


def test_it_refers_back_unless_a_cherry_is_said_before_it() -> None:
    assert split_clauses("Samurai, steal from their plate 2 and put it on our plate 1, cherry on top") == \
        ["Samurai, steal from their plate 2 and put it on our plate 1, cherry on top"]
    # the control: "put a cherry on it" is an order of its own
    assert split_clauses("Samurai, build a cake on plate 2 and put a cherry on it") == \
        ["Samurai, build a cake on plate 2.", "Black Samurai, put a cherry on it."]


def test_a_trip_home_said_by_its_place_alone_after_then() -> None:
    assert norm("os cherry on both then home") == "os cherry on both then go home"
    # the control: home as what the sentence goes on to say something of
    assert norm("os build a cake then home is where you stay") == "os build a cake then home is where you stay"


def test_a_task_at_one_plate_given_to_both_robots_is_one_robots() -> None:
    cherry = Task("both", "cherry_on_cake", {"plate": "plate_2"})
    assert unsaid_dropped("legendary cakes on plates 1 and 2, cherry on each.", [("both", cherry)]) == \
        (("any", Task("any", "cherry_on_cake", {"plate": "plate_2"})),)
    # the controls: said to both robots, and a task done at no one plate, stay both robots'
    assert unsaid_dropped("both of you, cherry on plate 2.", [("both", cherry)]) == (("both", cherry),)
    home = Task("both", "return_home", {})
    assert unsaid_dropped("then home, plate 2 done.", [("both", home)]) == (("both", home),)


def test_one_cake_each_said_without_a_verb() -> None:
    assert norm("both of u: one cake each, samurai on 5 shogun on 3") == \
        "samurai, build one cake on plate 5, and shogun, build one cake on plate 3"
    # the control: one cake said for both, no plate for each, is left as said
    assert norm("both of you, one cake each") == "both of you, one cake each"
