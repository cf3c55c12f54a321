"""What an operator says by reference, spelt out before the model reads it.

- A recipe given by its layers: "with sponge at the bottom, then cream, icing on
  top", "brown, yellow, pink", "brown then yellow, pink on top" is the legendary
  recipe (brown at the bottom, yellow in the middle, pink on top), which the
  program names ``legendary``; the layers become that word.
- "do the same on plate 4" repeats the last order said with a plate, on plate 4:
  "build a legendary cake on plate 5, then do the same on plate 3" is two cakes.

Pure and deterministic; each change is returned as (before, after).
"""
from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import replace

from ..names import OUR_ROBOTS
from .edits import recorded
from .program import Item, Task, Wrapper
from .recipes import RECIPE_PATTERN

_COLOR = r"(?:brown|yellow|pink)"
# Words that may sit between the colours of a recipe said by its layers.
_GLUE = (r"(?:\s+|\s*(?:,|\band\b|\bthen\b|\bat\b|\bon\b|\bthe\b|\bbottom\b|\btop\b|\bin\b|\bmiddle\b|\bcenter\b|"
         r"\bnext\b|\bover\b|\babove\b|\bthan\b|\bit\b|\blayers?\b|\bfirst\b|\bsecond\b|\bthird\b|\blast\b|\bfinally\b|"
         r"\bwith\b|\bas\b|\bbase\b|\b-+\b|/|>)\s*)*")
_RECIPE = re.compile(rf"(?:\bwith\s+(?:a\s+)?)?(?:\bthe\s+)?\b(?P<a>{_COLOR})\b{_GLUE}\b(?P<b>{_COLOR})\b{_GLUE}"
                     rf"\b(?P<c>{_COLOR})\b(?:\s+(?:on|at)\s+(?:the\s+)?(?:top|bottom))?(?:\s+like always)?", re.I)
_POSITION = re.compile(rf"\b(?P<color>{_COLOR})\b\s+(?:layer\s+)?(?:at|on|in)\s+(?:the\s+)?(?P<where>bottom|top|middle)",
                       re.I)
_SUPPORT_SAID = re.compile(r"\bthe\s+(?:blue|green|north|south)\s+support\b|\b(?:the\s+)?support_(?:blue|green|north|south)\b",
                           re.I)
_SAME = re.compile(r"\b(?:do|does|make|build)?\s*(?:the\s+)?same(?:\s+(?:thing|again|here))*\s*,?\s+"
                   r"(?:(?:but|only|just)\s+)?(?:(?:on|for|at|with|to|onto)\s+(?P<plate>(?:our\s+)?plates?\s+\d(?:\s*(?:,|and|&)\s*(?:plate\s+)?\d)*)|"
                   r"(?:from|at|with|on|using)\s+(?P<support>" + _SUPPORT_SAID.pattern + "))", re.I)
_RECIPE_AFTER = re.compile(r"\s*[,:]?\s*(?:" + RECIPE_PATTERN + ")", re.I)
# A plate said for an order; "on our home" is the home plate (the alias of "home plate").
_PLATE = re.compile(r"\bplates?\s+\d(?:\s*(?:,|and|&)\s*\d)*|(?<=\bon )(?:our\s+)?home\b", re.I)
_LEAD = re.compile(r"^\s*(?:(?:um+|uh+|ok|okay|so|well|right|pls|please)[, ]+)*"
                   r"(?:(?:black\s+)?samurai|(?:orange\s+)?shogun|bs|os)?\s*[,:]?\s*"
                   r"(?:(?:first|then|and|next|after that|begin by|start by|start with|you|u|will|are going to|"
                   r"is going to|is gonna|gonna|should|must)[, ]+)*", re.I)


def _legendary_order(span: str, colors: list[str]) -> bool:
    """The three colours of the span make the legendary recipe: said bottom to top, or placed so."""
    if sorted(colors) != ["brown", "pink", "yellow"]:
        return False
    where = {m.group("color").lower(): m.group("where").lower() for m in _POSITION.finditer(span)}
    if not where:
        return colors == ["brown", "yellow", "pink"]
    return where.get("brown", "bottom") == "bottom" and where.get("pink", "top") == "top" and \
        where.get("yellow", "middle") == "middle"


