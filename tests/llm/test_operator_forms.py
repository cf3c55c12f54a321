"""Forms of orders the front end reads as meant: plates named by what lies around them, lists of steps,
self-corrections that name the value taken back, ordering said at the end, both robots said by name."""
from __future__ import annotations

from llm_mars.llm.corrections import resolve_corrections
from llm_mars.llm.decompose import split_clauses, split_command
from llm_mars.llm.places import resolve_places
from llm_mars.llm.recipes import cut_recipes
from llm_mars.llm.references import resolve_references
from .said import norm


def test_a_plate_between_two_places_is_the_one_on_the_way_from_one_to_the_other():
    said = "steal the cake from their plate between our plate 3 and our home, then go home"
    assert resolve_places(said, "blue")[0] == "steal the cake from their plate 4, then go home"
    assert resolve_places(said, "green")[0] == "steal the cake from their plate 4, then go home"  # mirrored
    # "the one between ...": whose plate, as said just before.
    after = "their plate in the bottom corner on our side, no, the one between our plate 3 and home"
    assert resolve_places(after, "blue")[0].endswith("no, their plate 4")
    assert resolve_places("their plate between plate 1 and plate 2", "blue")[0] == "their plate 1"
    # Between two places with no plate of theirs on the way: left to the model.
    assert resolve_places("their plate between plate 1 and plate 3", "blue")[0] == \
        "their plate between plate 1 and plate 3"


def test_a_corner_plate_on_our_side():
    assert resolve_places("samurai steal a cake off their corner plate on our side", "blue")[0] == \
        "samurai steal a cake off their plate 2"
    assert resolve_places("grab the cake off there corner plate on our side", "green")[0] == \
        "grab the cake off their plate 2"
    # Without "corner", our side holds two of their plates: not told apart.
    assert "their plate on our side" in resolve_places("steal from their plate on our side, then go", "blue")[0]


def test_a_support_on_a_short_side_is_an_end_one():
    assert resolve_places("collect 8 cherries from the support on the short side near our home", "blue")[0] == \
        "collect 8 cherries from the north support"
    assert resolve_places("ten from the dispenser of the green side", "blue")[0] == "ten from the green support"
    assert resolve_places("the dispenser on the far side", "blue")[0] == "the dispenser on the far side"


def test_numbered_and_bulleted_steps_are_sentences():
    assert norm("ok plan. 1) samurai legendary cake on plate 5 2) shogun go home") == \
        "ok plan. samurai legendary cake on plate 5. shogun go home"
    assert norm("samurai pls: 1. ten cherries in the basket 2. then go home") == \
        "samurai pls: 10 cherries in the basket. then go home"
    assert norm("chklist: - samurai: go to the center - shogun: go home") == \
        "chklist: samurai: go to the center. shogun: go home"
    # A number that ends a sentence is no step: the steps count up from 1, at least two of them.
    assert norm("Shogun, build cakes on plates 1 and 3. Samurai, go home") == \
        "Shogun, build cakes on plates 1 and 3. Samurai, go home"
    assert norm("put it on our plate 1. then go home") == "put it on our plate 1. then go home"


def test_abbreviations_and_number_words_said_otherwise():
    assert norm("samurai ten chr in the bsk, then to pl 3") == "samurai 10 cherries in the basket, then to plate 3"
    assert norm("shogun make cakes on plates one and tree") == "shogun make cakes on plates 1 and 3"
    assert norm("collect tree cherries") == "collect 3 cherries"
    assert norm("shogun sit there ten sec") == "shogun wait 10 sec"
    assert norm("samurai go to the yellow stack 3 and sit there") == "samurai go to the yellow stack 3 and sit there"
    assert norm("wait 10 sec, after go to the center") == "wait 10 sec, then go to the center"
    assert norm("wait, after you build it go home") == "wait, after you build it go home"  # a time clause
    assert norm("a cherry on the cake of plate 2") == "a cherry on the cake on plate 2"


