"""An answerer over a QA context: what it is, how it reads a question and what it answers.

An answerer reads the question into a query and answers it from the context's facts
(reference.QueryAnswerer): the LM's qa adapter when one is installed, else the keyword parser
of the reference answerer. Every place that answers shares these steps: a question asked of a
log (app/ask.py), the chat over a live match (chat.py), the QA evaluation (app/qa_eval.py).
"""
from __future__ import annotations

import hashlib
from dataclasses import replace
from typing import Callable

from ..msgs.base import NS_PER_S
from .facts import QAContext
from .questions import Query, QuestionError, parse_question
from .reference import answer_query

Answerer = Callable[[str, str], str]


def answerer_name(answerer: Answerer) -> str:
    """The adapter name AnswerGiven records for an answerer ("reference", "qa", ...)."""
    return str(getattr(answerer, "name", None) or getattr(answerer, "adapter_name", "qa"))


def context_hash(context: str) -> str:
    return hashlib.sha256(context.encode()).hexdigest()[:16]


def read_question(question: str, robot: str | None = None, at_s: float | None = None,
                  answerer: Answerer | None = None) -> tuple[Query | None, str | None, float | None]:
    """The query (None when unreadable) and the robot and time to build the context for.

    The answerer's own reader tells the query (a comparison or the score is about the team);
    an answerer without one is read with the keyword parser."""
    read = getattr(answerer, "read", None)
    if read is not None:
        query: Query | None = read(question)
    else:
        try:
            query = parse_question(question)
        except QuestionError:
            query = None
    if robot is None and query is not None and query.kind != "compare":
        robot = query.robot
    if at_s is None and query is not None:
        at_s = query.at_s
    return query, robot, at_s


def answer_read(answerer: Answerer, query: Query | None, context: QAContext | str, question: str) -> str:
    """The answer to a question whose query ``read_question`` already read: an answerer with its own
    reader is not run a second time (for the qa adapter that is a second pass of the model)."""
    if query is not None and hasattr(answerer, "read"):
        return answer_query(query, context)
    return answerer(context if isinstance(context, str) else context.to_xml(), question)


def past_the_record(query: Query | None, at_s: float | None, last_ns: int,
                    nothing_after: str) -> tuple[Query | None, float | None, str]:
    """A question about a time after the last record is answered at that record's time, and says so:
    "at 140 s" in a 100 s match must not read as if something had been seen at 140 s. ``nothing_after``
    says why nothing is there ("the match log ends at", "the match is at"); returns the query and time to answer
    and the note to put before the answer ("" when the time was recorded)."""
    if at_s is None or at_s * NS_PER_S <= last_ns:
        return query, at_s, ""
    last_s = last_ns / NS_PER_S
    note = (f"({nothing_after[:1].upper()}{nothing_after[1:]} {last_s:.1f} s, before {at_s:.1f} s: "
            "this is the latest there is.) ")
    if query is not None and query.at_s is not None:
        query = replace(query, at_s=last_s)
    return query, last_s, note