def _recipes(text: str, changes: list[tuple[str, str]]) -> str:
    out = text
    for m in reversed(list(_RECIPE.finditer(text))):
        colors = [m.group(k).lower() for k in "abc"]
        if not _legendary_order(m.group(0), colors):
            continue
        clause_start = max(text.rfind(s, 0, m.start()) for s in (".", ";", "!", "?", ":"))
        ends = [i for i in (text.find(s, m.end()) for s in (".", ";", "!", "?")) if i >= 0]
        # the cake may be said before a colon: "build a cake on plate 1: brown at the bottom, ..."
        sentence_start = max(text.rfind(s, 0, m.start()) for s in (".", ";", "!", "?"))
        sentence = text[sentence_start + 1:min(ends) if ends else len(text)]
        if not re.search(r"\b(?:cakes?|plates?)\b", sentence, re.I) or \
                re.match(r"\s*(?:stacks?|layers?)\b", text[m.end():], re.I):
            continue  # colours of stacks to take, not a cake's layers
        if re.search(r"\b(?:grab|take|pick|get|fetch|collect|load|bring)\w*\s+(?:up\s+)?(?:the\s+)?$",
                     text[clause_start + 1:m.start()], re.I):
            continue
        if text[clause_start:clause_start + 1] == ":" and not text[clause_start + 1:m.start()].strip():
            clause_start = sentence_start  # the recipe after a colon: the cake is said before it
        clause = out[clause_start + 1:m.start()]
        cake = re.search(r"\b(an?\s+)?(?:\d+\s*-?\s*layers?\s+)?cakes?\b(?!.*\bcakes?\b)", clause, re.I)
        if cake is not None and not re.search(r"legendary", clause, re.I):
            # "build a cake on plate 3 with brown ..., pink on top" -> "build a legendary cake on plate 3"
            at = clause_start + 1 + cake.start()
            word = "a legendary cake" if cake.group(1) else "legendary " + cake.group(0)
            new = out[:at] + word + out[at + len(cake.group(0)):m.start()].rstrip(" ,:") + out[m.end():]
            changes.append((m.group(0), "legendary"))
            out = new
        else:
            said = "legendary" if re.search(r"legendary", clause, re.I) or cake else "a legendary cake"
            changes.append((m.group(0), said))
            out = out[:m.start()] + said + out[m.end():]
    return out


_ROBOT = re.compile(r"\b(?:(?:black\s+)?samurai|(?:orange\s+)?shogun|bs|os)\b", re.I)
_ADDRESS = re.compile(r"\s*(?:(?:and|then|now|ok|so|um+|uh+)[, ]+)*(?:(?:black\s+)?samurai|(?:orange\s+)?shogun|bs|os|you)"
                      r"\s*[,:]?\s*(?:(?:you|u|will|should|can|pls|please|just|now)[, ]+)*", re.I)


def _what_changes(m: re.Match[str]) -> tuple[re.Pattern[str], str]:
    """What a "do the same" changes in the order it repeats: its plate, or its support."""
    if m.group("plate"):
        return _PLATE, "plate " + re.findall(r"\d", m.group("plate"))[0]
    return _SUPPORT_SAID, m.group("support")


def _same_as_teammate(text: str, m: re.Match[str]) -> str | None:
    """ "Samurai, build a cake on plate 4, then a cherry on it. Shogun, same again on plate 2": every order
    said to the robot before, from its name to this sentence, on the new plate (None: not so said)."""
    start = max(text.rfind(s, 0, m.start()) for s in (".", ";", "!", "?")) + 1
    if not _ADDRESS.fullmatch(text[start:m.start()]):
        return None
    names = list(_ROBOT.finditer(text, 0, start))
    if not names:
        return None
    block = text[names[-1].end():start].strip(" ,:;.!?")
    said, new = _what_changes(m)
    if not said.search(block) or len(block.split()) < 3:
        return None
    return said.sub(new, block)


def _joined(before: str, said: str, after: str) -> str:
    """The repeated order put where "same" was, a word apart from the words around it (the match may
    start right after a name: "Shogun same on plate 4")."""
    gap = " " if before and not before[-1].isspace() else ""
    return before + gap + said + after


