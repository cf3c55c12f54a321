"""An operator's self-corrections, applied before the model reads the command.

Operators correct themselves as they type: "build a cake on plate 2, no scratch
that, plate 4", "collect eight cherries. No, make that five.", "grab the pink
stack, no wait, the yellow one", "wait five seconds. Actually, forget the
waiting." The model never saw such text in training and would build both
cakes; the retracted value is work nobody wants. ``resolve_corrections``
rewrites the command as the operator meant it:

- a marker ("no", "nah", "uh no", "actually", "scratch that", "wait no",
  "make that", "I mean", ...) followed by a value replaces the last value of
  the same kind said before it: a plate (or a list of plates) by a plate, a
  list of numbers by the list of plates said before it, a number by a number, a recipe said by its colours
  ("brown then pink") by a recipe, a colour by a colour, a cherry support by a support;
- "forget / cancel / skip / drop the X" removes the last clause about X;
- "no wait, Shogun does that", "give that job to Samurai", "no, make it Shogun": the robot named last
  before the marker becomes that robot.

A marker followed by anything else is left as it is (the model reads it). Pure
and deterministic; each change is returned as (before, after).
"""
from __future__ import annotations

import re

from .robot_words import ROBOT

_NUM_WORDS = ("zero|one|two|three|four|five|six|seven|eight|nine|ten|eleven|twelve|fifteen|twenty|thirty|forty|"
              "fifty|sixty|seventy|eighty|ninety")
_NUM = rf"(?:\d+|(?:twenty|thirty|forty|fifty|sixty|seventy|eighty|ninety)(?:[ -](?:one|two|three|four|five|six|" \
       rf"seven|eight|nine))?|{_NUM_WORDS})"
_COLOR = r"(?:brown|yellow|pink)"
# A corner of the table in the long forms places.py reads ("the bottom right", "the north-west one").
_COMPASS = r"(?:(?:north|south)[- ]?(?:west|east)|(?:top|upper|bottom|lower)[- ]?(?:left|right))"
# A cherry support as the command says it before the places are named ("the north support", "the one on our side").
_SUPPORT = (r"(?:the\s+)?(?:(?:north|south|blue|green)\s+(?:support|one)\b|support_(?:north|south|blue|green)\b|"
            r"(?:support|dispenser|rack)\s+(?:right\s+|just\s+)?(?:next\s+to|by|beside|near)\s+(?:u|you|me|us|him|her)\b|"
            r"(?:one|support|dispenser|rack)\s+(?:on|at|by|in)\s+(?:the\s+|our\s+|their\s+)?(?:[a-z]+\s+){0,3}?"
            r"(?:side|end|wall|edge)\b(?:\s+(?:by|near|at)\s+(?:our\s+|the\s+)?(?:home|basket))?)")
_KIND = r"(?:plates?|waypoints?|wp|stacks?)"
# A recipe said by its colours: "brown then pink", "pink bottom n yellow on top", "brown/yellow/pink".
_AT = r"(?:\s+(?:layers?\s+)?(?:(?:at|on|in)\s+(?:the\s+)?)?(?:bottom|botom|base|top|middle))?"
_RECIPE = rf"\b{_COLOR}{_AT}(?:\s*(?:,|/|\+|->|&)?\s*(?:(?:and|n|then)\s+)?(?:then\s+)?{_COLOR}\b{_AT}){{1,2}}"
# "plate one, three layers": the three counts layers; it is not the list's next plate.
_NOT_A_COUNT = r"(?!\s*-?\s*(?:layers?|cherr\w*|sec\w*|s\b|points?|pts|times|of\b))"
_FILLER = r"(?:(?:uh+|um+|er+|oh|hmm+|sorry|oops|wait|hold on|sry)[,.!]?\s+)*"
# What opens a correction. "no" alone must be set off (", no," / "no scratch that"), not "no one".
_MARKER = re.compile(
    r"(?P<sep>\s*(?:[,.;:!?]+|\.\.+|\s-+)?\s+|^|(?<=\s))" + _FILLER +
    r"(?P<m>(?:no+|nah|nope|negative)\s*[,.!]?\s*(?:wait[,.]?\s*)?(?:actually[,.]?\s*)?(?:scratch that[,.]?\s*)?(?:make (?:that|it)|i mean|sorry)?|"
    r"actually[,.]?\s*(?:no[,.]?\s*)?(?:make (?:that|it)|scratch that|i mean)?|"
    r"scratch that|(?:i\s+)?(?:cancel|forget)\s+(?:that|this)(?=\s*[,.;:!])|wait[,.]?\s*no|i mean|correction:?|"
    r"make (?:that|it)|rather|change (?:that|it) to|"
    r"(?=(?:forget|cancel|skip) (?:the|that|about)|scratch the\b))"
    r"[,.:!]?\s*(?:to\s+|use\s+|go with\s+)?" + _FILLER, re.I)
