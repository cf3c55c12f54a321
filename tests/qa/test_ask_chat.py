from __future__ import annotations

import time

import pytest

from llm_mars.app.ask import ask
from llm_mars.log import LogWriter
from llm_mars.msgs import AnswerGiven, QuestionAsked
from llm_mars.qa.chat import ChatSession, chat, route
from llm_mars.qa.reference import answer_from_facts
from llm_mars.synthetic.qa_match import synthetic_match
from llm_mars.record import ListSink
from tests.qa.records import S, hand_match, write_hand_log


@pytest.fixture(scope="module")
def log_path(tmp_path_factory):
    return write_hand_log(tmp_path_factory.mktemp("qa") / "hand.mcap")


def test_ask_infers_robot_and_time_from_the_question(log_path):
    res = ask(log_path, "Why did Orange Shogun stop at 9 s?", answerer=answer_from_facts)
    assert (res.robot, res.at_s, res.kind, res.recovered, res.answerer) == \
        ("orange_shogun", 9.0, "why_failed", False, "reference")
    assert res.answer == "Orange Shogun failed taking stack brown 1 at 9.1 s because stack brown 1 is empty."
    assert '<robot name="orange_shogun">' in res.context and "black_samurai" not in res.context
    res = ask(log_path, "What was the shogun doing at 4 s?", answerer=answer_from_facts)
    assert res.answer == "At 4.0 s, Orange Shogun is filling the basket since 3.1 s."


def test_ask_team_questions_and_explicit_arguments(log_path):
    res = ask(log_path, "What is the score?", answerer=answer_from_facts)
    assert res.robot is None and res.answer == "The team has 13 points."
    res = ask(log_path, "How many cherries does it hold?", robot="orange_shogun", at_s=5.0,
              answerer=answer_from_facts)
    assert res.answer == "Orange Shogun holds 4 cherries."  # 4 at 5 s (1 left at the end)
    assert res.context.splitlines()[1] == "match: t 5.0 running team blue"
    with pytest.raises(ValueError):
        ask(log_path, "How many cherries?", robot="opponent_1", answerer=answer_from_facts)


def test_ask_passes_context_and_question_to_the_answerer(log_path):
    seen = []
    res = ask(log_path, "Where is Orange Shogun?", answerer=lambda c, q: seen.append((c, q)) or "Near plate 2.")
    assert res.answer == "Near plate 2." and seen == [(res.context, "Where is Orange Shogun?")]
    assert res.answerer == "qa" and len(res.context_hash) == 16


def test_ask_on_a_crashed_log_says_it_is_recovered(tmp_path):
    path = tmp_path / "cut.mcap"
    with LogWriter(path, flush_interval_ns=S) as w:
        for r in synthetic_match(1):
            w.write(r.event, r.robot)
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * 0.7)])
    res = ask(path, "What is the score?", answerer=answer_from_facts)
    assert res.recovered and res.answer.startswith("(Based on a recovered log")
    assert "The team has" in res.answer


def test_ask_is_fast_on_a_full_match_log(tmp_path):
    path = tmp_path / "syn.mcap"
    with LogWriter(path) as w:
        for r in synthetic_match(2):
            w.write(r.event, r.robot)
    t0 = time.perf_counter()
    ask(path, "What was Black Samurai doing at 12 s?", answerer=answer_from_facts)
    assert time.perf_counter() - t0 < 1.0


@pytest.mark.parametrize("text, expected", [
    ("What is Orange Shogun doing?", "question"), ("why did the samurai fail", "question"),
    ("Orange Shogun, where are you?", "question"), ("tell me the score", "question"),
    ("Could you tell me how many cherries we have", "question"), ("is black samurai at home", "question"),
    ("Do the robots hold any layers", "question"),
    ("Black Samurai, take the brown stack 1", "command"), ("collect cherries from the north support", "command"),
    ("Can you build a legendary cake on plate 2", "command"), ("please return home", "command"),
    ("Do the funny action", "command"), ("Orange Shogun: fill the basket", "command"),
])
def test_route_tells_commands_from_questions(text, expected):
    assert route(text) == expected


def test_chat_routes_each_line_and_logs_questions_and_answers():
    sink = ListSink()
    sink.records.extend(hand_match())
    commands = []
    session = ChatSession(records=sink.records, sink=sink, command_handler=lambda u: commands.append(u) or "trees ready",
                          answerer=answer_from_facts)
    replies = chat(["What is the score?", "", "Orange Shogun, collect the cherries", "where was it at 2 s? the shogun"],
                   session)
    assert replies == ["[question] (reference answerer) The team has 13 points.", "[command] trees ready",
                       "[question] (reference answerer) At 2.0 s, Orange Shogun is near support north."]
    assert commands == ["Orange Shogun, collect the cherries"]
    asked = sink.events(QuestionAsked)
    answered = sink.events(AnswerGiven)
    assert [(q.question_id, q.robot, q.at_ns, q.t_ns) for q in asked] == [(1, None, 16 * S, 16 * S),
                                                                          (2, "orange_shogun", 2 * S, 16 * S)]
    assert [(a.question_id, a.adapter, a.text) for a in answered] == [
        (1, "reference", "The team has 13 points."), (2, "reference", "At 2.0 s, Orange Shogun is near support north.")]


def test_chat_without_a_command_handler_says_so():
    session = ChatSession(records=hand_match(), answerer=answer_from_facts)
    assert chat(["take stack brown 1"], session) == [
        "[command] no command handler in this session: the command was not run."]


def test_a_time_after_the_record_is_answered_at_its_end_and_says_so(log_path):
    end_s = max(r.log_time_ns for r in hand_match()) / S
    res = ask(log_path, "Where was the shogun at 500 s?", answerer=answer_from_facts)
    assert res.at_s == end_s
    assert res.answer.startswith(f"(The match log ends at {end_s:.1f} s, before 500.0 s: this is the latest there "
                                 f"is.) At {end_s:.1f} s, Orange Shogun is near ")
    assert ask(log_path, "Where was the shogun at 5 s?", answerer=answer_from_facts).answer.startswith("At 5.0 s,")
    # Live: a question about a time the paused match has not reached.
    paused = [r for r in hand_match() if r.log_time_ns <= 4 * S]  # its last record: 3.1 s
    reply = chat(["What was the shogun doing at 40 s?"], ChatSession(records=paused, answerer=answer_from_facts))[0]
    assert reply == ("[question] (reference answerer) (The match is at 3.1 s, before 40.0 s: this is the latest "
                     "there is.) At 3.1 s, Orange Shogun is filling the basket since 3.1 s.")
