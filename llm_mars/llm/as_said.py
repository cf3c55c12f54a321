"""The model's reading of a clause put right where the clause itself says otherwise.

Who does a task (the robot a clause is said to, not the one carried in before it; one robot for a task
at one plate that the model gave both), a cake's recipe ("plate 1 legendary"), a take's stack ("brown
layers from the brown stack 2"), and the order of a clause's takes and drives (a cake's layers before
it; waypoints in the order said). Each reads the clause's words and the items the model wrote for it;
what the clause does not say, the model's reading keeps.

Pure: the same clause and items give the same items.
"""
from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import replace

from ..names import OUR_ROBOTS
from .decompose import robots_addressed, robots_named, said_to_both
from .program import Item, Task, for_robot
from .robot_words import ROBOT_SAID

# "plates 1 and 3", "plate 4": the plates of ours a clause names by number.
PLATES_SAID = re.compile(r"\bplates?\s+(\d(?:\s*(?:,|and|&|or|then|n)\s*\d)*)", re.I)

# A clause said to both robots ("both of you, ...", "Both robots, ..." as decompose carries it on).
_TO_BOTH = re.compile(r"\b(?:both\s+(?:of\s+)?(?:you|u|ya|robots|bots)|(?:you|u)\s+(?:two|both)|each\s+of\s+(?:you|u)|"
                      r"the\s+two\s+of\s+(?:you|u)|they\s+(?:each|both)|everyone|all\s+of\s+you)\b", re.I)
# "Black Samurai, ...", "ok then samurai announce 120": a clause said to a robot.
_OPENS_WITH_A_ROBOT = re.compile(rf"^\W*(?:(?:ok|okay|so|and|then|now|uh+|um+)\W+)*{ROBOT_SAID}\b(?!'s)", re.I)
# Tasks done at one plate: one cake a plate, one cherry a cake, one steal a cake.
_AT_ONE_PLATE = ("build_cake", "cherry_on_cake", "steal_cake")


def one_robot(who: str, item: Item, text: str) -> tuple[str, Item]:
    """Who does a task the model gave both robots: the robot the clause names, else one of them ("any"), where the task is done at one plate the
    clause names and the clause is not said to both ("cakes on plates 1 and 2, legendary both, cherry on each":
    the two robots do not each put a cherry on each cake)."""
    if who != "both" or not isinstance(item, Task) or item.type not in _AT_ONE_PLATE or _TO_BOTH.search(text):
        return who, item
    plate = str(item.params.get("to_plate" if item.type == "steal_cake" else "plate", "")).rsplit("_", 1)[-1]
    said = {d for m in PLATES_SAID.finditer(text) for d in re.findall(r"\d", m.group(1))}
    if plate not in said:
        return who, item
    named = robots_named(text)  # ("Orange Shogun, a cherry on each of the cakes on plates 2 and 4": Shogun's)
    one = next(iter(named)) if len(named) == 1 else "any"
    return one, Task(one, item.type, dict(item.params))


def stack_said(task: Task, text: str, items: Sequence[tuple[str, Item]]) -> Task:
    """A take of a colour with no stack, where the clause names one stack of that colour that no other take
    of the clause has ("brown layers from the brown stack 2" read as any brown stack)."""
    color = str(task.params.get("color", ""))
    if task.type != "take_layers" or "stack" in task.params or not color:
        return task
    said = {a or b for a, b in re.findall(rf"\b{color}\s+stack\s+([1-4])\b|\bstack_{color}_([1-4])\b", text, re.I)}
    taken = {str(it.params.get("stack")) for _, it in items if isinstance(it, Task) and it.type == "take_layers"}
    if len(said) != 1 or (stack := f"stack_{color}_{next(iter(said))}") in taken:
        return task
    return Task(task.robot, task.type, {"stack": stack, "color": color})


def takes_first(items: tuple[tuple[str, Item], ...]) -> tuple[tuple[str, Item], ...]:
    """A clause's takes written after its one cake, by the cake's robot, go before it: within one clause they are
    the cake's layers ("build a two-layer cake on plate 4 using brown stack 4 for the sponge"), and a take
    after the cake would feed none."""
    cakes = [i for i, (_, it) in enumerate(items) if isinstance(it, Task) and it.type == "build_cake"]
    if len(cakes) != 1:
        return items
    at = cakes[0]
    robot = items[at][0]

    def take(pair: tuple[str, Item]) -> bool:
        return isinstance(pair[1], Task) and pair[1].type == "take_layers" and pair[0] == robot

    if any(take(p) for p in items[:at]) or not any(take(p) for p in items[at + 1:]):
        return items
    after = items[at + 1:]
    return items[:at] + tuple(p for p in after if take(p)) + (items[at],) + tuple(p for p in after if not take(p))


