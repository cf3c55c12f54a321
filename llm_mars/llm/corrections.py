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
  list of numbers by the list of plates said before it, a number by a number (a score by a score), a recipe
  said by its colours ("brown then pink") by a recipe, a colour by a colour, a cherry support by a support,
  a cake by a legendary one. The value is looked for where the correction points: in the orders of the
  robot it names ("no wait os plate 4"), among their plates or ours ("no wait their plate 4"), at the
  value it takes back ("plate 2 not 4"), at the cake its verb names ("build it on plate 2 instead");
- "forget / cancel / skip / drop the X" removes the last clause about X;
- "scratch that" followed by an order puts that order in the place of the last one;
- "no wait, Shogun does that", "give that job to Samurai", "no, make it Shogun": the robot named last
  before the marker becomes that robot.

A marker followed by anything else is left as it is (the model reads it). Pure
and deterministic; each change is returned as (before, after).
"""
from __future__ import annotations

import re

from .edits import recorded, sentence_start
from .robot_words import NAME_OR_INITIALS, ROBOT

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
            r"(?:side|end|wall|edge)\b(?:\s+(?:by|near|at)\s+(?:our\s+|the\s+)?(?:home|basket))?|"
            r"(?<=\bfrom\s)(?:north|south)\b(?!\s+(?:plate|stack|side|support|one|rack|wall|edge|end)))")
_KIND = r"(?:plates?|waypoints?|wp|stacks?)"
# A recipe said by its colours: "brown then pink", "pink bottom n yellow on top", "brown/yellow/pink".
_AT = r"(?:\s+(?:layers?\s+)?(?:(?:at|on|in)\s+(?:the\s+)?)?(?:bottom|botom|base|top|middle))?"
_RECIPE = rf"\b{_COLOR}{_AT}(?:\s*(?:,|/|\+|->|&)?\s*(?:(?:and|n|then)\s+)?(?:then\s+)?{_COLOR}\b{_AT}){{1,2}}"
# "plate one, three layers": the three counts layers; it is not the list's next plate.
_NOT_A_COUNT = r"(?!\s*-?\s*(?:layers?|cherr\w*|sec\w*|s\b|points?|pts|times|of\b))"
_FILLER = r"(?:(?:uh+|um+|er+|oh|hmm+|sorry|oops|wait|hold on|sry|you know what)[,.!]?\s+)*"
# What opens a correction. "no" alone must be set off (", no," / "no scratch that"), not "no one".
_MARKER = re.compile(
    r"(?P<sep>\s*(?:[,.;:!?]+|\.\.+|\s-+)?\s+|^|(?<=\s))" + _FILLER +
    r"(?P<m>(?:no+|nah|nope|negative)\b\s*[,.!]?\s*(?:wait[,.]?\s*)?(?:actually[,.]?\s*)?(?:scratch that[,.]?\s*)?(?:make (?:that|it)|i\s+meant?|sorry)?|"
    r"actually[,.]?\s*(?:no\b[,.]?\s*)?(?:make (?:that|it)|scratch that|i\s+meant?)?|"  # ("actually not plate 1")
    r"scratch that|(?:i\s+)?(?:cancel|forget)\s+(?:that|this)(?=\s*[,.;:!])|wait[,.]?\s*no\b|i\s+meant?\b|correction:?|"
    r"(?:never\s*mind|nvm)(?:\s+that)?(?=[,.!\s]+[^.;!?]*\binstead\b)|"  # "never mind, go to plate 3 instead"
    r"wait[,.]?\s*(?=not\s)|"  # "uh wait, not plate 4, plate 2"
    r"make (?:that|it)|rather|change (?:that|it) to|"
    r"(?=(?:forget|cancel|skip) (?:the|that|about)|scratch the\b))"
    r"[,.:!]?\s*(?:to\s+|use\s+|go with\s+)?" + _FILLER, re.I)
_CLAUSE_END = re.compile(r"\s*(?:[.;:!?]|,\s*(?:then|and)\b|,|\bthen\b|\band\b|\bn\b|$)", re.I)
# The verb said again with the value: "no wait say seventy", "scratch that, take them from the south one".
_VERB_AGAIN = (r"(?:not\s+[^,.;!?]{1,20},\s*(?:make\s+(?:that|it)\s+|i\s+mean\s+|rather\s+)?)?(?:(?:you|u|i)\s+)?(?:(?:say|says|announce|wait(?:\s+for)?|pause(?:\s+for)?|put|drop|dump|prefer|want|'d\s+prefer|would\s+prefer|use|do|make\s+it|go\s+with|(?:take|get|grab|collect)(?:\s+(?:them|em|it|those|yours|mine|his|"
               r"cherries))?(?:\s+(?:from|at|off))?|from|off|onto|into|to)\s+)?")  # ("no scratch that, from the south one")
_JUST = rf"(?:(?:just|only)\s+)?{_VERB_AGAIN}(?:(?:the|our)\s+)?(?:(?:one|cake)\s+(?:on|at)\s+)?"
# "no, their plate 5": a plate of theirs said again (their number alone, "um no, their 2", is left to the model)
_JUST_A_PLACE = (r"(?:(?:just|only)\s+)?"
                 r"(?:not\s+(?P<was>[^,.;!?]{1,20}),\s*(?:make\s+(?:that|it)\s+|i\s+mean[t]?\s+|rather\s+)?)?"
                 r"(?:i\s+(?:prefer|want|'d\s+prefer|would\s+prefer)\s+)?"
                 r"(?:(?:it'?s|it\s+is)\s+(?:on\s+)?|(?:do|use)\s+|(?P<goverb>go|goes|drive|drives|head|heads)\s+(?:to\s+)?|(?P<verb>put|bring|take|move|drop|place|carry|build|make|bake|do)\s+"
                 r"(?:it|them|that|yours|mine|his|ours|the\s+cake|(?P<nth>the\s+(?:second|2nd|other|last)\s+(?:one|cake)))\s+"
                 r"(?:on|onto|to|at|in)\s+|(?P<prep>on|onto|to|from)\s+)?"
                 r"(?:(?P<side>the|our|their)\s+)?(?:(?:one|cake)\s+(?:on|at)\s+(?:(?P<side2>the|our|their)\s+)?)?")
# "is enough" after a count said again: "ten cherries, nah eight is enough"
_ENOUGH_SAID = r"\s+(?:is|are|will do|should do)\s+(?:enough|fine|plenty|ok|okay)\b"
_ENOUGH = re.compile("^" + _ENOUGH_SAID, re.I)
_DANGLING = re.compile(r"(?:[,;]?\s*\b(?:no+|nah|nope|wait|oh|uh+|um+|sorry|hmm+|actually|and|also|scratch\s+that)\b)+[,.:!\s]*$",
                       re.I)
# "take them from the south one instead its closer": the value meant, "instead" and its reason said after it.
_INSTEAD = re.compile(r"^\s+instead\b(?:\s*,?\s*(?:it'?s|its|cuz|because|coz|since|that'?s)\b[^,.;!?]*)?", re.I)
# "no wait, their plate 2 has the better cake, take that one instead", "no their plate 3, same target": why the
# value is meant, said after it.
_WHY = re.compile(r"^(?:\s+(?:has|have|is|looks?)\s+[^,.;!?]*(?:,\s*(?:take|use|get|steal|do)\s+(?:that|this|it)"
                  r"(?:\s+one)?(?:\s+instead)?\b)?|\s*,\s*same\s+(?:target|destination|plate|place)\b)", re.I)
_VALUE = re.compile(
    rf"{_JUST_A_PLACE}(?P<kind>{_KIND})(?:\s+|(?<=wp))(?P<nums>{_NUM}(?:\s*(?:,|and|&)\s*{_NUM})*)|"
    rf"{_JUST}(?P<list>{_NUM}(?:\s*(?:,|and|&)\s*{_NUM})+)(?=\s*(?:[.,;!?]|$|\s+(?:then|and|n)\b))|"
    rf"{_JUST}(?P<num>{_NUM})(?=\s*(?:[.,;!?]|$|(?:s|secs?|seconds)\b|-?\s*layers?\b(?!\s*,?\s*(?:of\s+)?(?:{_COLOR}))|\s+(?:then|and|n|not|cherries|cherrys|seconds|secs?|s|points|pts|of|in(?=\s*(?:[.,;!?]|$|then\b|and\b))|"
    rf"instead|its|it'?s|cuz|because|coz|since)\b|"
    rf"{_ENOUGH_SAID}))|"
    # "Actually, no, put pink in the middle and yellow on top": layers of the recipe said moved
    rf"(?:(?:just\s+)?(?:put|make|have)\s+)?(?P<pc1>{_COLOR})\s+(?:layer\s+)?(?:in|at|on)\s+(?:the\s+)?(?P<pw1>bottom|middle|center|centre|top)"
    rf"\s*(?:,|and|&)\s*(?:(?:put|make|have)\s+)?(?P<pc2>{_COLOR})\s+(?:layer\s+)?(?:in|at|on)\s+(?:the\s+)?"
    r"(?P<pw2>bottom|middle|center|centre|top)\b|"
    rf"{_JUST}(?:an?\s+)?(?:(?:\d|one|two|three)\s*-?\s*(?:layers?|tiers?)\s*,?\s*)?(?:cake\s+)?(?:(?:of|with)\s+)?"
    rf"(?P<recipe>{_RECIPE})|"
    rf"{_JUST}(?:the\s+)?(?P<scolor>{_COLOR})\s+(?:(?:layers?|ones?)\s+)?(?:(?:from|off|at)\s+(?:the\s+)?)?(?:stack\s+)?"
    r"(?P<snum>[1-4]|(?<=stack\s)(?:one|two|three|four))\b"
    r"(?!\s*(?:layers?|cherr|sec|s\b))|"
    rf"{_JUST}(?:the\s+)?(?P<color>{_COLOR})s?\b(?:\s+(?:ones?|stacks?|layers?)\b)?|"
    rf"{_JUST}(?P<support>{_SUPPORT})|"
    rf"{_JUST}(?:an?\s+)?(?P<legend>legendary)(?:\s+(?:one|cake))?\b|"
    rf"{_JUST}(?:the\s+)?(?P<compass>{_COMPASS})(?:\s+one\b|(?=\s+(?:corner|stack|side)\b))", re.I)
# "no wait, Shogun does that", "scratch that, give that job to Samurai", "no, make it Shogun": the order
# said before goes to the other robot.
_TO_ROBOT = re.compile(
    rf"^(?:let\s+|have\s+)?(?P<a>{ROBOT})\s*,?\s+(?:u\s+|you\s+)?(?:does|do|will do|should do|can do|takes?|gets?|"
    rf"handles?|builds?|makes?|steals?|puts?|grabs?|collects?|fills?)\s+"
    rf"(?:that|it|this|the\s+(?P<task>steal|stealing|cherry|cherries|cake|basket|layers|waiting|wait|funny\s+action|"
    rf"estimate|announcement|collecting|drive|trip))(?:\s+(?:one|job|task|part|bit|instead))*\b|"
    rf"^(?:give|hand|pass)\s+(?:that|it|this)(?:\s+(?:job|one|task))?\s+(?:over\s+)?to\s+(?P<b>{ROBOT})\b(?:\s+instead\b)?|"
    rf"^make\s+(?:it|that)\s+(?P<e>{ROBOT})(?:\s+who\s+(?:does|do|will\s+do)\s+(?:that|it|this))?(?:\s+instead)?\b|"
    rf"^(?P<c>{ROBOT})\s*,?\s*not\s+{ROBOT}\b|"
    rf"^(?P<d>{ROBOT})(?:\s+who\s+(?:does|do|will\s+do)\s+(?:that|it|this))?(?:\s+instead)?(?=\s*(?:[.,;!?]|$))", re.I)
_FORGET = re.compile(r"^(?:(?:forget|cancel|skip|drop|never mind)\s+(?:about\s+)?(?:the\s+|that\s+|doing\s+the\s+)?|"
                     r"(?:don'?t|do\s+not)\s+(?:do\s+)?(?:the\s+|that\s+|a\s+|any\s+)?|"  # "no dont dance, go to wp 2"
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


_ADDRESSED = re.compile(rf"(?P<who>{ROBOT})\s*,?\s+", re.I)
# Each robot's words in a command, one pattern a robot: "black samurai", "samurai", "bs".
_EACH_ROBOT = tuple(re.compile(rf"\b(?:{said})\b", re.I) for said in NAME_OR_INITIALS)
_THEIRS = re.compile(r"\b(?:their|opponents?'?|enemy)\s+$", re.I)
# The value a correction takes back, said after the one meant: "do plate 2 not 4", "it's on plate 2 not 1".
_NOT_SAID = re.compile(r"^\s*,?\s*(?:and\s+)?not\s+(?:(?:the|our|their)\s+)?(?:plate|waypoint|wp|stack)?\s*"
                       r"(?P<n>[1-5]|one|two|three|four|five)\b", re.I)
_NOT_NUM = re.compile(rf"^\s*,?\s*(?:and\s+)?not\s+{_NUM}(?:\s*(?:s|secs?|seconds?|points?|pts|cherr\w*|layers?))?\b", re.I)
# A plate said by its number alone, before the references name it ("steal their 4 to our 4").
_PLATE_ALONE = r"(?:(?<=\bour\s)|(?<=\btheir\s)|(?<=\br\s))[1-5]\b(?!\s*(?:-|cherr|layers?|points?|pts|sec|s\b|cakes?|plates?))"
# What makes a cake: a correction that says "build it on plate 2" moves the plate of the cake.
_BUILDS = re.compile(r"\b(?:build|make|bake|legendary|cake|layers?)\b", re.I)


def _place_said(before: str, value: re.Match[str], kind: str, pattern: str, was: str | None,
                orders: tuple[int, int]) -> re.Match[str] | None:
    """The place said before that a correction's place replaces.

    The last place of the kind in the orders of the robot it names ("no wait os plate 4": Shogun's), narrowed by
    what the correction says of it: whose plate, strictly ("their plate 4", "from their plate 5": one of theirs;
    "to our plate 2": one of ours); then, each narrowing dropped if nothing is left, the value taken back ("plate 2
    not 4", "not plate 3, I meant plate 1") and the verb ("build it on plate 2": the plate of a cake)."""
    found = _said_in(pattern, before, orders)
    side = (value.group("side") or value.group("side2") or "").lower()
    side = "their" if not side and value.group("prep") == "from" else side
    if kind == "plate" and side in ("their", "our"):
        # strictly: "bs steal their plate 4 to our 4, no wait to our plate 2" waits for "our 4" to be a plate
        found = [m for m in found if bool(_THEIRS.search(before[:m.start()])) == (side == "their")]
    said_was = _number_in(value.group("was")) or _number_in(was)
    verb = (value.group("verb") or "").lower()
    narrowings = [
        (lambda m: said_was in re.findall(r"\d", m.group(0))) if said_was else None,
        (lambda m: bool(_BUILDS.search(re.split(r"[.;!?,]|\b(?:then|and|n)\b", before[:m.start()])[-1]))) if verb in (
            "build", "make", "bake") and not value.group("nth") else None,  # ("the second one": the plate said last)
    ]
    for keep in narrowings:
        if keep is not None and (narrowed := [m for m in found if keep(m)]):
            found = narrowed
    return found[-1] if found else None


def _said_in(pattern: str, text: str, orders: tuple[int, int]) -> list[re.Match[str]]:
    """The matches of ``pattern`` in ``text`` that start within ``orders`` (a span from ``_orders_of``)."""
    return [m for m in re.finditer(pattern, text, re.I) if orders[0] <= m.start() < orders[1]]


def _orders_of(before: str, who: str | None) -> tuple[int, int]:
    """Where the orders of the robot a correction names are: from its last mention to the next robot's, or the
    whole text if it names none."""
    robot = next((w for w in _EACH_ROBOT if w.fullmatch(who or "")), None)
    said = _last(robot.pattern, before) if robot is not None else None
    if said is None:
        return 0, len(before)
    other = [m.start() for w in _EACH_ROBOT if w is not robot for m in w.finditer(before, said.end())]
    return said.start(), min(other, default=len(before))


def _number_in(said: str | None) -> str | None:
    """The number a phrase holds as a digit ("plate three": 3), or None."""
    if not said:
        return None
    m = re.search(r"\b(?:[1-5]|one|two|three|four|five)\b", said, re.I)
    return None if m is None else next((d for d, w in _DIGIT_WORD.items() if w == m.group(0).lower()), m.group(0))


def _replace_value(before: str, value: re.Match[str], was: str | None = None,
                   who: str | None = None) -> tuple[str, str, str] | None:
    """``before`` with its last value of the kind ``value`` holds replaced: (new text, old, new); the last in the
    orders of the robot the correction names, if any there ("no wait os do yellow then pink")."""
    orders = _orders_of(before, who)

    def last(pattern: str, text: str = before) -> re.Match[str] | None:
        found = _said_in(pattern, text, orders)
        return found[-1] if found else None

    if value.group("kind"):
        kind = value.group("kind").lower().rstrip("s")
        kinds = {"plate": r"plates?", "waypoint": r"waypoints?|wp", "wp": r"waypoints?|wp", "stack": r"stacks?"}[kind]
        said = rf"\b(?:{kinds})(?:\s+|(?<=wp)){_NUM}(?:\s*(?:,|and|&)\s*{_NUM}{_NOT_A_COUNT})*"
        old = _place_said(before, value, kind, said + (f"|{_PLATE_ALONE}" if kind == "plate" else ""), was, orders)
        several = kind != "wp" and len(re.findall(rf"{_NUM}", value.group("nums"))) > 1
        new = f"{kind}{'s' if several else ''} {value.group('nums')}"
        if old is None:
            return None
        said_was = _number_in(value.group("was")) or _number_in(was)
        listed = list(re.finditer(r"\d", old.group(0)))
        taken_back = [d for d in listed if d.group(0) == said_was]
        if len(listed) > 1 and len(taken_back) == 1 and re.fullmatch(r"[1-5]", value.group("nums")):
            # "cakes on plates 3 and 1. actually not plate 1, plate 2": the one plate taken back, in its list
            n = taken_back[0]
            new = old.group(0)[:n.start()] + value.group("nums") + old.group(0)[n.end():]
    elif value.group("list"):
        # "plates one and three, no wait one and four": a list said again is the list of the kind said last
        old = last(rf"\b(?:plates?|waypoints?|wp|stacks?)\s+{_NUM}(?:\s*(?:,|and|&)\s*{_NUM}{_NOT_A_COUNT})+", before)
        if old is None:
            return None
        new = f"{old.group(0).split()[0]} {value.group('list')}"
    elif value.group("num"):
        numbers = _said_in(rf"(?<![\w_]){_NUM}(?=(?:s|secs?)?(?![\w_]))", before, orders)  # ("wait 20s")
        if _SECONDS_AFTER.match(value.string, value.end()) or re.match(r"(?:wait|pause)\b", value.group(0), re.I):
            # "wait 10 s then a cake on plate 2. actually wait 15 seconds": a time corrects a time
            numbers = [n for n in numbers if _SECONDS_AFTER.match(before, n.end())
                       or re.search(r"\b(?:wait|pause)\w*\s+(?:for\s+)?$", before[max(0, n.start() - 20):n.start()], re.I)]
        if re.match(r"\s*-?\s*layers?\b", value.string[value.end():]):
            # "two layers, brown then yellow. Actually, make it three layers": a count of layers corrects one
            numbers = [n for n in numbers if re.match(r"\s*-?\s*layers?\b", before[n.end():], re.I)]
        if _SCORE_WORD.search(value.group(0)):
            # "No, scratch that, just announce ninety points": a score said again corrects a score, no other number
            numbers = [n for n in numbers if _SCORE_WORD.search(before[max(0, n.start() - 30):n.start()])
                       or re.match(r"\s*(?:points?|pts)\b", before[n.end():], re.I)]
        old = numbers[-1] if numbers else None
        new = value.group("num")
        if old is None:
            return None
    elif value.group("pc1"):
        # the recipe said last, its layers moved where the correction puts them (the layer there takes the
        # place the moved one left)
        old = last(_RECIPE, before)
        if old is None:
            return None
        layers = [c.lower() for c in re.findall(_COLOR, old.group(0), re.I)]
        said = [(c.lower(), w.lower()) for c, w in ((value.group("pc1"), value.group("pw1")),
                                                      (value.group("pc2"), value.group("pw2")))]
        placed = re.search(r"\b(?:bottom|botom|base|top|middle|center|centre)\b", old.group(0), re.I)
        if placed or len(layers) < 3 or any(c not in layers for c, _ in said):
            # a recipe said with places of its own, or of two layers: the one said now is the recipe
            new = re.sub(r"^(?:just\s+)?(?:put|make|have)\s+", "", value.group(0), flags=re.I)
        else:
            for c, w in said:
                at = {"bottom": 0, "middle": 1, "center": 1, "centre": 1, "top": len(layers) - 1}[w]
                was = layers.index(c)
                layers[was], layers[at] = layers[at], c
            new = ", ".join(layers)
    elif value.group("recipe"):
        # "brown then pink, um no, pink then yellow": the recipe said last, by its colours
        old = last(_RECIPE, before)
        new = value.group("recipe")
        if old is None:
            # "os legendary plate 4. no wait os make it brown then pink": the legendary cake becomes one of these
            legendary = last(r"\blegendary(?:\s+cake)?\b(?P<where>\s+(?:on\s+)?plate\s+\d)?")
            if legendary is None:
                # "a one-layer yellow cake on plate 4. No wait, make it two layers, yellow on the bottom and pink
                # on top": the cake said last (with one colour, a size or neither) gets the layers said now
                cake = last(rf"\b(?:(?:\d|one|two|three|single)[- ]?layer(?:ed)?\s+)?(?:{_COLOR}\s+)?cake\b"
                            r"(?P<where>\s+(?:on\s+)?(?:our\s+)?plate\s+\d)?")
                if cake is None:
                    return None
                said = f"cake{cake.group('where') or ''}, {new}"
                return before[:cake.start()] + said + before[cake.end():], cake.group(0), said
            cake = f"cake{legendary.group('where') or ''} {new}"
            return before[:legendary.start()] + cake + before[legendary.end():], legendary.group(0), cake
        if (too := re.match(r"\s+(?:too|as\s+well)\b", before[old.end():], re.I)) is not None:
            # "os cake on plate 2 brown yellow too, wait no os do yellow then pink": not the same any more
            return before[:old.start()] + new + before[old.end() + too.end():], old.group(0) + too.group(0), new
    elif value.group("scolor"):
        # "take brown from stack 3.. no wait brown 4": the stack said last, and the colour said before it
        old = last(rf"\bstacks?\s+{_NUM}\b|\b{_COLOR}\s+[1-4]\b", before)
        said = last(rf"\b{_COLOR}\b", before)
        if said is not None and (old is None or said.start() >= old.end()):
            # "the brown from stack 4, then the same but pink, i mean pink stack 4": the colour said last
            new = f"{value.group('scolor').lower()} stack {_number_in(value.group('snum'))}"
            # ("the yellow stack next to home. No, scratch that, yellow stack one": the stack said by its place too)
            place = re.match(r"\s+(?:stack|pile|one|layers?)\b(?:\s+(?:next\s+to|by|near|beside|at|in)\s+(?:the\s+|our\s+)?"
                             r"[a-z]+(?:\s+corner)?)?", before[said.end():], re.I)
            end = said.end() + (place.end() if place else 0)
            return before[:said.start()] + new + before[end:], before[said.start():end], new
        if old is None:
            return None
        colour = last(rf"\b{_COLOR}\b", before[:old.end()])
        number = _number_in(value.group("snum"))
        new = f"stack {number}" if old.group(0).lower().startswith("stack") else f"{value.group('scolor').lower()} {number}"
        out = before[:old.start()] + new + before[old.end():]
        if colour is not None and colour.end() <= old.start():
            out = out[:colour.start()] + value.group("scolor").lower() + out[colour.end():]
        return out, old.group(0), new
    elif value.group("legend"):
        # "a cake on plate 3 with 3 layers of anything. Actually, make it a legendary one": that cake, legendary
        old = last(r"\b(?:an?\s+)?(?:(?:\d|one|two|three)[- ]layers?\s+)?cake\b(?P<rest>[^.;!?]*?)(?:\s*,?\s*(?:with\s+)?"
                   r"(?:\d|three|two)\s+layers?(?:\s+of\s+(?:anything|any\s+colou?rs?|whatever))?)?(?=\s*[.;!?,]|$)")
        if old is None or re.search(r"\blegendary\b", old.group(0), re.I):
            return None
        # ("2 layer cake plate 1 brown then yellow, um no make it legendary": the colours said go with it)
        rest = re.sub(rf",?\s*{_RECIPE}", "", old.group("rest"), flags=re.I)
        new = f"a legendary cake{rest}"
    elif value.group("compass"):
        old = last(rf"\b{_COMPASS}\b", before)
        new = value.group("compass")
        if old is None:
            return None
    elif value.group("support"):
        old = last(_SUPPORT, before)
        if old is None:
            return None
        new = re.sub(r"\b(north|south|blue|green)\s+one$", r"\1 support", value.group("support"), flags=re.I)
        new = "the " + new if old.group(0).lower().startswith("the ") and not new.lower().startswith("the ") else new
    else:
        old = last(rf"\b{_COLOR}s?\b", before)
        new = value.group("color").lower()
        if old is None:
            return None
    return before[:old.start()] + new + before[old.end():], old.group(0), new


def _handed(robot: re.Match[str]) -> str | None:
    """What the order handed over by its name is about ("let Shogun do the steal": steal); None: "do that"."""
    task = robot.group("task")
    return None if task is None else _ABOUT.get(task.lower(), task[:5])


_NAME_FIRST = re.compile(rf"\s*(?:(?:ok|so|um+|uh+)[,\s]+)*{ROBOT}\s*[,:]?\s+", re.I)
_SECONDS_AFTER = re.compile(r"\s*(?:s|secs?|seconds?)\b", re.I)
_SCORE_WORD = re.compile(r"\b(?:announce\w*|say|says|estimate\w*|predict\w*|score)\b", re.I)
_RETRACTED = re.compile(r"\bscratch\s+that\b|\b(?:forget|cancel)\s+(?:that|this)\b", re.I)
# An order said after "scratch that": a verb, or a robot and its verb ("make it plate 2" is a value said again).
_ORDER_SAID = re.compile(rf"(?!\s*make\s+(?:it|that)\b)\s*(?:(?:{ROBOT})\s*,?\s+)?(?:(?:please|pls|just|instead|rather)\s+)*(?:go|drive|head|be|build|make|"
                         r"take|grab|collect|steal|put|fill|wait|do|announce|estimate|say|return|come|stay)\b", re.I)


# Verbs that give the same order: "go to the center, wait no actually go to wp2" says the drive again.
_VERB_KINDS = (r"go|goes|drive|drives|head|heads|move|moves", r"build|builds|make|makes|bake|bakes",
               r"take|takes|grab|grabs|get|gets|collect|collects|pick|picks", r"steal|steals", r"announce|announces|say|says",
               r"wait|waits|pause|pauses")


def _same_verb_again(before: str, rest: str) -> bool:
    """The order after a correction's marker says the verb of the clause just before it again: that clause is
    taken back, not added to ("build it on 2, no wait, build one on 4 too" adds one)."""
    said = re.match(rf"\s*(?:(?:{ROBOT})\s*,?\s+)?(?:(?:please|pls|just|instead|rather)\s+)*(?P<v>[a-z]+)\b(?P<rest>[^,.;!?]*)",
                    rest, re.I)
    if said is None or re.search(r"\b(?:too|as\s+well|also)\b", said.group("rest"), re.I) or \
            re.match(r"\s*(?:that|it)\b", said.group("rest"), re.I):
        return False  # ("Actually, Samurai, make that plate 2": a value said again)
    start = _last_clause(before)
    if (name := _NAME_FIRST.match(before, start)) is not None:
        start = name.end()
    last = re.match(r"\s*(?:(?:please|pls|just|then|and)\s+)*(?P<v>[a-z]+)\b", before[start:], re.I)
    return last is not None and any(re.fullmatch(kind, said.group("v"), re.I) and re.fullmatch(kind, last.group("v"), re.I)
                                    for kind in _VERB_KINDS)


def _last_clause(before: str) -> int:
    """Where the last clause of ``before`` starts (after its sentence's start, ", then", " and ", ", ")."""
    bounds = [0] + [m.end() for m in re.finditer(r"[.;!?]\s*|,\s*(?:then\s+|and\s+)?|\s+then\s+|\s+and\s+", before)
                    if m.end() < len(before.rstrip())]
    return bounds[-1]


def _drop_clause(before: str, about: str) -> tuple[str, str] | None:
    """``before`` without its last clause mentioning ``about``: (new text, the clause dropped)."""
    bounds = [0] + [m.end() for m in re.finditer(r"[.;!?]\s*|,\s*(?:then\s+|and\s+)?|\s+then\s+|\s+and\s+", before)]
    for start, end in reversed(list(zip(bounds, bounds[1:] + [len(before)]))):
        if re.search(about, before[start:end], re.I):
            kept = (before[:start] + before[end:]).rstrip(" ,;")
            return kept + ("." if before[start:end].rstrip()[-1:] == "." and start else ""), before[start:end].strip()
    return None


_BRACKETED = re.compile(r"\s*\((\s*(?:no+|nah|nope|wait|actually|i\s+mean|sorry|oops|scratch\s+that)\b[^()]*)\)", re.I)


def resolve_corrections(text: str) -> tuple[str, list[tuple[str, str]]]:
    """The command with its self-corrections applied, and each change as (before, after)."""
    changes: list[tuple[str, str]] = []
    # "take yellow frm stk 4 (no wait, stk 2)": a correction said in brackets is one said after a comma
    text = _BRACKETED.sub(recorded(lambda m: f", {m.group(1).strip()}", changes), text)
    text = _scratch_named(text, changes)
    pos = 0
    while True:
        m = _MARKER.search(text, pos)
        if m is None:
            return text, changes
        rest = text[m.end():]
        before = text[:m.start()]
        value = _VALUE.match(rest)
        if value is not None and value.group("goverb") and (_RETRACTED.search(m.group("m")) or (
                _same_verb_again(before, rest)
                and not re.search(rf"\b(?:{value.group('kind')})", before[_last_clause(before):], re.I))):
            # "go to the center, wait no actually go to wp2": the drive said again, to a place of another kind;
            # "... then wait 5 s. scratch that, go to wp 3": the order said last taken back, a drive in its place
            value = None
        # "no wait os plate 4", "No, wait, Shogun, put yours on plate 4": the robot whose order it corrects
        who = addressed.group("who") if value is None and (addressed := _ADDRESSED.match(rest)) and (
            value := _VALUE.match(rest, addressed.end())) else None
        forget = _FORGET.match(rest)
        done = None
        tail = rest[value.end():] if value is not None else ""
        was = _NOT_SAID.match(tail) if value is not None and value.group("kind") else None
        replaced = _replace_value(before, value, was.group("n") if was else None, who) \
            if value is not None and before.strip() else None
        if value is not None and replaced is not None:
            new_before, old, new = replaced
            tail = tail[was.end():] if was else tail
            tail = tail[enough.end():] if (enough := _ENOUGH.match(tail)) else tail
            if value.group("num") and (layers := re.match(r"\s*-?\s*layers?\b|\s+in\b(?=\s*(?:[.,;!?]|$|then\b|and\b))",
                                                          tail, re.I)):
                tail = tail[layers.end():]  # the count's "layers" ("in") is said with the count it corrects
            tail = _WHY.sub("", _INSTEAD.sub("", tail)) if value.group("kind") else _INSTEAD.sub("", tail)
            # "the pink by home, nah the yellow by home": what follows the new value repeats the old one's.
            said_again = re.match(r"[^,.;!?]*", tail).group(0)
            if said_again.strip() and new_before[new_before.rfind(new) + len(new):].lstrip().startswith(
                    said_again.strip()):
                tail = tail[len(said_again):]
            if value.group("num") and (not_num := _NOT_NUM.match(tail)):
                tail = tail[not_num.end():]  # "wait 15 seconds, not ten": the number taken back, said after
            # a marker said just before this one, that took nothing back ("no, wait, I cancel that, 60")
            new_before = _DANGLING.sub("", new_before) if new_before.rstrip() != before.rstrip() else new_before
            if new_before.rstrip()[-1:] in (".", ";", "!", "?") and tail.lstrip()[:1] in (".", ";", "!", "?"):
                tail = tail.lstrip()[1:]  # "put a cherry on it. And, um, no, not plate 3, plate 1. Also": one stop
            done = (new_before + tail, f"{old} ... {m.group(0).strip()} {value.group(0).strip()}", new)
        elif (_RETRACTED.search(m.group("m")) or _same_verb_again(before, rest)) and before.strip() and \
                _ORDER_SAID.match(rest) and not (
                (handed := _TO_ROBOT.match(rest)) and (handed.group("a") or handed.group("b") or handed.group("c") or handed.group("e") or
                                                      not re.match(r"\s*,", rest[handed.end():]))):
            # "go to the north support. No, scratch that, go home before 60 seconds": the new order in the
            # place of the one taken back
            start = _last_clause(before)
            if _ADDRESSED.match(rest):  # "Black Samurai, be home by 90. No, scratch that, Samurai, ...": one name
                start = sentence_start(before, start, ".;!?")
            elif (name := _NAME_FIRST.match(before, start)) is not None:
                start = name.end()  # "shogun go to center. no scratch that, go to wp 4": still Shogun's
            kept = before[:start]
            done = (kept + ("" if not kept or kept[-1].isspace() else " ") + rest,
                    f"{before[start:].strip()} ... {m.group(0).strip()}", rest.split(".")[0])
        elif (robot := _TO_ROBOT.match(rest)) is not None and (old := _last(rf"\b{ROBOT}\b", before)) and (
                # "let Shogun do the steal": the order said last is that one
                (about := _handed(robot)) is None or re.search(about, before[old.end():], re.I)):
            name = next(robot.group(g) for g in "abcde" if robot.group(g))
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