def test_a_correction_that_names_the_value_taken_back():
    assert resolve_corrections("build cakes on plates 5 and 4. No, scratch plate 4, make it plate 3. Go")[0] == \
        "build cakes on plates 5 and 3. Go"
    assert resolve_corrections("fill the basket w 10 cherries, nah eight is enough, then go")[0] == \
        "fill the basket w eight cherries, then go"
    assert resolve_corrections("steal from their plate 2 and put it on plate 1. no wait scratch that, put it on "
                               "plate 3 instead")[0] == "steal from their plate 2 and put it on plate 3"
    # "do not forget" keeps what it names.
    kept = "build a cake on plate 3 and put a cherry on it, and do not forget the cherry"
    assert resolve_corrections(kept)[0] == kept
    assert resolve_corrections("wait 5 seconds. Actually, forget the waiting. go home")[0].strip() == "go home"


def test_a_recipe_said_with_its_adjectives_and_the_middle_as_centre():
    assert cut_recipes("build a cake on plate 1, brown at the bottom, yellow in the center and that gorgeous pink "
                       "right on top, and go")[1][0].colours == ("brown", "yellow", "pink")
    assert norm("samurai legendary cake on plate 5, sponge bottom cream middle icing top, and go home") == \
        "samurai legendary cake on plate 5, and go home"


def test_the_same_repeats_what_was_done_there():
    assert resolve_references("Samurai goes to plate 3 and makes a cake there, then he does the same on plate 1.")[0] \
        == "Samurai goes to plate 3 and makes a cake on plate 3, then he goes to plate 1 and makes a cake on plate 1."
    assert resolve_references("go to plate 3, then do the same on plate 4")[0] == "go to plate 3, then go to plate 4"


def test_at_the_end_but_first_puts_the_first_part_first():
    clauses = split_clauses("Both of you do the funny action at the end, but first Black Samurai builds a cake on "
                            "plate 5.")
    assert clauses == ["Black Samurai builds a cake on plate 5.", "Both of you do the funny action at the end."]
    parts = split_command("ok both of you funny action at the end. b4 that: samurai steal a cake.")
    assert parts[0].startswith("b4 that") and parts[1].startswith("ok both")


def test_both_robots_said_by_name_and_one_order_each():
    assert norm("samurai and shogun both go to center first. then samurai go home") == \
        "both of you go to center first. then samurai go home"
    assert norm("Both of you make one legendary cake each, Samurai on plate 5 and Shogun on plate 3.") == \
        "Samurai, make one legendary cake on plate 5, and Shogun, make one legendary cake on plate 3."
    assert norm("put a cherry on samurai and shogun cakes") == "put a cherry on samurai and shogun cakes"
    # "you two" names both: the sentence does not go to the robot said before.
    assert split_command("shogun: a cake on plate 3. then you two go home")[1] == "then you two go home."


def test_slips_in_place_words_and_plate_numbers():
    assert norm("after that got waypoint one and wait") == "after that go to waypoint 1 and wait"
    assert norm("we got the cake") == "we got the cake"  # nothing is got at a place word
    assert norm("the pink layers from the stk next to home") == "the pink stack 3"
    assert norm("ten cherries from the dispenser on the shor edge by home") == "10 cherries from the north support"
    assert norm("shogun make a cake on plate treee") == "shogun make a cake on plate 3"
    assert norm("cakes on plates one and trew") == "cakes on plates 1 and 3"
    assert norm("put it on plate thee") == "put it on plate 3"
    assert norm("go to plate then wait") == "go to plate then wait"  # a word meant as it is
    assert norm("bring it to our plate tee") == "bring it to our plate tee"  # two and three as close: asked


def test_an_alias_made_by_another_alias_and_a_corrected_word():
    # "r side" is "our side" and "rck" "rack": together "our side rack", ours.
    assert norm("os get 1 chey frm r sife rck") == "os get 1 cherry from support_blue"
    assert norm("os get 1 cherry frm r sife rck", "green") == "os get 1 cherry from support_green"