_CLAUSE_END = re.compile(r"\s*(?:[.;!?]|,\s*(?:then|and)\b|,|\bthen\b|\band\b|\bn\b|$)", re.I)
# The verb said again with the value: "no wait say seventy", "scratch that, take them from the south one".
_VERB_AGAIN = (r"(?:not\s+[^,.;!?]{1,20},\s*(?:make\s+(?:that|it)\s+|i\s+mean\s+|rather\s+)?)?(?:(?:you|u|i)\s+)?(?:(?:say|says|announce|prefer|want|'d\s+prefer|would\s+prefer|use|do|make\s+it|go\s+with|(?:take|get|grab|collect)(?:\s+(?:them|em|it|those|"
               r"cherries))?(?:\s+(?:from|at|off))?|from|off)\s+)?")  # ("no scratch that, from the south one")
_JUST = rf"(?:(?:just|only)\s+)?{_VERB_AGAIN}(?:(?:the|our)\s+)?(?:(?:one|cake)\s+(?:on|at)\s+)?"
# "no, their plate 5": a plate of theirs said again (their number alone, "um no, their 2", is left to the model)
_JUST_A_PLACE = (r"(?:(?:just|only)\s+)?(?:not\s+[^,.;!?]{1,20},\s*(?:make\s+(?:that|it)\s+|i\s+mean\s+|rather\s+)?)?(?:i\s+(?:prefer|want|'d\s+prefer|would\s+prefer)\s+)?(?:(?:put|bring|take|move|drop|place|carry)\s+(?:it|them|that)\s+"
                 r"(?:on|onto|to|at|in)\s+|(?:on|onto|to)\s+)?(?:(?:the|our|their)\s+)?(?:(?:one|cake)\s+(?:on|at)\s+"
                 r"(?:(?:the|our|their)\s+)?)?")
# "is enough" after a count said again: "ten cherries, nah eight is enough"
_ENOUGH_SAID = r"\s+(?:is|are|will do|should do)\s+(?:enough|fine|plenty|ok|okay)\b"
_ENOUGH = re.compile("^" + _ENOUGH_SAID, re.I)
_DANGLING = re.compile(r"(?:[,;]?\s*\b(?:no+|nah|nope|wait|oh|uh+|um+|sorry|hmm+|actually)\b)+[,.!\s]*$", re.I)
# "take them from the south one instead its closer": the value meant, "instead" and its reason said after it.
_INSTEAD = re.compile(r"^\s+instead\b(?:\s*,?\s*(?:it'?s|its|cuz|because|coz|since|that'?s)\b[^,.;!?]*)?", re.I)
_VALUE = re.compile(
    rf"^{_JUST_A_PLACE}(?P<kind>{_KIND})\s+(?P<nums>{_NUM}(?:\s*(?:,|and|&)\s*{_NUM})*)|"
    rf"^{_JUST}(?P<list>{_NUM}(?:\s*(?:,|and|&)\s*{_NUM})+)(?=\s*(?:[.,;!?]|$|\s+(?:then|and|n)\b))|"
    rf"^{_JUST}(?P<num>{_NUM})(?=\s*(?:[.,;!?]|$|\s+(?:then|and|n|cherries|cherrys|seconds|secs?|s|points|pts|of|"
    rf"instead|its|it'?s|cuz|because|coz|since)\b|"
    rf"{_ENOUGH_SAID}))|"
    rf"^{_JUST}(?:\d\s*-?\s*layers?\s*,?\s*)?(?P<recipe>{_RECIPE})|"
    rf"^{_JUST}(?:the\s+)?(?P<scolor>{_COLOR})\s+(?:stack\s+)?(?P<snum>[1-4])\b(?!\s*(?:layers?|cherr|sec|s\b))|"
    rf"^{_JUST}(?:the\s+)?(?P<color>{_COLOR})s?\b(?:\s+(?:ones?|stacks?|layers?)\b)?|"
    rf"^{_JUST}(?P<support>{_SUPPORT})|"
    rf"^{_JUST}(?:the\s+)?(?P<compass>{_COMPASS})(?:\s+one\b|(?=\s+(?:corner|stack|side)\b))", re.I)
