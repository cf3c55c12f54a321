"""How robots, places, actions and statuses are said, and how to find them again in free text.

One vocabulary serves four jobs: the dataset writes answers with it, the
reference answerer too, the question parser reads robots, places and times with
it, and the grader extracts the facts an answer states. A fact is a pair
``(type, canonical value)``: ("number", "10"), ("robot", "orange_shogun"),
("place", "support_north"), ("action", "CollectCherries"), ("status", "running"),
("polarity", "no"), ("color", "brown").
"""
from __future__ import annotations

import re

Fact = tuple[str, str]

ROBOT_WORDS: dict[str, str] = {
    "black_samurai": "Black Samurai", "orange_shogun": "Orange Shogun",
    "opponent_1": "opponent 1", "opponent_2": "opponent 2",
}
_ROBOT_PATTERNS: tuple[tuple[str, str], ...] = (
    (r"black[ _]samurai|\bsamurai\b", "black_samurai"),
    (r"orange[ _]shogun|\bshogun\b", "orange_shogun"),
    (r"opponent[ _#]?(?:1|one)\b|first opponent|opponent_1", "opponent_1"),
    (r"opponent[ _#]?(?:2|two)\b|second opponent|opponent_2", "opponent_2"),
)
_ROBOT_RE = [(re.compile(p), r) for p, r in _ROBOT_PATTERNS]

COLORS: tuple[str, ...] = ("brown", "yellow", "pink")
_PLACE_PATTERNS: tuple[tuple[str, str], ...] = (
    (r"(?:opponent(?:'s|s')?|their|enemy)[ _]plate[ _#]?(\d)", "opponent_plate_{0}"),
    (r"\bplate[ _#]?(\d)\s+of the opponent", "opponent_plate_{0}"),
    (r"\bstack[ _](brown|yellow|pink)[ _#]?(\d)", "stack_{0}_{1}"),
    (r"\b(brown|yellow|pink)[ _]stack[ _#]?(\d)", "stack_{0}_{1}"),
    (r"\bsupport[ _](blue|green|south|north)", "support_{0}"),
    (r"\b(blue|green|south|north)(?:ern)?(?:[ _]cherry)?[ _]support", "support_{0}"),
    (r"\b(?:wp|waypoint)[ _#]?(\d)", "wp_{0}"),
    (r"\bplate[ _#]?(\d)", "plate_{0}"),
    (r"\bbasket\b", "basket"),
    (r"\bhome\b|\bbase\b", "home"),
    (r"\bcent(?:er|re)\b|\bmiddle\b", "center"),
)
_PLACE_RE = [(re.compile(p), t) for p, t in _PLACE_PATTERNS]

