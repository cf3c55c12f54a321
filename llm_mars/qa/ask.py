"""Ask a question about a recorded match: read the log, answer from what it holds.

``ask(log_path, question)`` reads the question into a typed query (reading.py), folds the log's
events into a timeline (timeline.py) and executes the query over it (queries.py): the default, the
"typed" answerer, which declines what no log answers. With an ``answerer`` given, the closed list
of context queries is used instead: it infers the robot and the time from the question
("why did Orange Shogun stop at 40 s?" -> orange_shogun, 40 s) unless given,
reads only the topics the context needs, folds them up to that time and hands
(context, question) to the answerer. An answerer reads the question into a
query and answers it from the context's facts (reference.QueryAnswerer): the
LM's qa adapter reads it when one is installed, else the keyword parser of the
reference answerer, labelled as such in the result. A log whose writer never finished is read as far as it goes and the
answer says so.
"""
from __future__ import annotations

import hashlib
import math
import os
from pathlib import Path
from dataclasses import dataclass, replace
from typing import Callable

from ..log.errors import NotALogError
from ..log.reader import LogReader
from ..log.record import Record
from ..msgs.base import NS_PER_S, OUR_ROBOTS, ROBOTS
from ..msgs.bt import NodeTransitioned, TreeGenerated
from ..msgs.foxglove import PoseEstimated
from ..msgs.perception import CameraDetections
from ..msgs.run import MatchEnded, RunStarted, ScoreChanged
from ..msgs.sensors import WheelOdometry
from ..msgs.world import ActionOutcome, CollisionDetected, ElementChanged
from .answer import TYPED, reply
from .context import PoseThinner, build_context
from .queries import NEEDS_POSES, OPPONENTS, members
from .reading import read_question as read_typed
from .timeline import fold_timeline, timeline_topics
from .questions import Query, QuestionError, parse_question
from .read_ahead import ReadAhead
from .facts import QAContext
from .reference import REFERENCE, QueryAnswerer, answer_query

Answerer = Callable[[str, str], str]
WHY_SLACK_NS = NS_PER_S  # "why did it stop at 40 s": the failure is logged up to a tick or so later


@dataclass(frozen=True)
class AskResult:
    answer: str
    context: str
    robot: str | None
    at_s: float | None  # the match time asked about (None: the end of the log)
    recovered: bool  # the log was not finished (a crash); the answer says so
    kind: str | None  # the question kind read from the question (None: not recognised)
    answerer: str  # "qa" (the LM adapter) or "reference" (the deterministic reference answerer)
    context_hash: str  # sha256 of the context text, first 16 hex digits (AnswerGiven.context_hash)
    query: str | None = None  # what was answered, in the query language (typed answerer)
    declined: str | None = None  # why the question was not answered (typed answerer)


def context_topics(available: set[str]) -> list[str]:
    """The topics a QA context is folded from; odometry only where a robot has no pose estimate."""
    fixed = [RunStarted.TOPIC, MatchEnded.TOPIC, ScoreChanged.TOPIC, ElementChanged.TOPIC, CameraDetections.TOPIC]
    per_robot = [TreeGenerated.TOPIC, NodeTransitioned.TOPIC, ActionOutcome.TOPIC, CollisionDetected.TOPIC]
    topics = fixed + [t.format(robot=r) for t in per_robot for r in ROBOTS]
    for r in OUR_ROBOTS:
        pose = PoseEstimated.TOPIC.format(robot=r)
        topics.append(pose if pose in available else WheelOdometry.TOPIC.format(robot=r))
    return [t for t in topics if t in available]


def log_topics(reader: LogReader) -> set[str]:
    """Topics of a log from its summary (no message is read), or from the scan of a recovered log."""
    if reader.recovered or reader.summary is None:
        return set(reader.topics())
    return {c.topic for c in reader.summary.channels.values()}


_DEFAULT_ANSWERER: QueryAnswerer | None = None


