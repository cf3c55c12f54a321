"""Cherry collections said in shared or clipped words, said out as one order each.

Operators share one verb between two collects: "both of you collect 5 cherries each: Samurai from the south
support, Shogun from the north one", "bs 5 from the green support os 5 from south", "collect 5 from the
north support and five more from the south support". The model reads a clause as one order with one support
and writes the first support twice; said out, each collect is a clause of its own. They also clip it: "bs 5
from the green support" and "shogun north support 5 cherries" have no verb, and in "go to the blue support
n grab five" what is grabbed, and where, is left unsaid. Read after the places are named; each rewrite is
recorded as (before, after); pure and deterministic.
"""
from __future__ import annotations

import re

from ..text.words import COUNT, count_text
from .edits import recorded
from .robot_words import ROBOT

_N = COUNT
_CHERRIES = r"(?:cherries|cherrys|cherry)"
_GATHER = r"(?:collect|collects|grab|grabs|take|takes|get|gets|fetch|fetches|pick\s+up|picks\s+up)"
_FROM = r"(?:from|frm|off|at)\s+(?:the\s+)?(?P<s{i}>north|south|blue|green)(?:\s+(?:support|one))?\b"
# "both of you collect 5 cherries each: ", "u both go take 5 cherries, " said before the two robots' parts
_LEAD = (rf"(?P<lead>(?:(?:(?:you|u|ya)\s+both|both|you\s+two)(?:\s+of\s+(?:you|u))?\s*,?\s*)?(?:go\s+(?:and\s+)?)?{_GATHER}\s+(?:(?P<n0>{_N})\s+)?(?:{_CHERRIES}\s*)?"
         rf"(?:(?P<n9>{_N})\s+)?(?:each\s*)?[:,]?\s+)?")
_ROBOT_PART = (rf"(?P<r{{i}}>{ROBOT})\s*[:,]?\s*{{verb}}(?:(?P<n{{i}}>{_N})\s+)?(?:{_CHERRIES}\s+)?(?:each\s+)?"
               + _FROM)
# (the second part has no verb of its own: "... and shogun get four from the south one" is read as said)
_TWO_ROBOTS = re.compile(r"\b" + _LEAD + _ROBOT_PART.format(i=1, verb=rf"(?:{_GATHER}\s+)?")
                         + r"\s*(?:,|;|&|\band\b|\bn\b)?\s*(?:and\s+|n\s+)?" + _ROBOT_PART.format(i=2, verb="")
                         # ("..., samurai at blue support shogun at the south one, 8 each": the count said after both)
                         + rf"(?:\s*,?\s*(?P<n8>{_N})\s+(?:{_CHERRIES}\s+)?each\b)?"
                         # ("..., shogun from the north one, each dump em in the basket": each robot's next order)
                         + r"(?P<each>\s*,\s*(?=each\s+(?!other\b)))?", re.I)
_TWO_SUPPORTS = re.compile(
    rf"\b(?P<verb>{_GATHER})\s+(?P<n1>{_N})\s+(?:{_CHERRIES}\s+)?" + _FROM.format(i=1)
    + rf"\s*(?:,|&|\+|\band\b|\bn\b|\bplus\b)\s*(?:then\s+)?(?:{_GATHER}\s+)?(?:another\s+)?(?P<n2>{_N})\s+(?:more\s+)?"
    rf"(?:{_CHERRIES}\s+)?" + _FROM.format(i=2), re.I)


# "bs 5 from the green support then basket": an order with no verb, the robot and what it collects where.
_NO_VERB = re.compile(rf"(?P<r>\b{ROBOT})\s*[:,]?\s*(?:(?:then|also)\s+)?(?P<n>{_N})\s+(?:{_CHERRIES}\s+)?(?:from|frm)\s+"
                      r"(?:the\s+)?(?:(?P<s>north|south|blue|green)(?:\s+(?:support|side))?|support_(?P<id>north|south|blue|green))\b"
                      r"(?!\s+(?:plate|stack))", re.I)
# "shogun north support 5 cherries, basket. then 5 more from south": another collect, from another support.
_MORE = re.compile(rf"\b(?P<j>then|and|n|plus)\s+(?P<n>{_N})\s+more\s+(?:{_CHERRIES}\s+)?(?:from|frm)\s+(?:the\s+)?"
                   r"(?P<s>north|south|blue|green)(?:\s+(?:support|side|one))?\b(?!\s+(?:plate|stack))", re.I)


