"""A cake order said once for both robots with a plate for each, said out as one order a robot.

"both of you steal a cake each from their plates and put them on plate 2 and plate 3", "you two build a
legendary cake each on plates 1 and 4": one cake a robot, the plates in the order the robots are named
everywhere (Samurai, then Shogun). The model reads such a clause as one order for both robots and writes
both plates for both, or a cake it was not asked for. Read once the places and numbers are named; each
rewrite is recorded as (before, after); pure and deterministic.
"""
from __future__ import annotations

import re

from ..field import load_field
from ..text.words import number_value
from .edits import recorded
from .decompose import robots_named
from .robot_words import FULL_NAME, ROBOT, ROBOTS

_BOTH = r"(?:both\s+of\s+(?:you|u|ya|yall|y'all)|both\s+(?:robots|bots)|(?:you|u)\s+both|both|you\s+two|u\s+two|each\s+of\s+(?:you|u))"
_CAKE = r"(?P<obj>(?:a|one)\s+(?:(?P<kind>legendary|[1-3][- ]layers?)\s+)?cake)"
_EACH_PLATE = re.compile(
    rf"\b{_BOTH}\s*,?\s+(?P<verb>steal|build|make|bake)\s+{_CAKE}(?P<each>\s+each)?(?P<mid>[^.;!?]*?)"
    r"\b(?:on|to|onto)\s+(?:our\s+)?(?:plates?\s+)?(?P<a>[1-5])\s*(?:,|\band\b|\bn\b|&)\s*(?:our\s+)?(?:plate\s+)?"
    r"(?P<b>[1-5])\b(?!\s*(?:-|layers?|cherr))", re.I)


def _each_plate(m: re.Match[str]) -> str | None:
    if m.group("a") == m.group("b"):
        return None
    steal = m.group("verb").lower() == "steal"
    if not m.group("each") and not re.search(r"\beach\b", m.group("mid"), re.I) and not steal:
        return None  # "both of you build a cake on plates 2 and 3": one cake built together is a reading too
    if steal:
        said = [f"steal a cake to our plate {m.group(p)}" for p in "ab"]
    else:
        mid = m.group("mid").strip(" ,")
        said = [f"{m.group('verb').lower()} {m.group('obj')}{' ' + mid if mid else ''} on plate {m.group(p)}"
                for p in "ab"]
    return ". ".join(f"{FULL_NAME[robot]}, {order}" for robot, order in zip(ROBOTS, said))


# "u both build 2 layer cakes brown bottom pink top, samurai on plate 3 shogun on plate 4", "both of you, build a
# legendary cake: Samurai on plate 5 and Shogun on plate 3", "samurai on p5 then p4, shogun on p3": the cakes said
# once, then each robot with its plates.
_ROBOT_PLATES = r"(?:plate\s+)?[1-5](?:\s*(?:,\s*then|,|\band\s+then|\band\b|\bthen\b|\bn\b|&)\s*(?:plate\s+)?[1-5])*"
_EACH_ROBOT_PLATE = re.compile(
    rf"\b{_BOTH}\s*,?\s+(?P<verb>build|make|bake|do)\s+(?P<obj>(?:(?:a|an|one|some|the|two|2)\s+)?"
    r"(?:(?!(?:on|and|then|plates?)\b)[\w-]+\s+){0,4}?cakes?)\b(?P<mid>(?:(?!\bplates?\b)[^.;!?])*?)\s*[,:]?\s*"
    rf"(?P<r1>{ROBOT})\s+(?:on\s+)?(?P<a>{_ROBOT_PLATES})\s*(?:,|\band\b|\bn\b|&)?\s*"
    rf"(?P<r2>{ROBOT})\s+(?:on\s+)?(?P<b>{_ROBOT_PLATES})\b(?!\s*(?:-|layers?|cherr))", re.I)


def _each_robot_plate(m: re.Match[str]) -> str | None:
    plates = {r: re.findall(r"[1-5]", m.group(p)) for r, p in (("r1", "a"), ("r2", "b"))}
    if robots_named(m.group("r1")) == robots_named(m.group("r2")) or set(plates["r1"]) & set(plates["r2"]):
        return None
    verb = "build" if m.group("verb").lower() == "do" else m.group("verb").lower()
    # one cake a plate: "legendary cakes", "the two-layer cakes" -> "a legendary cake", "a two-layer cake"
    obj = re.sub(r"^(?:(?:a|an|one|some|the|two|2)\s+(?![-\s]*layer))?", "", m.group("obj"), flags=re.I)
    obj = re.sub(r"cakes$", "cake", obj, flags=re.I)
    mid = m.group("mid").strip(" ,:")
    cake = f"a {obj}" + (f" {mid}" if mid else "")
    # one sentence, as said: "before that" in the next one comes before both robots' cakes
    return ", and ".join(f"{m.group(r)}, " + ", then ".join(f"{verb} {cake} on plate {p}" for p in plates[r])
                         for r in ("r1", "r2"))


