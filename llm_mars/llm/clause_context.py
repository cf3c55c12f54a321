"""What a clause read alone cannot know, taken from the clauses read before it.

The model reads a command one clause at a time (decompose.py), so "then put a cherry on it", "os too" or
"take six cherries there" reach it without what "it", "too" and "there" point at. This pass runs over
the programs of a command's clauses, in order, and fills that in from what the clauses before placed,
collected or drove to. Pure and deterministic.
"""
from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import replace

from ..field import load_field
from ..names import OUR_ROBOTS
from .decompose import robots_addressed, robots_named
from .program import Item, Task, Wrapper, for_robot
from .robot_words import NAMED, ROBOT_ALTERNATION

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
                        r"\b(?:1|one|it|them)\s+(?:on|onto)\s+(?:the|that|this)\s+cake\b|"
                        r"\b(?:1|one)\s+(?:on|onto)\s+(?:the\s+)?plate\s+\d\s+cake\b|\b(?:put|place|drop|stick|add|set)\w*\s+(?:it|one|them|the last one)\s+"
                        r"(?:on|onto|atop)\s+(?:top\s+of\s+)?(?:the|that|this|his|her|its|their|our)?\s*cakes?\b", re.I)
_BUILD_WORDS = re.compile(r"\b(?:build|builds|building|built|make|makes|bake|bakes|assemble|stack them|layers?|"
                          r"legendary|recipe|brown|yellow|pink)\b", re.I)
# A drive said in words: without one, "bs -> cake plate 3" is a cake to build on plate 3, not a drive there.
# Not grounding._MOTION_SAID, on purpose: that one (a drive the model wrote stays only if its clause says a
# trip) counts an arrow, a waypoint or "the middle" as a trip, which here would keep the drive of
# "bs -> cake plate 3"; and it has no "wait", which here means the robot is to be at the plate ("wait by
# the cake on plate 3") but there says no drive of its own.
_MOTION = re.compile(r"\b(?:go|goes|drive\w*|head\w*|move\w*|visit\w*|park\w*|travel\w*|navigat\w*|come|stand\w*|"
                     r"stop\w*|reach\w*|roll\w*|wait\w*|stay\w*|be at|get to)\b", re.I)
_TOO = re.compile(rf"(?:and\s+|n\s+)?(?P<robot>{ROBOT_ALTERNATION})\s*,?\s*"
                  r"(?:too|as well|also|the same|same)\s*[.!]*", re.I)
# "Samurai builds a legendary cake on plate 2 and Shogun builds one on plate 4": that recipe again.
_ONE_LIKE_IT = re.compile(r"\b(?:one|another|same)\b", re.I)
_RECIPE_SAID = re.compile(r"\b(?:legendary|layers?|tiers?|tiered|any|anything|whatever|colou?rs?|brown|yellow|pink|recipe)\b", re.I)
_ON_EACH = re.compile(r"\bon\s+(?:each|both|all|every)(?:\s+(?:of\s+)?(?:them|those|these|the|our|his|her|"
                      + "|".join(rf"{named}'?s?" for named in NAMED) + r")?\s*(?:cakes?|ones?|plates?)?)?\b", re.I)
_JUST_A_CHERRY = re.compile(r"\bcherr(?:y|ies)\b", re.I)
_GATHER_WORDS = re.compile(r"\d|\b(?:basket|bskt|collect\w*|grab\w*|get|gets|take|takes|pick\w*|fetch\w*|gather\w*|"
                           r"supports?|support_\w+|racks?|dispensers?|holders?|fill\w*|load\w*|from|frm|some|all|"
                           r"many|few|several|more|[a-z]+teen|twenty|thirty|forty)\b", re.I)
_STAYS = ("wait", "estimate_score", "collect_cherries")  # tasks done where the robot stands
_TO_A_STACK = re.compile(r"\b(?:(?:go|goes|drive|drives|head|heads|move|moves|park|parks|roll|rolls)\s+(?:over\s+|back\s+)?"
                         r"(?:to|by|next\s+to|up\s+to)|goto)\s+(?:the\s+)?(?:(?:brown|yellow|pink)\s+stack|stack\s+(?:brown|yellow|pink))\b",
                         re.I)
