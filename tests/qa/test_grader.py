from __future__ import annotations

import pytest

from llm_mars.qa.context import build_context
from llm_mars.qa.grader import grade, truth
from llm_mars.qa.questions import Query, QuestionError, at_time, parse_question
from llm_mars.qa.reference import answer_from_facts
from llm_mars.synthetic.qa_match import synthetic_match
from llm_mars.qa.vocab import extract_facts
from tests.qa.records import S, hand_match


@pytest.fixture(scope="module")
def end_ctx():
    return build_context(hand_match(), "orange_shogun")


@pytest.fixture(scope="module")
def team_ctx():
    return build_context(hand_match(), None)


def _ok(answer: str, q: Query, ctx) -> bool:
    return grade(answer, truth(q, ctx), ctx).correct


def test_count_passes_varied_right_wordings_and_fails_a_wrong_number(end_ctx):
    q = Query("count", "cherries_collected", "orange_shogun")
    for right in ("Orange Shogun collected 4 cherries.", "It has collected four cherries so far.",
                  "4", "The shogun picked up 4 cherries at support north."):
        assert _ok(right, q, end_ctx), right
    g = grade("Orange Shogun collected 3 cherries.", truth(q, end_ctx), end_ctx)
    assert not g.correct and ("number", "3") in g.wrong_facts and ("number", "4") in g.missing_facts


def test_number_not_in_context_is_invented(end_ctx):
    g = grade("Orange Shogun collected 4 cherries and 27 layers.", truth(Query("count", "cherries_collected",
                                                                               "orange_shogun"), end_ctx), end_ctx)
    assert not g.correct and g.invented_facts == (("number", "27"),)


def test_wrong_robot_fails(end_ctx):
    q = Query("count", "cherries_held", "orange_shogun")
    assert _ok("Orange Shogun holds 1 cherry.", q, end_ctx)
    g = grade("Black Samurai holds 1 cherry.", truth(q, end_ctx), end_ctx)
    assert not g.correct and ("robot", "black_samurai") in g.invented_facts + g.wrong_facts


def test_invented_place_fails_and_right_place_passes(end_ctx):
    q = Query("location", "robot", "orange_shogun")
    for right in ("Orange Shogun is near plate 2.", "It is at plate_2 (x 1.70, y 0.30).", "Near our plate 2"):
        assert _ok(right, q, end_ctx), right
    g = grade("Orange Shogun is near stack pink 4.", truth(q, end_ctx), end_ctx)
    assert not g.correct and g.invented_facts == (("place", "stack_pink_4"),)
    g = grade("Orange Shogun is near stack brown 2.", truth(q, end_ctx), end_ctx)  # in the context, but wrong
    assert not g.correct and ("place", "stack_brown_2") in g.wrong_facts


def test_wrong_status_fails(end_ctx):
    q = Query("state", "tree_status", "orange_shogun")
    assert _ok("Orange Shogun's tree is still running.", q, end_ctx)
    assert _ok("It is in progress.", q, end_ctx)
    g = grade("Orange Shogun's tree has failed.", truth(q, end_ctx), end_ctx)
    assert not g.correct and ("status", "failure") in g.wrong_facts


def test_yes_no_questions_check_polarity(end_ctx):
    q = Query("state", "at_base", "orange_shogun")
    assert _ok("No, Orange Shogun is not at base.", q, end_ctx)
    assert _ok("It didn't make it home.", q, end_ctx)
    assert not _ok("Yes, Orange Shogun is at base.", q, end_ctx)


def test_why_failed_needs_the_action_and_the_reason():
    ctx = build_context(hand_match(), "orange_shogun", 10 * S)
    q = parse_question("Why did Orange Shogun fail at 9 s?")
    assert (q.kind, q.robot, q.at_s) == ("why_failed", "orange_shogun", 9.0)
    t = truth(q, ctx)
    assert t.sentence == "Orange Shogun failed taking stack brown 1 at 9.1 s because stack brown 1 is empty."
    assert _ok("TakeStack on stack_brown_1 failed at 9.1 s: the stack was empty.", q, ctx)
    g = grade("Taking stack brown 1 failed because the gripper jammed.", t, ctx)
    assert not g.correct and g.missing_facts[0][0] == "reason"
    assert not _ok("Placing a cake on plate 2 failed because stack brown 1 is empty.", q, ctx)