# "build legendary cakes on plates 1 and 4, samurai does 1 shogun does 4", "cakes on plates 1 and 2. os does 1,
# bs the other one": the cakes said once with their plates, then which robot builds which.
_DOES = r"(?:does|do|takes|take|gets|get|handles|handle|builds|build|makes|make|bakes|bake|on|at|is\s+on|for)"
_PLATE_NUMBER = r"(?:[1-5]|one|two|three|four|five)"
_PLATES_THEN_ROBOTS = re.compile(
    rf"(?:\b{_BOTH}\s*,?\s+)?\b(?:(?P<verb>build|make|bake)\s+)?(?:(?:some|the|two|2)\s+)?"
    r"(?P<kind>(?:legendary\s+|[1-3][- ]layers?\s+)?)cakes\s+(?:on|onto|at)\s+(?:our\s+)?plates\s+(?P<a>[1-5])\s*"
    r"(?:,|\band\b|\bn\b|&)\s*(?P<b>[1-5])\b(?!\s*(?:-|layers?|cherr))(?P<mid>[^.;!?]*?)\s*[,.;:!]*\s*"
    rf"(?P<r1>{ROBOT})\s*,?\s+(?:(?:u|you)\s+)?{_DOES}\s+(?:plate\s+)?(?P<x>{_PLATE_NUMBER})\b\s*(?:,|\band\b|\bn\b|&)?\s*"
    rf"(?P<r2>{ROBOT})\s*,?\s+(?:(?:u|you)\s+)?"
    rf"(?:(?:{_DOES}\s+)?(?:plate\s+)?(?P<y>{_PLATE_NUMBER})\b|(?:(?:does|takes|gets|handles|builds)\s+)?the\s+(?:other(?:\s+one)?|rest))",
    re.I)



def _plates_then_robots(m: re.Match[str]) -> str | None:
    plates = {m.group("a"), m.group("b")}
    said = [(v if v.isdigit() else str(number_value(v))) if v else None for v in (m.group("x"), m.group("y"))]
    x, y = said[0], said[1] or ((plates - {said[0]}).pop() if len(plates) == 2 and said[0] in plates else None)
    if len(plates) != 2 or robots_named(m.group("r1")) == robots_named(m.group("r2")) or {x, y} != plates:
        return None
    verb = (m.group("verb") or "build").lower()
    # what was said of both cakes is said of each: "with a cherry on each" -> "with a cherry on it"
    mid = re.sub(r"\bon\s+(?:each(?:\s+one)?|both|them|top\s+of\s+(?:each|both|them))\b", "on it",
                 m.group("mid").strip(" ,"), flags=re.I)
    return ". ".join(f"{m.group(r)}, {verb} a {m.group('kind')}cake on plate {p}" + (f" {mid}" if mid else "")
                     for r, p in (("r1", x), ("r2", y)))


# "both of u build a cake on ur start plates, then a cherry on each", "you two steal a cake each onto your own
# plates": each robot's own plate is the one it starts the match on (field.json), which the model cannot know.
_EACH_OWN_PLATE = re.compile(
    rf"\b{_BOTH}\s*,?\s+(?P<verb>steal|build|make|bake)\s+(?P<obj>(?:a|one)\s+(?:(?:legendary|[1-3][- ]layers?)\s+)?cake|"
    r"(?:(?:legendary|[1-3][- ]layers?)\s+)?cakes)(?:\s+each)?\s+(?:on|to|onto)\s+(?:your|their)\s+"
    r"(?:(?:own|start|starting)\s+)+plates?\b(?:\s+each)?(?P<rest>[^.;!?]*)", re.I)
_START_PLATE = {robot: load_field().start_plate(robot) for robot in ROBOTS}


