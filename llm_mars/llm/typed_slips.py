"""Words typed in a hurry that the spelling pass would misread, read before it.

An operator who does not reread types "off opp plate5" (a number run into its noun), "the sth support" (a
compass point cut short: "sth" is "something" elsewhere), "os: 1st go to wp 2" (an ordinal said alone, not a
number), "wat time is it" ("what" by ear, where a question goes on; "wat 5s" is a wait), "a 3 tieer cake" (a
tier the spelling pass would make "their"), "and then... wat was i saying" (the thread found again), "half a
minute", "a couple of cherries" (amounts in words that are no number words). Each rewrite is recorded as
(before, after); pure and deterministic.
"""
from __future__ import annotations

import re

from rapidfuzz.distance import OSA

from .edits import recorded
from .robot_words import ROBOT

# "wait half a minute", "half a dozen cherries", "a couple of cherries": an amount said in words that are no
# number words.
_AMOUNTS = {"half a minute": "30 seconds", "half a min": "30 seconds", "a quarter of a minute": "15 seconds",
            "quarter of a minute": "15 seconds", "a quarter minute": "15 seconds", "half a dozen": "6",
            "a dozen": "12", "a couple of": "2", "a couple": "2", "a pair of": "2"}
_AMOUNT = re.compile(rf"\b(?:{'|'.join(sorted(map(re.escape, _AMOUNTS), key=len, reverse=True))})\b", re.I)

# "a 3 tieer ckae", "2 tierw": "tier" mistyped after its number (the spelling pass would make it "their").
_TIER_TYPED = re.compile(r"\b(?P<n>[1-3]|one|two|three|single|double|triple)(?P<sep>[\s-]+)(?P<word>t[a-z]{2,5})\b", re.I)
_NOT_TIER = frozenset({"tier", "tiers", "the", "then", "they", "them", "to", "too", "ten", "tie", "time", "times", "tree",
                       "trees", "three", "two", "their", "there", "ther", "this", "that", "tho", "tops", "top", "take",
                       "takes", "tall", "tiny", "tray"})


def _tier_typed(m: re.Match[str]) -> str | None:
    word = m.group("word").lower()
    if word in _NOT_TIER or min(OSA.distance(word, "tier"), OSA.distance(word, "tiers")) > 2:
        return None
    if word in ("teir", "tir", "tiar") or OSA.distance(word, "tier") <= OSA.distance(word, "their"):
        return f"{m.group('n')}{m.group('sep')}tier"
    return None


# "each build a legendary cake: Samurai on 1, Shogun on 2": a robot's plate said by its number alone.
_ROBOT_ON_A_NUMBER = re.compile(rf"\b(?P<robot>{ROBOT})\s+on\s+(?P<n>[1-5])\b(?!\s*(?:-|\.\d|layers?|cherr\w*|sec\w*|s\b|points?|pts))",
                                re.I)

# "off opp plate5", "stk2": a place's number typed without its space.
_GLUED_NUMBER = re.compile(r"\b(plates?|stacks?|stk|plt)(\d)\b", re.I)

# "the sth support", "nrth dispenser": a compass point cut short before the place it names ("sth" is
# "something" elsewhere, "est" an estimate).
_COMPASS_SHORT = {"sth": "south", "sou": "south", "sht": "south", "nth": "north", "nrth": "north", "nrt": "north",
                  "wst": "west", "est": "east", "eas": "east"}
_COMPASS_CUT = re.compile(rf"\b({'|'.join(_COMPASS_SHORT)})\b(?=\s+(?:supp\w*|dispenser\w*|disp|rack|side|edge|corner|"
                          r"end|wall|one)\b)", re.I)

# "os: 1st go to wp 2": an ordinal said alone is an ordering word, not a number ("1st plate" is plate 1,
# read with the numbers).
_FIRST_TYPED = re.compile(r"\b1st\b(?!\s*(?:plates?|stacks?|ones?|cakes?|layers?|supports?|waypoints?|wp|cherr\w*|"
                          r"basket|dispensers?|time)\b)", re.I)

# "and then... wat was i saying oh ya go home": the operator finding his thread, no question and no order.
_LOST_THREAD = re.compile(r"\b(?:wat|what|where)\s+was\s+i(?:\s+saying|\s+at)?\b\s*[,.!?]*\s*(?:(?:oh|ah)\s+)?"
                          r"(?:ya|yeah|yes|right|ok|okay)?\b\s*[,.!]*\s*", re.I)

# "wat time is it", "wats our score": "what" typed by ear, where a question goes on; elsewhere it is a wait
# typed short ("wat 5s", "wat there 15 sec", "wats fie seconds").
_WHAT_TYPED = re.compile(r"\b(wat)(s?)\b(?=\s+(?:is|was|are|were|time|do|does|did|about|happened|if|our|ur|your|score)\b|"
                         r"\s*\?)", re.I)


def read_typed_slips(text: str) -> tuple[str, list[tuple[str, str]]]:
    """The text with the slips above said as the words they stand for."""
    changes: list[tuple[str, str]] = []
    text = _AMOUNT.sub(recorded(lambda m: _AMOUNTS[m.group(0).lower()], changes), text)
    text = _TIER_TYPED.sub(recorded(_tier_typed, changes), text)
    text = _ROBOT_ON_A_NUMBER.sub(recorded(lambda m: f"{m.group('robot')} on plate {m.group('n')}", changes), text)
    text = _GLUED_NUMBER.sub(recorded(lambda m: f"{m.group(1)} {m.group(2)}", changes), text)
    text = _COMPASS_CUT.sub(recorded(lambda m: _COMPASS_SHORT[m.group(1).lower()], changes), text)
    text = _FIRST_TYPED.sub(recorded(lambda m: "first", changes), text)
    text = _LOST_THREAD.sub(recorded(lambda m: "", changes), text)
    text = _WHAT_TYPED.sub(recorded(lambda m: "what" + ("'s" if m.group(2) else ""), changes), text)
    return text, changes