# "no wait, Shogun does that", "scratch that, give that job to Samurai", "no, make it Shogun": the order
# said before goes to the other robot.
_TO_ROBOT = re.compile(
    rf"^(?:let\s+|have\s+)?(?P<a>{ROBOT})\s*,?\s+(?:u\s+|you\s+)?(?:does|do|will do|should do|can do|takes?|gets?|"
    rf"handles?)\s+"
    rf"(?:that|it|this|the\s+(?P<task>steal|stealing|cherry|cherries|cake|basket|layers|waiting|wait|funny\s+action|"
    rf"estimate|announcement|collecting|drive|trip))(?:\s+(?:one|job|task|part|bit|instead))*\b|"
    rf"^(?:give|hand|pass)\s+(?:that|it|this)(?:\s+(?:job|one|task))?\s+to\s+(?P<b>{ROBOT})\b(?:\s+instead\b)?|"
    rf"^(?P<c>{ROBOT})\s*,?\s*not\s+{ROBOT}\b|"
    rf"^(?P<d>{ROBOT})(?:\s+instead)?(?=\s*(?:[.,;!?]|$))", re.I)
_FORGET = re.compile(r"^(?:(?:forget|cancel|skip|drop|never mind)\s+(?:about\s+)?(?:the\s+|that\s+|doing\s+the\s+)?|"
                     r"scratch\s+the\s+)(?P<what>[a-z]+)(?:\s+(?:bit|part|one|thing|order))?", re.I)
# What a forgotten noun is about, as the clause says it ("the waiting" is "wait 5 seconds").
_ABOUT = {"waiting": "wait", "wait": "wait", "pause": "wait", "cherries": "cherr", "cherry": "cherr",
          "basket": "basket", "funny": "funny", "dance": "funny", "show": "funny", "cake": "cake", "steal": "steal",
          "stealing": "steal", "estimate": "estimat|announc", "announcement": "announc", "score": "estimat|announc",
          "home": "home", "waypoint": "waypoint|wp", "stack": "stack", "layers": "layer",
          "last": r"\S"}  # "scratch the last bit": whatever the last clause said


# "No, scratch plate 4, make it plate 3", "scratch plate 4, shogun do plate 3": the value taken back is said,
# then the one meant.
_SCRATCH_NAMED = re.compile(
    r"\s*[,.;!]*\s*(?:(?:no+|nah|oh|uh+|um+|wait)[,.]?\s*)*scratch\s+(?:the\s+)?"
    r"(?P<kind>plate|waypoint|stack)\s+(?P<old>\d|one|two|three|four|five)\s*[,.;:]?\s*(?:" + ROBOT + r"\s*,?\s*)?"
    r"(?:(?:make\s+(?:it|that)|use|go\s+with|do|does|it'?s)\s+)?"
    r"(?:the\s+)?(?P=kind)\s+(?P<new>\d|one|two|three|four|five)(?:\s+instead)?\b", re.I)
_DIGIT_WORD = {"1": "one", "2": "two", "3": "three", "4": "four", "5": "five"}


def _scratch_named(text: str, changes: list[tuple[str, str]]) -> str:
    while (m := _SCRATCH_NAMED.search(text)) is not None:
        kind, old, new = m.group("kind").lower(), m.group("old").lower(), m.group("new")
        before = text[:m.start()]
        word = _DIGIT_WORD.get(old, old)
        digit = next((d for d, w in _DIGIT_WORD.items() if w == word), old)
        said = _last(rf"\b{kind}s?\s+(?:{_NUM}\s*(?:,|and|&|or)\s*)*(?P<n>{digit}|{word})\b", before)
        if said is None:
            return text
        fixed = said.group(0)[:said.start("n") - said.start()] + new
        text = before[:said.start()] + fixed + before[said.end():] + text[m.end():]
        changes.append((f"{said.group(0)} ... {m.group(0).strip()}", fixed))
    return text


def _last(pattern: str, text: str) -> re.Match[str] | None:
    found = None
    for m in re.finditer(pattern, text, re.I):
        found = m
    return found