def _same(text: str, changes: list[tuple[str, str]]) -> str:
    while True:
        m = _SAME.search(text)
        if m is None:
            return text
        whole = _same_as_teammate(text, m)
        if whole is not None:
            changes.append((m.group(0), whole))
            text = _joined(text[:m.start()], whole, text[m.end():])
            continue
        before = text[:m.start()]
        said, new = _what_changes(m)
        # The last order with a plate (a support): from the start of its clause to its end, robot and ordering
        # words dropped.
        plates = list(said.finditer(before))
        if not plates:
            return text
        last = plates[-1]
        start = max(before.rfind(s, 0, last.start()) for s in (".", ";", "!", "?", ":")) + 1
        recipe = _RECIPE_AFTER.match(before, last.end()) if said is _PLATE else None  # "on plate 4, brown then pink"
        end = re.compile(r"[.;!?,]|\b(?:and|then|n)\b").search(before, recipe.end() if recipe else last.end())
        order = before[start:end.start() if end else len(before)]
        cut = re.search(r",?\s*\b(?:then|and then|and)\s*$|,\s*$", order)
        order = order[:cut.start()] if cut else order
        order = _LEAD.sub("", order).strip(" ,")
        if not order:
            return text
        numbers = re.findall(r"\d", m.group("plate")) if m.group("plate") else [None]
        # "then do the same on plate 2 and plate 3": the order once for each plate
        repeated = ", then ".join(said.sub(new if n is None else f"plate {n}", order) for n in numbers)
        changes.append((m.group(0), repeated))
        text = _joined(text[:m.start()], repeated, text[m.end():])


# "then put a cherry on it", "a cherry on that same cake", "cherry on top": the cake of the last plate of
# ours said before (a stolen cake's too: "to our plate 2"); "on each of them": every plate of that list.
_CHERRY_ON_IT = re.compile(r"\b(?P<what>cherr(?:y|ies)|one)\s+(?:on|onto|atop)\s+(?:top\s+of\s+)?"
                           r"(?P<it>it|them|top|that(?:\s+same)?\s+cake|the same cake|"
                           r"this cake|the cake|(?:each|both) of (?:the|his|her|their|samurai'?s|shogun'?s|ur|your) cakes|"
                           r"(?:each\s+)?(?:the\s+)?(?:samurai|shogun)'?s?\s+cakes?)"
                           r"\b(?!\s+(?:on|at)\s+(?:our\s+)?plate)", re.I)
_OUR_PLATES = re.compile(r"(?<!their )(?<!opponent )(?<!opponents )(?<!enemy )\bplates?\s+(\d(?:\s*(?:,|and|&)\s*\d)*)",
                         re.I)


def _cherry_on_it(text: str, changes: list[tuple[str, str]]) -> str:
    def cherry_plates(m: re.Match[str]) -> str | None:
        lists = list(_OUR_PLATES.finditer(text, 0, m.start()))
        if not lists:
            return None
        numbers = re.findall(r"\d", lists[-1].group(1))
        every = re.search(r"each|both|them|all", m.group("it"), re.I)
        if every and len(numbers) == 1:  # "a cake on plate 2 and another on plate 4, a cherry on each"
            start = max(text.rfind(s, 0, m.start()) for s in (".", ";", "!", "?")) + 1
            numbers = list(dict.fromkeys(n for lst in lists if lst.start() >= start
                                         for n in re.findall(r"\d", lst.group(1)))) or numbers
        plates = numbers if every else numbers[-1:]
        return f"{m.group('what')} on the cake on plate {plates[0]}" + "".join(
            f", then put a cherry on the cake on plate {p}" for p in plates[1:])

    return _CHERRY_ON_IT.sub(recorded(cherry_plates, changes), text)


_BUILD_IT_THERE = re.compile(r"\b(?:go|drive|head|move)\s+to\s+(?:our\s+)?plate\s+(\d)\s*(?:,|and|then|n)\s*(?:then\s+)?"
                             r"(build|make|bake)\s+it\b", re.I)
_LAYERS_OF_A_STACK = re.compile(r"\b(?:the\s+)?(brown|yellow|pink)\s+(?:layers\s+)?(?:from|at|off|of)\s+(?:the\s+)?(?:\1\s+)?"
                                r"stack\s+(\d)\b",
                                re.I)


# "collect ten cherries, put nine in the basket and the last one on the cake": a cherry.
_ONE_CHERRY = re.compile(r"\b(put|drop|place|stick|add|set)\s+(?:the\s+last\s+one|the\s+other\s+one|one|the\s+last)\s+"
                         r"(on|onto|atop)\b", re.I)