# Actions: what the robot is doing, as said in an answer (gerund), and patterns that find it.
ACTION_WORDS: dict[str, str] = {
    "GoTo": "going to", "GoToPoint": "driving to a point", "TakeStack": "taking", "TakeLayers": "taking layers",
    "Restack": "restacking layers", "PlaceCake": "placing a cake on", "CollectCherries": "collecting cherries at",
    "DropCherry": "dropping a cherry on", "FillBasket": "filling the basket", "StealCake": "stealing a cake from",
    "ReturnHome": "returning home", "FunnyAction": "doing the funny action", "AnnounceScore": "announcing the score",
    "Wait": "waiting", "WaitForTeammate": "waiting for its teammate",
}
_ACTION_PATTERNS: tuple[tuple[str, str], ...] = (  # most specific first; a span is claimed once
    (r"\bsteal\w*|\bstole\b", "StealCake"),
    (r"\bfunny\b|\bdisguise", "FunnyAction"),
    (r"\bannounc\w*", "AnnounceScore"),
    (r"\bre-?stack\w*|\bsort(?:s|ing|ed)? (?:the )?layers", "Restack"),
    (r"\bfill\w*\b[^.,;]{0,20}\bbasket|\bcherries (?:in|into) the basket", "FillBasket"),
    (r"\bdrop\w*\b[^.,;]{0,12}\bcherr\w*|\bcherry on (?:the |a )?cake", "DropCherry"),
    (r"\b(?:collect\w*|gather\w*|suck\w*|pick\w* up)\b[^.,;]{0,12}\bcherr\w*", "CollectCherries"),
    (r"\b(?:plac\w*|put\w*|set\w* down)\b[^.,;]{0,12}\bcake", "PlaceCake"),
    (r"\b(?:tak\w*|took|grab\w*|pick\w*)\b[^.,;]{0,12}\blayers?\b", "TakeLayers"),
    (r"\b(?:tak\w*|took|grab\w*|pick\w*)\b[^.,;]{0,20}\bstack", "TakeStack"),
    (r"\b(?:return\w*|go\w*|head\w*|driv\w*|com\w*|back)\b[^.,;]{0,8}\bhome\b|\bback to base", "ReturnHome"),
    (r"\bwait\w*\b[^.,;]{0,12}\b(?:teammate|partner|the other (?:one|robot)|samurai|shogun)\b", "WaitForTeammate"),
    (r"\bwait\w*", "Wait"),
    (r"\b(?:driv\w*|go\w*|head\w*|mov\w*)\b[^.,;]{0,6}\b(?:a|the) point\b|coordinates", "GoToPoint"),
    (r"\b(?:go|goes|going|went|driv\w*|head\w*|mov\w*|travel\w*)\b[^.,;]{0,4}\bto\b", "GoTo"),
    (r"\bdriving\b|\bmoving\b|\bon the move\b", "GoTo"),
)
_ACTION_RE = [(re.compile(p), a) for p, a in _ACTION_PATTERNS]
# CamelCase node names written as they are in the context ("FillBasket").
_NODE_NAME_RE = re.compile(r"\b(" + "|".join(sorted(ACTION_WORDS, key=len, reverse=True)) + r")\b")

_STATUS_PATTERNS: tuple[tuple[str, str], ...] = (
    (r"\bno tree\b|\bwithout a tree\b", "no_tree"),
    (r"\bnot started\b|\bhas not started\b|\bnot begun\b", "not_started"),
    (r"\brunning\b|\bin progress\b|\bstill going\b|\bbusy\b", "running"),
    (r"\bfail\w*\b", "failure"),
    (r"\bsucce\w*\b|\bcompleted\b|\bfinished\b|\bdone\b", "success"),
    (r"\bidle\b|\bnothing\b|\bno action\b", "idle"),
    (r"\bunknown\b|\bnot known\b", "unknown"),
)
_STATUS_RE = [(re.compile(p), s) for p, s in _STATUS_PATTERNS]
STATUS_WORDS: dict[str, str] = {"running": "running", "success": "finished successfully", "failure": "failed",
                                "idle": "idle", "not_started": "not started",
                                "no_tree": "without a tree"}

_NEGATION_RE = re.compile(r"\bno\b|\bnot\b|n't\b|\bnever\b|\bnone\b")
_TIE_RE = re.compile(r"\bsame\b|\bequal\w*\b|\btie\w*\b|\bboth\b|\bas many\b|\beven\b")
_FEWER_RE = re.compile(r"\bfewer\b|\bless\b|\blower\b|\bbehind\b|\bworse\b")

_NUMBER_WORDS = {w: i for i, w in enumerate(
    "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen sixteen "
    "seventeen eighteen nineteen twenty".split())}
_NUMBER_RE = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?![\w])|\b(" + "|".join(_NUMBER_WORDS) + r")\b")
_NO_COUNT_RE = re.compile(r"\b(?:no|none of the)\s+(?:\w+\s+)?(cherr\w*|layers?|cakes?|points?|collisions?|"
                          r"failures?|actions?)\b")


_DECIMAL_GAP = re.compile(r"(?<=\d) ?\. ?(?=\d)")


