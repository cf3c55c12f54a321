"""The command normaliser: spelling, aliases, numbers, corrections, places and references."""
from __future__ import annotations

import pytest

from llm_mars.llm.corrections import resolve_corrections
from llm_mars.llm.decompose import split_command
from llm_mars.llm.normalize import correct_word, default_lexicon, normalize_command, number_value
from llm_mars.llm.places import resolve_places
from llm_mars.llm.references import resolve_references


@pytest.mark.parametrize("typo,word", [("smaurai", "samurai"), ("legendry", "legendary"), ("shgun", "shogun"),
                                       ("baskit", "basket"), ("secnds", "seconds"), ("stak", "stack"),
                                       ("dispencer", "dispenser"), ("yelow", "yellow"), ("neer", "near")])
def test_misspelt_words_become_lexicon_words(typo: str, word: str) -> None:
    assert correct_word(typo, default_lexicon()) == word


@pytest.mark.parametrize("word", ["your", "seal", "math", "form", "wanna", "cake", "icing", "hold"])
def test_english_words_and_ties_are_left_alone(word: str) -> None:
    # "your" is one edit from "four", "seal" from "steal", "math" from "match": words as they stand.
    assert correct_word(word, default_lexicon()) is None


def test_numbers_are_never_touched_and_number_words_become_digits_only_where_they_count() -> None:
    out = normalize_command("shogun, plates one and three, then the other one waits five seconds; 42 points").text
    assert out == "shogun, plates 1 and 3, then the other one waits 5 seconds; 42 points"
    assert normalize_command("announce forty-two").text == "announce 42"
    assert normalize_command("be home b4 ninety").text == "be home b4 90"
    assert normalize_command("the two of you, one by one").text == "the two of you, one by one"
    assert number_value("seventy three") == 73 and number_value("plate") is None


def test_aliases_are_team_relative_and_longest_first() -> None:
    assert normalize_command("go to the middle of the table").text == "go to the center"
    assert normalize_command("cherries from the dispenser on our side", "green").text == \
        "cherries from the support_green"
    assert normalize_command("cherries from the dispenser on their side", "green").text == \
        "cherries from the support_blue"
    n = normalize_command("samuri goto home")
    assert n.text == "samurai go to home"
    assert [(e.kind, e.before, e.after) for e in n.edits] == [("alias", "goto", "go to"),
                                                              ("spelling", "samuri", "samurai")]


@pytest.mark.parametrize("said,meant", [
    ("build a cake on plate 2, no scratch that, plate 4", "build a cake on plate 4"),
    ("put it on plate 4, um, no, plate 2, then put a cherry on it", "put it on plate 2, then put a cherry on it"),
    ("legendary on plates 4 and 2, wait no just plate 4, then go home", "legendary on plate 4, then go home"),
    ("collect 8 cherries from the north support. No, make that five.", "collect five cherries from the north support."),
    ("grab the pink stack, no wait the yellow one, then go", "grab the yellow stack, then go"),
    ("go to waypoint two.. uh no, four", "go to waypoint four"),
    ("wait 5 seconds, then go home. Actually, forget the waiting.", "go home"),
])
def test_self_corrections_keep_what_the_operator_meant(said: str, meant: str) -> None:
    text, changes = resolve_corrections(said)
    assert text == meant and changes


@pytest.mark.parametrize("said", ["no one goes home", "collect cherries, no opponent near", "build a cake on plate 2"])
def test_no_correction_without_a_marker_and_a_value(said: str) -> None:
    assert resolve_corrections(said) == (said, [])


def test_places_by_landmark_are_the_nearest_of_their_kind() -> None:
    text, _ = resolve_places("take the pink stack by the basket, then the yellow one closest to plate 3", "blue")
    assert text == "take the pink stack 3, then the yellow stack 1"
    # Green plays the mirrored half: the pink stack by its home is stack 4.
    assert resolve_places("take the pink stack next to home", "green")[0] == "take the pink stack 4"
    assert resolve_places("steal from their plate thats closest to our home", "blue")[0] == \
        "steal from their plate 4"
    assert resolve_places("cherries from the support at the bottom end", "blue")[0] == "cherries from the south support"
    assert resolve_places("be home by 90 s", "blue") == ("be home by 90 s", [])


