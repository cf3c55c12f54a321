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


def test_short_words_are_never_read_as_another() -> None:
    # "one after another" is no slip of "once", however often "once after" was written
    said = "Black Samurai, one after another: waypoint 3, then home"
    assert correct_in_context(said, default_lexicon().targets) == (said, [])
