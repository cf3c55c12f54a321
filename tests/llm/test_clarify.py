"""Asking back: unknown words and places that do not exist, and the answer put in their place."""
from __future__ import annotations

from llm_mars.llm.clarify import Clarification, apply_answer, clarification

VOCAB = frozenset("samurai shogun black orange grab take the from stack brown build a cake on plate go home".split())


def test_an_unknown_word_is_asked_about_and_the_answer_takes_its_place() -> None:
    asked = clarification("Samurai, grab the glorbs from stack brown 1", "blue", VOCAB)
    assert asked == Clarification("I don't know the word 'glorbs': what do you mean by it?", "glorbs", "unknown_word")
    assert apply_answer("Samurai, grab the glorbs from stack brown 1", asked, "layers") == \
        "Samurai, grab the layers from stack brown 1"
    assert apply_answer("Samurai, grab the glorbs from stack brown 1", asked, "go on") is None


def test_a_place_the_field_does_not_have_is_asked_about() -> None:
    asked = clarification("Black Samurai, build a cake on plate 7", "blue", VOCAB)
    assert asked is not None and asked.kind == "no_such_place" and "1 to 5" in asked.question
    assert apply_answer("Black Samurai, build a cake on plate 7", asked, "plate 3 please") == \
        "Black Samurai, build a cake on plate 3"


def test_nothing_to_ask_for_known_common_or_misspelt_words_and_passing_questions() -> None:
    assert clarification("Samurai, build a cake on plate 2 and go home", "blue", VOCAB) is None
    assert clarification("smaurai build a cake on plate 2", "blue", VOCAB) is None  # the normaliser's
    assert clarification("Shogun, build a cake quickly on plate 2", "blue", VOCAB) is None  # common English
    assert clarification("hows the scorez? anyway samurai go home", "blue", VOCAB) is None  # not an order
