"""What an operator says by reference, spelt out before the model reads it.

- A recipe given by its layers: "with sponge at the bottom, then cream, icing on
  top", "brown, yellow, pink", "brown then yellow, pink on top" is the legendary
  recipe (brown at the bottom, yellow in the middle, pink on top), which the
  program names ``legendary``; the layers become that word.
- "do the same on plate 4" repeats the last order said with a plate, on plate 4:
  "build a legendary cake on plate 5, then do the same on plate 3" is two cakes ("..., but brown then
  yellow": with that recipe; "same for shogun from south": Shogun's, from that support).
- A cherry by reference ("then put a cherry on it", "on the stolen cake"): cherry_references.py, the
  last pass.

What only the programs read can tell ("then put a cherry on it" after a cake) is clause_context.py's.

Pure and deterministic; each change is returned as (before, after).
"""
from __future__ import annotations

import re

from ..field import load_field
from .edits import recorded, sentence_start
from .recipes import RECIPE_PATTERN
from .cherry_references import cakes_waited_for, resolve_cherries
from .decompose import robots_named
from .robot_words import ROBOT, ROBOT_ALTERNATION

_COLOR = r"(?:brown|yellow|pink)"
# Words that may sit between the colours of a recipe said by its layers.
_GLUE = (r"(?:\s+|\s*(?:,|\band\b|\bthen\b|\bat\b|\bon\b|\bthe\b|\bbottom\b|\btop\b|\bin\b|\bmiddle\b|\bcenter\b|\bgoes\b|"
         r"\bnext\b|\bover\b|\babove\b|\bthan\b|\bit\b|\blayers?\b|\bfirst\b|\bsecond\b|\bthird\b|\blast\b|\bfinally\b|"
         r"\bwith\b|\bas\b|\bbase\b|\b-+\b|/|>)\s*)*")
_RECIPE = re.compile(rf"(?:\bwith\s+(?:a\s+)?)?(?:\bthe\s+)?\b(?P<a>{_COLOR})\b{_GLUE}\b(?P<b>{_COLOR})\b{_GLUE}"
                     rf"\b(?P<c>{_COLOR})\b(?:\s+(?:goes\s+|go\s+|is\s+|sits\s+|comes\s+)?(?:right\s+|just\s+)?(?:(?:on|at)\s+"
                     r"(?:the\s+)?)?(?:top|bottom)\b)?"
                     r"(?:\s+like always)?", re.I)
_POSITION = re.compile(rf"\b(?P<color>{_COLOR})\b\s+(?:layer\s+)?(?:(?:goes|go|is|sits|comes)\s+)?(?:at|on|in)\s+(?:the\s+)?"
                       r"(?P<where>bottom|top|middle)",
                       re.I)
# (cherries "from green side" are from the green support, as the model reads them)
_SUPPORT_SAID = re.compile(r"\bthe\s+(?:blue|green|north|south)\s+support\b|\b(?:the\s+)?support_(?:blue|green|north|south)\b|"
                           r"(?<=\bfrom\s)(?:the\s+)?(?:blue|green)\s+side\b|(?<=\bfrom\s)(?:north|south)\b(?!\s+\w+)", re.I)
_SAME = re.compile(r"\b(?:do|does|make|build)?\s*(?:the\s+)?same(?:\s+(?:thing|again|here|cake))*\s*,?\s+"
                   rf"(?:for\s+(?P<for>{ROBOT})\s+)?"
                   r"(?:(?:but|only|just)\s+)?(?:(?:on|for|at|with|to|onto)\s+(?:the\s+(?:cake|one)\s+(?:on|at)\s+)?(?P<plate>(?:our\s+)?plates?\s+\d(?:\s*(?:,|and|&)\s*(?:plate\s+)?\d)*)|"
                   r"(?:(?:from|at|with|on|using)\s+|(?<=but ))(?P<support>" + _SUPPORT_SAID.pattern +
                   r"|(?:the\s+)?(?:blue|green|north|south)(?:\s+(?:support|one))?\b(?!\s+(?:plate|stack|wp|waypoint))))", re.I)
_RECIPE_AFTER = re.compile(r"\s*[,:]?\s*(?:an?\s+cake\s+(?:with\s+)?)?(?:(?:\d|one|two|three)[\s-]*layers?\s*[,:]?\s*)?(?:" +
                           RECIPE_PATTERN + ")", re.I)  # ("builds on plate 2 a cake with two layers, brown and pink")