def _replace_value(before: str, value: re.Match[str]) -> tuple[str, str, str] | None:
    """``before`` with its last value of the kind ``value`` holds replaced: (new text, old, new)."""
    if value.group("kind"):
        kind = value.group("kind").lower().rstrip("s")
        kinds = {"plate": r"plates?", "waypoint": r"waypoints?", "wp": r"wp", "stack": r"stacks?"}[kind]
        old = _last(rf"\b(?:{kinds})\s+{_NUM}(?:\s*(?:,|and|&)\s*{_NUM}{_NOT_A_COUNT})*", before)
        new = f"{kind} {value.group('nums')}"
        if old is None:
            return None
    elif value.group("list"):
        # "plates one and three, no wait one and four": a list said again is the list of the kind said last
        old = _last(rf"\b(?:plates?|waypoints?|wp|stacks?)\s+{_NUM}(?:\s*(?:,|and|&)\s*{_NUM}{_NOT_A_COUNT})+", before)
        if old is None:
            return None
        new = f"{old.group(0).split()[0]} {value.group('list')}"
    elif value.group("num"):
        old = _last(rf"(?<![\w_]){_NUM}(?![\w_])", before)
        new = value.group("num")
        if old is None:
            return None
    elif value.group("recipe"):
        # "brown then pink, um no, pink then yellow": the recipe said last, by its colours
        old = _last(_RECIPE, before)
        new = value.group("recipe")
        if old is None:
            return None
    elif value.group("scolor"):
        # "take brown from stack 3.. no wait brown 4": the stack said last, and the colour said before it
        old = _last(rf"\bstacks?\s+{_NUM}\b|\b{_COLOR}\s+[1-4]\b", before)
        said = _last(rf"\b{_COLOR}\b", before)
        if said is not None and (old is None or said.start() >= old.end()):
            # "the brown from stack 4, then the same but pink, i mean pink stack 4": the colour said last
            new = f"{value.group('scolor').lower()} stack {value.group('snum')}"
            return before[:said.start()] + new + before[said.end():], said.group(0), new
        if old is None:
            return None
        colour = _last(rf"\b{_COLOR}\b", before[:old.end()])
        new = f"stack {value.group('snum')}" if old.group(0).lower().startswith("stack") else \
            f"{value.group('scolor').lower()} {value.group('snum')}"
        out = before[:old.start()] + new + before[old.end():]
        if colour is not None and colour.end() <= old.start():
            out = out[:colour.start()] + value.group("scolor").lower() + out[colour.end():]
        return out, old.group(0), new
    elif value.group("compass"):
        old = _last(rf"\b{_COMPASS}\b", before)
        new = value.group("compass")
        if old is None:
            return None
    elif value.group("support"):
        old = _last(_SUPPORT, before)
        if old is None:
            return None
        new = value.group("support")
        new = "the " + new if old.group(0).lower().startswith("the ") and not new.lower().startswith("the ") else new
    else:
        old = _last(rf"\b{_COLOR}s?\b", before)
        new = value.group("color").lower()
        if old is None:
            return None
    return before[:old.start()] + new + before[old.end():], old.group(0), new


def _handed(robot: re.Match[str]) -> str | None:
    """What the order handed over by its name is about ("let Shogun do the steal": steal); None: "do that"."""
    task = robot.group("task")
    return None if task is None else _ABOUT.get(task.lower(), task[:5])


def _drop_clause(before: str, about: str) -> tuple[str, str] | None:
    """``before`` without its last clause mentioning ``about``: (new text, the clause dropped)."""
    bounds = [0] + [m.end() for m in re.finditer(r"[.;!?]\s*|,\s*(?:then\s+|and\s+)?|\s+then\s+|\s+and\s+", before)]
    for start, end in reversed(list(zip(bounds, bounds[1:] + [len(before)]))):
        if re.search(about, before[start:end], re.I):
            kept = (before[:start] + before[end:]).rstrip(" ,;")
            return kept + ("." if before[start:end].rstrip()[-1:] == "." and start else ""), before[start:end].strip()
    return None