# "take brown 1, yellow 1, pink 1", "bs: pink 4 -> yellow 4": a stack by its colour and number.
_COLOR_NUMBER = re.compile(r"(?<!\bstack )(?<!\bplate )\b(brown|yellow|pink)\s+([1-4])\b(?!\s*-?\s*(?:layers?|x\b|times|cherr|"
                           r"sec|s\b|points?|pts|cakes?))", re.I)


# "steal from their 2 to our 1": a plate by its number alone.
_PLATE_BY_NUMBER = re.compile(r"\b(their|our|r)\s+([1-5])\b(?!\s*(?:-|cherr|chr|layers?|points?|pts|sec|s\b|robots?|of\b|cakes?|"
                              r"stacks?|plates?|x\b|times))", re.I)


def _spelt_out(text: str, changes: list[tuple[str, str]]) -> str:
    def build(m: re.Match[str]) -> str:
        return f"{m.group(2)} a cake on plate {m.group(1)}"

    def layers(m: re.Match[str]) -> str:
        return f"the {m.group(1).lower()} stack {m.group(2)}"

    def cherry(m: re.Match[str]) -> str | None:
        return f"{m.group(1)} a cherry {m.group(2)}" if re.search(r"\bcherr", text[:m.start()], re.I) else None

    text = _LAYERS_OF_A_STACK.sub(recorded(layers, changes), _BUILD_IT_THERE.sub(recorded(build, changes), text))
    def numbered(m: re.Match[str]) -> str:
        said_the = re.search(r"\bthe\s+$", m.string[:m.start()], re.I)
        return f"{'' if said_the else 'the '}{m.group(1).lower()} stack {m.group(2)}"

    text = _COLOR_NUMBER.sub(recorded(numbered, changes), text)
    text = _PLATE_BY_NUMBER.sub(recorded(lambda m: f"{m.group(1)} plate {m.group(2)}", changes), text)
    return _ONE_CHERRY.sub(recorded(cherry, changes), text)


def resolve_references(text: str) -> tuple[str, list[tuple[str, str]]]:
    changes: list[tuple[str, str]] = []
    text = _spelt_out(text, changes)
    text = _recipes(text, changes)
    text = _same(text, changes)
    text = _cherry_on_it(text, changes)
    return text, changes


# ---------------------------------------------------------------- in the programs read
# A clause read alone loses what "it" was: "build a cake on plate 3" and "then put a cherry on it" are two
# clauses, and the second's plate is the model's guess. A cherry whose clause names no plate goes on the
# cake placed last before it (built, or stolen to a plate of ours); "your own cake", and a cherry for
# both robots ("each of you, a cherry on your cake"), on each robot's own last cake. Cherries collected
# with no support said, right after driving to one ("go to the north rack and take six there"), come
# from that support; "put them in the basket" after collecting five is five.
_SAYS_A_PLATE = re.compile(r"\bplates?\s+\d|\bhome\s+plate\b|\b\d(?:st|nd|rd|th)?\s+plate\b", re.I)
# "put one on the cake on plate 2", "a cherry on the cake already on plate 1": a cherry on a cake that stands
# there, which the model, seeing a cake and a plate, may read as a cake to build.
_ON_A_CAKE = re.compile(r"\bcherr\w*|\bcakes?\s+(?:that\s+is\s+|that'?s\s+|which\s+is\s+)?already\b|"
                        r"\b(?:1|one|it|them)\s+(?:on|onto)\s+(?:the|that|this)\s+cake\b|\b(?:put|place|drop|stick|add|set)\w*\s+(?:it|one|them|the last one)\s+"
                        r"(?:on|onto|atop)\s+(?:top\s+of\s+)?(?:the|that|this|his|her|its|their|our)?\s*cakes?\b", re.I)
_BUILD_WORDS = re.compile(r"\b(?:build|builds|building|built|make|makes|bake|bakes|assemble|stack them|layers?|"
                          r"legendary|recipe|brown|yellow|pink)\b", re.I)
_MOTION = re.compile(r"\b(?:go|goes|drive\w*|head\w*|move\w*|visit\w*|park\w*|travel\w*|navigat\w*|come|stand\w*|"
                     r"stop\w*|reach\w*|roll\w*|wait\w*|stay\w*|be at|get to)\b", re.I)