def robot_words(robot: str) -> str:
    return ROBOT_WORDS.get(robot, robot.replace("_", " "))


def place_words(place: str | None) -> str:
    """support_north -> "support north"; opponent_plate_2 -> "opponent plate 2"; wp_1 -> "waypoint 1"."""
    if not place:
        return "an unknown place"
    if place.startswith("wp_"):
        return "waypoint " + place[3:]
    return place.replace("_", " ")


def number_key(x: float) -> str:
    """Canonical text of a number: 40.0 -> "40", 0.810 -> "0.81"."""
    v = round(float(x), 2)
    return f"{v:g}" if v != 0 else "0"


def _blank(text: str, span: tuple[int, int]) -> str:
    return text[: span[0]] + " " * (span[1] - span[0]) + text[span[1]:]


def _take(text: str, patterns: list[tuple[re.Pattern[str], str]], fmt: bool) -> tuple[str, list[tuple[int, str]]]:
    found: list[tuple[int, str]] = []
    for pattern, value in patterns:
        for m in pattern.finditer(text):
            if text[m.start(): m.end()].strip() == "":
                continue  # already claimed by an earlier pattern
            found.append((m.start(), value.format(*m.groups()) if fmt else value))
            text = _blank(text, m.span())
    return text, found


def robots_in(text: str) -> list[str]:
    """Robots named in the text, in order of appearance (repeats kept)."""
    _, found = _take(text.lower(), _ROBOT_RE, False)
    return [r for _, r in sorted(found)]


def places_in(text: str) -> list[str]:
    low = text.lower()
    low, _ = _take(low, _ROBOT_RE, False)
    _, found = _take(low, _PLACE_RE, True)
    return [p for _, p in sorted(found)]


def polarity_of(text: str) -> str:
    """"no" when the sentence is negated ("did not", "didn't", "never"), else "yes"."""
    return "no" if _NEGATION_RE.search(text.lower()) else "yes"


def says_tie(text: str) -> bool:
    return bool(_TIE_RE.search(text.lower()))


def says_fewer(text: str) -> bool:
    return bool(_FEWER_RE.search(text.lower()))


def extract_facts(text: str) -> list[Fact]:
    """Every fact an answer states, in order of appearance; robots and places are taken before numbers,
    so "plate 2" and "opponent 1" are not read as the numbers 2 and 1."""
    # Word-level decoders write "8 . 8" and "stack _ yellow _ 1": read them as 8.8 and stack yellow 1.
    text = " ".join(_DECIMAL_GAP.sub(".", text).replace("_", " ").split())
    low = " " + text.lower() + " "
    node_low = " " + text + " "
    facts: list[tuple[int, Fact]] = []
    for m in _NODE_NAME_RE.finditer(node_low):
        facts.append((m.start(), ("action", m.group(1))))
        low = _blank(low, m.span())
    low, found = _take(low, _ROBOT_RE, False)
    facts += [(i, ("robot", r)) for i, r in found]
    # Places, actions and statuses are read independently ("returning home" is an action and a place);
    # colours and numbers only outside place names ("stack brown 1" is neither brown nor 1).
    bare, found = _take(low, _PLACE_RE, True)
    facts += [(i, ("place", p)) for i, p in found]
    _, found = _take(low, _ACTION_RE, False)
    facts += [(i, ("action", a)) for i, a in found]
    _, found = _take(low, _STATUS_RE, False)
    facts += [(i, ("status", s)) for i, s in found]
    for c in COLORS:
        facts += [(m.start(), ("color", c)) for m in re.finditer(rf"\b{c}\b", bare)]
    for m in _NO_COUNT_RE.finditer(bare):
        facts.append((m.start(), ("number", "0")))
    for m in _NUMBER_RE.finditer(bare):
        word = m.group(1)
        facts.append((m.start(), ("number", number_key(_NUMBER_WORDS[word] if word else float(m.group(0))))))
    return [f for _, f in sorted(facts, key=lambda e: e[0])]
