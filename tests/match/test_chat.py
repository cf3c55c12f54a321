"""``llm-mars chat``: commands continue one match in segments; questions are answered in between."""
from __future__ import annotations

import io

import pytest

from llm_mars.match.chat import ChatRunner, run_chat
from llm_mars.cli import main
from llm_mars.llm.generate import CommandRefused
from llm_mars.log import check_log, read_records
from llm_mars.msgs import AnswerGiven, CommandReceived, MatchEnded, QuestionAsked, RunStarted, TreeGenerated
from llm_mars.qa.chat import is_quit, route
from llm_mars.qa.reference import answer_from_facts

from .helpers import tree


ORDERS = {  # what the model would write, by hand: fast and the same every time
    "take the brown layers": '<TakeLayers color="brown"/>',
    "put the cake on plate 1": '<PlaceCake plate="plate_1"/>',
    "do the funny action": "<FunnyAction/>",
    "misspell it": "<FunyAction/>",
}


def fake_model(command: str, team: str) -> tuple[dict[str, str], dict]:
    if command not in ORDERS:
        raise CommandRefused("nothing recognisable")
    return {"black_samurai": tree("black_samurai", ORDERS[command])}, {"command": command}


def runner(tmp_path, **kw) -> ChatRunner:
    return ChatRunner(seed=3, opponents="none", logs_dir=str(tmp_path), generate=fake_model,
                      answerer=answer_from_facts, **kw)


def test_two_commands_continue_one_match_and_a_question_between_is_answered_from_it(tmp_path):
    chat = runner(tmp_path)
    first = chat.reply("take the brown layers")
    assert first.startswith("[command] started match run-3-") and "at 0.0 s" in first and "paused" in first
    assert "score so far 5 points" in first
    switch_s = chat.match.now_s
    held = chat.reply("How many layers does Black Samurai hold?")
    assert held == "[question] (reference answerer) Black Samurai holds 3 layers."
    second = chat.reply("put the cake on plate 1")
    assert second.startswith(f"[command] continued match {chat.match.run_id} at {switch_s:.1f} s")
    assert "score so far 8 points" in second  # 5 carried over + the 3 brown layers held across the switch
    assert chat.reply("What is the score?") == "[question] (reference answerer) The team has 8 points."
    ended = chat.reply("end the match")
    assert ended.startswith(f"[command] match {chat.match.run_id} ended") and "final score" in ended
    chat.close()
    [path] = chat.log_paths
    assert list(tmp_path.glob("*.mcap")) == [path] and check_log(path).ok
    records = read_records(path)
    events = [r.event for r in records]
    assert sum(isinstance(e, RunStarted) for e in events) == sum(isinstance(e, MatchEnded) for e in events) == 1
    switch_ns = int(round(switch_s * 1e9))
    assert [(e.command_id, e.t_ns) for e in events if isinstance(e, TreeGenerated)] == [(1, 0), (2, switch_ns)]
    assert [e.text for e in events if isinstance(e, CommandReceived)] == ["take the brown layers",
                                                                          "put the cake on plate 1"]
    asked = [e for e in events if isinstance(e, QuestionAsked)]
    assert [q.t_ns for q in asked][0] == switch_ns and asked[1].t_ns > switch_ns
    assert len([e for e in events if isinstance(e, AnswerGiven)]) == 2
    times = [r.log_time_ns for r in records]
    assert times == sorted(times)


def test_a_refused_command_leaves_the_match_as_it_was(tmp_path):
    chat = runner(tmp_path)
    assert chat.reply("gibberish") == "[command] refused: nothing recognisable. No match was started."
    assert chat.reply("misspell it").startswith("[command] refused: the trees do not build:")
    assert list(tmp_path.glob("*.mcap")) == []  # nothing was opened for them
    chat.reply("take the brown layers")
    before = (len(chat.session.records), chat.match.now_s)
    reply = chat.reply("misspell it")
    assert "FunyAction" in reply and f"is as it was: paused at {before[1]:.1f} s, score so far 5 points" in reply
    assert chat.reply("gibberish").startswith("[command] refused: nothing recognisable. Match ")
    assert (len(chat.session.records), chat.match.now_s) == before and chat.match.commands == 1
    chat.close()