_WAYPOINT_SAID = re.compile(r"\b(?:wp|waypoint)\s*_?([1-4])\b", re.I)


def drives_as_said(text: str, items: tuple[tuple[str, Item], ...]) -> tuple[tuple[str, Item], ...]:
    """One robot's drives to waypoints, written side by side, in the order the clause says the waypoints ("wp 1,
    wp 2, wp 3, wp 4" written 1, 3, 4, 2)."""
    said = _WAYPOINT_SAID.findall(text)
    at = [i for i, (_, it) in enumerate(items)
          if isinstance(it, Task) and it.type == "go_to" and str(it.params.get("place", "")).startswith("wp_")]
    if len(at) < 2 or len(set(said)) != len(said) or at != list(range(at[0], at[0] + len(at))) or \
            len({items[i][0] for i in at}) != 1:
        return items
    drives = [items[i] for i in at]
    if {str(it.params["place"])[3:] for _, it in drives} != set(said):  # type: ignore[union-attr]
        return items
    drives.sort(key=lambda pair: said.index(str(pair[1].params["place"])[3:]))  # type: ignore[union-attr]
    return items[:at[0]] + tuple(drives) + items[at[-1] + 1:]


def to_the_named(text: str, items: tuple[tuple[str, Item], ...]) -> tuple[tuple[str, Item], ...]:
    """A clause said to one robot is that robot's: a task the model gave the other one, or both, is the named
    one's ("samurai announce 120" read as Shogun's announcement)."""
    named = robots_addressed(text)
    if len(named) != 1 or _TO_BOTH.search(text) or said_to_both(text) or not _OPENS_WITH_A_ROBOT.match(text):
        return items  # (a robot named later in the clause may take over from the one carried in)
    (robot,) = named
    return tuple((robot, for_robot(it, robot)) if who in (*OUR_ROBOTS, "both") and who != robot else (who, it)
                 for who, it in items)


_LEGENDARY = re.compile(r"(?<!\bnot\s)(?<!\bno\s)(?<!\bnon\s)(?<!\bnon-)\blegendary\b", re.I)


# ("cake on plate 3, 10 cherries in the basket": no list)
_PLATE_LIST = re.compile(r"\bplates?\s+([1-5](?:\s*(?:,|and|&|then|n)\s*(?:plate\s+)?[1-5]\b)+)"
                         r"(?!\s*(?:\d|-?\s*layers?|cherr|sec|s\b|points?|pts))", re.I)


def cakes_in_said_order(text: str, items: tuple[tuple[str, Item], ...]) -> tuple[tuple[str, Item], ...]:
    """Cakes over a list of plates are built in the list's order ("legendary cakes on plates 1, 2 and 4, then a
    cherry on the one on plate 4"): the model wrote the same cakes in another order. Only where its cakes are
    one robot's and their plates are the list's, each once."""
    said = next((re.findall(r"\d", m.group(1)) for m in _PLATE_LIST.finditer(text)), None)
    at = [i for i, (_, it) in enumerate(items) if isinstance(it, Task) and it.type == "build_cake"]
    plates = [str(items[i][1].params.get("plate", "")).rsplit("_", 1)[-1] for i in at]  # type: ignore[union-attr]
    if said is None or len(set(said)) != len(said) or sorted(plates) != sorted(said) or plates == said \
            or len({items[i][0] for i in at}) != 1:
        return items
    by_plate = {p: items[i] for p, i in zip(plates, at)}
    out = list(items)
    for i, p in zip(at, said):
        out[i] = by_plate[p]
    return tuple(out)


def legendary_said(text: str, items: tuple[tuple[str, Item], ...]) -> tuple[tuple[str, Item], ...]:
    """A cake said to be legendary is legendary: the one cake of a clause that says "legendary" ("a cake of
    three layers on plate 1, the legendary one"), or a cake whose plate the word is said beside ("plate 1
    legendary, plate 4 legendary"): the model wrote it as any."""
    cakes = [it for _, it in items if isinstance(it, Task) and it.type == "build_cake"
             and it.params.get("recipe") == "any" and "colors" not in it.params]
    if not cakes or not _LEGENDARY.search(text):
        return items
    only = len([it for _, it in items if isinstance(it, Task) and it.type == "build_cake"]) == 1

    def said(cake: Task) -> bool:
        n = str(cake.params.get("plate", "")).rsplit("_", 1)[-1]
        return only or bool(re.search(rf"\bplate\s+{n}\s*,?\s*(?:a\s+)?legendary\b|\blegendary(?:\s+(?:cake|one))?\s+"
                                      rf"(?:on\s+)?(?:our\s+)?plate\s+{n}\b", text, re.I))

    return tuple((who, replace(it, params={**it.params, "recipe": "legendary"}) if it in cakes and said(it) else it)
                 for who, it in items)
