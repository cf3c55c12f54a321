"""Cherries said by reference, spelt out before the model reads them (a pass of references.py).

"then put a cherry on it", "cherry" alone after a cake, "a cherry on the stolen cake", "on os cake",
"3 in basket, 1 on the stolen cake", "a cherry on the cakes on plates 1 and 2", and cherries taken
"from it" after a question about a support: each named by the plate or support it means, where the
text before it says one. What only the programs can tell is clause_context.py's.

Pure and deterministic; each change is recorded as (before, after).
"""
from __future__ import annotations

import re

from ..field import load_field
from .clause_context import OWN_CAKE
from .decompose import robots_named
from .edits import recorded, sentence_start
from ..text.words import number_value
from .robot_words import INITIALS, NAMES, NAMES_POSSESSIVE, ROBOT, ROBOT_ALTERNATION

_ROBOT = re.compile(rf"\b{ROBOT}\b", re.I)


# "then put a cherry on it", "a cherry on that same cake", "cherry on top": the cake of the last plate of
# ours said before (a stolen cake's too: "to our plate 2"); "on each of them": every plate of that list;
# "on the other one": the one other plate said before; "it" after "the first cake", "on the first one": the plate
# said first.
_CHERRY_ON_IT = re.compile(r"\b(?P<what>cherr(?:y|ies)|one)\s+(?:on|onto|atop)\s+(?:top\s+of\s+)?"
                           r"(?P<it>it|them|top|that(?:\s+same)?\s+cake|the same cake|th(?:at|is)\s+one|"
                           r"that(?=\s+(?:once|when|after|as\s+soon|too|as\s+well)\b|\s*[,.;!?]|\s*$)|"
                           rf"this cake|the\s+(?:first|second|last)(?:\s+(?:one|cake))?|the cake|the other (?:one|cake)|(?:each|both) of (?:the|those|these|his|her|their|{NAMES_POSSESSIVE}|ur|your) "
                           r"(?:stolen\s+)?cakes|(?:each|both)\s+(?:of\s+the\s+)?stolen\s+(?:cakes|ones)|"
                           rf"(?:each\s+)?(?:the\s+)?(?:black\s+|orange\s+)?(?:{NAMES})'?s?\s+cakes?|(?:the\s+)?(?:{ROBOT_ALTERNATION})'?s?\s+stolen\s+(?:cake|one)|"
                           rf"(?:the\s+)?(?:{INITIALS})'?s?\s+cake|(?:the|that)\s+stolen\s+(?:cake|one))"
                           r"\b(?!\s+(?:(?:that'?s|that\s+is|which\s+is|already|still|now|standing|sitting|waiting)\s+)*"
                           r"(?:on|at|of|in)\s+(?:our\s+)?plate)", re.I)
# ("a cake on plate 5, 3 layers whatever": the 3 counts layers)
_OUR_PLATES = re.compile(r"(?<!their )(?<!opponent )(?<!opponents )(?<!enemy )\bplates?\s+([1-5](?:\s*(?:,|and|&)\s*[1-5]"
                         r"(?!\s*-?\s*layers?\b))*)\b", re.I)


# "4 cherries from our support, 3 in basket, 1 on the stolen cake", "put 1 of them on that cake", "2 of them on the
# cakes on plates 1 and 2": the cherries shared out, each share an order of its own.
_SHARE_START = r"(?:(?<=[,;:]\s)|(?<=\band\s)|(?<=\bn\s)|(?<=\bthen\s)|(?<=\bput\s))"
_IN_BASKET = re.compile(_SHARE_START + r"(?:the\s+)?(?:other|remaining|last|rest\s+of\s+the)?\s*(?P<n>\d+)\s+(?:of\s+(?:them|em)\s+)?(?:in|into)\s+(?:the\s+|our\s+)?basket\b", re.I)
_ON_A_CAKE_SHARE = re.compile(_SHARE_START + r"(?P<n>\d+|one)\s+(?:of\s+(?:them|em)\s+)?(?:on|onto)\s+(?=(?:the|that|this|it\b|"
                              rf"(?:{ROBOT_ALTERNATION})'?s?\s+(?:stolen\s+)?cake))", re.I)