# "Samurai, do the same on plate 4, but brown then yellow": the order again with another recipe.
_BUT_RECIPE = re.compile(r"\s*,?\s*but\s+(?:with\s+|make\s+it\s+|(?:this|that)\s+time\s+)?(?P<recipe>" + RECIPE_PATTERN + ")",
                         re.I)
# A plate said for an order; "on our home" is the home plate (the alias of "home plate").
_PLATE = re.compile(r"\bplates?\s+\d(?:\s*(?:,|and|&)\s*\d(?!\s*-?\s*layers?\b))*|(?<=\bon )(?:our\s+)?home\b", re.I)
_PRIORITY = r"(?:priority|step|job|task)\s+(?:one|two|three|four|five|six|\d)[,:]?"  # "priority two, Shogun ..."
_LEAD = re.compile(rf"^\s*(?:(?:um+|uh+|ok|okay|so|well|right|pls|please|first|then|next|{_PRIORITY})[, ]+)*"
                   rf"{ROBOT}?\s*[,:]?\s*"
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
        elif re.search(r"\blegendary\s+cakes?\b", clause, re.I):
            # "a legendary cake on plate 5, sponge bottom cream middle icing top": the layers say it again
            changes.append((m.group(0), ""))
            out = out[:m.start()].rstrip(" ,:") + out[m.end():]
        else:
            said = "legendary" if re.search(r"legendary", clause, re.I) or cake else "a legendary cake"
            changes.append((m.group(0), said))
            out = out[:m.start()] + said + out[m.end():]
    return out


_ROBOT = re.compile(rf"\b{ROBOT}\b", re.I)
_ADDRESS = re.compile(rf"\s*(?:(?:and|then|now|ok|so|um+|uh+|{_PRIORITY})[, ]+)*(?:{ROBOT_ALTERNATION}|you)"
                      r"\s*[,:]?\s*(?:(?:you|u|will|should|can|pls|please|just|now)[, ]+)*", re.I)


def _what_changes(m: re.Match[str]) -> tuple[re.Pattern[str], str]:
    """What a "do the same" changes in the order it repeats: its plate, or its support."""
    if m.group("plate"):
        return _PLATE, "plate " + re.findall(r"\d", m.group("plate"))[0]
    support = m.group("support")
    if re.match(r"(?:the\s+)?support_", support, re.I):
        return _SUPPORT_SAID, support
    return _SUPPORT_SAID, f"the {re.search(r'blue|green|north|south', support, re.I).group(0).lower()} support"


def _same_as_teammate(text: str, m: re.Match[str]) -> str | None:
    """ "Samurai, build a cake on plate 4, then a cherry on it. Shogun, same again on plate 2": every order
    said to the robot before, from its name to this sentence, on the new plate (None: not so said)."""
    start = sentence_start(text, m.start())
    if not _ADDRESS.fullmatch(text[start:m.start()]) or re.search(r"\bcake\b", m.group(0), re.I):
        return None  # ("Shogun, same cake on plate 1": the cake, not every order)
    names = list(_ROBOT.finditer(text, 0, start))
    if not names:
        return None
    block = _LEAD.sub("", text[names[-1].end():start]).strip(" ,:;.!?")
    said, new = _what_changes(m)
    if not said.search(block) or len(block.split()) < 3:
        return None
    return said.sub(new, block)


def _but_recipe(order: str, text: str, end: int) -> tuple[str, int]:
    """The order repeated with the recipe said after "same" ("do the same on plate 4, but brown then yellow")
    in place of its own, and where what "same" says ends."""
    but = _BUT_RECIPE.match(text, end)
    if but is None:
        return order, end
    said = re.search(RECIPE_PATTERN, order, re.I)
    recipe = f"with {but.group('recipe')}"
    return (order[:said.start()] + recipe + order[said.end():] if said else f"{order} {recipe}"), but.end()


def _joined(before: str, said: str, after: str) -> str:
    """The repeated order put where "same" was, a word apart from the words around it (the match may
    start right after a name: "Shogun same on plate 4")."""
    gap = " " if before and not before[-1].isspace() else ""
    return before + gap + said + after


# "do the same on the plate u started on": the plate where the sentence's robot starts (field.json), by number,
# so that the repeated order has a plate to change.
_SAME_ON_START = re.compile(r"\bsame(?:\s+(?:thing|again|here))*\s*,?\s+(?:(?:but|only|just)\s+)?(?:on|at|onto)\s+"
                            r"(?P<where>the\s+plate\s+(?:that\s+|where\s+)?(?:you|u|he|she|it)\s+(?:start(?:ed)?\s+"
                            r"(?:from|on|at|in)|started|began))\b", re.I)


def _same_on_start(text: str, changes: list[tuple[str, str]]) -> str:
    def plate(m: re.Match[str]) -> str | None:
        names = list(_ROBOT.finditer(text, sentence_start(text, m.start()), m.start()))
        if not names:
            return None
        robot = robots_named(names[-1].group(0))
        if len(robot) != 1:
            return None
        where = f"plate {load_field().start_plate(robot.pop())}"
        return m.group(0)[:m.start("where") - m.start()] + where

    return _SAME_ON_START.sub(recorded(plate, changes), text)


# "then on plate 3 same": the same order said after its plate.
_PLATE_THEN_SAME = re.compile(r"\b(?P<on>on|at)\s+(?P<plate>plate\s+\d)\s+(?:the\s+)?same\b(?:\s+(?:thing|again))?", re.I)
# "then another one like that on plate 1", "another like it on plate 2": the cake before, again on that plate.
_ANOTHER_LIKE = re.compile(r"\b(?:(?:build|builds|make|makes|bake|do)\s+)?(?:an?other|one\s+more)(?:\s+(?:one|cake))?\s+"
                           r"(?:(?:just|exactly)\s+)?(?:like\s+(?:that|it|this|the\s+first)(?:\s+(?:one|cake))?|the\s+same"
                           r"(?:\s+way)?|identical(?:\s+one)?)\s*,?\s+(?=(?:on|at|onto)\s+(?:our\s+)?plates?\s+\d)", re.I)
# "put a cherry on plate 1 then on plate 3 too": the order before again, on another plate (said with its
# place alone, up to the clause's end).
_THEN_ON_PLATE = re.compile(r"(?P<lead>\s*,?\s*(?:and\s+)?then\s+(?:also\s+)?|\s*,\s*(?:and\s+)?(?:also\s+)?|\s+and\s+(?:also\s+)?)"
                            r"(?:one\s+)?(?P<on>on|onto)\s+(?P<the>the\s+(?:one|cake)\s+on\s+)?(?P<plate>(?:our\s+)?plate\s+\d)(?P<too>\s+(?:too|as\s+well|also))?"
                            r"(?=\s*(?:[,.;!?]|$|\b(?:then|and|n|after|once|when)\b))", re.I)
# "cherry on the p3 cake then the p1 cake", "then plate 3 cake": the order before again, on that plate's cake.
_THEN_THE_CAKE = re.compile(r"(?P<lead>\s*,?\s*(?:and\s+)?then\s+(?:also\s+)?)(?:on\s+)?(?:the\s+)?(?:(?P<p1>plate\s+\d)\s+cake\b|"
                            r"(?:cake|one)\s+on\s+(?P<p2>(?:our\s+)?plate\s+\d))"
                            r"(?=\s*(?:[,.;!?]|$|\b(?:then|and|n|after|once|when)\b))", re.I)
# "os same cake on plate 1, no cherry": the order again, without the cherry said with it.
_NO_CHERRY = re.compile(r"(?:\s*,?\s*(?:no\s+rush|no\s+hurry|take\s+your\s+time))?\s*,?\s*(?:but\s+)?(?:no|without(?:\s+a|\s+the)?)\s+cherr(?:y|ies)\b(?:\s+(?:this|that)\s+time)?", re.I)
_CHERRY_AFTER = re.compile(r"\s*,?\s*(?:and|then|n)?\s*(?:then\s+)?(?:(?:put|puts|drop|drops|place|add)\s+)?(?:a\s+)?cherry(?:\s+on\s+"
                           r"(?:it|top|the\s+cake\s+on\s+plate\s+\d)\b|(?=\s*(?:[,.;!?]|$|\bthen\b|\band\b)))", re.I)

_BASKET_AFTER = re.compile(r"\s*,?\s*(?:and|then|n)?\s*(?:then\s+)?(?:(?:put|puts|drop|drops|dump|dumps|place)\s+(?:them|em|"
                           r"it|those)\s+(?:all\s+)?(?:in|into)\s+(?:the\s+|our\s+)?basket|fill\s+the\s+basket|basket\s+(?:them|em))\b",
                           re.I)


def _then_the_cake(m: re.Match[str]) -> str | None:
    before = m.string[:m.start()]
    last = re.search(r"(?:\bcherry\s+on(?:\s+top\s+of)?|\bon)\s+(?:the\s+)?(?:cake\s+on\s+)?plate\s+\d(?:\s+cake)?\s*$", before, re.I)
    if last is None:
        return None  # ("steal their cake then the plate 2 cake": no order on a cake said just before)
    return _said_again(m, m.group("p1") or m.group("p2"), "on")


def _then_on_plate(m: re.Match[str]) -> str | None:
    """The clause before, up to its plate, said again with this plate (else "do the same" on it)."""
    then = "then" in m.group("lead").lower()
    if not (m.group("too") or then):
        return None
    if m.group("the") and (not then or m.group(0).lstrip(" ,").lower().startswith(("one ", "then one ", "and then one "))):
        return None  # "..., and one on the cake on plate 5 too": a cherry's "one"
    return _said_again(m, m.group("plate"), m.group("on"))


def _said_again(m: re.Match[str], plate: str, on: str) -> str:
    before = m.string[:m.start()]
    # the last clause with a plate that says its verb ("build cakes on plate 1, then on plate 2, then on plate 4":
    # the third one is the first one's again)
    for said in reversed(list(re.finditer(r"\bplate\s+\d\b", before, re.I))):
        start = max([sentence_start(before, said.start(), ".;!?:"),
                     *(c.end() for c in re.finditer(r",|\bthen\b|\band\b", before[:said.start()], re.I))])
        order = _LEAD.sub("", before[start:said.start()]).strip(" ,")
        if re.match(r"(?:put|puts|build|builds|make|makes|bake|bakes|bring|brings|drop|drops|place|places|(?:a\s+)?cherry)\b",
                    order, re.I):
            order = re.sub(r"(?:the\s+)?(?:(?:cake|one)\s+on\s+)?(?:our\s+)?$", "", order).rstrip()
            return f"{m.group('lead')}{order} {plate}"
        if not re.fullmatch(r"(?:on|onto)(?:\s+our)?", order, re.I):
            break  # a clause of another kind: "do the same" finds the order
    return f"{m.group('lead')}do the same {on} {plate}"


_CLAUSE_OPENING = re.compile(r",\s*(?:and\s+)?then\s+|,\s*and\s+|;\s*", re.I)
_ORDER_OPENS = re.compile(r"(?:also\s+)?(?:put|puts|place|places|drop|drops|build|builds|make|makes|bake|bakes|steal|steals|"
                          r"take|takes|grab|grabs|collect|collects|bring|brings)\b", re.I)


def _same(text: str, changes: list[tuple[str, str]]) -> str:
    text = _same_on_start(text, changes)
    text = _THEN_ON_PLATE.sub(recorded(_then_on_plate, changes), text)
    text = _THEN_THE_CAKE.sub(recorded(_then_the_cake, changes), text)
    text = _ANOTHER_LIKE.sub(recorded(lambda m: "do the same ", changes), text)
    text = _PLATE_THEN_SAME.sub(recorded(lambda m: f"the same {m.group('on')} {m.group('plate')}", changes), text)
    while True:
        m = _SAME.search(text)
        if m is None:
            return text
        whole = _same_as_teammate(text, m)
        if whole is not None:
            whole, end = _but_recipe(whole, text, m.end())
            changes.append((text[m.start():end], whole))
            text = _joined(text[:m.start()], whole, text[end:])
            continue
        before = text[:m.start()]
        said, new = _what_changes(m)
        # The last order with a plate (a support): from the start of its clause to its end, robot and ordering
        # words dropped.
        plates = list(said.finditer(before))
        if not plates:
            return text
        last = plates[-1]
        start = sentence_start(before, last.start(), ".;!?:")
        # "collect 10 cherries, then put 4 in the basket, then put one on the cake on plate 4, and do the same for the
        # cake on plate 1": the clause of that plate, where it opens with its own verb
        for cut in reversed([c.end() for c in _CLAUSE_OPENING.finditer(before, start, last.start())]):
            if _ORDER_OPENS.match(before, cut):
                start = cut
                break
        recipe = _RECIPE_AFTER.match(before, last.end()) if said is _PLATE else None  # "on plate 4, brown then pink"
        end = re.compile(r"[.;!?,]|\b(?:and|then|n)\b").search(before, recipe.end() if recipe else last.end())
        there = re.compile(r"\s*(?:and|n)\s+[^.;!?,]*?\bthere\b").match(before, end.start()) if end else None
        if there is not None:  # "go to plate 3 and make a cake there, then the same on plate 1": both
            end = re.compile(r"[.;!?,]|\b(?:and|then|n)\b|$").search(before, there.end())
        cherry = _CHERRY_AFTER.match(before, end.start()) if end and said is _PLATE else \
            _BASKET_AFTER.match(before, end.start()) if end else None
        no_cherry = _NO_CHERRY.match(text, m.end())
        if no_cherry is not None:  # ("..., no cherry" is said with the order and goes with it)
            cherry = None
        m_end = no_cherry.end() if no_cherry is not None else m.end()
        if cherry is not None:  # "a cake on plate 2 and a cherry on it, then do the same on plate 4": both
            # ("collect 4 from the green support and put them in the basket, same for shogun from south": both)
            end = re.compile(r"[.;!?,]|\b(?:and|then|n)\b|$").search(before, cherry.end())
        order = before[start:end.start() if end else len(before)]
        cut = re.search(r",?\s*\b(?:then|and then|and)\s*$|,\s*$", order)
        order = order[:cut.start()] if cut else order
        order = _LEAD.sub("", order).strip(" ,")
        found = list(said.finditer(order))
        if cherry is None and len(found) > 1 and len({f.group(0).lower() for f in found}) > 1:
            # "build cakes: first on plate 1, then on plate 2, then the same on plate 3": the last plate's clause,
            # not every plate said in the sentence again
            cut = max((c.end() for c in re.finditer(r",|\bthen\b|\band\b", order[:found[-1].start()], re.I)), default=0)
            order = _LEAD.sub("", order[cut:]).strip(" ,")
        if not order:
            return text
        if said is _PLATE:
            order, m_end = _but_recipe(order, text, m_end)
        numbers = re.findall(r"\d", m.group("plate")) if m.group("plate") else [None]
        # "then do the same on plate 2 and plate 3": the order once for each plate
        repeated = ", then ".join(said.sub(new if n is None else f"plate {n}", order) for n in numbers)
        if m.group("for"):  # "..., same for shogun from south": Shogun's order
            changes.append((text[m.start():m_end], f"{m.group('for')}, {repeated}"))
            text = f"{text[:m.start()].rstrip(' ,;')}. {m.group('for')}, {repeated}{text[m_end:]}"
            continue
        changes.append((text[m.start():m_end], repeated))
        text = _joined(text[:m.start()], repeated, text[m_end:])


_BUILD_IT_THERE = re.compile(r"\b(?:go|drive|head|move)\s+to\s+(?:our\s+)?plate\s+(\d)\s*(?:,|and|then|n)\s*(?:then\s+)?"
                             r"(build|make|bake)\s+it\b", re.I)
# "go to our plate 2, then build a two-layer cake there": the cake on the plate it went to.
# ("go to plate 4, build a 1 layer yellow cake": the cake said with no plate, right after the drive, is there too)
_CAKE_THERE = re.compile(r"\b(?:go|goes|drive|drives|head|heads|move|moves)\s+(?:over\s+)?to\s+(?:our\s+)?plate\s+(?P<n>\d)\b"
                         r"(?P<mid>\s*(?:,|and|then|n)\s*(?:then\s+)?(?:build|make|bake|put)s?\s+(?:an?\s+|the\s+)?"
                         r"(?:[\w-]+\s+){0,3}?cake)(?:\s+there\b|(?=\s*(?:[.;!?]|$)))", re.I)
_LAYERS_OF_A_STACK = re.compile(r"\b(?:the\s+)?(brown|yellow|pink)\s+(?:layers\s+)?(?:from|at|off|of)\s+(?:the\s+)?(?:\1\s+)?"
                                r"stack\s+(\d)\b",
                                re.I)


# "collect ten cherries, put nine in the basket and the last one on the cake": a cherry.
_ONE_CHERRY = re.compile(r"\b(put|drop|place|stick|add|set)\s+(?:the\s+last\s+one|the\s+other\s+one|one|the\s+last)\s+"
                         r"(on|onto|atop)\b", re.I)


# "take brown 1, yellow 1, pink 1", "bs: pink 4 -> yellow 4": a stack by its colour and number.
# "the green dispenser on our side" (green): its colour, then the support it names.
_SUPPORT_SAID_TWICE = re.compile(r"\b(?:the\s+)?(blue|green|north|south)\s+support_\1\b", re.I)
# "put one on the cake already at 4", "the home cake": the cake on that plate of ours.
_CAKE_AT = re.compile(r"\bthe\s+cake\s+(?:that'?s\s+|that\s+is\s+)?(?:already\s+)?(?:at|on)\s+([1-5])\b(?!\s*(?:-|layers?|cherr|sec|s\b))|"
                      r"\bthe\s+home\s+cake\b", re.I)
# "then cake on plate 4, legendary": a legendary cake, said after its plate.
_LEGENDARY_AFTER = re.compile(r"\b(an?\s+)?(cake\s+on\s+plate\s+\d)\s*,?\s*(?:a\s+)?legendary(?:\s+one)?\b(?!\s+(?:cake|on))",
                              re.I)
# "the layers from the second brown stack", "the first brown pile": that stack, by its number.
_NTH = {"first": 1, "second": 2, "third": 3, "fourth": 4}
_NTH_STACK = re.compile(r"\bthe\s+(first|second|third|fourth)\s+(brown|yellow|pink)\s+(?:stack|pile)\b", re.I)
# "the pink stack 3, the yellow stack 3, brown stack 1": the last of a list of stacks said without its article.
_STACK_NO_ARTICLE = re.compile(r"(?<=\bstack [1-4], )(?P<a>and\s+)?(?P<s>(?:brown|yellow|pink)\s+stack\s+[1-4])\b(?!\s*(?:layers?\b|-))",
                               re.I)
# "yellow stack 2 layers", "brown stack 3 layers": the stack to take, its layers said after it.
_STACK_LAYERS = re.compile(r"\b(?:the\s+)?(brown|yellow|pink)\s+stack\s+([1-4])\s+layers\b", re.I)
# "brown, yellow and pink stacks 1": a stack of each colour, by one number.
_STACKS_OF_ONE_NUMBER = re.compile(r"\b(brown|yellow|pink)(?:\s*,\s*|\s+and\s+|\s+n\s+)(brown|yellow|pink)"
                                   r"(?:(?:\s*,\s*|\s*,?\s+and\s+|\s+n\s+)(brown|yellow|pink))?\s+stacks\s+([1-4])\b", re.I)
_COLOR_NUMBER = re.compile(r"(?<!\bstack )(?<!\bplate )\b(brown|yellow|pink)\s+([1-4])\b(?!\s*-?\s*(?:layers?|x\b|times|cherr|"
                           r"sec|s\b|points?|pts|cakes?))", re.I)


# "steal from their 2 to our 1": a plate by its number alone.
_PLATE_BY_NUMBER = re.compile(r"\b(their|our|r)\s+([1-5])\b(?!\s*(?:-|cherr|chr|layers?|points?|pts|sec|s\b|robots?|of\b|cakes?|"
                              r"stacks?|plates?|x\b|times))", re.I)


# "the enemy's plate 1", "the opponents' plate 5": their plate, as the model reads it.
_THEIR_PLATE = re.compile(r"\b(?:the\s+(?:enemy|enemies|opponents?|other\s+team|opposing\s+team)(?:'s|s'|'|s)?|"
                          r"(?:enemy|opponent|other\s+team)(?:'s|s'|')|enemies'?|opponents')\s+(plates?\s+\d)\b", re.I)


# "samurai, once shogun's cake is on plate 2, put a cherry on it": the cake is the one on plate 2, and the
# order is Samurai's; a second robot's name would read as the order's robot.
_ONCE_ROBOTS_CAKE = re.compile(rf"\b(once|when|after|as soon as)\s+(?:the\s+)?(?:{ROBOT_ALTERNATION})(?:'s|s)?\s+"
                               r"(cake\s+(?:is|has\s+been|gets)\s+(?:on|at|there|done|finished|built|placed|standing|ready))",
                               re.I)


def _spelt_out(text: str, changes: list[tuple[str, str]]) -> str:
    def build(m: re.Match[str]) -> str:
        return f"{m.group(2)} a cake on plate {m.group(1)}"

    def layers(m: re.Match[str]) -> str:
        return f"the {m.group(1).lower()} stack {m.group(2)}"

    def cherry(m: re.Match[str]) -> str | None:
        return f"{m.group(1)} a cherry {m.group(2)}" if re.search(r"\bcherr", text[:m.start()], re.I) else None

    text = _NTH_STACK.sub(recorded(lambda m: f"the {m.group(2).lower()} stack {_NTH[m.group(1).lower()]}", changes), text)
    text = _LAYERS_OF_A_STACK.sub(recorded(layers, changes), _BUILD_IT_THERE.sub(recorded(build, changes), text))
    text = _CAKE_THERE.sub(recorded(lambda m: f"{m.group(0)[:m.start('mid') - m.start()]}{m.group('mid')} on plate {m.group('n')}",
                                    changes), text)
    def numbered(m: re.Match[str]) -> str:
        said_the = re.search(r"\bthe\s+$", m.string[:m.start()], re.I)
        return f"{'' if said_the else 'the '}{m.group(1).lower()} stack {m.group(2)}"

    text = _STACK_NO_ARTICLE.sub(recorded(lambda m: f"{m.group('a') or ''}the {m.group('s')}", changes), text)
    text = _STACK_LAYERS.sub(recorded(lambda m: f"the {m.group(1).lower()} stack {m.group(2)}", changes), text)
    text = _STACKS_OF_ONE_NUMBER.sub(recorded(lambda m: ", ".join(
        f"the {c.lower()} stack {m.group(4)}" for c in m.groups()[:3] if c), changes), text)
    text = _COLOR_NUMBER.sub(recorded(numbered, changes), text)
    text = _PLATE_BY_NUMBER.sub(recorded(lambda m: f"{m.group(1)} plate {m.group(2)}", changes), text)
    text = _THEIR_PLATE.sub(recorded(lambda m: f"their {m.group(1)}", changes), text)
    text = _SUPPORT_SAID_TWICE.sub(recorded(lambda m: f"the support_{m.group(1).lower()}", changes), text)
    text = _CAKE_AT.sub(recorded(lambda m: f"the cake on plate {m.group(1) or 5}", changes), text)
    text = _LEGENDARY_AFTER.sub(recorded(lambda m: f"{m.group(1) or ''}legendary {m.group(2)}", changes), text)
    text = _ONCE_ROBOTS_CAKE.sub(recorded(lambda m: f"{m.group(1)} the {m.group(2)}", changes), text)
    return _ONE_CHERRY.sub(recorded(cherry, changes), text)


# "shogun, a cake on plate 1, same recipe": the recipe of the cake said before, when that was legendary.
_SAME_RECIPE = re.compile(r"\s*,?\s*(?:with\s+|using\s+)?(?:the\s+)?same\s+(?:recipe|layers|colou?rs|kind)\b"
                          r"(?:\s+(?:as\s+(?:before|his|hers|that\s+one|the\s+other))\b)?", re.I)


def _same_recipe(text: str, changes: list[tuple[str, str]]) -> str:
    for m in reversed(list(_SAME_RECIPE.finditer(text))):
        before = text[:m.start()]
        start = sentence_start(before, len(before), ".;!?)")
        cake = list(re.finditer(r"\b(?:an?\s+)?(cakes?)\b", before[start:], re.I))
        if not cake or not re.search(r"\blegendary\s+cakes?\b", before[:start], re.I) or \
                re.search(r"\blegendary\b", before[start:], re.I):
            continue
        at = start + cake[-1].start(1)
        new = before[:at] + "legendary " + before[at:] + text[m.end():]
        changes.append((m.group(0).strip(" ,"), "legendary"))
        text = new
    return text


def resolve_references(text: str) -> tuple[str, list[tuple[str, str]]]:
    changes: list[tuple[str, str]] = []
    text = cakes_waited_for(text, changes)
    text = _spelt_out(text, changes)
    text = _recipes(text, changes)
    text = _same_recipe(text, changes)
    text = _same(text, changes)
    text = resolve_cherries(text, changes)
    return text, changes
