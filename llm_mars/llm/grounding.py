"""Tasks the model wrote that its clause never asked for.

A small model reading one clause sometimes writes, beside what the clause says, a task its training
commands often held there: a trip home at the end ("... then put a cherry on it" -> ... ; return_home),
a drive to the place of a take ("take yellow from stack 4" -> go_to stack 4 ; take_layers ...), which
the take makes anyway. The
extra trip costs match time the asked tasks needed and is work nobody ordered. A trip home or a drive
is kept only when its clause says one (a word for home, a word of motion), and so for cherries, waits
and the plate of a cake. Where a clause names one support, or one plate of ours or of theirs, a task
of the model's at another is put there (``_as_said``).

Pure: the same clause and items give the same items.
"""
from __future__ import annotations

import re
from collections.abc import Sequence

from .as_said import PLATES_SAID, cakes_in_said_order, drives_as_said, legendary_said, one_robot, stack_said, takes_first, to_the_named
from .program import Item, Task

_HOME_SAID = re.compile(r"\b(?:home|base|end\s*zone|start(?:ing)?\s+(?:zone|area|corner)|zone|back|return\w*|"
                        r"corner|park\w*|garage|finish line)\b|\bhme\b|\bhom\b", re.I)
# Any way a clause says a trip, arrows and waypoints included: broader than clause_context._MOTION, and
# without its "wait", on purpose (see there).
_MOTION_SAID = re.compile(r"\b(?:go|goes|going|gone|went|drive\w*|drove|head\w*|move\w*|moving|visit\w*|park\w*|"
                          r"travel\w*|navigat\w*|come|comes|coming|stand\w*|stop\w*|reach\w*|roll\w*|run|runs|"
                          r"wander\w*|swing\w*|cruise\w*|sit|sits|stay\w*|hang\w*|get (?:to|over|there)|be (?:at|by|on|in|there)|"
                          r"pop over|over to|goto|waypoints?|wp\s*\d|wp_\d|cent(?:er|re)|middle)\b|->|>", re.I)


_CHERRIES_SAID = re.compile(r"\bch[a-z]*r|\bcher|\bsupports?\b|support_|\brack|\bdispens|\bholder|\bbasket|\bbskt|"
                            r"\bfrom\b|\bfrm\b|\bcollect", re.I)
_WAIT_SAID = re.compile(r"\bwait|\bpaus|\bhold|\bsec|\d+\s*s\b|\bidle|\bstay|\bsit\b|\bnothing|\brest\b|\bchill|"
                        r"\brelax|\bbreak\b|\bmoment|\bmin(?:ute)?s?\b", re.I)


# Words that name a place of each kind (go_to's place, by its name's first part).
_PLACE_SAID = {
    "stack": re.compile(r"\bstacks?\b|\blayers?\b|\bpile|\bbrown|\byellow|\bpink|\bsponge|\bcream|\bicing", re.I),
    "plate": re.compile(r"\bplates?\b|\bplt\b|\bcake|\bhome|\bstart", re.I),
    "opponent": re.compile(r"\bplates?\b|\btheir|\bopponent|\benemy|\bcake", re.I),
    "support": _CHERRIES_SAID,
    "wp": re.compile(r"\bwaypoints?\b|\bwp\b|\bwp_?\d|\bpoint\b", re.I),
    "center": re.compile(r"\bcent(?:er|re)\b|\bmiddle\b|\bmid\b", re.I),
    "basket": re.compile(r"\bbasket|\bbskt", re.I),
    "home": _HOME_SAID,
}


_BY_THE_BASKET = re.compile(r"\b(?:by|near|next\s+to|beside|closest\s+to|nearest(?:\s+to)?|close\s+to|near\s+to)\s+"
                            r"(?:the\s+|our\s+|their\s+)?basket\b", re.I)


def _places(task: Task) -> set[str]:
    """Where a task is done (the drive there is part of it)."""
    if task.type == "fill_basket":
        return {"basket"}
    keys = ("stack", "support", "plate", "from_plate", "to_plate")
    return {str(task.params[k]) for k in keys if k in task.params}


