"""Question kinds, and reading a free-text question into one: kind, subject, robot, time.

Kinds (what an operator asks about a match):
  count      how many of something (cherries held, cakes placed, collisions ...)
  state      yes/no or status facts (at base, funny action, tree status, announced estimate),
             and what stands on one of our plates (param: the plate's number)
  location   where a robot is (ours: estimated pose; opponents: where last seen)
  why_failed why an action failed (the failure's reason and time)
  doing      what a robot is doing now, or was doing at a time
  score      the score so far, a part of it, or the opponents' score
  next       what comes next in a robot's tree
  compare    which of our robots did more of something
The parser is a keyword reader, good for the dataset's paraphrase families and
plain operator questions; the dataset tests check it reads every template back.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from ..names import OUR_ROBOTS
from .vocab import robots_in

KINDS: tuple[str, ...] = ("count", "state", "location", "why_failed", "doing", "score", "next", "compare")
COUNT_SUBJECTS: tuple[str, ...] = (
    "cherries_held", "layers_held", "color_layers", "sorted_cakes", "unsorted_cakes", "cherries_collected",
    "cherries_in_basket", "cakes_stolen", "collisions", "failures", "cakes_placed",
)
STATE_SUBJECTS: tuple[str, ...] = ("at_base", "funny_action", "tree_status", "estimate", "plate")
PLATE_NUMBERS: tuple[str, ...] = ("1", "2", "3", "4", "5")  # our plates, as trees and operators name them
SCORE_SUBJECTS: tuple[str, ...] = ("total", "part", "opponent")
COMPARE_SUBJECTS: tuple[str, ...] = (
    "cherries_collected", "sorted_cakes", "cakes_placed", "collisions", "cherries_held", "layers_held",
)
SCORE_PARTS: tuple[str, ...] = ("cake_layers", "legendary", "cake_cherries", "basket", "end_zone", "funny_action")


class QuestionError(ValueError):
    """A question whose kind or subject could not be read; says what was missing."""


@dataclass(frozen=True)
class Query:
    """What a question asks: kind, subject, about whom (None: the team), at what match time, a parameter
    (a colour for color_layers, a score part for score/part, an opponent's name for location, a plate's
    number for state/plate)."""

    kind: str
    subject: str
    robot: str | None = None
    at_s: float | None = None
    param: str | None = None


_TIME_RES = (
    re.compile(r"\b(?:at|around|by|after)\s+(?:t\s*=\s*)?(\d+(?:\.\d+)?)\s*(?:s|sec|secs|seconds?)\b"),
    re.compile(r"\bt\s*=\s*(\d+(?:\.\d+)?)"),
    re.compile(r"\b(\d+(?:\.\d+)?)\s*(?:s|sec|secs|seconds?)\s+(?:in|into)\b"),
    re.compile(r"\b(?:at\s+)?second\s+(\d+(?:\.\d+)?)\b"),
)
_COLOR_RE = re.compile(r"\b(brown|yellow|pink)\b")

_WHY = re.compile(r"\bwhy\b|\bwhat went wrong\b|\breason\b|\bwhat made\b|\bcause\b")
_NEXT = re.compile(r"\bnext\b|\bafter (?:that|this|the current)\b|\bcoming up\b|\bplanned\b|\bafterwards\b")
_WHERE = re.compile(r"\bwhere\b|\blocation\b|\bposition\b|\bwhereabouts\b|\blast seen\b")
_ESTIMATE = re.compile(r"\bestimat\w*|\bannounc\w*|\bpredict\w*|\bguess\w*")
_SCORE = re.compile(r"\bscore\w*\b|\bpoints?\b")
_DOING = re.compile(r"\bdoing\b|\bup to\b|\bbusy with\b|\bworking on\b|\bcurrent (?:task|action)\b|"
                    r"\bwhat action\b|\bwhat did .{0,20}\bdo\b|\bwhat was .{0,20}\bdoing\b|\bactivity\b")
_BASE = re.compile(r"\bhome\b|\bbase\b|\bend zone\b")
_FUNNY = re.compile(r"\bfunny\b|\bdisguise")
_TREE = re.compile(r"\btree\b|\bplan\b|\bmission\b|\bprogram\b")
_COUNT = re.compile(r"\bhow many\b|\bnumber of\b|\bcount\b|\bhow often\b|\btimes\b")
# "plate 3", "plate #3", "plate_3"; not an opponent's plate (the context has facts about ours only).
_PLATE = re.compile(r"(?<!opponent )(?<!their )(?<!opponent's )(?<!opponents' )\bplate\s*#?\s*([1-5])\b")
_MORE = re.compile(r"\bmore\b|\bmost\b|\bfewer\b|\bless\b|\bbetter\b|\bhigher\b|\bahead\b")


def at_time(text: str) -> float | None:
    """The match time a question is about ("at 40 s", "t=12.5", "40 seconds in"), or None: now."""
    low = text.lower()
    for pattern in _TIME_RES:
        m = pattern.search(low)
        if m:
            return float(m.group(1))
    return None


def _count_subject(low: str) -> tuple[str, str | None] | None:
    color = _COLOR_RE.search(low)
    if re.search(r"\bcollision\w*|\bbump\w*|\bcrash\w*|\bcollid\w*|\bhit\b", low):
        return "collisions", None
    if re.search(r"\bfail\w*", low):
        return "failures", None
    if re.search(r"\bsteal\w*|\bstole\w*|\bstolen\b", low) or re.search(  # or taking from them
            r"\b(?:take|took|taken|grab\w*|snatch\w*)\b.{0,30}\b(?:opponent\w*|their|other team|enemy)\b",
            low):
        return "cakes_stolen", None
    if re.search(r"\blayers?\b", low):  # before cakes: "cake layers" are layers
        return ("color_layers", color.group(1)) if color else ("layers_held", None)
    if re.search(r"\bcakes?\b", low):
        if re.search(r"\bunsorted\b|\bnon-legendary\b|\bnot legendary\b|n't legendary\b|\bordinary\b|"
                     r"\bplain\b|\bmixed\b", low):
            return "unsorted_cakes", None
        if re.search(r"\bsorted\b|\blegendary\b|\brecipe\b", low):
            return "sorted_cakes", None
        return "cakes_placed", None
    if re.search(r"\bcherr\w*", low):
        if re.search(r"\bbasket\b", low):
            return "cherries_in_basket", None
        if re.search(r"\bcollect\w*|\bgather\w*|\bpick\w*|\bpicked\b|\bharvest\w*", low):
            return "cherries_collected", None
        return "cherries_held", None
    return None


def _normal(text: str) -> str:
    return " ".join(text.lower().replace("_", " ").split())


def who_and_when(text: str) -> tuple[str | None, float | None]:
    """The one robot of ours a question names (None: none or both) and the match time it names (None: now)."""
    low = _normal(text)
    ours = [r for r in dict.fromkeys(robots_in(low)) if r in OUR_ROBOTS]
    return (ours[0] if len(ours) == 1 else None), at_time(low)


def parse_question(text: str) -> Query:
    """Read a question's kind, subject, robot and time; raises QuestionError when it says too little."""
    low = _normal(text)
    named = robots_in(low)
    ours = [r for r in dict.fromkeys(named) if r in OUR_ROBOTS]
    opponents = [r for r in dict.fromkeys(named) if r not in OUR_ROBOTS]
    robot, at_s = who_and_when(low)
    if _WHY.search(low):
        return Query("why_failed", "last_failure", robot, at_s)
    if len(ours) == 2 or (re.search(r"\bwho\b|\bwhich (?:robot|one)\b", low) and _MORE.search(low)):
        subject = _count_subject(low)
        if subject is None or subject[0] not in COMPARE_SUBJECTS:
            raise QuestionError(f"a comparison of what? {text!r} names no count both robots have "
                                f"({', '.join(COMPARE_SUBJECTS)})")
        return Query("compare", subject[0], None, at_s)
    if _NEXT.search(low):
        return Query("next", "next_action", robot, at_s)
    if _WHERE.search(low):
        if opponents:
            return Query("location", "opponent", None, at_s, opponents[0])
        return Query("location", "robot", robot, at_s)
    if _ESTIMATE.search(low):
        return Query("state", "estimate", robot, at_s)
    plate = _PLATE.search(low)
    if plate and not _SCORE.search(low):  # "What is on plate 3?", "What did the samurai put on plate 1?"
        return Query("state", "plate", robot, at_s, plate.group(1))
    if _SCORE.search(low):
        if re.search(r"\bopponent\w*|\btheir\b|\bother team\b|\benemy\b|\bthey\b", low):
            return Query("score", "opponent", None, at_s)
        part = _score_part(low)
        return Query("score", "part", None, at_s, part) if part else Query("score", "total", None, at_s)
    if _DOING.search(low):
        return Query("doing", "now", robot, at_s)
    if _COUNT.search(low):
        subject = _count_subject(low)
        if subject is None:
            raise QuestionError(f"how many of what? {text!r} names nothing countable "
                                f"({', '.join(COUNT_SUBJECTS)})")
        return Query("count", subject[0], robot, at_s, subject[1])
    if _FUNNY.search(low):
        return Query("state", "funny_action", robot, at_s)
    if _BASE.search(low):
        return Query("state", "at_base", robot, at_s)
    if _TREE.search(low) or re.search(r"\bfinish\w*|\bdone\b|\bsucceed\w*|\bstatus\b|\bstill running\b", low):
        return Query("state", "tree_status", robot, at_s)
    subject = _count_subject(low)
    if subject is not None:
        return Query("count", subject[0], robot, at_s, subject[1])
    raise QuestionError(f"cannot tell what {text!r} asks; ask about counts, states, locations, failures, "
                        f"what a robot is doing or does next, the score, or compare the robots")


def _score_part(low: str) -> str | None:
    if re.search(r"\bfunny\b|\bdisguise", low):
        return "funny_action"
    if re.search(r"\bbasket\b", low):
        return "basket"
    if re.search(r"\blegendary\b|\brecipe\b", low):
        return "legendary"
    if re.search(r"\bcherr\w* on\b|\bcake cherr\w*", low):
        return "cake_cherries"
    if re.search(r"\bend zone\b|\bhome\b|\bbase\b", low):
        return "end_zone"
    if re.search(r"\blayers?\b|\bcakes?\b", low):
        return "cake_layers"
    return None
