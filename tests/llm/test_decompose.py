"""Command decomposition (llm/decompose.py): sentences become parts, each with its robot."""
from __future__ import annotations

from llm_mars.llm.decompose import split_command


def test_one_sentence_is_one_part_unchanged():
    cmd = "Black Samurai, build two legendary cakes on plates 1 and 3, then come home"
    assert split_command(cmd) == [cmd]
    assert split_command("  We're green. Build a cake on plate 2.  ") == ["We're green. Build a cake on plate 2."]


def test_each_robot_sentence_is_a_part():
    assert split_command("Black Samurai, build a cake on plate 1. Orange Shogun, fill the basket and go home.") == [
        "Black Samurai, build a cake on plate 1.", "Orange Shogun, fill the basket and go home."]
    assert split_command("bs takes brown stack 3; os goes to waypoint 2") == [
        "bs takes brown stack 3.", "os goes to waypoint 2."]


def test_a_scene_sentence_goes_in_front_of_the_next_part():
    assert split_command("They will contest everything. Orange Shogun, take a pink stack. "
                         "Black Samurai, fill the basket.") == [
        "They will contest everything. Orange Shogun, take a pink stack.", "Black Samurai, fill the basket."]


def test_a_part_naming_no_robot_continues_the_previous_robot():
    assert split_command("let orange shogun build a cake on plate 2. next, go get cherries. and then do the funny "
                         "action") == [
        "let orange shogun build a cake on plate 2.", "Orange Shogun, next, go get cherries.",
        "Orange Shogun, and then do the funny action."]
    # "next it ..." is the same robot even when the sentence names the other one later.
    assert split_command("the black robot gets cherries; next it loads the yellow layers, orange shogun loads pink "
                         "stack 4")[1] == "Black Samurai, next it loads the yellow layers, orange shogun loads pink stack 4."


def test_someone_or_both_is_not_the_previous_robot():
    parts = split_command("Black Samurai, take brown stack 1. Someone builds a cake on plate 2. Both go home.")
    assert parts == ["Black Samurai, take brown stack 1.", "Someone builds a cake on plate 2.", "Both go home."]


def test_politeness_joins_the_part_before_it():
    assert split_command("Orange Shogun, go to waypoint 1. Black Samurai, go home. thanks") == [
        "Orange Shogun, go to waypoint 1.", "Black Samurai, go home, thanks."]


def test_the_shipped_generator_reads_a_long_command_part_by_part():
    from llm_mars.llm.generate import load_default_model

    out = load_default_model().generate("Black Samurai, go to waypoint 3. Orange Shogun, do the funny action.")
    assert out.decoding["decompose"] is True and out.decoding["parts"] == 2
    assert out.extras["parts"] == ["Black Samurai, go to waypoint 3.", "Orange Shogun, do the funny action."]
    robots = {t["robot"] for t in out.tasks}
    assert robots == {"black_samurai", "orange_shogun"}


def test_a_question_in_passing_is_no_order_and_a_request_put_as_a_question_is_one():
    order = "Orange Shogun, build a cake on plate 3."
    for aside in ("Is that something you can manage in under a minute?", "By the way, why does it wobble?",
                  "How long does picking up layers take?"):
        assert split_command(f"{order} {aside}") == [order]
    assert split_command(f"{order} Can you go home after?") == [order, "Orange Shogun, can you go home after."]
    assert split_command(f"{order} Are you able to go home after?")[1:] == ["Orange Shogun, are you able to go home after."]


def test_a_robot_named_in_a_question_in_passing_is_the_one_the_next_order_is_for():
    assert split_command("Black Samurai, can you hear me? Wait 4 seconds, then go home.") == \
        ["Black Samurai, wait 4 seconds, then go home."]


def test_a_robot_named_at_the_end_of_a_sentence_is_put_in_front_of_it():
    assert split_command("Put a cherry on the cake on plate 4, then announce 42 points, Orange Shogun.") == \
        ["Orange Shogun, put a cherry on the cake on plate 4, then announce 42 points."]
    assert split_command("Black Samurai, go home, Orange Shogun.") == ["Black Samurai, go home, Orange Shogun."]


def test_a_sentence_without_a_robot_continues_the_one_said_just_before() -> None:
    from llm_mars.llm.decompose import split_command

    parts = split_command("Okay, one more go. First, Shogun, grab one of their cakes and bring it to plate 3. "
                          "Then put a cherry on it.")
    assert parts[-1] == "Orange Shogun, then put a cherry on it."