def _said(task: Task, text: str, plates: set[str], worked_at: set[str]) -> bool:
    if task.type == "return_home":
        return bool(_HOME_SAID.search(text))
    if task.type == "go_to":
        place = str(task.params.get("place"))
        if _MOTION_SAID.search(text):
            return True
        # a drive said by its place alone ("Samurai, waypoint 3"), not one to a place the clause never names
        # ("ok both of you listen up" -> both go_to stack pink 4)
        named = _PLACE_SAID.get(place.split("_")[0])
        return place not in worked_at and (named is None or bool(named.search(text)))
    if task.type == "collect_cherries":
        return bool(_CHERRIES_SAID.search(text))
    if task.type == "wait":
        return bool(_WAIT_SAID.search(text))
    if task.type == "fill_basket":
        # ("take the layers from the one by the basket": the basket a landmark)
        return bool(_PLACE_SAID["basket"].search(_BY_THE_BASKET.sub(" ", text)))
    if task.type == "build_cake" and plates:
        return str(task.params.get("plate", "")).rsplit("_", 1)[-1] in plates
    return True


_BUILD_SAID = re.compile(r"\b(?:build\w*|bu?ild|make|makes|making|bake\w*|layers?|legendary|recipe|tiers?|brown|yellow|"
                         r"pink|sponge|cream|icing)\b", re.I)


def _a_steals_drop(task: Task, stolen_to: set[str], text: str) -> bool:
    """A cake the model wrote on the plate a steal of the clause puts its cake on, in a clause that says no
    building ("take the cake on their plate 3 to our plate 3": the steal's drop, not a cake of ours)."""
    return task.type == "build_cake" and str(task.params.get("plate")) in stolen_to and not _BUILD_SAID.search(text)


_COLLECT_SAID = re.compile(r"\b(?:collect\w*|grab\w*|take|takes|taking|get|gets|getting|pick\w*|fetch\w*|load\w*|gather\w*|"
                           r"from|frm|supports?|dispens\w*|rack|holder)\b|support_", re.I)


def _the_cherrys_collect(task: Task, items: Sequence[tuple[str, Item]], text: str) -> bool:
    """Cherries collected, none said, beside a cherry on a cake in a clause that says no collecting ("then put a
    cherry on the cake already standing on our plate 4"): the model's own trip for the cherry, which the tree
    makes anyway where the robot holds none."""
    return task.type == "collect_cherries" and not task.params and not _COLLECT_SAID.search(text) and any(
        isinstance(it, Task) and it.type == "cherry_on_cake" for _, it in items)


_MERGED = ("collect_cherries", "fill_basket", "build_cake", "cherry_on_cake", "funny_action")


def _one_task(a: Task, b: Task, text: str) -> Task | None:
    """Two tasks of one kind the model wrote side by side for one thing said ("collect_cherries support
    north ; collect_cherries 10", "build_cake plate 5 any ; build_cake plate 5 legendary", a show written twice
    for "do your dance thing, the funny action"), as one; None when
    they are two things."""
    if a.robot != b.robot or a.type != b.type or a.type not in _MERGED:
        return None
    if a.type == "build_cake":
        if a.params.get("plate") != b.params.get("plate"):
            return None
        legendary = bool(re.search(r"\blegendary\b", text, re.I))
        fits = [t for t in (a, b) if (t.params.get("recipe") == "legendary") == legendary] or [a]
        return max(fits, key=lambda t: len(t.params))  # the one that says more ("layers yellow pink")
    if any(a.params[k] != b.params[k] for k in a.params.keys() & b.params.keys()):
        return None
    if a.type == "cherry_on_cake":
        return a if a.params == b.params else None  # a cake scores one cherry on top
    if re.search(r"\b(?:then|and then|again|another|twice|more)\b", text, re.I):
        return None  # "take 3 from the north rack, then 3 more": two collections
    return Task(a.robot, a.type, {**a.params, **b.params})


def _from_the_support_driven_to(before: Task, task: Task) -> Task:
    """Cherries collected with no support, written after a drive to one ("north support grab 5 cherries" ->
    go_to support north ; collect_cherries 5): that support's (the drive itself stays only where a word of
    motion says it)."""
    place = str(before.params.get("place", ""))
    if task.type != "collect_cherries" or "support" in task.params or before.type != "go_to" or \
            before.robot != task.robot or not place.startswith("support_"):
        return task
    return Task(task.robot, task.type, {"support": place, **task.params})


def _merged(text: str, items: Sequence[tuple[str, Item]]) -> tuple[tuple[str, Item], ...]:
    out: list[tuple[str, Item]] = []
    for who, item in items:
        if out and isinstance(item, Task) and isinstance(out[-1][1], Task) and out[-1][0] == who:
            item = _from_the_support_driven_to(out[-1][1], item)  # type: ignore[arg-type]
            one = _one_task(out[-1][1], item, text)  # type: ignore[arg-type]
            if one is not None:
                out[-1] = (who, one)
                continue
        out.append((who, item))
    return tuple(out)