_ROBOT_NAMES = (("black_samurai", r"(?:black\s+)?samurai|bs"), ("orange_shogun", r"(?:orange\s+)?shogun|os"))
_TOO = re.compile(r"(?:and\s+|n\s+)?(?P<robot>(?:black\s+)?samurai|(?:orange\s+)?shogun|bs|os)\s*,?\s*"
                  r"(?:too|as well|also|the same|same)\s*[.!]*", re.I)
# "Samurai builds a legendary cake on plate 2 and Shogun builds one on plate 4": that recipe again.
_ONE_LIKE_IT = re.compile(r"\b(?:one|another|same)\b", re.I)
_RECIPE_SAID = re.compile(r"\b(?:legendary|layers?|any|anything|whatever|colou?rs?|brown|yellow|pink|recipe)\b", re.I)
_ON_EACH = re.compile(r"\bon\s+(?:each|both|all|every)(?:\s+(?:of\s+)?(?:them|those|these|the|our|his|her|"
                      r"(?:black\s+)?samurai'?s?|(?:orange\s+)?shogun'?s?)?\s*(?:cakes?|ones?|plates?)?)?\b", re.I)
_JUST_A_CHERRY = re.compile(r"\bcherr(?:y|ies)\b", re.I)
_GATHER_WORDS = re.compile(r"\d|\b(?:basket|bskt|collect\w*|grab\w*|get|gets|take|takes|pick\w*|fetch\w*|gather\w*|"
                           r"supports?|support_\w+|racks?|dispensers?|holders?|fill\w*|load\w*|from|frm|some|all|"
                           r"many|few|several|more|[a-z]+teen|twenty|thirty|forty)\b", re.I)
_STAYS = ("wait", "estimate_score", "collect_cherries")  # tasks done where the robot stands
_SAYS_A_SUPPORT = re.compile(r"\bsupports?\b|\bsupport_\w+", re.I)
_OWN_CAKE = re.compile(r"\b(?:his|her|ur|your|its|their)\s+(?:own\s+)?cakes?\b|\bown\s+cakes?\b", re.I)


def _cake_plate(task: Task) -> str | None:
    if task.type == "build_cake":
        plate = task.params.get("plate")
    elif task.type == "steal_cake":
        plate = task.params.get("to_plate")
    else:
        return None
    return str(plate) if plate and plate != "any" else None


def repeats_for_another_robot(text: str) -> bool:
    """The clause only hands the orders just said to another robot ("os too", "and Shogun as well")."""
    return _TOO.fullmatch(text.strip()) is not None


def _for_robot(item: Item, robot: str) -> Item:
    if isinstance(item, Wrapper):
        return replace(item, tasks=tuple(replace(t, robot=robot) for t in item.tasks))
    return replace(item, robot=robot)