_TO_A_STACK_NAMED = re.compile(r"\b(?:go|goes|drive|drives|head|heads|move|moves)\s+(?:over\s+)?to\s+(?:the\s+)?"
                               r"(?P<c>brown|yellow|pink)\s+stack\s+(?P<n>[1-4])\b", re.I)
_TAKE_SAID = re.compile(r"\b(?:take|takes|took|grab\w*|pick\w*|get|gets|collect\w*|nab\w*|fetch\w*|layers?|load\w*|"
                        r"scoop\w*|lift\w*|bring\w*|carry\w*|empty|clear|use)\b", re.I)
_ANOTHER_ON = re.compile(r"\b(?:another(?:\s+one)?|one\s+more|a\s+second\s+one)\s+(?:on|onto|at)\s+(?:our\s+)?plate\s+\d",
                         re.I)
# "build legendary cakes first on plate 1, then on plate 2", "..., same thing on plate 4": a clause of a plate
# alone, after a cake's
_THE_CAKES = re.compile(r"\b(?:the|those|these|both)\s+cakes\b|\beach\s+of\s+the\s+cakes?\b", re.I)
_ONLY_A_PLATE = re.compile(rf"^(?:(?:{ROBOT_ALTERNATION})\s*,\s*)?(?:(?:and\s+)?then\s+|and\s+|also\s+)?"
                           r"(?:(?:do\s+)?(?:the\s+)?same(?:\s+thing)?\s+)?(?:on|onto)\s+(?:our\s+)?plate\s+\d\s*[.!]?$", re.I)
# "go to wp3 then pink stack 3": a clause that is a place alone.
_ONLY_A_PLACE = re.compile(rf"^(?:(?:{ROBOT_ALTERNATION})\s*,\s*)?(?:(?:and\s+)?then\s+|and\s+)?(?:to\s+)?(?:the\s+)?"
                           r"(?:(?:brown|yellow|pink)\s+stack\s+\d|(?:north|south|blue|green)\s+support)\s*[.!]?$", re.I)
_SAYS_A_SUPPORT = re.compile(r"\bsupports?\b|\bsupport_\w+", re.I)
# "go to their plate 2 and steal the cake there": the plate of theirs a clause names by its number.
_THEIR_PLATE = re.compile(r"\b(?:their|opponent'?s?|opponents'?|enemy'?s?|other\s+team'?s?)\s+plates?\s+(\d)\b", re.I)
# "grab a cherry n put it on shogun's cake when it's there": a cherry on the cake the other robot placed.
_ROBOTS_CAKE = re.compile(rf"\b(?P<owner>{ROBOT_ALTERNATION})(?:'s|s)?\s+cakes?\b", re.I)
_PUT_IT_ON = re.compile(r"\b(?:put|stick|place|drop|add|set|pop)\w*\s+(?:it|one|1|a\s+cherry|the\s+cherry)\s+(?:on|onto|atop)\b",
                        re.I)
# "his own cake", "the cake you brought", "the one u moved": the cake the robot itself placed.
OWN_CAKE = re.compile(r"\b(?:his|her|ur|your|its|their)\s+(?:own\s+)?cakes?\b|\bown\s+cakes?\b|"
                      r"\beach\s+(?:on\s+)?(?:his|her|ur|your|its|their)\s+own\b(?!\s+plate)|"
                      r"\b(?:the\s+)?(?:cake|one)\s+(?:that\s+)?(?:you|u|he|she|it|they)\s+(?:just\s+)?"
                      r"(?:brought|moved|stole|carried|built|made|baked|placed|put\s+(?:down|there)|took|nabbed|grabbed)\b", re.I)


