"""A dialogue with the operator: each utterance is a command (new trees: a match starts or
continues), the end of the match, or a question.

``route(utterance)`` tells which. ``chat(input_lines, session)`` answers each
line: commands go to the lead's ``command_handler``, "end the match" to its
``end_handler`` (both replies start "[command]"); questions are answered over
the current match's records (the context at the latest time, or at the time the
question names), and QuestionAsked / AnswerGiven are appended to the match's
sink at the match's latest time (simulation time, never the wall clock). Every
reply starts with the path it took: "[command] ..." or "[question] ...".
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Callable, Iterable, Sequence

from ..msgs.base import NS_PER_S, OUR_ROBOTS
from ..msgs.operator import AnswerGiven, QuestionAsked
from ..record import EventSink, Record
from .answer import TYPED, reply
from .answering import Answerer, answer_read, answerer_name, context_hash, past_the_record, read_question
from .context import build_context
from .timeline import fold_timeline
from .reference import REFERENCE_ADAPTER

Route = str  # "command" | "end" | "question"

_VOCATIVE = re.compile(r"^(?:hey\s+|ok\s+|okay\s+)?(?:black[ _]samurai|orange[ _]shogun|samurai|shogun|robots?|"
                       r"team|both(?: robots)?)\s*[,:]\s*")
_POLITE = re.compile(r"^(?:please\s+|kindly\s+)?(?:(?:can|could|would|will)\s+(?:you|they|the robots)\s+)?(?:please\s+)?")
_QUESTION_WORDS = frozenset("what where why how who whom whose which when".split())
_AUX = frozenset("did does is are was were has have had".split())
_ASKING_VERBS = frozenset("tell explain describe report say show list give".split())
_DO_SUBJECTS = re.compile(r"^do\s+(?:you|they|we|the robots|both|black|orange|samurai|shogun|our)\b")
# The whole utterance, so "finish the cake on plate 1" stays an order for the robots.
_END_OF_MATCH = re.compile(r"(?:let'?s\s+)?(?:(?:end|finish)(?:\s+(?:the\s+|this\s+)?(?:match|game))?"
                           r"|(?:stop|abort|close)\s+(?:the\s+|this\s+)?(?:match|game))(?:\s+(?:it|now|here))*"
                           r"|(?:play|run)\s+(?:it|the match|the rest(?: of the match)?)\s+out"
                           r"|(?:play|run)\s+out\s+(?:the match|the rest(?: of the match)?)|game over|that'?s all")
_TO_ONE_ROBOT = re.compile(r"^(?:hey\s+|ok\s+|okay\s+)?(?:black|orange|samurai|shogun)\b")  # "Shogun, finish": an order


_QUIT = re.compile(r"(?:quit|exit|bye|goodbye|q)[.!]*")


def is_quit(utterance: str) -> bool:
    """Whether the operator leaves the chat ("quit", "exit", "bye"), as a REPL's user would type."""
    return _QUIT.fullmatch(" ".join(utterance.strip().lower().split())) is not None


def route(utterance: str) -> Route:
    """"question" for questions about the match, "command" for orders (new trees: the match starts
    or continues), "end" for ending the match ("end the match", "finish", "play it out")."""
    text = " ".join(utterance.strip().lower().split())
    if not text:
        return "question"
    to_one_robot = _TO_ONE_ROBOT.match(text) is not None
    text = _VOCATIVE.sub("", text)
    if text.endswith("?"):
        return "question"
    if not to_one_robot and _END_OF_MATCH.fullmatch(_POLITE.sub("", text, count=1).rstrip(" .!")):
        return "end"
    polite = _POLITE.match(text)
    rest = text[polite.end():] if polite else text
    first = rest.split()[0] if rest.split() else ""
    if rest is not text and first in _ASKING_VERBS:  # "could you tell me the score"
        return "question"
    if first in _QUESTION_WORDS or first in _ASKING_VERBS:
        return "question"
    if rest is text and first in _AUX:  # "is orange shogun at home" (not "could you ...")
        return "question"
    if _DO_SUBJECTS.match(rest):
        return "question"
    return "command"