def default_answerer() -> QueryAnswerer:
    """The shipped qa adapter when there is one, else the reference answerer.

    The adapter runs from its ONNX export when that matches the shipped folders (no torch: a fresh
    ``llm-mars ask`` answers in well under a second), else on torch with the whole model."""
    global _DEFAULT_ANSWERER
    if _DEFAULT_ANSWERER is None:
        # The model is a runtime choice of the answerer, not a dependency of qa: imported on first use.
        from ..llm import default_model_available, default_model_dir

        try:
            if not default_model_available():
                # No shipped weights: say so without importing torch and transformers (~5 s per `ask`).
                raise FileNotFoundError("no shipped model")
            _DEFAULT_ANSWERER = _onnx_answerer(default_model_dir()) or _torch_answerer()
        except (ImportError, FileNotFoundError, OSError, ValueError):
            _DEFAULT_ANSWERER = REFERENCE
    return _DEFAULT_ANSWERER


def _onnx_answerer(root: Path) -> QueryAnswerer | None:
    from ..llm.onnx_qa import shipped_reader

    found = shipped_reader(root)
    return None if found is None else QueryAnswerer("qa", found[0], found[1])


def _torch_answerer() -> QueryAnswerer:
    from ..llm.generate import load_default_model

    model = load_default_model()
    if "qa" not in getattr(model, "adapters", {}):
        raise FileNotFoundError("the shipped model has no qa adapter")
    return model.qa_answerer()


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


def _check_args(question: str, robot: str | None, at_s: float | None) -> None:
    if not isinstance(question, str) or not question.strip():
        raise ValueError("ask: empty question")
    if robot is not None and robot not in OUR_ROBOTS:
        raise ValueError(f"ask: robot must be one of {', '.join(OUR_ROBOTS)}, got {robot!r}")
    if at_s is not None and not (math.isfinite(at_s) and at_s >= 0):
        raise ValueError(f"ask: the time asked about must be a number of seconds >= 0, got {at_s}")


def log_note(reader: LogReader, last_ns: int, at_ns: int | None = None) -> str:
    """What an answer says first about a log that is not one whole finished match; ``at_ns``: the time the
    question is about (None: the whole match, up to its end), which a gap in the log may precede."""
    gaps = gap_note(reader, at_ns)
    if reader.being_written:
        return f"(The match is still being recorded: its facts so far end at {last_ns / NS_PER_S:.1f} s.) " + gaps
    if reader.recovered:
        return (f"(Based on a recovered log: the match log was cut off, its facts end at "
                f"{last_ns / NS_PER_S:.1f} s.) " + gaps)
    complete = reader.complete_until_ns()
    if complete is not None:  # the file `log recover` made of a cut one
        return (f"(This log was recovered from a cut file: every topic is complete up to "
                f"{complete / NS_PER_S:.1f} s, and nothing after {last_ns / NS_PER_S:.1f} s was kept.) " + gaps)
    return gaps


def gap_note(reader: LogReader, at_ns: int | None) -> str:
    """The caveat of an answer about a time in or after a gap of the log (what `log recover` skipped):
    the events of that stretch are not in the log, so the answer cannot count them. "" when there is
    none, or every gap is after the time asked about."""
    gaps = [g for g in reader.gaps() if at_ns is None or g.start_ns <= at_ns]
    if not gaps:
        return ""
    spans = ", ".join(f"{g.start_ns / NS_PER_S:.3f}-{g.end_ns / NS_PER_S:.3f} s" for g in gaps)
    topics = len({t for g in gaps for t in g.topics})
    counts = [g.messages for g in gaps]
    lost = f"{sum(counts)} messages" if None not in counts else "messages"  # type: ignore[arg-type]
    inside = at_ns is not None and any(g.start_ns <= at_ns <= g.end_ns for g in gaps)
    when = ("the time asked about falls in it, so the answer is from what was logged before it"
            if inside else "what happened then is not in it, and the answer cannot take it into account")
    return (f"(Part of this match is missing from the log: {spans}, {lost} on {topics} topics, lost with a "
            f"damaged chunk; {when}.) ")