# "the plate you started from", "where u started", "ur own plate", "the plate ur standing on", "the plate
# Shogun started on": the plate the robot starts the match on (field.json), which the model cannot know.
_START_PLATE = re.compile(
    rf"\b(?:the\s+)?plate\s+(?:that\s+|where\s+)?(?P<who>you|u|he|she|it|{ROBOT_ALTERNATION})\s+"
    r"(?:started|start(?:ed)?\s+(?:from|on|at|in)|began|(?:is|are|r|were)?\s*stand(?:ing|s)?\s+on|"
    r"(?:is|are|r)\s+on\s+now)\b|"
    r"\b(?:where\s+(?:you|u|he|she|it)\s+(?:started|began|start(?:ed)?\s+from))\b|"
    rf"\b(?P<owner>your|ur|his|her|its|(?:{ROBOT_ALTERNATION})'?s)\s+(?:own\s+|start(?:ing)?\s+)plate\b|"
    r"\b(?:your|ur|his|her|its)\s+plate\b|"
    r"\b(?:your|ur|his|her|its|the)\s+start(?:ing)?\s+(?:plate|spot|position|point)\b|"
    # "the plate ur sitting on", "the plate you're parked on right now" (said at the start: where it starts)
    r"\b(?:the\s+)?plate\s+(?:that\s+)?(?:you'?re|your|you\s+are|u\s+r|ur|he'?s|she'?s|it'?s)\s+(?:sitting|sat|parked|"
    r"standing|waiting)\s+on\b(?:\s+(?:right\s+)?now)?", re.I)
_START_PLATES = {r: f"plate_{load_field().start_plate(r)}" for r in OUR_ROBOTS}
_HOME_PLATE = f"plate_{int(load_field().raw['home_plate'])}"


def _started_on(text: str, items: Sequence[tuple[str, Item]]) -> list[tuple[str, Item]]:
    """The plate a clause names by where its robot started, put where the model guessed one."""
    m = _START_PLATE.search(text)
    if m is None or _SAYS_A_PLATE.search(text):
        return list(items)
    named = sorted(robots_named(m.group("who") or m.group("owner") or ""))  # a pronoun names none
    out = []
    for who, item in items:
        robot = named[0] if len(named) == 1 else who
        plate = _START_PLATES.get(robot)
        if plate is not None and isinstance(item, Task):
            if item.type in ("build_cake", "cherry_on_cake") and "plate" in item.params:
                item = replace(item, params={**item.params, "plate": plate})
            elif item.type == "steal_cake":
                item = replace(item, params={**item.params, "to_plate": plate})
            elif item.type == "go_to" and str(item.params.get("place", "")).startswith("plate_"):
                item = replace(item, params={**item.params, "place": plate})
            elif item.type == "return_home" and plate != _HOME_PLATE and re.search(r"\bstart", m.group(0)):
                item = Task(item.robot, "go_to", {"place": plate})  # "drive back to where you started"
        out.append((who, item))
    return out


# A count said for the basket ("put 3 in the basket", "basket 5 of them"); the count of a collect ("collect 4 cherries
# from the green support and put them in the basket") is none.
_BASKET_COUNT = re.compile(r"\b\d+\b(?!\s*cherr\w*\s+(?:from|frm|off|at)\b)(?=[^.;!?\d]{0,25}\bbasket)|"
                           r"\bbasket\b[^.;!?\d]{0,12}\b\d+\b", re.I)


# A clause that says which stack its take is from: two stacks named, or a colour taken ("go to pink stack 4 and
# take the yellow stack 2").
_SAYS_A_STACK = re.compile(r"\bstacks?\s+\d\b.*\bstacks?\s+\d\b|\b(?:take|grab|get)\w*\s+(?:the\s+)?(?:brown|yellow|pink)\b", re.I | re.S)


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