def resolve_program_references(parts: Sequence[tuple[str, Sequence[tuple[str, Item]]]]) -> list[list[tuple[str, Item]]]:
    """The items of each (clause, items) part, a cherry said without a plate put on the cake before it and
    cherries said without a support taken where the robot went, a basket filled with what was collected.

    Where nothing was said before, the model's reading stands (nothing better is known)."""
    last_any: str | None = None
    last_own: dict[str, str] = {}
    last_support: dict[str, str | None] = {}  # robot -> the support its last go_to drove to
    collected: dict[str, int | None] = {}  # robot -> the cherries it collected since it last filled the basket
    out: list[list[tuple[str, Item]]] = []
    last_cake: Task | None = None  # the last cake to build, whose recipe "one on plate 4" repeats
    cakes: list[str] = []  # plates a cake was placed on, in the order said
    for text, items in parts:
        too = _TOO.fullmatch(text.strip())
        if too and out and out[-1] and not any(who == "both" for who, _ in out[-1]):
            # "bs home b4 90, os too": the orders just said, for the robot named now
            robot = next(r for r, pattern in _ROBOT_NAMES if re.fullmatch(pattern, too.group("robot"), re.I))
            items = [(robot, _for_robot(it, robot)) for _, it in out[-1]]
        free = not _SAYS_A_PLATE.search(text)
        own = bool(_OWN_CAKE.search(text))
        kept: list[tuple[str, Item]] = []
        if last_any is not None and len(text.split()) <= 8 and _JUST_A_CHERRY.search(text) and \
                not _GATHER_WORDS.search(text) and "?" not in text and items and not any(
                isinstance(it, Task) and it.type == "cherry_on_cake" for _, it in items):
            # "then cherry", "+ cherry", "cherry too": a cherry on the cake, read as a trip to fetch cherries
            who = items[0][0]
            items = [(who, Task(who, "cherry_on_cake", {"plate": "plate_1"}))]
        cherries = [(who, it) for who, it in items if isinstance(it, Task) and it.type == "cherry_on_cake"]
        if free and cherries and len(cakes) > 1 and _ON_EACH.search(text):
            # "then cherries on both", "a cherry on each of those cakes": every cake placed so far ("both":
            # the last two), by whoever the cherry was given to
            who = cherries[0][0]
            plates = cakes[-2:] if re.search(r"\bboth\b", _ON_EACH.search(text).group(0), re.I) else cakes
            items = [it for it in items if it not in cherries] + [
                (who, Task(who, "cherry_on_cake", {"plate": p})) for p in plates]
            free = False
        if re.search(r"\bcakes?\b", text, re.I) and not re.search(r"\bcherr|\bsteal|\btheir\b|\bopponent|\benemy", text, re.I) \
                and not _MOTION.search(text):
            # "bs -> cake plate 3": a cake to build there, read as a drive to the plate
            items = [(who, Task(it.robot, "build_cake", {"plate": str(it.params["place"]), "recipe": "any"}))
                     if isinstance(it, Task) and it.type == "go_to" and str(it.params.get("place", "")).startswith("plate_")
                     else (who, it) for who, it in items]
        on_a_cake = _ON_A_CAKE.search(text) and not _BUILD_WORDS.search(text)
        cherried = {it.params.get("plate") for _, it in items if isinstance(it, Task) and it.type == "cherry_on_cake"}
        for who, item in items:
            if on_a_cake and isinstance(item, Task) and item.type == "build_cake" and \
                    item.params.get("plate") not in cherried:  # "a cake on plate 2 with a cherry": both
                item = Task(item.robot, "cherry_on_cake", {"plate": item.params.get("plate", "plate_1")})
            if isinstance(item, Task) and item.type == "build_cake" and last_cake is not None and \
                    _ONE_LIKE_IT.search(text) and not _RECIPE_SAID.search(text) and \
                    item.params.get("recipe") == "any" and "colors" not in item.params:
                recipe = {k: v for k, v in last_cake.params.items() if k in ("recipe", "colors")}
                item = replace(item, params={**item.params, **recipe})
            if isinstance(item, Task) and item.type == "build_cake":
                last_cake = item
            tasks = item.tasks if isinstance(item, Wrapper) else (item,)
            cherry = isinstance(item, Task) and item.type == "cherry_on_cake" and free
            there = last_support.get(who) if who != "both" else None
            if isinstance(item, Task) and item.type == "fill_basket" and "count" not in item.params and \
                    not re.search(r"\d", text) and (held := collected.get(who)) is not None:
                item = replace(item, params={**item.params, "count": held})
            if isinstance(item, Task) and item.type == "collect_cherries" and "support" not in item.params and \
                    there and not _SAYS_A_SUPPORT.search(text):
                item = replace(item, params={**item.params, "support": there})
            each_own = who == "both" or (who == "any" and own)  # "each will put a cherry on its own cake"
            if cherry and each_own and len(set(last_own.get(r, last_any) for r in OUR_ROBOTS)) > 1:
                kept.extend((r, replace(item, robot=r, params={**item.params, "plate": last_own.get(r, last_any)}))
                            for r in OUR_ROBOTS)
            elif cherry and last_any is not None:
                plate = last_own.get(who, last_any) if who == "both" or own else last_any
                kept.append((who, replace(item, params={**item.params, "plate": plate})))
            else:
                kept.append((who, item))
            for task in tasks:
                for r in (OUR_ROBOTS if who == "both" else (who,)):
                    if task.type == "collect_cherries":
                        count = task.params.get("count")
                        collected[r] = int(count) if count is not None else None
                    elif task.type == "fill_basket":
                        collected[r] = None
                if task.type not in _STAYS:  # the robot drove elsewhere (or to a support)
                    place = str(task.params.get("place", "")) if task.type == "go_to" else ""
                    for r in (OUR_ROBOTS if who == "both" else (who,)):
                        last_support[r] = place if place.startswith("support_") else None
                plate = _cake_plate(task)
                if plate is not None:
                    last_any = plate
                    cakes = [p for p in cakes if p != plate] + [plate]
                    for r in (OUR_ROBOTS if who == "both" else (who,)):
                        last_own[r] = plate
        out.append(kept)
    return out