def _each_own_plate(m: re.Match[str]) -> str:
    obj = m.group("obj")
    if obj.lower().endswith("cakes"):
        obj = "a " + obj[:-1]
    rest = re.sub(r"\bon\s+(?:each(?:\s+one)?|both|them|top\s+of\s+(?:each|both|them))\b", "on it",
                  m.group("rest").rstrip(" ,"), flags=re.I)
    to = "to our" if m.group("verb").lower() == "steal" else "on"
    return ". ".join(f"{FULL_NAME[robot]}, {m.group('verb').lower()} {obj} {to} plate {_START_PLATE[robot]}{rest}"
                     for robot in ROBOTS)


# "both of u grab 3 cherries: samurai from our dispenser, shogun from the south one": the order said once,
# then where each robot does it.
_EACH_FROM = re.compile(
    rf"\b{_BOTH}\s*,?\s+(?P<verb>grab|take|collect|get|fetch|pick\s+up)\s+(?P<what>(?:\d+\s+)?cherries)(?:\s+each)?"
    # ("both robots grab 4 cherries each then dump em in the basket, samurai from ...": the order after, each's too)
    r"(?P<then>\s*,?\s*(?:and\s+)?then\s+[^,.;!?]+?)?\s*[:,;-]?\s*"
    rf"(?P<r1>{ROBOT})\s+(?:from\s+|at\s+)?(?P<a>[^,;.!?]+?)\s*(?:,|;|\band\b|\bn\b|&)\s*(?:and\s+)?"
    rf"(?P<r2>{ROBOT})\s+(?:from\s+|at\s+)?(?P<b>[^,;.!?]+?)(?=\s*(?:[.;!?]|$))", re.I)


def _each_from(m: re.Match[str]) -> str | None:
    if robots_named(m.group("r1")) == robots_named(m.group("r2")):
        return None
    then = m.group("then") or ""
    return ". ".join(f"{m.group(r)}, {m.group('verb').lower()} {m.group('what')} from {m.group(p)}{then}"
                     for r, p in (("r1", "a"), ("r2", "b")))


# "both of u steal a cake each, dont care from where. samurai to plate 1, shogun to plate 3", "each steal one: samurai
# from their plate 4 to our 3, shogun whatever else u can reach to our plate 2": one steal a robot, each to its plate.
_STEAL_PART = r"(?P<p{i}>[^,.;!?]*?)\b(?:on)?to\s+(?:our\s+)?(?:plate\s+)?(?P<{n}>[1-5])\b(?!\s*(?:-|layers?|cherr|sec|s\b))"
_EACH_STEAL = re.compile(
    rf"\b{_BOTH}\s*,?\s+(?:each\s+)?(?P<verb>steal|nick|snatch|pinch)\s+(?:a\s+cake|one)(?:\s+each)?[^.;!?:]*[.:;,!]?\s*"
    rf"(?P<r1>{ROBOT})\s*,?\s+{_STEAL_PART.format(i=1, n='a')}\s*[,;]?\s*(?:and\s+|n\s+)?"
    rf"(?P<r2>{ROBOT})\s*,?\s+{_STEAL_PART.format(i=2, n='b')}", re.I)


def _each_steal(m: re.Match[str]) -> str | None:
    if robots_named(m.group("r1")) == robots_named(m.group("r2")) or m.group("a") == m.group("b"):
        return None

    def source(said: str) -> str:
        plate = re.search(r"\bfrom\s+(?:their|opponent)\s+plate\s+([1-5])\b", said, re.I)
        return f" from their plate {plate.group(1)}" if plate else ""

    return ". ".join(f"{m.group(r)}, {m.group('verb').lower()} a cake{source(m.group(p))} to our plate {m.group(n)}"
                     for r, p, n in (("r1", "p1", "a"), ("r2", "p2", "b")))


def read_each_orders(text: str) -> tuple[str, list[tuple[str, str]]]:
    """The command with each cake order said for both robots said once a robot, its plate its own."""
    changes: list[tuple[str, str]] = []
    text = _PLATES_THEN_ROBOTS.sub(recorded(_plates_then_robots, changes), text)
    text = _EACH_ROBOT_PLATE.sub(recorded(_each_robot_plate, changes), text)
    text = _EACH_OWN_PLATE.sub(recorded(_each_own_plate, changes), text)
    text = _EACH_FROM.sub(recorded(_each_from, changes), text)
    text = _EACH_STEAL.sub(recorded(_each_steal, changes), text)
    return _EACH_PLATE.sub(recorded(_each_plate, changes), text), changes