# "legendary on plate 5, then cherry", "cake on plate 2, cherry, home": a cherry on the cake said before it, said
# by the one word.
_BARE_CHERRY = re.compile(r"(?:(?<=,\s)|(?<=\bthen\s)|(?<=\band\s)|(?<=\bn\s)|(?<=\+\s))(?:a\s+)?cherry(?:\s+on\s+top)?"
                          r"(?=\s*(?:[,.;!?]|$|\bthen\b|\band\b|\bn\b))", re.I)


# "Samurai puts a cherry on plate 3 and Shogun on plate 4": the second robot's cherry, its verb left out.
_CHERRY_AND_ROBOT = re.compile(rf"(?P<head>\b{ROBOT}\s+(?:puts?|places?|adds?|drops?)\s+a\s+cherry\s+on\s+)(?P<a>[^,.;!?]+?)"
                               rf"\s*,?\s+and\s+(?P<r2>{ROBOT})\s+on\s+(?P<b>[^,.;!?]+?)(?=\s*(?:[,.;!?]|$))", re.I)


def _bare_cherry(text: str, changes: list[tuple[str, str]]) -> str:
    text = _CHERRY_AND_ROBOT.sub(recorded(lambda m: f"{m.group('head')}{m.group('a')}, and {m.group('r2')} puts a "
                                                    f"cherry on {m.group('b')}", changes), text)
    def on_it(m: re.Match[str]) -> str | None:
        return "put a cherry on it" if re.search(r"\b(?:cakes?|legendary)\b", text[:m.start()], re.I) else None

    return _BARE_CHERRY.sub(recorded(on_it, changes), text)


def _shares(text: str, changes: list[tuple[str, str]]) -> str:
    put = re.compile(r"\bput\s+$", re.I)

    def basket(m: re.Match[str]) -> str | None:
        if put.search(m.string[:m.start()]):
            return None  # "put 7 in the basket" is said
        return f"put {m.group('n')} {'cherry' if m.group('n') == '1' else 'cherries'} in the basket"

    def on_cake(m: re.Match[str]) -> str | None:
        if not m.group("n").isdigit() and not _cherries_said_before(m):
            return None  # "one on the cake" is a cherry where the sentence said cherries
        return f"{'' if put.search(m.string[:m.start()]) else 'put '}a cherry on "

    return _ON_A_CAKE_SHARE.sub(recorded(on_cake, changes), _IN_BASKET.sub(recorded(basket, changes), text))


def _clause_start(text: str, end: int) -> int:
    """Where the clause that ``end`` is in starts: its sentence's start, or the last "once" / "when" / "after"
    in it ("Once the first one is finished, Shogun puts a cherry on it, and once the second one is ...")."""
    start = sentence_start(text, end)
    return max([start, *(w.start() for w in re.finditer(r"\b(?:once|when|after|as\s+soon\s+as)\b", text[:end], re.I)
                         if w.start() >= start)])


