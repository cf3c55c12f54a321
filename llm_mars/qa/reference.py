"""Answering as a query over the context's facts, and the REFERENCE answerer (no model).

An answerer reads a question into a Query (kind, subject, robot, time, param)
and answers with that query's truth over the context (grader.truth): its
canonical sentence, which states only facts of the context. What differs is the
reader: the reference answerer reads questions with the keyword parser
(questions.parse_question); the LM's answerer with its qa adapter
(llm.generate.TreeGenerator.read_query, query_text.py). Tests use the
reference, and ``ask`` falls back to it (labelled as such) when no qa adapter
is installed.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from .facts import ContextFormatError, QAContext
from .grader import truth
from .questions import Query, QuestionError, parse_question

REFERENCE_ADAPTER = "reference"  # the adapter name AnswerGiven records for this answerer


def answer_query(query: Query, context: QAContext | str) -> str:
    """The truth of a query over a context, as a sentence; a sentence saying why when it has none."""
    try:
        ctx = context if isinstance(context, QAContext) else QAContext.from_xml(context)
        return truth(query, ctx).sentence
    except (QuestionError, ContextFormatError) as e:
        return f"I cannot answer that: {e}."


@dataclass(frozen=True)
class QueryAnswerer:
    """``answerer(context, question) -> answer``: read the question with ``reader``, answer from the facts.

    ``name`` is what AnswerGiven records as the adapter ("reference", "qa"), ``adapter_hash`` its hash."""

    name: str
    reader: Callable[[str], Query]
    adapter_hash: str = ""

    def read(self, question: str) -> Query | None:
        """The query a question asks, or None when the reader cannot tell."""
        try:
            return self.reader(question)
        except QuestionError:
            return None

    def __call__(self, context: QAContext | str, question: str) -> str:
        try:
            query = self.reader(question)
        except QuestionError as e:
            return f"I cannot answer that: {e}."
        return answer_query(query, context)


REFERENCE = QueryAnswerer(REFERENCE_ADAPTER, parse_question)


# ``answer_from_facts(context, question)``: the reference answer, a sentence saying why when the question or
# the context cannot be read. The reference answerer itself, so that it has the reader every query answerer
# has (``ask`` and ``chat`` read the question once and answer that query).
answer_from_facts = REFERENCE
