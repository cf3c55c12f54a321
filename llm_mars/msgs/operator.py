"""The operator's side of the dialogue: commands, questions, answers."""
from __future__ import annotations

from typing import Any

from .base import SimEvent


class CommandReceived(SimEvent):
    TOPIC = "/operator/command"
    SCHEMA = "llm_mars.CommandReceived"
    command_id: int
    text: str
    benchmark_item: dict[str, Any] | None = None  # the eval item this command came from, if any


class QuestionAsked(SimEvent):
    TOPIC = "/operator/question"
    SCHEMA = "llm_mars.QuestionAsked"
    question_id: int
    text: str
    robot: str | None = None  # None: the team
    at_ns: int  # the moment of the match the question is about


class AnswerGiven(SimEvent):
    TOPIC = "/operator/answer"
    SCHEMA = "llm_mars.AnswerGiven"
    question_id: int
    text: str
    adapter: str
    adapter_hash: str
    context_hash: str