def _cherry_on_it(text: str, changes: list[tuple[str, str]]) -> str:
    def cherry_plates(m: re.Match[str]) -> str | None:
        lists = list(_OUR_PLATES.finditer(text, 0, m.start()))
        if not lists:
            return None
        numbers = re.findall(r"\d", lists[-1].group(1))
        start = sentence_start(text, m.start())
        if OWN_CAKE.match(text, m.start("it")):
            return None  # "each of you, a cherry on the cake you brought": each robot's own (clause_context)
        if re.match(r"th(?:at|is) one", m.group("it"), re.I) and \
                re.search(r"\bplates?\b(?!\s*\d)", text[lists[-1].end():m.start()], re.I):
            return None  # "a cake on the plate where you started, then a cherry on that one": not said by number
        # every plate of ours said before, once each in the order said
        said = list(dict.fromkeys(n for lst in lists for n in re.findall(r"\d", lst.group(1))))
        nth_said = re.fullmatch(r"the\s+(first|second|last)(?:\s+(?:one|cake))?", m.group("it"), re.I)
        if nth_said:
            # "cakes on plates 1 and 2. Shogun, a cherry on the first (one)": the plate said first (second, last)
            k = {"first": 0, "second": 1, "last": len(said) - 1}[nth_said.group(1).lower()]
            if len(said) < 2 or not 0 <= k < len(said):
                return None
            numbers = said[k:k + 1]
        elif re.match(r"the other", m.group("it"), re.I):
            if re.match(r"[^.;!?]{0,30}?\bplate\s+\d", text[m.end():], re.I):
                return None  # "on the other cake as well, the one on plate 3": said
            # "a cake on plate 5, then on plate 3 ... a cherry on it, then on the other one": the plate said
            # before other than the last one
            others = [n for n in said if n != numbers[-1]]
            if len(others) != 1:
                return None
            numbers = others
        elif (nth := re.search(r"\b(?P<nth>first|second)\s+(?:cake|one)\b(?![^,.;!?]*\bplate\s+\d)",
                               text[(clause := _clause_start(text, m.start())):m.start()], re.I)) and \
                not _OUR_PLATES.search(text, clause, m.start()):
            # "once Shogun's first cake is down, put a cherry on it", "once the second one is finished, a cherry on
            # that one too": the cake said first (second)
            k = 0 if nth.group("nth").lower() == "first" else 1
            if len(said) <= k:
                return None
            numbers = said[k:k + 1]
        stolen = re.search(r"\bstolen\b", m.group("it"), re.I)
        if stolen:
            # "a cherry on the stolen cake", "on bs's stolen one": the plate a cake was stolen to
            stolen_to = [lst for lst in lists if re.search(r"\bst(?:eal|ole)\w*\b[^.;!?]*$", text[:lst.start()], re.I)]
            if not stolen_to:
                return None
            numbers = [n for lst in (stolen_to if re.match(r"each|both", m.group("it"), re.I) else stolen_to[-1:])
                       for n in re.findall(r"\d", lst.group(1))]  # ("a cherry on each of the stolen cakes": all)
        owner = re.match(rf"(?:the\s+)?({ROBOT_ALTERNATION})'?s?\s+(?:stolen\s+)?cake\b", m.group("it"), re.I)
        if owner and not re.search(r"each|both", m.group("it"), re.I):
            # "bs, a cherry on os cake when it's done": the plate of the last cake said in that robot's orders
            (robot,) = robots_named(owner.group(1)) or ("",)
            told = [r for r in _ROBOT.finditer(text, 0, m.start()) if robots_named(r.group(0)) == {robot}]
            if told:
                others = [r.start() for r in _ROBOT.finditer(text, told[-1].end(), m.start())
                          if robots_named(r.group(0)) != {robot}]
                theirs = [lst for lst in lists if told[-1].start() <= lst.start() < min(others, default=m.start())]
                if theirs:
                    numbers = re.findall(r"\d", theirs[-1].group(1))
        every = re.search(r"each|both|them|all", m.group("it"), re.I)
        whose = re.search(rf"\b({NAMES})'?s?\s+cakes\b", m.group("it"), re.I)
        if every and whose:
            # "a cherry on each of Shogun's cakes": the plates said since that robot was last told its orders
            named_at = m.start() + m.group(0).find(whose.group(1))
            told = [r.start() for r in re.finditer(rf"\b{re.escape(whose.group(1))}\b", text[:named_at], re.I)]
            since = told[-1] if told else start
            said = list(dict.fromkeys(n for lst in lists if lst.start() >= since for n in re.findall(r"\d", lst.group(1))))
            if said:
                numbers, start = said, since
        if every and len(numbers) == 1:  # "a cake on plate 2 and another on plate 4, a cherry on each"
            numbers = list(dict.fromkeys(n for lst in lists if lst.start() >= start
                                         for n in re.findall(r"\d", lst.group(1)))) or numbers
        if every and len(numbers) == 1 and re.search(r"\b(?:those|these)\b", m.group("it"), re.I):
            # "Shogun, steal ... to our plate 1, then ... to our plate 2. Samurai, a cherry on each of those cakes"
            numbers = list(dict.fromkeys(n for lst in lists for n in re.findall(r"\d", lst.group(1))))
        plates = numbers if every else numbers[-1:]
        return f"{m.group('what')} on the cake on plate {plates[0]}" + "".join(
            f", then put a cherry on the cake on plate {p}" for p in plates[1:])

    return _CHERRY_ON_IT.sub(recorded(cherry_plates, changes), text)