def test_a_recipe_said_by_its_layers_is_legendary_only_in_the_legendary_order() -> None:
    said = "build a cake on plate 3 with sponge at the bottom, then cream, and icing on top."
    assert normalize_command(said).text == "build a legendary cake on plate 3."
    assert resolve_references("build a cake on plate 3, pink at the bottom, then yellow, brown on top")[1] == []
    assert resolve_references("take brown, then yellow, then pink stacks")[1] == []


def test_do_the_same_repeats_the_last_order_with_a_plate() -> None:
    text, _ = resolve_references("Black Samurai, build a legendary cake on plate 5, and Orange Shogun, do the same "
                                 "on plate 3. Then go home.")
    assert text == ("Black Samurai, build a legendary cake on plate 5, and Orange Shogun, build a legendary cake on "
                    "plate 3. Then go home.")


def test_questions_in_passing_are_no_orders() -> None:
    assert split_command("How are we doing? Anyway, Samurai, go home.") == ["Anyway, Samurai, go home."]
    assert split_command("samurai go home. how many pts we got rn?") == ["samurai go home."]
    assert split_command("Can you build a cake on plate 2?") == ["Can you build a cake on plate 2?"]


def test_normalising_twice_changes_nothing_more() -> None:
    said = "ok so samuri pls fill teh baskit, ten cherrys. shogn goto the middle of the field"
    once = normalize_command(said).text
    assert normalize_command(once).text == once


def test_hundreds_and_a_negative_correction():
    from llm_mars.llm.normalize import normalize_command

    assert "announce 110 points" in normalize_command("somebody announce a hundred and ten points").text
    assert "announce 100 points" in normalize_command("announce one hundred points").text
    fixed = normalize_command("priority one is a legendary cake on plate 2. Negative, use plate 3.").text
    assert "plate 3" in fixed and "plate 2" not in fixed


@pytest.mark.parametrize("typo,word", [
    ("pimk", "pink"),  # a neighbouring key, not "pick"
    ("baske", "basket"),  # cut short, not "base"
    ("blck", "black"),  # "blk" (a shorthand of black) is the same candidate
    ("hoe", "home"), ("garb", "grab"), ("tak", "take"),  # a slip that makes a rare word is still a slip
    ("botto", "bottom"), ("sidde", "side"), ("fou", "four"),
    ("wich", "which"),  # one slip (h dropped) makes it from "which"; "with" needs a key far from "t"
    ("plats", "plate"), ("balck", "black"), ("baset", "basket"),  # of two slips, the word written far more
    ("wset", "west"), ("alredy", "already"),
])
def test_typing_slips_of_an_order_are_read_as_the_word_meant(typo: str, word: str) -> None:
    assert correct_word(typo, default_lexicon()) == word


def test_the_question_readers_lexicon_keeps_the_stricter_rules() -> None:
    from llm_mars.text.words import Lexicon

    strict = Lexicon(aliases=(), targets=("home", "pink", "pick", "grab"), known=frozenset(),
                     task_words=("home", "pink", "pick", "grab"))
    assert correct_word("hoe", strict) is None and correct_word("garb", strict) is None
    assert correct_word("pimk", strict) is None  # a tie, left alone
    assert correct_word("hme", strict) == "home"


@pytest.mark.parametrize("said,meant", [
    ("Samurai, go take brown stack 4. No, Shogun does that one. Samurai, go home.",
     "Shogun, go take brown stack 4. Samurai, go home."),
    ("um samurai grab 5 cherries from the north rack, no wait, shogun does that. samurai go home",
     "um shogun grab 5 cherries from the north rack. samurai go home"),
    ("Shogun, pick up five cherries. No, scratch that, give that job to Samurai.", "Samurai, pick up five cherries."),
    ("bs build a cake on plate 2. no, make it os.", "os build a cake on plate 2."),
])
def test_a_correction_that_names_the_other_robot_gives_it_the_order(said: str, meant: str) -> None:
    text, changes = resolve_corrections(said)
    assert text == meant and changes