@dataclass
class ChatSession:
    """The dialogue's state. ``records`` is the current match's records (a ListSink's list grows live,
    also while a command continues the match); a command handler that starts a new match replaces
    ``records`` and ``sink``."""

    records: Sequence[Record]
    sink: EventSink | None = None
    command_handler: Callable[[str], str] | None = None
    end_handler: Callable[[str], str] | None = None  # "end the match": plays the rest out or stops it
    answerer: Answerer | None = None  # None: the typed answerer (as `ask`); else a reader of the closed list
    adapter_hash: str = ""
    next_question_id: int = 1
    transcript: list[tuple[str, str]] = field(default_factory=list)  # (utterance, reply)


def _now_ns(records: Sequence[Record]) -> int:
    return max((r.log_time_ns for r in records), default=0)


def _answer_typed(session: ChatSession, question: str) -> str:
    # The same path as `ask`: the question read into a typed query over the match's timeline so far.
    now_ns = _now_ns(session.records)
    records = list(session.records)  # a snapshot: the fold must not see the QuestionAsked it causes
    tl = fold_timeline(records)
    out = reply(question, tl, recorded_word="the match is at")
    at_s = out.query.at_s if out.query is not None else None
    at_ns = now_ns if at_s is None else min(int(round(at_s * NS_PER_S)), now_ns)
    qid = session.next_question_id
    session.next_question_id += 1
    robot = out.query.subject if out.query is not None and out.query.subject in OUR_ROBOTS else None
    what = out.query.text() if out.query is not None else f"declined: {out.declined}"
    if session.sink is not None:
        session.sink.write(QuestionAsked(t_ns=now_ns, question_id=qid, text=question, robot=robot, at_ns=at_ns))
        session.sink.write(AnswerGiven(t_ns=now_ns, question_id=qid, text=out.text, adapter=TYPED, adapter_hash="",
                                       context_hash=context_hash(what)))
    return f"[question] {out.text}"


def _answer(session: ChatSession, question: str) -> str:
    if session.answerer is None:
        return _answer_typed(session, question)
    fn = session.answerer
    name = answerer_name(fn)
    query, robot, at_s = read_question(question, answerer=fn)
    now_ns = _now_ns(session.records)
    query, at_s, note = past_the_record(query, at_s, now_ns, "the match is at")  # "at 40 s", paused at 29 s
    at_ns = now_ns if at_s is None else min(int(round(at_s * NS_PER_S)), now_ns)
    records = list(session.records)  # a snapshot: the fold must not see the QuestionAsked it causes
    ctx = build_context(records, robot, at_ns).to_xml()
    qid = session.next_question_id
    session.next_question_id += 1
    if session.sink is not None:
        session.sink.write(QuestionAsked(t_ns=now_ns, question_id=qid, text=question, robot=robot, at_ns=at_ns))
    answer = note + answer_read(fn, query, ctx, question)
    if session.sink is not None:
        session.sink.write(AnswerGiven(t_ns=now_ns, question_id=qid, text=answer, adapter=name,
                                       adapter_hash=(getattr(fn, "adapter_hash", "") or session.adapter_hash)
                                       if name != REFERENCE_ADAPTER else "",
                                       context_hash=context_hash(ctx)))
    label = " (reference answerer)" if name == REFERENCE_ADAPTER else ""
    return f"[question]{label} {answer}"


def chat(input_lines: Iterable[str], session: ChatSession) -> list[str]:
    """One reply per non-empty line, each starting with the path it took."""
    replies: list[str] = []
    for line in input_lines:
        utterance = line.strip()
        if not utterance:
            continue
        path = route(utterance)
        if path == "command":
            if session.command_handler is None:
                reply = "[command] no command handler in this session: the command was not run."
            else:
                reply = f"[command] {session.command_handler(utterance)}"
        elif path == "end":
            if session.end_handler is None:
                reply = "[command] no match to end in this session."
            else:
                reply = f"[command] {session.end_handler(utterance)}"
        else:
            reply = _answer(session, utterance)
        session.transcript.append((utterance, reply))
        replies.append(reply)
    return replies