# "a cherry on the cake on plate 2 and plate 3", "cherries on the cakes on plates 1 and 4": one cherry a plate.
_CHERRY_ON_PLATES = re.compile(r"\b(?:a\s+)?(?:cherry|cherries)\s+(?:on|onto|atop)\s+(?:top\s+of\s+)?(?:the\s+|both\s+)?cakes?\s+"
                               r"(?:(?:already\s+)?(?:standing|sitting|waiting)\s+)?"
                               r"(?:on|at)\s+(?:our\s+)?plates?\s+(?P<a>\d)(?P<rest>(?:\s*(?:,|and|&|n)\s*(?:(?:on|at)\s+)?(?:our\s+)?"
                               r"(?:plate\s+)?\d)+)\b(?!\s*(?:layers?|cherr))", re.I)


# "grab 3 cherries and drop them on the cakes on plates 2, 3 and 4, one each": those cherries.
_THEM_ON_PLATES = re.compile(r"\b(?P<verb>drop|put|place|stick)\s+(?:them|em|those|one)\s+(?:on|onto)\s+(?:top\s+of\s+)?the\s+cakes\s+"
                             r"(?:(?:that\s+are\s+|already\s+)*(?:standing\s+|sitting\s+|waiting\s+)?)?(?:on|at)\s+(?:our\s+)?plates\s+(?P<a>\d)(?P<rest>(?:\s*(?:,|and|&|n)\s*(?:plate\s+)?\d)+)\b"
                             r"(?:\s*,?\s*one\s+(?:each|on\s+each))?", re.I)


# "grab cherries and put 1 on each of those": a cherry on each of the cakes said.
_ONE_ON_EACH = re.compile(r"\b(?P<verb>put|drop|place|stick)\s+(?:1|one|a\s+cherry)\s+on\s+(?:top\s+of\s+)?each\s+(?:one\s+)?"
                          r"(?:of\s+)?(?:those|them|these|the\s+cakes)\b", re.I)


def _cherries_said_before(m: re.Match[str]) -> bool:
    """The sentence says cherries before the match: "them", "one" are those cherries."""
    return re.search(r"\bcherr", m.string[sentence_start(m.string, m.start()):m.start()], re.I) is not None


def _them_on_plates(m: re.Match[str]) -> str | None:
    return "put " + _cherry_on_plates(m) if _cherries_said_before(m) else None


def _cherry_on_plates(m: re.Match[str]) -> str:
    plates = [m.group("a"), *re.findall(r"\d", m.group("rest"))]
    return "a cherry on the cake on plate " + ", then put a cherry on the cake on plate ".join(dict.fromkeys(plates))


# "Is the south support still full? Samurai, take 5 cherries from it.": the support the question was about.
_ASKED_SUPPORT = re.compile(r"(?P<q>[^.!?]*\b(?P<s>(?:north|south|blue|green)\s+support)\b[^.!?]*\?+)(?P<gap>\s+[^.!?]*?"
                            r"\b(?:cherries|cherrys|cherry|\d+|them|em|some|(?P<word>one|two|three|four|five|six|seven|eight|nine|ten)))"
                            r"\s+(?P<it>from\s+(?:it|there|that\s+one)|"
                            r"of\s+(?:them|those|em)|there)\b", re.I)


def _asked_support(m: re.Match[str]) -> str | None:
    if len(re.findall(r"\bsupport\b", m.group("q"), re.I)) != 1:
        return None  # "is the north support fuller than the south one?": which one is not said
    of = re.match(r"of\s", m.group("it"), re.I)
    gap = m.group("gap")
    if m.group("word"):  # "take five from it": a count said as a word, of cherries
        gap = gap[:m.start("word") - m.start("gap")] + str(number_value(m.group("word"))) + " cherries"
    return f"{m.group('q')}{gap}{' cherries' if of else ''} from the {m.group('s')}"



# "build a cake on plate 2 with a cherry on top": the cherry an order of its own once its cake is named (the
# model reads "a cake ... with a cherry on the cake on plate 2" as two cakes).
_BUILT_WITH_CHERRY = re.compile(r"(?P<head>\b(?:build|builds|make|makes|bake|bakes)\b[^.;!?,]*?\bcake\b[^.;!?,]*?)\s*,?\s+"
                                r"with\s+(?P<cherry>(?:a|one)\s+cherry\s+on\s+the\s+cake\s+on\s+plate\s+[1-5])\b", re.I)