def test_supports_said_by_their_wall_or_side_of_the_table() -> None:
    assert resolve_places("cherries from the holder on our side of the table", "green")[0] == \
        "cherries from the green support"
    assert resolve_places("cherries from the holder on their side", "green")[0] == "cherries from the blue support"
    # compass sides are the field's: west is the blue side whoever we play
    assert resolve_places("five from the rack on the west wall", "green")[0] == "five from the blue support"
    assert resolve_places("five from the dispenser along the south wall", "blue")[0] == "five from the south support"


def test_supports_said_by_the_end_of_the_table_home_is_at() -> None:
    # home and the basket are at the north end for both teams: the far end is the south one
    for said, meant in (("ten from the dispenser in the center of the end wall by home", "north"),
                        ("ten from the rack at the far end by our basket", "north"),
                        ("ten from the support at the basket end of the table", "north"),
                        ("ten from the dispenser at the far end of the table, the end away from home", "south"),
                        ("ten cherries from the one in the center of the far end wall", "south")):
        assert resolve_places(said, "green")[0] == said.split(" from ")[0] + f" from the {meant} support", said
    assert resolve_places("ten from the dispenser on the opposite long wall", "blue")[0] == "ten from the green support"
    # a stack said by its colour is no support; an end not said names none
    for said in ("take the yellow one at the far end", "ten from the one at the end",
                 "a cake on our plate in the corner, the one on the opposite side from your start"):
        assert resolve_places(said, "blue")[0] == said


def test_a_correction_by_colour_takes_the_plural_with_it() -> None:
    assert normalize_command("shogun grab the yellow layers by home, no scratch that the pink ones, then wait 5").text \
        == "shogun grab the pink stack 3, then wait 5"


def test_aliases_leave_no_word_twice_and_then_is_read_for_than() -> None:
    assert normalize_command("carry it back to our home plate").text == "carry it to plate 5"
    assert normalize_command("announce fourty two").text == "announce 42"
    assert normalize_command("samurai cake on plate 1, brown than yellow than pink").text == \
        "samurai legendary cake on plate 1"
    assert normalize_command("more than 5 cherries").text == "more than 5 cherries"


def test_plates_said_as_the_operators_see_them() -> None:
    assert normalize_command("build a cake on the mid-right plate").text == "build a cake on plate 4"
    assert normalize_command("build a cake on our middle left plate").text == "build a cake on our plate 3"
    assert normalize_command("build it on the plate in our home corner").text == "build it on plate 5"
    assert normalize_command("steal a cake and bring it to our home").text == "steal a cake and bring it to plate 5"


def test_the_same_said_right_after_a_name_keeps_the_name_a_word() -> None:
    text, _ = resolve_references("samurai build legendary on plate 3. shogun same on plate 4.")
    assert text == "samurai build legendary on plate 3. shogun build legendary on plate 4."


def test_the_same_from_another_support_repeats_the_order_with_that_support() -> None:
    text, _ = resolve_references("Samurai, collect 5 cherries from the support_blue and put them in the basket. "
                                 "Shogun, do the same with the north support.")
    assert text == ("Samurai, collect 5 cherries from the support_blue and put them in the basket. "
                    "Shogun, collect 5 cherries from the north support and put them in the basket.")


def test_stacks_said_by_colour_and_number_or_by_a_corner() -> None:
    assert normalize_command("bs take brown 1 yellow 1 pink 1 n build legendary on plate 1").text == \
        "bs take the brown stack 1 the yellow stack 1 the pink stack 1 and build legendary on plate 1"
    assert normalize_command("os yellow frm stack 4 then plate 2").text == "os the yellow stack 4 then plate 2"
    # a count of layers, a plate, a stack already named: no stack made up
    assert normalize_command("build brown 2 layers on plate 2, then take the pink stack 1").text == \
        "build brown 2 layers on plate 2, then take the pink stack 1"
    assert normalize_command("take the icing pile near the south-west corner").text == "take the pink stack 1"
    assert normalize_command("take the cream stack in the north-east corner", "green").text == "take the yellow stack 4"


