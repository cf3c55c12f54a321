"""Orders as speech-to-text writes them and as a terminal operator types them: numbers that sound like words,
arrows and slashes, layer lists with their direction, reasons beside orders, lists corrected, "the other one"."""
from __future__ import annotations

from llm_mars.llm.corrections import resolve_corrections
from llm_mars.llm.decompose import split_command
from llm_mars.llm.references import resolve_references
from .said import norm


def test_a_plate_number_that_sounds_like_a_word():
    assert norm("samurai put a cherry on the cake on plate too") == "samurai put a cherry on the cake on plate 2"
    assert norm("build a cake on plate won") == "build a cake on plate 1"
    assert norm("steal from there plate for and bring it to plate to") == "steal from their plate 4 and bring it to plate 2"
    assert norm("shogun drive to way point too") == "shogun drive to waypoint 2"
    assert norm("build cakes on plates one and for") == "build cakes on plates 1 and 4"
    # "build a cake on plate to put a cherry on it": the plate is two, the cherry goes on it.
    assert norm("build a cake on plate to put a cherry on it") == \
        "build a cake on plate 2 put a cherry on the cake on plate 2"
    # Where a place or a person follows, "to" and "for" are what they say.
    assert norm("bring it from their plate to our plate 3") == "bring it from their plate to our plate 3"
    assert norm("go to plate to the left") == "go to plate to the left"
    assert norm("take 2 and go home") == "take 2 and go home"


def test_counts_and_scores_that_sound_like_words():
    assert norm("samurai build too cakes on plates one and three") == "samurai build 2 cakes on plates 1 and 3"
    assert norm("then say forty too points") == "then announce 42 points"
    assert norm("orange shogun, estimate score seventy") == "orange shogun, estimate score 70"
    assert norm("it is too far, go home") == "it is too far, go home"


def test_robot_names_as_they_are_shortened_and_misheard():
    assert norm("samu: go home; sho: funny action") == "samurai: go home; shogun: funny action"
    assert norm("black summer eye go home").startswith("black samurai go home")
    assert norm("orange show gun go home").startswith("orange shogun go home")


def test_arrows_and_slashes_of_terminal_shorthand():
    assert norm("BS: steal cake frm their plate 4 -> our plate 3") == "BS: steal cake from their plate 4 to our plate 3"
    assert norm("samurai: legendary cakes on plates 3/5") == "samurai: legendary cakes on plates 3 and 5"
    # A list of layers with the way it is read: each colour gets its place.
    assert norm("BS: cake on plate 4, brown/yellow/pink bottom->top") == "BS: legendary cake on plate 4"
    assert norm("BS: cake on plate 4, pink, yellow, brown from top to bottom") == "BS: legendary cake on plate 4"
    assert norm("build a cake on plate 4 (yellow then pink, bottom up)") == \
        "build a cake on plate 4 (yellow at the bottom, pink on top)"
    # Read from the top, the list turns over: pink at the bottom here.
    assert norm("build a cake on plate 4, brown/pink top to bottom") == \
        "build a cake on plate 4, pink at the bottom, brown on top"


def test_a_reason_beside_an_order_is_no_order():
    said = "Black Samurai, please wait 10 seconds first so that you do not get in Shogun's way. Then drive to the center."
    assert norm(said) == "Black Samurai, please wait 10 seconds first. Then drive to the center."
    # The reason ends at its comma: what follows is an order.
    assert norm("put a cherry on it so that we earn the bonus, and then return home") == \
        "put a cherry on it, and then return home"


def test_a_list_said_again_after_a_correction_replaces_the_list():
    assert resolve_corrections("build cakes on plates 1 and 3, no, 2 and 4")[0] == "build cakes on plates 2 and 4"
    assert norm("samurai build two cakes on plates one and three no wait one and for and shogun go home") == \
        "samurai build 2 cakes on plates 1 and 4 and shogun go home"
    # A number alone still replaces the last number.
    assert resolve_corrections("collect 10 cherries and wait 5 seconds, no 3 and go home")[0] == \
        "collect 10 cherries and wait 3 seconds and go home"