def test_why_with_no_failure_says_what_the_robot_was_doing_then():
    # "Why did Orange Shogun stop at 5 s?": nothing failed by then; at 5 s it was filling the basket.
    ctx = build_context(hand_match(), "orange_shogun", 5 * S)
    q = parse_question("Why did Orange Shogun stop at 5 s?")
    t = truth(q, ctx)
    assert t.sentence == ("Orange Shogun had no failure by then; at 5.0 s, Orange Shogun is filling the basket "
                          "since 3.1 s.")
    assert grade(t.sentence, t, ctx).correct
    assert _ok("It had no failure; it was still filling the basket.", q, ctx)
    assert not _ok("It failed taking stack brown 1.", q, ctx)  # the failure came at 9.1 s
    assert not _ok("No failure; it was placing a cake on plate 2.", q, ctx)  # not what it was doing then


def test_doing_and_next(end_ctx):
    ctx = build_context(hand_match(), "orange_shogun", 4 * S)
    doing = Query("doing", "now", "orange_shogun", 4.0)
    assert _ok("At 4 s the shogun is filling the basket.", doing, ctx)
    assert not _ok("At 4 s the shogun is collecting cherries at support north.", doing, ctx)
    nxt = Query("next", "next_action", "orange_shogun")
    assert truth(nxt, ctx).sentence == "Next, Orange Shogun will take stack brown 1."
    assert _ok("It will take stack_brown_1 next.", nxt, ctx)
    assert not _ok("Next it will place a cake on plate 2.", nxt, ctx)


def test_score_answers(team_ctx):
    assert _ok("We have 13 points.", Query("score", "total"), team_ctx)
    assert not _ok("We have 15 points.", Query("score", "total"), team_ctx)
    assert _ok("The basket gives 13 points.", Query("score", "part", param="basket"), team_ctx)


def test_compare_checks_who_has_more_in_either_phrasing():
    ctx = build_context(synthetic_match(1), None, 30 * S)
    q = parse_question("Who collected more cherries, Black Samurai or Orange Shogun?")
    assert (q.kind, q.subject) == ("compare", "cherries_collected")
    t = truth(q, ctx)
    assert t.winner == "orange_shogun"
    assert _ok("Orange Shogun collected more cherries than Black Samurai.", q, ctx)
    assert _ok("Black Samurai collected fewer cherries than Orange Shogun.", q, ctx)
    assert not _ok("Black Samurai collected more cherries than Orange Shogun.", q, ctx)


def test_reference_answers_grade_correct_on_every_kind():
    records = synthetic_match(2)
    questions = [
        ("orange_shogun", "How many cherries does Orange Shogun hold?"), ("black_samurai", "Where is Black Samurai?"),
        ("black_samurai", "Why did black samurai fail?"), ("black_samurai", "What is the samurai doing?"),
        ("orange_shogun", "What will Orange Shogun do next?"), (None, "What is the score?"),
        (None, "Did the team do the funny action?"), (None, "Which robot had more collisions?"),
        (None, "Where was opponent 2 last seen?"), ("orange_shogun", "What score did Orange Shogun announce?"),
    ]
    for at in (6 * S, 25 * S, None):
        for robot, text in questions:
            ctx = build_context(records, robot, at)
            t = truth(parse_question(text), ctx)
            assert answer_from_facts(ctx.to_xml(), text) == t.sentence
            assert grade(t.sentence, t, ctx.to_xml()).correct, (text, t.sentence)


def test_question_parsing_reads_robot_time_and_kind():
    q = parse_question("why did Orange Shogun stop at 40 s?")
    assert (q.kind, q.robot, q.at_s) == ("why_failed", "orange_shogun", 40.0)
    assert parse_question("How many brown layers does the samurai hold?") == \
        Query("count", "color_layers", "black_samurai", None, "brown")
    assert parse_question("What was black_samurai doing 12.5 seconds in?") == \
        Query("doing", "now", "black_samurai", 12.5)
    assert parse_question("what are the opponents' points?").subject == "opponent"
    assert at_time("status at t=33") == 33.0 and at_time("what now?") is None
    with pytest.raises(QuestionError):
        parse_question("tell me a joke")
    assert answer_from_facts("<qa>broken", "What is the score?").startswith("I cannot answer that")