def test_a_recipe_after_a_colon_makes_the_cake_before_it_legendary() -> None:
    assert normalize_command("build a cake on plate 1: brown at the bottom, yellow in the middle, pink on top.").text \
        == "build a legendary cake on plate 1."


def test_a_plate_said_by_its_number_alone_after_their_or_our() -> None:
    assert normalize_command("bs go steal from their 2 to our 1").text == "bs go steal from their plate 2 to our plate 1"
    # counts stay counts
    assert normalize_command("our 2 robots go home, their 2 cakes are safe").text == \
        "our 2 robots go home, their 2 cakes are safe"


def test_one_slip_of_a_finger() -> None:
    from llm_mars.text.words import one_slip

    assert one_slip("plae", "plate") and one_slip("platte", "plate") and one_slip("palte", "plate")
    assert one_slip("plste", "plate")  # s is next to a on the keyboard
    assert one_slip("plaet", "plate") and not one_slip("pleta", "plate")  # neighbours swapped, not far ones
    assert not one_slip("plmte", "plate")  # m is far from a
    assert not one_slip("platpe", "plate")  # an added letter that doubles none
    assert not one_slip("plate", "plate") and not one_slip("pl", "plate")


def test_plates_said_by_the_edge_and_end_of_the_table() -> None:
    for said, team, meant in (
            ("a cake on our plate at the far end on our half of the table.", "blue", "a cake on our plate 1."),
            ("the cake on their plate in the far corner on our side.", "blue", "the cake on their plate 2."),
            ("put it on our plate along the opposite long edge, the one nearer home.", "blue", "put it on our plate 4."),
            ("from their plate in the other corner at our home end, then", "green", "from their plate 5, then"),
            ("a cake on our plate in the far corner diagonally opposite our basket.", "green", "a cake on our plate 2.")):
        assert resolve_places(said, team)[0] == meant, said
    # one long edge holds two plates of each team: without an end, nothing is chosen
    assert resolve_places("put it on our plate on our side.", "blue")[0] == "put it on our plate on our side."


def test_two_typed_for_to_after_a_motion() -> None:
    assert normalize_command("shogun go 2 the middle n bring it 2 r plate 2").text == \
        "shogun go to the center and bring it to our plate 2"
    assert normalize_command("grab 2 the pink layers").text == "grab 2 the pink layers"  # a count stays


def test_the_enemys_plate_is_their_plate() -> None:
    assert normalize_command("steal the cake from the enemy's first plate to our plate 2").text == \
        "steal the cake from their plate 1 to our plate 2"
    assert normalize_command("go to the opponents' fifth plate").text == "go to their plate 5"
    assert normalize_command("steal from opponent plate 3").text == "steal from opponent plate 3"  # the model's words


def test_the_same_but_another_support_repeats_the_order_there() -> None:
    assert normalize_command("shogun take 5 cherries from the south rack. samurai the same but north rack").text == \
        "shogun take 5 cherries from the south support. samurai take 5 cherries from the north support"


def test_a_correction_names_another_support() -> None:
    assert normalize_command("samurai grab 3 from the south support, no the north support").text == \
        "samurai grab 3 from the north support"
    assert normalize_command("samurai 10 cherries from the north dispenser.. actually no the one on our side. then home",
                             "green").text == "samurai, collect 10 cherries from the green support. then go home"


def test_a_correction_names_another_stack_by_colour_and_number_or_their_plate() -> None:
    assert normalize_command("shogun take brown from stak 3.. no wait brown 4. then home").text == \
        "shogun take the brown stack 4. then go home"
    assert normalize_command("shogun take the brown stack 3, no the yellow 2").text == "shogun take the yellow stack 2"
    assert normalize_command("then go to their plate 4. Hmm, no, their plate 5. Samurai, home").text == \
        "then go to their plate 5. Samurai, home"


def test_a_colour_made_clear_by_its_stack_is_no_other_stack() -> None:
    assert normalize_command("grab the brown from brown stack 4. then the same but pink, i mean pink stack 4").text \
        .endswith("then the same but pink stack 4")