# "shogun north support 5 cherries", "bs the south support 5": the support, then the count.
_SUPPORT_THEN_COUNT = re.compile(rf"(?P<r>\b{ROBOT})\s*[:,]?\s*(?:(?:then|also)\s+)?(?:the\s+)?(?P<s>north|south|blue|green)\s+"
                                 rf"support\s+(?P<n>{_N})\b(?:\s+{_CHERRIES})?(?!\s*(?:s\b|sec|seconds|times|layers?))", re.I)
# "go to the blue support n grab five": the cherries, grabbed where the robot went.
_THERE = re.compile(rf"(?P<go>\b(?:go|goes|drive|drives|head|heads|move|moves|to)\s+(?:over\s+|back\s+)?(?:to\s+)?(?:the\s+)?"
                    r"(?:(?P<s>north|south|blue|green)\s+support|support_(?P<id>north|south|blue|green)))\b"
                    r"(?P<j>\s*(?:,|and|n|then|&)?\s*(?:then\s+)?)"
                    rf"(?P<v>grab|grabs|take|takes|get|gets|collect|collects|pick\s+up)\s+(?P<n>{_N})(?:\s+{_CHERRIES})?\b"
                    rf"(?!\s*(?:{_CHERRIES}\s+)?(?:from|frm|off|there|of|layers?|s\b|sec|seconds))", re.I)


def _cherries(said: str | None) -> str:
    """ "5 cherries", "1 cherry", "cherries" (no count said)."""
    n = count_text(said) if said is not None else None
    return "cherries" if n is None else f"{n} cherry" if n == "1" else f"{n} cherries"


def _collect(robot: str, count: str | None, support: str) -> str:
    return f"{robot}, collect {_cherries(count)} from the {support.lower()} support"


def _two_robots(m: re.Match[str]) -> str | None:
    if m.group("s1").lower() == m.group("s2").lower():
        return None  # one support for both: the model reads that as it is
    shared = m.group("n0") or m.group("n9") or m.group("n8")
    return ". ".join(_collect(m.group(f"r{i}"), m.group(f"n{i}") or shared or m.group(f"n{3 - i}"), m.group(f"s{i}"))
                     for i in (1, 2)) + (". " if m.group("each") else "")


def _two_supports(m: re.Match[str]) -> str | None:
    if m.group("s1").lower() == m.group("s2").lower():
        return None
    verb = m.group("verb")
    return (f"{verb} {_cherries(m.group('n1'))} from the {m.group('s1').lower()} support, then {verb} "
            f"{_cherries(m.group('n2'))} from the {m.group('s2').lower()} support")


def _more(m: re.Match[str]) -> str | None:
    said = re.findall(r"\b(north|south|blue|green)\b", m.string[:m.start()], re.I)
    if said and said[-1].lower() == m.group("s").lower():
        return None  # "5 from the north support and 5 more from the north support": left to the model
    return f"{m.group('j')} collect {_cherries(m.group('n'))} from the {m.group('s').lower()} support"


def read_collect_orders(text: str) -> tuple[str, list[tuple[str, str]]]:
    """The command with its collects said out one by one, each with its verb, count and support."""
    changes: list[tuple[str, str]] = []
    text = _TWO_ROBOTS.sub(recorded(_two_robots, changes), text)
    text = _TWO_SUPPORTS.sub(recorded(_two_supports, changes), text)
    text = _NO_VERB.sub(recorded(lambda m: _collect(m.group("r"), m.group("n"), m.group("s") or m.group("id")), changes),
                        text)
    said_out = recorded(lambda m: _collect(m.group("r"), m.group("n"), m.group("s")), changes)
    text = _MORE.sub(recorded(_more, changes), text)
    text = _SUPPORT_THEN_COUNT.sub(said_out, text)
    text = _THERE.sub(recorded(lambda m: f"{m.group('go')}{m.group('j')}{m.group('v')} {_cherries(m.group('n'))} "
                                         f"from the {(m.group('s') or m.group('id')).lower()} support", changes), text)
    return text, changes