# ("the south one", "from north": a support too, when counting those a clause names)
_SUPPORT_NAMED = re.compile(r"\b(north|south|blue|green)\s+(?:support|one|rack|side|dispenser|holder)\b|"
                            r"\bsupport_(north|south|blue|green)\b|\bfrom\s+(?:the\s+)?(north|south)\b", re.I)
_THEIR_PLATE_NAMED = re.compile(r"\b(?:their|opponents?'?|enemy'?s?)\s+plates?\s+([1-5])\b", re.I)
_OUR_PLATE_NAMED = re.compile(r"(?<!their )(?<!opponent )(?<!opponents )(?<!opponents' )(?<!enemy )(?<!enemy's )"
                              r"\bplates?\s+([1-5])\b(?!\s*(?:,|and|&|or|n)\s*\d)", re.I)


def _named(text: str) -> tuple[set[str], set[str], set[str]]:
    """The supports, plates of theirs and plates of ours a clause names."""
    return ({"".join(said).lower() for said in _SUPPORT_NAMED.findall(text)}, set(_THEIR_PLATE_NAMED.findall(text)),
            set(_OUR_PLATE_NAMED.findall(_THEIR_PLATE_NAMED.sub(" ", text))))


def _as_said(task: Task, named: tuple[set[str], set[str], set[str]], items: Sequence[tuple[str, Item]]) -> Task:
    """The task with the one support, or the one plate of ours or theirs, its clause names (``_named``), where
    the model wrote another ("We're green today. Shogun, go to the blue support" -> go_to support green). A
    clause that names two of a kind, or none, leaves the model's reading; so does a value another task of its
    kind in the clause already has (the unsaid one is dropped after)."""
    supports, theirs, ours = named
    written = {str(v) for _, it in items if isinstance(it, Task) and it.type == task.type and it is not task
               for v in it.params.values()}

    def one(task: Task, key: str, said: set[str], name: str) -> Task:
        value = str(task.params.get(key, ""))
        if len(said) != 1 or not value.startswith(name.format("")):
            return task
        meant = name.format(next(iter(said)))
        if value == meant or meant in written:
            return task
        return Task(task.robot, task.type, {**task.params, key: meant})

    if task.type == "go_to" and str(task.params.get("place", "")).startswith("support_") or \
            task.type == "collect_cherries":
        return one(task, "place" if task.type == "go_to" else "support", supports, "support_{}")
    if task.type in ("build_cake", "cherry_on_cake"):
        return one(task, "plate", ours, "plate_{}")
    if task.type == "steal_cake":
        return one(one(task, "from_plate", theirs, "opponent_plate_{}"), "to_plate", ours, "plate_{}")
    return task


def unsaid_dropped(text: str, items: Sequence[tuple[str, Item]]) -> tuple[tuple[str, Item], ...]:
    """The items of a clause without a lone task the clause does not say: a trip home with no word for
    one, a drive with no word of motion to where another of its tasks is done anyway, cherries collected or a wait with no word for them, a cake on a plate other than the
    clause's ("build a two-layer cake on plate 5" -> plate 2 beside plate 5). A task inside a retry or
    fallback is the model's reading of a wrapper that was said, and stays. Two tasks of one kind written
    side by side for one thing said are one (``_one_task``); who does a task, a cake's recipe, a take's stack
    and the order of takes and drives are first put as the clause says them (``as_said``)."""
    items = to_the_named(text, tuple(one_robot(who, it, text) for who, it in _merged(text, items)))
    named = _named(text)
    items = tuple((who, _as_said(it, named, items) if isinstance(it, Task) else it) for who, it in items)
    items = tuple((who, stack_said(it, text, items) if isinstance(it, Task) else it) for who, it in items)
    items = drives_as_said(text, takes_first(cakes_in_said_order(text, legendary_said(text, items))))
    plates = {d for m in PLATES_SAID.finditer(text) for d in re.findall(r"\d", m.group(1))}
    worked_at = {p for _, it in items if isinstance(it, Task) and it.type != "go_to" for p in _places(it)}
    stolen_to = {str(it.params.get("to_plate")) for _, it in items if isinstance(it, Task) and it.type == "steal_cake"}
    kept = tuple((who, it) for who, it in items if not isinstance(it, Task) or (
        _said(it, text, plates, worked_at) and not _a_steals_drop(it, stolen_to, text)
        and not _the_cherrys_collect(it, items, text)))
    if kept:
        return kept
    if all(isinstance(it, Task) and it.type == "go_to" for _, it in items) and \
            not any(p.search(text) for p in _PLACE_SAID.values()):
        return ()  # drives in a clause that names no place at all ("ok both of you listen up")
    return tuple(items)  # nothing better is known: the model's reading stands rather than an empty order
