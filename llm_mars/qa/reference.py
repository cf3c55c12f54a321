"""The REFERENCE answerer: a deterministic reading of a context's facts, no model.

``answer_from_facts(context, question)`` parses the question (questions.py),
computes the true answer (grader.truth) and returns its canonical sentence,
the same sentence the QA dataset trains the model to say. Tests use it, and
``ask`` falls back to it (labelled as such) when no trained qa adapter is there.
"""
from __future__ import annotations

from .facts import ContextFormatError, QAContext
from .grader import truth
from .questions import QuestionError, parse_question

REFERENCE_ADAPTER = "reference"  # the adapter name AnswerGiven records for this answerer


def answer_from_facts(context: QAContext | str, question: str) -> str:
    """The reference answer; a sentence saying why when the question or the context cannot be read."""
    try:
        ctx = context if isinstance(context, QAContext) else QAContext.from_xml(context)
        return truth(parse_question(question), ctx).sentence
    except (QuestionError, ContextFormatError) as e:
        return f"I cannot answer that: {e}."
