"""Orders whose order is said by a clause of time, read in the order they are to be done.

Operators put the order done second first: "go home after you put a cherry on the cake", "build a cake on
plate 1, but only after you've collected 5 cherries", "before you go home, do a dance", "before building a
cake on plate 2, take the brown layers". The model reads clauses in the order said; said out, the order done
first comes first ("put a cherry on the cake, then go home"). Only clauses whose verb is a task's are read
so ("after that", "after 5 seconds", "after Shogun's cake is done" are left to the readers of those).
Read after the numbers are digits; each rewrite is recorded as (before, after); pure and deterministic.
"""
from __future__ import annotations

import re

from .edits import recorded
from .robot_words import ROBOT

# A task's verb as a clause of time says it ("after putting", "after you've collected", "before you go"),
# and the imperative that says it as an order.
_FORMS_OF: dict[str, tuple[str, ...]] = {
    "put": ("put", "putting", "puts"), "collect": ("collect", "collecting", "collected", "collects"),
    "take": ("take", "taking", "taken", "took", "takes"), "build": ("build", "building", "built", "builds"),
    "make": ("make", "making", "made", "makes"), "steal": ("steal", "stealing", "stolen", "stole", "steals"),
    "grab": ("grab", "grabbing", "grabbed", "grabs"), "fill": ("fill", "filling", "filled", "fills"),
    "go": ("go", "going", "gone", "went", "goes"), "get": ("get", "getting", "got", "gotten", "gets"),
    "drop": ("drop", "dropping", "dropped", "drops"), "pick": ("pick", "picking", "picked", "picks"),
    "wait": ("wait", "waiting", "waited", "waits"), "drive": ("drive", "driving", "driven", "drove", "drives"),
    "head": ("head", "heading", "headed", "heads"), "return": ("return", "returning", "returned", "returns"),
    "dance": ("dance", "dancing", "danced", "dances"), "do": ("do", "doing", "done", "did", "does"),
    "announce": ("announce", "announcing", "announced", "announces"),
    "place": ("place", "placing", "placed", "places"), "visit": ("visit", "visiting", "visited", "visits"),
}
_VERB_FORMS = {form: base for base, forms in _FORMS_OF.items() for form in forms}
_VERB = "|".join(sorted(_VERB_FORMS, key=len, reverse=True))
# (the robot told, or no one: "after he gets em" is often the teammate, whose work is no order of this robot's)
_DOER = r"(?:(?:you|u)(?:\s+have|'ve|\s+ve)?\s+)?"

# "A after you V ...", "A, but only after V-ing ...": the clause of time runs to the sentence's end or a "then".
# ("..., after you go to plate 1", "... and after he puts a cherry on it": "after" for "then", as some say it)
_AFTER = re.compile(rf"(?:(?<!,)\s+|\s*,\s*(?=but\b))(?:but\s+)?(?:only\s+)?after\s+{_DOER}(?P<verb>{_VERB})\b(?P<rest>[^.;!?]*?)"
                    r"(?=\s*(?:[.;!?]|,?\s*\bthen\b|$))", re.I)
# "before you V ..., A", "before V-ing ..., A": said at the sentence's start (or after the robot's name).
_BEFORE = re.compile(rf"(?P<lead>(?:^|(?<=[.;!?])\s+|\b{ROBOT}\s*[,:]\s*))before\s+{_DOER}(?P<verb>{_VERB})\b"
                     r"(?P<rest>[^.;!?,]*),\s*(?P<then>(?!then\b)[^.;!?]+)", re.I)
# Where the order said before "after" begins: the sentence's start, a robot's name, a "then".
_CLAUSE_START = re.compile(rf"(?:^|[.;!?:]\s*|\bthen\s+|\b{ROBOT}\s*,\s*)", re.I)


def _said_as_order(verb: str, rest: str) -> str:
    return f"{_VERB_FORMS[verb.lower()]}{rest}".strip()


def read_clause_order(text: str) -> tuple[str, list[tuple[str, str]]]:
    """The text with orders said by a clause of time put in the order they are done."""
    changes: list[tuple[str, str]] = []
    text = _BEFORE.sub(recorded(lambda m: f"{m.group('lead')}{m.group('then').strip()}, then "
                                          f"{_said_as_order(m.group('verb'), m.group('rest'))}", changes), text)
    out, at = [], 0
    for m in _AFTER.finditer(text):
        starts = [s.end() for s in _CLAUSE_START.finditer(text, at, m.start())]
        start = max(starts) if starts else at
        first = text[start:m.start()].strip(" ,")
        if m.start() < at or re.fullmatch(rf"(?:{ROBOT}|and|so|ok|okay|now)?", first, re.I) or \
                re.search(r"\b(?:and|then|n)$", first, re.I) or \
                re.fullmatch(r"\s*(?:it|them|em|those|these|that|this|one|there|done|back|home)?\s*", m.group("rest"), re.I):
            continue  # ("Samurai, after you take the layers, build ...": said in the order done)
        after = f"{_said_as_order(m.group('verb'), m.group('rest'))}, then {first}"
        changes.append((text[start:m.end()], after))
        out.append(text[at:start] + after)
        at = m.end()
    return "".join(out) + text[at:], changes