def ask_typed(log_path: str | os.PathLike[str], question: str, robot: str | None = None,
              at_s: float | None = None) -> AskResult:
    """Answer with the typed reader: the question read into a query, executed over the log's timeline."""
    _check_args(question, robot, at_s)
    reading = read_typed(question)
    q0 = reading.query
    poses: tuple[str, ...] = ()
    if q0 is not None and q0.kind in NEEDS_POSES:
        poses = members(robot or q0.subject) + (OPPONENTS if q0.kind == "closest_opponent" else ())
    reader = LogReader(log_path)
    records = reader.records(topics=timeline_topics(log_topics(reader), poses=poses))
    if not any(isinstance(r.event, RunStarted) for r in records):
        raise NotALogError(str(log_path), f"no RunStarted on {RunStarted.TOPIC}: not the log of an LLM-MARS match")
    tl = fold_timeline(records)
    if reader.recovered:
        tl.ended_ns = None  # a cut log's match did not end where it stops: its facts do
    out = reply(question, tl, robot, at_s, "the match log ends at")
    q = out.query
    asked_s = q.at_s if q is not None and q.at_s is not None else at_s
    text = log_note(reader, tl.last_ns, None if asked_s is None else int(round(asked_s * NS_PER_S))) + out.text
    where = q.text() if q is not None else f"declined: {out.declined}"
    return AskResult(text, where, (q.subject if q is not None and q.subject in OUR_ROBOTS else None),
                     q.at_s if q is not None else None, reader.recovered, q.measure if q is not None else None,
                     TYPED, context_hash(where), q.text() if q is not None else None, out.declined)


def ask(log_path: str | os.PathLike[str], question: str, robot: str | None = None, at_s: float | None = None,
        answerer: Answerer | None = None, read_ahead: ReadAhead | None = None) -> AskResult:
    """Answer a question about the match in a log (see module doc). ``read_ahead``: the shipped model
    reading this question in a child process (the CLI's, read_ahead.py), collected once the log is read."""
    if answerer is None and read_ahead is None:
        return ask_typed(log_path, question, robot, at_s)
    _check_args(question, robot, at_s)
    reader = LogReader(log_path)
    topics = context_topics(log_topics(reader))
    everything: list[Record] | None = None
    if answerer is None and read_ahead is not None:
        # The child reads the question meanwhile; the question's time cuts what was read after.
        everything = reader.records(topics=topics, keep=PoseThinner())
        fn: Answerer = read_ahead.answerer() or default_answerer()
    else:
        fn = answerer if answerer is not None else default_answerer()
    query, robot, at_s = read_question(question, robot, at_s, fn)
    if query is not None and query.kind == "compare":
        robot = None
    at_ns = None if at_s is None else int(round(at_s * NS_PER_S))
    asked_ns = at_ns  # the time the question names (a gap's caveat is about it, not the slack below)
    if at_ns is not None and query is not None and query.kind == "why_failed":
        at_ns += WHY_SLACK_NS
    end_ns = None if at_ns is None else at_ns + 1
    if everything is None:
        records: list[Record] = reader.records(topics=topics, end_ns=end_ns, keep=PoseThinner())
    else:
        records = [r for r in everything if end_ns is None or r.log_time_ns < end_ns]
    if not any(isinstance(r.event, RunStarted) for r in records):
        # A foreign MCAP file (or one with its start cut off) has no match to answer about: say so
        # rather than answer "0 points" from an empty context.
        raise NotALogError(str(log_path), f"no RunStarted on {RunStarted.TOPIC}: not the log of an LLM-MARS match")
    last_ns = reader.last_log_time_ns() or 0
    query, at_s, note = past_the_record(query, at_s, last_ns, "the match log ends at")
    if note:
        at_ns = last_ns
    if reader.recovered:
        note = ""  # a cut log's own note (below) says where its facts end
    ctx = build_context(records, robot, at_ns).to_xml()
    name = answerer_name(fn)
    answer = note + answer_read(fn, query, ctx, question)
    answer = gap_note(reader, asked_ns) + answer
    if reader.recovered:
        last_s = last_ns / NS_PER_S
        answer = (f"(Based on a recovered log: the match log was cut off, its facts end at {last_s:.1f} s.) "
                  + answer)
    return AskResult(answer, ctx, robot, at_s, reader.recovered, query.kind if query else None, name,
                     context_hash(ctx))
