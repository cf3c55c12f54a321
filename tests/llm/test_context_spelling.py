"""Slips that make another English word are told apart by their neighbours."""
from __future__ import annotations

from llm_mars.llm.context_spelling import correct_in_context
from llm_mars.llm.normalize import default_lexicon, normalize_command


def test_a_slip_that_makes_an_english_word_is_read_as_the_order_word_its_neighbours_go_with() -> None:
    targets = default_lexicon().targets
    assert correct_in_context("Back Samurai, seal the cake", targets) == \
        ("Black Samurai, steal the cake", [("Back", "Black"), ("seal", "steal")])
    assert correct_in_context("shogun tale the pink stack 3", targets)[0] == "shogun take the pink stack 3"


def test_the_word_stands_where_its_neighbours_are_its_own() -> None:
    targets = default_lexicon().targets
    for said in ("samurai go back home", "come back to the center", "wait for Shogun", "build two cakes"):
        assert correct_in_context(said, targets) == (said, [])


def test_the_normaliser_records_the_change_as_spelling() -> None:
    n = normalize_command("back samurai, build a came on plate 2")
    assert n.text == "black samurai, build a cake on plate 2"
    assert ("spelling", "came", "cake") in [(e.kind, e.before, e.after) for e in n.edits]


def test_a_short_word_the_writers_use_is_never_read_as_another() -> None:
    # "one after another" is no slip of "once", however often "once after" was written
    targets = default_lexicon().targets
    for said in ("Black Samurai, one after another: waypoint 3, then home", "wait for 5 seconds, let shogun go"):
        assert correct_in_context(said, targets) == (said, [])


def test_a_three_letter_slip_nobody_writes_is_read_by_its_neighbours() -> None:
    targets = default_lexicon().targets
    assert correct_in_context("samurai tae the pink layers", targets)[0] == "samurai take the pink layers"
    assert correct_in_context("grab the layers from pik stack 4", targets)[0] == "grab the layers from pink stack 4"
    # without neighbours that go with an order word, the word stays
    assert correct_in_context("tae", targets) == ("tae", [])


def test_two_slips_in_a_word_only_by_a_clear_margin_of_its_neighbours() -> None:
    targets = default_lexicon().targets
    assert correct_in_context("bs billd a cake on plate 1", targets)[0] == "bs build a cake on plate 1"
    # an English word is never two slips away from an order word
    assert correct_in_context("bs bald a cake on plate 1", targets)[0] == "bs bald a cake on plate 1"


def test_an_english_word_is_an_order_word_only_by_one_slip_of_a_finger() -> None:
    targets = default_lexicon().targets
    for said in ("Shogun, you take care of the cherries", "go to the dispenser on the opposite long wall, collect 10",
                 "place a cherry on top", "then stick a cherry on it"):
        assert correct_in_context(said, targets) == (said, []), said
    assert correct_in_context("shogun tame the pink stack 3", targets)[0] == "shogun take the pink stack 3"