def resolve_program_references(parts: Sequence[tuple[str, Sequence[tuple[str, Item]]]]) -> list[list[tuple[str, Item]]]:
    """The items of each (clause, items) part, a cherry said without a plate put on the cake before it and
    cherries said without a support taken where the robot went, a basket filled with what was collected.

    Where nothing was said before, the model's reading stands (nothing better is known)."""
    last_any: str | None = None
    last_own: dict[str, str] = {}
    last_support: dict[str, str | None] = {}  # robot -> the support its last go_to drove to
    at_theirs: dict[str, str | None] = {}  # robot -> the plate of theirs its last go_to drove to
    last_stack: dict[str, str | None] = {}  # robot -> the stack its last go_to drove to
    collected: dict[str, int | None] = {}  # robot -> the cherries it collected since it last filled the basket
    out: list[list[tuple[str, Item]]] = []
    last_cake: Task | None = None  # the last cake to build, whose recipe "one on plate 4" repeats
    cakes: list[str] = []  # plates a cake was placed on, in the order said
    placed_by: dict[str, str] = {}  # plate -> the robot said to place its cake
    prev_text = ""
    for text, items in parts:
        too = _TOO.fullmatch(text.strip())
        if too and out and out[-1] and not any(who == "both" for who, _ in out[-1]):
            # "bs home b4 90, os too": the orders just said, for the robot named now
            (robot,) = robots_named(too.group("robot"))
            items = [(robot, for_robot(it, robot)) for _, it in out[-1]]
        items = _started_on(text, items)
        owner = _ROBOTS_CAKE.search(text)
        if owner and _PUT_IT_ON.search(text) and items and not any(
                isinstance(it, Task) and it.type == "cherry_on_cake" for _, it in items):
            (whose,) = robots_named(owner.group("owner")) or ("",)
            who = items[-1][0]
            if whose in last_own and who in OUR_ROBOTS:
                items = [*items, (who, Task(who, "cherry_on_cake", {"plate": last_own[whose]}))]
        free = not _SAYS_A_PLATE.search(text) and not _START_PLATE.search(text)
        own = bool(OWN_CAKE.search(text))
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
            on_each = _ON_EACH.search(text)
            kept_items = [it for it in items if it not in cherries]
            if len({last_own.get(r) for r in OUR_ROBOTS} - {None}) > 1 and OWN_CAKE.search(text, on_each.start()):
                # "cherries on both, each your own": each robot on its own cake
                items = [it for it in kept_items if not (isinstance(it[1], Task) and it[1].type == "cherry_on_cake")] + [
                    (r, Task(r, "cherry_on_cake", {"plate": last_own[r]})) for r in OUR_ROBOTS if r in last_own]
            else:
                who = cherries[0][0]
                plates = cakes[-2:] if re.search(r"\bboth\b", on_each.group(0), re.I) else cakes
                named = robots_addressed(text)
                who = next(iter(named)) if who not in OUR_ROBOTS and len(named) == 1 else who  # "shogun does that"
                # (given to no one robot: each cake's cherry by the robot that placed it)
                by = {p: placed_by[p] if who not in OUR_ROBOTS and placed_by.get(p) in OUR_ROBOTS else who
                      for p in plates}
                items = kept_items + [(by[p], Task(by[p], "cherry_on_cake", {"plate": p})) for p in plates]
            free = False
        if re.search(r"\bcakes?\b", text, re.I) and not re.search(r"\bcherr|\bsteal|\btheir\b|\bopponent|\benemy", text, re.I) \
                and not _MOTION.search(text):
            # "bs -> cake plate 3": a cake to build there, read as a drive to the plate
            items = [(who, Task(it.robot, "build_cake", {"plate": str(it.params["place"]), "recipe": "any"}))
                     if isinstance(it, Task) and it.type == "go_to" and str(it.params.get("place", "")).startswith("plate_")
                     else (who, it) for who, it in items]
        drove_to = _TO_A_STACK_NAMED.search(text)
        if drove_to and _TAKE_SAID.search(text):
            # "go to yellow stack 1 and take the yellow there": the drive, then the take
            stack = f"stack_{drove_to.group('c').lower()}_{drove_to.group('n')}"
            first = next((i for i, (_, it) in enumerate(items) if isinstance(it, Task) and it.type == "take_layers"
                          and it.params.get("stack") == stack), None)
            if first is not None and not any(isinstance(it, Task) and it.type == "go_to" and it.params.get("place") == stack
                                             for _, it in items):
                who0 = items[first][0]
                items = items[:first] + [(who0, Task(items[first][1].robot, "go_to", {"place": stack}))] + items[first:]
        if _TO_A_STACK.search(text) and not _TAKE_SAID.search(text):
            # "goto the yellow stack next to home n sit there": a drive to the stack, read as a take from it
            items = [(who, Task(it.robot, "go_to", {"place": str(it.params["stack"])}))
                     if isinstance(it, Task) and it.type == "take_layers" and "stack" in it.params else (who, it)
                     for who, it in items]
        drove_before = bool(out) and bool(out[-1]) and isinstance(out[-1][-1][1], Task) and out[-1][-1][1].type == "go_to" \
            and bool(_MOTION.search(prev_text))  # (a drive said, not one read into "the layers in the centre")
        if drove_before and _ONLY_A_PLACE.match(text.strip()):
            # "go to wp3 then pink stack 3": the next place of the drive, read as a take there
            items = [(who, Task(it.robot, "go_to", {"place": str(it.params["stack"])}))
                     if isinstance(it, Task) and it.type == "take_layers" and "stack" in it.params else
                     (who, Task(it.robot, "go_to", {"place": str(it.params["support"])}))
                     if isinstance(it, Task) and it.type == "collect_cherries" and "support" in it.params else (who, it)
                     for who, it in items]
        cake_before = bool(out) and any(isinstance(it, Task) and it.type == "build_cake" for _, it in out[-1])
        if last_cake is not None and not _MOTION.search(text) and (
                _ANOTHER_ON.search(text) or (cake_before and _ONLY_A_PLATE.match(text.strip()))):
            # "build a cake on plate 3, then another one on plate 4": that cake again, read as a drive there
            items = [(who, Task(it.robot, "build_cake", {**{k: v for k, v in last_cake.params.items() if k != "plate"},
                                                         "plate": str(it.params["place"])}))
                     if isinstance(it, Task) and it.type == "go_to" and str(it.params.get("place", "")).startswith("plate_")
                     else (who, it) for who, it in items]
            items = [pair for i, pair in enumerate(items) if pair not in items[:i]]  # the drive was read twice
        on_a_cake = _ON_A_CAKE.search(text) and not _BUILD_WORDS.search(text)
        cherried = {it.params.get("plate") for _, it in items if isinstance(it, Task) and it.type == "cherry_on_cake"}
        for who, item in items:
            if on_a_cake and isinstance(item, Task) and item.type == "build_cake":
                if item.params.get("plate") not in cherried:  # "a cake on plate 2 with a cherry": both
                    item = Task(item.robot, "cherry_on_cake", {"plate": item.params.get("plate", "plate_1")})
                elif _THE_CAKES.search(text):
                    continue  # "a cherry on each of the cakes on plates 2 and 4": cakes there, not to build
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
                    not _BASKET_COUNT.search(text) and (held := collected.get(who)) is not None:
                item = replace(item, params={**item.params, "count": held})
            if isinstance(item, Task) and item.type == "collect_cherries" and "support" not in item.params and \
                    there and not _SAYS_A_SUPPORT.search(text):
                item = replace(item, params={**item.params, "support": there})
            stack = last_stack.get(who) if who != "both" else None
            # ("go to pink stack 1 n grab the pinks": that stack's colour said again is still that stack)
            if isinstance(item, Task) and item.type == "take_layers" and "stack" not in item.params and stack and \
                    (not _SAYS_A_STACK.search(text) or item.params.get("color") == stack.split("_")[1]
                     and not re.search(r"\bstacks?\s+\d", text, re.I)):
                # "go to the pink stack 1 and take some layers": that stack's (the model guesses a colour)
                item = replace(item, params={"stack": stack, "color": stack.split("_")[1]})
            theirs = at_theirs.get(who) if who in OUR_ROBOTS else None
            if isinstance(item, Task) and item.type == "steal_cake" and theirs is not None and \
                    set(_THEIR_PLATE.findall(text)) <= {theirs.rsplit("_", 1)[1]}:
                # "go to their plate 2 and steal the cake there": the cake of the plate it drove to
                item = replace(item, params={**item.params, "from_plate": theirs})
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
                    elif task.type == "cherry_on_cake" and collected.get(r):
                        collected[r] -= 1  # ("put a cherry on each cake and the rest in the basket")
                if task.type not in _STAYS:  # the robot drove elsewhere (or to a support)
                    place = str(task.params.get("place", "")) if task.type == "go_to" else ""
                    for r in (OUR_ROBOTS if who == "both" else (who,)):
                        last_support[r] = place if place.startswith("support_") else None
                        last_stack[r] = place if place.startswith("stack_") else None
                        at_theirs[r] = place if place.startswith("opponent_plate_") else None
                plate = _cake_plate(task)
                if plate is not None:
                    last_any = plate
                    cakes = [p for p in cakes if p != plate] + [plate]
                    placed_by[plate] = who
                    for r in (OUR_ROBOTS if who == "both" else (who,)):
                        last_own[r] = plate
        out.append(kept)
        prev_text = text
    return out