def test_a_command_after_the_end_starts_a_new_match_in_a_new_log(tmp_path):
    chat = runner(tmp_path)
    chat.reply("do the funny action")
    stopped = chat.reply("stop the match now")
    assert stopped.startswith("[command] match ") and "ended: stopped at" in stopped
    assert chat.reply("end the match").startswith("[command] no match in progress")
    again = chat.reply("do the funny action")
    assert again.startswith("[command] started match run-4-")  # the next match takes the next seed
    chat.close()  # quitting stops the match in progress and closes its log
    assert len(chat.log_paths) == 2 and all(check_log(p).ok for p in chat.log_paths)
    ended = [r.event for r in read_records(chat.log_paths[-1]) if isinstance(r.event, MatchEnded)]
    assert [e.reason for e in ended] == ["stopped"]


def test_a_command_when_the_time_is_up_starts_a_new_match(tmp_path):
    chat = runner(tmp_path, duration_s=3.0)  # taking the layers needs 4 s
    over = chat.reply("take the brown layers")
    assert "played to 3.0 s: the match is over (time_up" in over and "The next order starts a new match" in over
    assert chat.reply("What is the score?").startswith("[question]")  # still about the match that ended
    assert chat.reply("do the funny action").startswith("[command] started match run-4-")
    chat.close()
    assert len(chat.log_paths) == 2 and all(check_log(p).ok for p in chat.log_paths)


def test_run_chat_ends_the_match_when_the_operator_quits(tmp_path):
    out = io.StringIO()
    run_chat(io.StringIO("do the funny action\nWhat is the score?\n"), out, seed=3, opponents="none",
             logs_dir=str(tmp_path), answerer=answer_from_facts, generate=fake_model)
    lines = out.getvalue().splitlines()
    assert [line.split()[0] for line in lines] == ["[command]", "[question]", "[command]"]
    assert "started match" in lines[0] and "ended: stopped at" in lines[2]
    [path] = tmp_path.glob("*.mcap")
    assert main(["log", "check", str(path)]) == 0


def test_quit_leaves_the_chat_as_ctrl_d_does(tmp_path):
    out = io.StringIO()
    run_chat(io.StringIO("do the funny action\nquit\nWhat is the score?\n"), out, seed=3, opponents="none",
             logs_dir=str(tmp_path), answerer=answer_from_facts, generate=fake_model)
    lines = out.getvalue().splitlines()
    assert [line.split()[0] for line in lines] == ["[command]", "[command]"]  # the question after it is not read
    assert "ended: stopped at" in lines[1]
    assert all(is_quit(t) for t in ("quit", "Exit", " bye! ", "q")) and not is_quit("quit the match now")


@pytest.mark.parametrize("text, expected", [
    ("end the match", "end"), ("Finish.", "end"), ("team, play it out", "end"), ("stop the match now", "end"),
    ("finish the cake on plate 2", "command"), ("Orange Shogun, finish", "command"), ("stop", "command"),
    ("should we end the match?", "question"),
])
def test_route_knows_the_end_of_the_match(text, expected):
    assert route(text) == expected


def test_an_unknown_word_is_asked_about_and_the_answer_completes_the_order(tmp_path):
    from llm_mars.llm.clarify import Clarification

    def clarify(text: str, team: str):
        return Clarification("I don't know the word 'glorbs': what do you mean by it?", "glorbs", "unknown_word") \
            if "glorbs" in text else None

    chat = runner(tmp_path, clarify=clarify)
    asked = chat.reply("take the brown glorbs")
    assert "I don't know the word 'glorbs'" in asked and chat.match is None  # nothing played on a guess
    done = chat.reply("layers")
    assert done.startswith("[command] started match run-3-")  # "take the brown layers" was read
    chat.close()