def test_plates_and_cakes_placed_are_read_and_an_opponent_plate_is_not_ours():
    assert parse_question("What did Black Samurai place on plate 1?") == \
        Query("state", "plate", "black_samurai", None, "1")
    assert parse_question("what's on plate_4 at 30 s?") == Query("state", "plate", None, 30.0, "4")
    assert parse_question("How many cakes have we placed?") == Query("count", "cakes_placed")
    assert parse_question("How many points does plate 2 give?").kind == "score"
    for theirs in ("what is on opponent plate 2?", "what is on the opponents' plate 2?"):
        with pytest.raises(QuestionError):
            parse_question(theirs)
    # Taking from the opponents is stealing; "aren't legendary" is unsorted.
    assert parse_question("did we take any cake from the opponents?").subject == "cakes_stolen"
    assert parse_question("how many cakes that aren't legendary did we place?").subject == "unsorted_cakes"


def test_a_plate_answer_names_its_cakes_and_grades_against_a_wrong_count():
    from llm_mars.qa.facts import PlateCake, QAContext

    ctx = QAContext(t_s=50.0, team="blue", ended=False, score=12, opponent_score=0, breakdown={}, robots=(),
                    opponents=(), focus=None, plates=(PlateCake("plate_3", ("brown", "yellow", "pink"), True,
                                                                "orange_shogun"),))
    t = truth(Query("state", "plate", None, None, "3"), ctx)
    assert t.sentence == ("Plate 3 has 1 cake: brown, yellow, pink from the bottom (legendary) with a cherry, "
                          "put there by Orange Shogun.")
    assert grade(t.sentence, t, ctx).correct
    assert not grade("Plate 3 has 2 cakes.", t, ctx).correct
    empty = truth(Query("state", "plate", None, None, "1"), ctx)
    assert empty.sentence == "There is no cake on plate 1." and grade(empty.sentence, empty, ctx).correct
    assert not grade("Plate 1 has 1 cake.", empty, ctx).correct
    with pytest.raises(QuestionError, match="plate's number"):
        truth(Query("state", "plate"), ctx)


def test_fact_extraction_keeps_places_apart_from_numbers():
    assert extract_facts("Opponent 1 took stack_pink_2 at 41.5 s, 3 layers") == [
        ("robot", "opponent_1"), ("action", "TakeStack"), ("place", "stack_pink_2"), ("number", "41.5"),
        ("number", "3")]
    assert ("number", "8.8") in extract_facts("at 8 . 8 s")  # a word-level decoder's spacing


def test_the_number_of_a_next_wait_or_announcement_is_part_of_the_true_answer():
    from llm_mars.qa.facts import ActionRef, QAContext, RobotFacts

    robots = (RobotFacts("black_samurai", tree_status="running", next=ActionRef("Wait", "2")),
              RobotFacts("orange_shogun", tree_status="running", next=ActionRef("AnnounceScore", "40")))
    ctx = QAContext(t_s=12.0, team="blue", ended=False, score=5, opponent_score=5, breakdown={}, robots=robots,
                    opponents=(), focus=None)
    t = truth(Query("next", "next_action"), ctx)
    assert "(2)" in t.sentence and "(40)" in t.sentence
    assert grade(t.sentence, t, ctx).correct
    assert not grade(t.sentence.replace("(2)", "(3)"), t, ctx).correct


def test_a_team_total_answering_the_wrong_question_is_wrong_but_not_invented(team_ctx):
    # The qa adapter read "where is the team?" as "count collisions": the team's total is the sum of
    # the robots' counts the context states, so it is a wrong answer, not an invented fact.
    from dataclasses import replace

    samurai, shogun = team_ctx.robots
    ctx = replace(team_ctx, robots=(replace(samurai, collisions=40), shogun))  # 40 + 1 collisions
    assert ("number", "41") not in extract_facts(ctx.to_xml())  # stated nowhere as such
    count = truth(Query("count", "collisions", None), ctx)
    assert count.sentence == "The team had 41 collisions."
    where = truth(Query("location", "robot", None), ctx)
    g = grade(count.sentence, where, ctx)
    assert not g.correct and g.invented_facts == ()
    assert ("number", "977") in grade("The team had 977 collisions.", where, ctx).invented_facts
