"""A question about a match, answered from its timeline, or declined with what can be asked instead.

``reply(question, timeline)`` reads the question (reading.py), checks that the time it asks about
was recorded, executes the query (queries.py) and returns the sentence with the query it answered.
A declined question states no fact of the match: it says why, and offers questions that can be
answered. This is the default answerer of ``ask`` and ``chat`` ("typed"); the qa adapter and the
keyword reader of the closed query list stay selectable (``--answerer qa|reference``).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from ..msgs.base import NS_PER_S
from ..names import OPPONENTS
from .queries import Query, QueryError, execute
from .reading import SUGGESTIONS, read_question
from .timeline import Timeline

MATCH_DURATION_S = 100.0  # Eurobot: a question past it asks about no match
TYPED = "typed"  # the answerer's name in AnswerGiven and --answerer
DECLINE = "I can't answer that"  # every declined answer starts so (the graders read it)


@dataclass(frozen=True)
class Reply:
    text: str
    query: Query | None
    declined: str | None = None  # the reason (None: answered)
    value: object = None
    normalized: str = ""


def declined(reason: str, normalized: str = "") -> Reply:
    offer = " ".join(f'"{s}"' for s in SUGGESTIONS[:3])
    return Reply(f"{DECLINE}: {reason}. You can ask, for example: {offer}", None, reason, None, normalized)


def reply(question: str, tl: Timeline, robot: str | None = None, at_s: float | None = None,
          recorded_word: str = "the match log ends at") -> Reply:
    """The answer to a question (robot and at_s, when given, override what the question names)."""
    if not isinstance(question, str) or not question.strip():
        return declined("the question is empty")
    reading = read_question(question)
    if reading.query is None:
        return declined(reading.declined or "I could not read it", reading.normalized)
    q = reading.query
    if robot is not None and q.subject not in ("opponents",) + OPPONENTS:
        q = replace(q, subject=robot)
    if at_s is not None:
        q = replace(q, at_s=at_s)
    end_s = tl.end_ns / NS_PER_S
    note = ""
    if q.at_s is not None and q.at_s > end_s + 0.05:
        if tl.final is None or q.at_s > MATCH_DURATION_S:
            # Nothing was recorded then: a cut or live log stops there, and no match lasts that long.
            return declined(f"{recorded_word} {end_s:.1f} s, before {q.at_s:.1f} s: nothing was recorded then",
                            reading.normalized)
        # The match ended early (every tree done): after its end, nothing changes.
        note = f"(The match ended at {end_s:.1f} s, before {q.at_s:.1f} s: as it ended.) "
    try:
        ans = execute(q, tl)
    except QueryError as e:
        return declined(str(e), reading.normalized)
    echo = ""
    if reading.spelling:  # a guess at the words: say which, so a wrong guess shows
        echo = " (I read " + ", ".join(f'"{w}" as "{c}"' for w, c in reading.spelling[:3]) + ".)"
    return Reply(note + ans.text + echo, q, None, ans.value, reading.normalized)