def test_a_plate_scratched_by_name_with_the_robot_said_again():
    assert norm("samurai build a cake on plate 2 and shogun build one on plate fore. no wait scratch plate four, "
                "shogun do plate three") == "samurai build a cake on plate 2 and shogun build one on plate 3"
    # A scratch that names a plate nobody said changes nothing.
    assert resolve_corrections("build a cake on plate 2, scratch plate 4, plate 3")[0] == \
        "build a cake on plate 2, scratch plate 4, plate 3"


def test_the_other_one_is_the_robot_not_named():
    parts = split_command("BS: collect 10 cherries, then dump them in basket; other one: wait 5 seconds")
    assert parts[-1].startswith("Orange Shogun, wait 5 seconds")


def test_a_cherry_on_the_other_cake_and_on_the_first_cake():
    said = ("Black Samurai, build a legendary cake on plate 5, then build a legendary cake on plate 3. Once the "
            "cake is on plate 5, put a cherry on it, then put a cherry on the other one as well")
    assert resolve_references(said)[0].endswith("put a cherry on the cake on plate 5, then put a cherry on the "
                                                "cake on plate 3 as well")
    # "the other cake, the one on plate 3": the plate is said, nothing to resolve.
    said_too = "a cake on plate 5, then a cherry on it. a cake on plate 3, then a cherry on the other cake, the one on plate 3"
    assert resolve_references(said_too)[0].endswith("a cherry on the other cake, the one on plate 3")
    first = "shogun build a cake on plate 2, then one on plate 1. samurai once shogun first cake is down put a cherry on it"
    assert resolve_references(first)[0].endswith("put a cherry on the cake on plate 2")
    # Without "first", "it" is the cake said last.
    last = "shogun build a cake on plate 2, then one on plate 1. samurai once it is down put a cherry on it"
    assert resolve_references(last)[0].endswith("put a cherry on the cake on plate 1")


def test_a_stack_right_next_to_a_place_and_a_cake_on_home():
    assert norm("pick up the pink layers from the pink stack right next to home") == "pick up the pink stack 3"
    assert norm("grab the pink layers just beside the basket") == "grab the pink stack 3"
    assert norm("go right by the basket") == "go right by the basket"  # no stack: nothing to name
    assert norm("samurai build a cake on home, 2 layers") == "samurai build a cake on plate 5, 2 layers"
    assert norm("steal their cake and put it on our home plate") == "steal their cake and put it on plate 5"
    assert norm("then go home") == "then go home"


def test_slips_in_questions_numbers_and_the_show():
    # A question with its words slipped is still a question, and gives no order.
    assert split_command(norm("hoows the scoree looling? w/e. OS: wait 2s then go to wp1")) == \
        ["w/e.", "OS: wait 2s then go to wp1."]
    assert norm("announce one hundrd and ten") == "announce 110"
    assert norm("get at last eight cherries") == "get at least 8 cherries"
    assert norm("at last we are done") == "at last we are done"
    assert norm("steal the cake off their plate closet to our home") == "steal the cake from their plate 4"
    assert norm("shogun do the fuy thing at the end") == "shogun do the funny thing at the end"
    assert norm("do the fun action") == "do the funny action"
    assert norm("the first action") == "the first action"  # a word of its own


def test_the_same_recipe_and_a_cherry_on_that_one():
    said = "samurai legendary cake on plate 5. shogun cake on plate 1, same recipe. shogun cherry on that one too"
    assert norm(said) == ("samurai legendary cake on plate 5. shogun legendary cake on plate 1. "
                          "shogun cherry on the cake on plate 1 too")
    # The recipe said before is no legendary one: nothing to copy.
    assert "same recipe" in norm("samurai build a cake on plate 2. shogun, a cake on plate 3, same recipe")
    # "that one" after a plate not said by number is left to what knows it.
    assert norm("build a cake on plate 5. shogun, build a cake on the plate where you started, then put a "
                "cherry on that one").endswith("put a cherry on that one")