# "sam cherry on the 5 one": the cake on that plate.
_THE_NUMBER_ONE = re.compile(r"\b(?P<head>cherr(?:y|ies)\s+(?:on|onto|atop)\s+(?:top\s+of\s+)?)the\s+(?:plate\s+)?(?P<n>[1-5])\s+"
                             r"(?:one|cake)\b", re.I)


# "put a cherry on the legendary one": the cake said legendary before it, when one was.
_ON_THE_LEGENDARY = re.compile(r"\b(?P<head>cherr(?:y|ies)\s+(?:on|onto|atop)\s+(?:top\s+of\s+)?)the\s+legendary\s+"
                               r"(?:one|cake)\b", re.I)
_LEGENDARY_ON = re.compile(r"\blegendary\b[^.;!?]{0,25}?\bplate\s+([1-5])\b", re.I)


def _on_the_legendary(m: re.Match[str]) -> str | None:
    plates = set(_LEGENDARY_ON.findall(m.string[:m.start()]))
    return f"{m.group('head')}the cake on plate {plates.pop()}" if len(plates) == 1 else None


# "a cherry on the plate 5 cake first and then one on its own cake": that one is a cherry too.
_ONE_ON_OWN = re.compile(r"\bone(?=\s+on\s+(?:its|his|her|your|ur|their)\s+own\s+(?:cake|one)\b)", re.I)


def _one_on_own(m: re.Match[str]) -> str | None:
    return "a cherry" if re.search(r"\bcherr", m.string[sentence_start(m.string, m.start()):m.start()], re.I) else None


# "Once Shogun's cake is ready, Samurai puts a cherry on it": that robot's cake; "As soon as each one is finished,
# Shogun puts a cherry on it": on each of the cakes said.
_WHOSE_CAKE_WAITED = re.compile(rf"\b(?:once|when|after|as\s+soon\s+as)\s+(?:the\s+)?(?:(?P<r>{ROBOT})(?:'s|s)\s+(?:cake|one)|"
                                r"(?P<each>each\s+(?:one|cake|of\s+them)))\s+(?:is|has\s+been|'s)\s+(?:ready|done|finished|"
                                r"built|there|placed|down)\s*,?\s*(?P<rest>[^.;!?]*?\bcherr(?:y|ies)\s+(?:on|onto)\s+(?:top\s+of\s+)?)"
                                r"(?:it|that(?:\s+(?:one|cake))?)\b", re.I)


def cakes_waited_for(text: str, changes: list[tuple[str, str]]) -> str:
    """The cherries put on a cake said by the wait for it (read before the waits lose their robot's name)."""
    return _WHOSE_CAKE_WAITED.sub(recorded(lambda m: m.group("rest") + ("each of them" if m.group("each")
                                                                         else f"{m.group('r')}'s cake"), changes), text)


# "top both stolen cakes with them": a cherry on each.
_TOP_WITH = re.compile(r"\btop\s+(?P<which>both|each\s+of\s+the|the\s+two|the)\s+(?P<stolen>stolen\s+)?cakes\s+(?:off\s+)?with\s+"
                       r"(?:them|em|those|cherries|a\s+cherry(?:\s+each)?)\b", re.I)
# "cherry on p1 and p3", "a cherry on plate 2 and plate 4": a cherry a plate (the model reads the second as a drive).
_CHERRY_ON_TWO = re.compile(r"\b(?P<head>cherr(?:y|ies)\s+on\s+(?:top\s+of\s+)?(?:our\s+)?)"
                            r"plate\s+(?P<a>[1-5])\s*(?:,|\band\b|&|\bn\b)\s*(?:on\s+)?(?:our\s+)?plate\s+(?P<b>[1-5])\b"
                            r"(?!\s*(?:-|layers?|cherr|sec|s\b|points?|pts))", re.I)
# "put a cherry on each of them, plate 1 first": the order of the cakes, said after "each".
_EACH_FIRST = re.compile(r"(?P<each>\bcherr(?:y|ies)\s+on\s+(?:top\s+of\s+)?(?:each|both)(?:\s+one)?(?:\s+of\s+(?:them|em|those|the\s+cakes))?)"
                         r"\s*,?\s*(?:starting\s+with\s+(?:the\s+one\s+on\s+)?plate\s+(?P<n>[1-5])(?:\s+first)?|"
                         r"(?:the\s+one\s+on\s+)?plate\s+(?P<n2>[1-5])\s+first)\b(?=\s*(?:[,.;!?]|$))", re.I)