def resolve_corrections(text: str) -> tuple[str, list[tuple[str, str]]]:
    """The command with its self-corrections applied, and each change as (before, after)."""
    changes: list[tuple[str, str]] = []
    text = _scratch_named(text, changes)
    pos = 0
    while True:
        m = _MARKER.search(text, pos)
        if m is None:
            return text, changes
        rest = text[m.end():]
        before = text[:m.start()]
        value = _VALUE.match(rest)
        forget = _FORGET.match(rest)
        done = None
        if value is not None and before.strip():
            replaced = _replace_value(before, value)
            if replaced is not None:
                new_before, old, new = replaced
                tail = rest[value.end():]
                tail = tail[enough.end():] if (enough := _ENOUGH.match(tail)) else tail
                tail = _INSTEAD.sub("", tail)
                # "the pink by home, nah the yellow by home": what follows the new value repeats the old one's.
                said_again = re.match(r"[^,.;!?]*", tail).group(0)
                if said_again.strip() and new_before[new_before.rfind(new) + len(new):].lstrip().startswith(
                        said_again.strip()):
                    tail = tail[len(said_again):]
                # a marker said just before this one, that took nothing back ("no, wait, I cancel that, 60")
                new_before = _DANGLING.sub("", new_before) if new_before.rstrip() != before.rstrip() else new_before
                done = (new_before + tail, f"{old} ... {m.group(0).strip()} {value.group(0).strip()}", new)
        elif (robot := _TO_ROBOT.match(rest)) is not None and (old := _last(rf"\b{ROBOT}\b", before)) and (
                # "let Shogun do the steal": the order said last is that one
                (about := _handed(robot)) is None or re.search(about, before[old.end():], re.I)):
            name = next(robot.group(g) for g in "abcd" if robot.group(g))
            tail = rest[robot.end():].lstrip(" ,")
            tail = re.sub(r"^[.;!]\s*", "", tail) if before.rstrip()[-1:] in ".;!" else tail
            said = before[old.end():]
            moved = _drop_clause(said, about) if about is not None else None
            if moved is not None and said[:said.find(moved[1])].strip(" ,.;:"):
                # "Samurai, build a cake, then put a cherry on it. No, Shogun does the cherry": that order alone
                # (the robot's first order is the one it was given: the name changes)
                kept, clause = moved
                clause = re.sub(r"^(?:(?:and|then|n)\b\s*)+|[\s,;.]*(?:\b(?:and|then|n)\b)?[\s,;.]*$", "", clause.strip())
                done = (f"{before[:old.end()]}{kept.rstrip(' ,;.')}. {name}, {clause}"
                        + (" " if tail and not tail.startswith((".", ";", ",")) else "") + (tail or "."),
                        f"{clause} ... {m.group(0).strip()} {robot.group(0)}", f"{name}, {clause}")
            else:
                new_before = before[:old.start()] + name + before[old.end():]
                done = (new_before.rstrip() + (" " if tail and not tail.startswith((".", ";", ",")) else "") + tail,
                        f"{old.group(0)} ... {m.group(0).strip()} {robot.group(0)}", name)
        elif forget is not None and before.strip() and not re.search(r"\b(?:not|don'?t|never)\s*$", before, re.I):
            # ("do not forget the cherry" keeps it)
            what = forget.group("what").lower()
            dropped = _drop_clause(before, _ABOUT.get(what, re.escape(what[:5])))
            if dropped is not None:
                new_before, clause = dropped
                end = _CLAUSE_END.search(rest, forget.end())
                tail = rest[end.end():].lstrip(" ,") if end is not None else ""
                stop = end.group(0).strip()[:1] if end is not None else ""
                if not tail or stop in (".", ";", "!", "?"):
                    # the connector that led to the dropped clause goes with it ("go to plate 2 and wait 10 s. no
                    # scratch the wait."); one the rest of the sentence follows stays
                    new_before = re.sub(r"(?:\s+(?:and|then|n))+$", "", new_before, flags=re.I)
                if tail and new_before.strip() and stop in (".", ";", "!", "?") and \
                        not new_before.rstrip().endswith((".", ";", "!", "?")):
                    new_before = new_before.rstrip(" ,") + stop  # "... nah scratch the basket. shogun home": two sentences
                done = (new_before + (" " if tail else "") + tail, f"{clause} ... {m.group(0).strip()} "
                        f"{forget.group(0)}", "")
        if done is None:
            pos = max(m.end(), m.start() + 1)  # a marker that reads nothing (a look-ahead) still moves on
            continue
        text, said, new = done
        changes.append((said, new))
        pos = 0
