"""Ask a question about a recorded match: read the log, answer from what it holds.

``ask(log_path, question)`` reads the question into a typed query (qa/reading.py), folds the log's
events into a timeline (qa/timeline.py) and executes the query over it (qa/queries.py): the default,
the "typed" answerer, which declines what no log answers. With an ``answerer`` given, the closed list
of context queries is used instead: it infers the robot and the time from the question
("why did Orange Shogun stop at 40 s?" -> orange_shogun, 40 s) unless given,
reads only the topics the context needs, folds them up to that time and hands
(context, question) to the answerer. An answerer reads the question into a
query and answers it from the context's facts (qa/answering.py): the
LM's qa adapter reads it when one is installed (``default_answerer``), else the keyword parser of the
reference answerer, labelled as such in the result. A log whose writer never finished is read as far as it goes and the
answer says so.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

from ..log.errors import NotALogError
from ..log.reader import LogReader
from ..msgs.base import NS_PER_S, OUR_ROBOTS
from ..msgs.run import RunStarted
from ..qa.answer import TYPED, reply
from ..qa.answering import Answerer, answer_read, answerer_name, context_hash, past_the_record, read_question
from ..qa.context import PoseThinner, build_context, context_topics
from ..qa.queries import NEEDS_POSES, OPPONENTS, members
from ..qa.reading import read_question as read_typed
from ..qa.reference import REFERENCE, QueryAnswerer
from ..qa.timeline import fold_timeline, timeline_topics
from ..record import Record
from .read_ahead import ReadAhead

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
        # Imported on first use: the typed and the reference answerers run without the model's code.
        from ..llm import default_model_available, default_model_dir

        try:
            if not default_model_available():
                # No shipped weights: say so without importing torch and transformers (seconds of every `ask`).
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