def _each_first(m: re.Match[str]) -> str | None:
    """"each, plate N first" where N is the first of the plates said before (in the orders of the robot said
    last, else in the command) is the order they were said in: the plate said again would read as the one
    cake meant."""
    def plates_since(start: int) -> list[str]:
        return [n for lst in _OUR_PLATES.finditer(m.string, start, m.start()) for n in re.findall(r"\d", lst.group(1))]

    told = [r.start() for r in _ROBOT.finditer(m.string, 0, m.start())]
    said = (plates_since(told[-1]) if told else []) or plates_since(0)
    return m.group("each") if said and said[0] == (m.group("n") or m.group("n2")) else None


# "cherry on the cake shogun stole": that robot's stolen cake, said the way the references read it.
_CAKE_THE_ROBOT_STOLE = re.compile(rf"\b(?P<on>on|onto)\s+the\s+(?:cake|one)\s+(?:that\s+)?(?P<r>{ROBOT_ALTERNATION})\s+"
                                   r"(?P<verb>stole|nicked|snatched|took|brought|built|made|baked)\b", re.I)


def _cake_the_robot_stole(m: re.Match[str]) -> str:
    stolen = m.group("verb").lower() in ("stole", "nicked", "snatched", "took", "brought")
    return f"{m.group('on')} {m.group('r')}'s {'stolen ' if stolen else ''}cake"


# "1 on plate 3s cake": the cake on that plate.
_PLATES_CAKE = re.compile(r"\b(?:the\s+)?plate\s+([1-5])'?s\s+cake\b", re.I)
# "a cherry on the cake already standing at home": the cake on the home plate.
_HOME_PLATE = load_field().raw["home_plate"]
_CAKE_AT_HOME = re.compile(r"\b(?P<head>cake\s+(?:that'?s\s+|already\s+|still\s+)*(?:standing\s+|sitting\s+|waiting\s+)?)"
                           r"(?:at|on|in)\s+(?:our\s+)?home\b(?!\s+(?:zone|corner|base))", re.I)


def resolve_cherries(text: str, changes: list[tuple[str, str]]) -> str:
    """The text with its cherries by reference named by plate (or support), each change added to ``changes``."""
    text = _ONE_ON_OWN.sub(recorded(_one_on_own, changes), text)
    text = _EACH_FIRST.sub(recorded(_each_first, changes), text)
    text = _CAKE_THE_ROBOT_STOLE.sub(recorded(_cake_the_robot_stole, changes), text)
    text = _PLATES_CAKE.sub(recorded(lambda m: f"the cake on plate {m.group(1)}", changes), text)
    text = _CAKE_AT_HOME.sub(recorded(lambda m: f"cake on plate {_HOME_PLATE}", changes), text)
    text = _TOP_WITH.sub(recorded(lambda m: f"put a cherry on each of the {m.group('stolen') or ''}cakes", changes), text)
    text = _CHERRY_ON_TWO.sub(recorded(lambda m: f"{m.group('head')}plate {m.group('a')}, then put a cherry on plate "
                                                 f"{m.group('b')}" if m.group("a") != m.group("b") else None, changes), text)
    text = _ON_THE_LEGENDARY.sub(recorded(_on_the_legendary, changes), text)
    text = _THE_NUMBER_ONE.sub(recorded(lambda m: f"{m.group('head')}the cake on plate {m.group('n')}", changes), text)
    text = _shares(text, changes)
    text = _bare_cherry(text, changes)
    text = _cherry_on_it(text, changes)
    text = _BUILT_WITH_CHERRY.sub(recorded(lambda m: f"{m.group('head')} and put {m.group('cherry')}", changes), text)
    text = _CHERRY_ON_PLATES.sub(recorded(_cherry_on_plates, changes), text)
    text = _THEM_ON_PLATES.sub(recorded(_them_on_plates, changes), text)
    text = _ONE_ON_EACH.sub(recorded(lambda m: f"{m.group('verb')} a cherry on each of them" if _cherries_said_before(m)
                                     else None, changes), text)
    return _ASKED_SUPPORT.sub(recorded(_asked_support, changes), text)
