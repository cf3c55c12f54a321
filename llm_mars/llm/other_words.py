"""Task words and forms the model was not taught, said as the orders it reads.

Operators name their work in words of their own: "empty the north support", "decorate the cake on plate 2 with a
cherry", "a cake with all three layers", "bottom layer brown, top layer pink", "put a brown layer on plate 2,
then a yellow one on it", "build a cake on plate 2 - legendary please", "the enemy's cake", "move their cake from
plate 3 to our plate 4", "give it 5 seconds", "after 5 seconds go home", "wait 5 seconds at the center",
"announce 60 when you get home", "score them in the basket", "Shogun, you too, on plate 2"; they say how to go
about an order ("please try and ...", "no rush, ...") and where not to go ("but avoid plate 3"), which are no
orders. Read after the numbers are digits and before the places are named; each rewrite is recorded as
(before, after); pure and deterministic.
"""
from __future__ import annotations

import re

from ..field import LEGENDARY_RECIPE
from ..text.words import COUNT, count_text
from .edits import recorded
from .robot_words import ROBOT

# "Samurai collects four cherries from the blue support while Shogun collects four from the green one", "collect
# 3 at the north dispenser": the cherries said once, and "the green one" a support (no stack is blue, green,
# north or south).
_COUNT_FROM_SUPPORT = re.compile(r"\b((?:collect|collects|take|takes|grab|grabs|get|gets|pick\s+up|picks\s+up)\s+)"
                                 rf"({COUNT})\s+(?:(?:from|frm|off)\s+the\s+(north|south|blue|green)\s+one|"
                                 r"at\s+the\s+(north|south|blue|green)\s+(?:one|support|dispenser))\b", re.I)

# "move their cake from plate 3 to our plate 4", "nick their cake on 3", "their cake on the plate by the green
# support": the plate is theirs (named by its number, or by what is near).
_THEIR_CAKE_FROM = re.compile(r"(?<![\d-] )(?<![\d-])(?<!one )(?<!two )(?<!three )\b(?:their|the\s+opponents?'?s?|the\s+opponents')\s+"
                              r"cake\s+(?P<prep>from|off|on|at)\s+(?:(?:plate\s+)?(?P<n>[1-5])\b(?!\s*(?:-|layers?|cherr|sec|s\b))|"
                              r"the\s+plate\s+(?=(?:right\s+|just\s+)?(?:by|near|next\s+to|beside|closest\s+to|in\s+front\s+of)\b))",
                              re.I)

# "Shogun, you too, on plate 2", "Shogun, same as Samurai but on plate 2": the order said before, again on that
# plate.
_YOU_TOO = re.compile(rf"(?<=[,:]\s)(?:you\s+too|you\s+as\s+well|(?:the\s+)?same\s+as\s+(?:{ROBOT}|the\s+other\s+(?:one|robot)|him|her))"
                      r"\s*,?\s*(?:but\s+)?(?=(?:on|at)\s+(?:our\s+)?plate\s+\d)", re.I)

# "please try and collect 5 cherries", "as fast as you can, collect ...", "no rush, ...": how to go about the
# order, which is no order of its own ("try twice to ..." is a retry, and stays).
_MANNER = re.compile(r"\b(?:(?:try|attempt)\s+and\s+(?=[a-z])|(?:as\s+(?:fast|quickly|soon)\s+as\s+(?:you\s+can|possible)|no\s+rush|"
                     r"no\s+hurry|take\s+your\s+time|in\s+your\s+own\s+time)\s*[,:;-]?\s*)", re.I)

# "don't go to plate 3", "go to plate 2 but avoid plate 3", "stay away from the north support": a place not to go
# to is no order (the program says where to go, not where not to).
_KEEP_AWAY = re.compile(r"\s*,?\s*(?:\b(?:but\s+|and\s+)?(?:don'?t|do\s+not|never)\s+(?:go|drive|head|move)\s+(?:to|near|into|onto|over\s+to)|"
                        r"\b(?:but\s+|and\s+)?(?:avoid|stay\s+away\s+from|keep\s+away\s+from|keep\s+clear\s+of|steer\s+clear\s+of))\s+"
                        r"(?:the\s+|our\s+|their\s+)?(?:plate\s+\d|opponent\s+plate\s+\d|(?:north|south|blue|green)\s+support|"
                        r"(?:brown|yellow|pink)\s+stack\s+\d|wp\s*\d|waypoint\s+\d|center|centre|middle|basket|"
                        r"opponents?'?s?(?:\s+robots?)?|them|their\s+robots?)\b", re.I)

# "put a brown layer on plate 2, then a yellow one on it and a pink one on top": a cake said layer by layer.
_LAYER_BY_LAYER = re.compile(
    r"\b(?:put|puts|place|places|set|sets|drop|drops|lay|lays)\s+(?:down\s+)?an?\s+(?P<c1>brown|yellow|pink)\s+(?:layer|one)\s+"
    r"(?:on|onto)\s+(?P<plate>(?:our\s+)?plate\s+\d)\s*,?\s*(?:and\s+|then\s+|and\s+then\s+)?(?:(?:put|place|set|drop|add|lay)\s+)?"
    r"an?\s+(?P<c2>brown|yellow|pink)\s+(?:layer|one)\s+(?:on\s+top(?:\s+of\s+it)?|on\s+it|over\s+it|above\s+it)"
    r"(?:\s*,?\s*(?:and\s+|then\s+|and\s+then\s+)?(?:(?:put|place|set|drop|add|lay)\s+)?an?\s+(?P<c3>brown|yellow|pink)\s+"
    r"(?:layer|one)\s+(?:on\s+top(?:\s+of\s+(?:it|that|them))?|on\s+it|over\s+it|above\s+it))?\b", re.I)

# "place a pink layer on plate 4": a cake of that one layer.
_ONE_LAYER_PUT = re.compile(r"\b(?:put|puts|place|places|set|sets|lay|lays)\s+(?:down\s+)?(?:an?|one)\s+(?P<c>brown|yellow|pink)\s+layer\s+"
                            r"(?:on|onto)\s+(?P<plate>(?:our\s+)?plate\s+\d)\b(?!\s*,?\s*(?:and|then)?\s*(?:put\s+|place\s+)?an?\s+"
                            r"(?:brown|yellow|pink)\s+(?:layer|one))", re.I)

# "build a cake on plate 2 - legendary please": the recipe said after the cake.
_RECIPE_AFTER = re.compile(r"\b(?P<cake>cake)\s+(?P<on>on\s+(?:our\s+)?plate\s+\d)\s*[-:;,.]\s*(?:make\s+it\s+|the\s+)?legendary"
                           r"(?:\s+(?:one|kind|please|pls|plz))*\b", re.I)

# "wait 5 seconds at the center", "dance in the middle of the field", "announce 60 when you get home": the drive
# there first, then what is done there.
_PLACE_SAID_AFTER = (r"(?:the\s+)?(?:center|centre|middle(?:\s+of\s+the\s+(?:field|table|board))?)|(?:our\s+)?plate\s+\d|wp\s*\d|"
                     r"waypoint\s+\d|the\s+basket")
_DONE_AT_A_PLACE = (r"(?P<act>wait\s+(?:for\s+)?\d+\s*(?:seconds?|secs?|s)|do\s+(?:the|a|your)\s+(?:little\s+)?(?:funny\s+action|"
                    r"dance)|dance|announce\s+\d+(?:\s+points)?)")
_DONE_THERE = re.compile(rf"\b{_DONE_AT_A_PLACE}\s+(?:at|in|on)\s+(?P<place>{_PLACE_SAID_AFTER})\b(?!\s*(?:-|layers?|cherr))", re.I)
_WHEN_HOME = re.compile(rf"\b{_DONE_AT_A_PLACE}\s+(?:when|once|after)\s+(?:you\s+)?(?:get|are|arrive|reach|'re|re)\s+"
                        r"(?:back\s+)?(?:at\s+)?home\b", re.I)

# "score them in the basket": put them there (no score is announced).
_SCORE_THEM_IN = re.compile(r"\bscore\s+(?=(?:them|em|those|these|it|the\s+cherries|all\s+of\s+them)\s+(?:in|into)\s+(?:the\s+|our\s+)?basket\b)",
                            re.I)

# "two brown layers and a pink one on top", "two sponge layers and an icing layer": a layer said twice by its count.
_TWO_OF_A_LAYER = re.compile(r"\b(?:two|2)\s+(?P<a>brown|yellow|pink)\s+layers\s+(?:and|with|plus|then)\s+(?:a|an|one)\s+"
                             r"(?P<b>brown|yellow|pink)\s+(?:layer|one)(?:\s+on\s+top)?\b", re.I)
# "an upside-down legendary cake", "a legendary cake without the cream": the legendary layers turned over, or
# with one left out.
_LEGENDARY_TURNED = re.compile(r"\b(?:an?\s+)?(?:upside[\s-]*down|reversed|inverted|backwards?|reverse)\s+legendary(?:\s+cake)?\b",
                               re.I)
_LEGENDARY_WITHOUT = re.compile(r"\b(?P<a>an?\s+)?legendary(?:\s+cake)?(?P<mid>\s+on\s+(?:our\s+)?plate\s+\d)?\s*,?\s*(?:but\s+)?"
                                r"(?:without|minus|except|with\s+no|skip(?:ping)?)\s+(?:the\s+)?(?P<no>brown|yellow|pink)"
                                r"(?:\s+(?:layer|one))?\b", re.I)
# "a brown cake with pink on top": a cake of those two layers.
_CAKE_WITH_A_TOP = re.compile(r"\b(?P<a>an?)\s+(?P<c1>brown|yellow|pink)\s+cake\s+with\s+(?:an?\s+)?(?P<c2>brown|yellow|pink)\s+"
                              r"(?:layer\s+|one\s+)?(?:on\s+top|as\s+the\s+top|at\s+the\s+top)\b", re.I)
# "a plain brown cake", "a pink cake on plate 2": a cake of that one colour.
_ONE_COLOUR_CAKE = re.compile(r"\b(?P<a>an?|one)\s+(?:plain\s+|simple\s+|single\s+)?(?P<c>brown|yellow|pink)\s+cake\b"
                              r"(?!\s+(?:with|of|and|,)\b)", re.I)
# "Shogun a brown-pink one on plate 2": a cake of those colours.
_COLOURS_ONE = re.compile(r"\b(?P<a>an?)\s+(?P<cols>(?:brown|yellow|pink|legendary)(?:[\s,-]+(?:and\s+)?(?:brown|yellow|pink))*)"
                          r"\s+one\s+(?=on\s+(?:our\s+)?plate\s+\d)", re.I)
# "Samurai and Shogun, each build a legendary cake: ...": "each" before the verb said to both.
_BOTH_EACH = re.compile(r"\b(?P<both>both\s+of\s+(?:you|u)|you\s+two|u\s+two)\s+each\s+(?=(?:build|make|bake|steal|collect|take|"
                        r"grab|go|put|get)\b)", re.I)
# "steal a cake from the green side", "from their side of the field": from their plates (a steal takes from theirs).
_THEIR_SIDE = re.compile(r"(?P<steal>\b(?:steal|steals|nick|snatch|pinch)\s+(?:(?:a|an|one|the|any|their)\s+)?(?:of\s+their\s+)?cakes?\s+)"
                         r"(?:from|off|on)\s+(?:the\s+)?(?:green|blue|their|"
                         r"opponents?'?s?|other\s+team'?s)\s+(?:side|half)(?:\s+of\s+the\s+(?:field|table|board))?\b", re.I)
# "steal their cakes: plate 1 to our plate 1, plate 3 to our plate 2": two steals, each said by its plates.
_STEALS_BY_PLATES = re.compile(r"\b(?P<verb>steal|steals|nick|snatch|pinch)\s+(?:their|the|both)\s+cakes?\s*[:,]?\s*(?:from\s+)?(?:their\s+)?"
                               r"plate\s+(?P<a>[1-5])\s+(?:to|onto|on)\s+(?:our\s+)?(?:plate\s+)?(?P<b>[1-5])\s*(?:,|;|and)\s*(?:and\s+)?"
                               r"(?:then\s+)?(?:from\s+)?(?:their\s+)?plate\s+(?P<c>[1-5])\s+(?:to|onto|on)\s+(?:our\s+)?(?:plate\s+)?"
                               r"(?P<d>[1-5])\b", re.I)
# "drive to their plate 1, pick up the cake and drop it on our plate 2": the cake there is stolen.
_PICK_UP_THEIR_CAKE = re.compile(r"\b(?:go|goes|drive|drives|head|heads)\s+to\s+their\s+plate\s+(?P<n>[1-5])\s*,?\s*(?:and\s+|then\s+)?"
                                 r"(?:pick\s+up|take|grab|get|lift)\s+(?:the|their|that)\s+cake\b", re.I)
# "bottom layer brown, top layer pink", "the base layer: yellow": a layer's place said before its colour.
_PLACE_THEN_COLOUR = re.compile(r"\b(?:the\s+)?(?P<where>bottom|base|middle|top)\s+layer\s*(?:is\s+|:\s*|=\s*|-\s*|should\s+be\s+)?"
                                r"(?P<colour>brown|yellow|pink)\b", re.I)

# "empty the north support", "clear out the blue rack": every cherry it holds collected.
_EMPTY_SUPPORT = re.compile(r"\b(?:empty|empties|clear\s+out|clears\s+out|clean\s+out|cleans\s+out|strip|strips|drain|drains)"
                            r"\s+(?=the\s+(?:north|south|blue|green)\s+support\b)", re.I)

# "decorate the cake on plate 2 with a cherry", "crown it with a cherry": a cherry put on it, no cake built.
_WITH_A_CHERRY = re.compile(r"\b(?:decorate|decorates|garnish|garnishes|crown|crowns|top|tops|finish|finishes|adorn|adorns)\s+"
                            r"(?P<what>the\s+cake\s+on\s+(?:our\s+)?plate\s+\d|it|that(?:\s+cake)?|the\s+cake)\s+"
                            r"(?:off\s+)?with\s+(?:a|one)\s+cherry(?:\s+on\s+top)?\b", re.I)

# "a cake with all three layers", "a cake on plate 2 using all 3 layers": a cake of three layers.
_ALL_THREE_LAYERS = re.compile(r"\b(?P<cake>cake)(?P<mid>\s+on\s+(?:our\s+)?plate\s+\d)?\s+(?:with|using|of)\s+all\s+"
                               r"(?:three|3|the)\s+layers\b", re.I)

# "give it 5 seconds", "after 5 seconds go home": a wait, said by its length.
_GIVE_IT = re.compile(r"\bgive\s+it\s+(?=(?:\d+|a\s+few)\s*(?:seconds?|secs?|s)\b)", re.I)
_AFTER_SECONDS = re.compile(r"(?:^|(?<=[,.;:] )|(?<=[,.;:]))after\s+(?P<n>\d+)\s*(?:seconds?|secs?|s)\s*,?\s+"
                            r"(?=(?:go|goes|head|heads|drive|drives|return|returns|build|builds|take|takes|collect|collects|"
                            r"put|puts|steal|steals|do|does|announce|announces)\b)", re.I)


def _legendary_without(m: re.Match[str]) -> str:
    left = [c for c in LEGENDARY_RECIPE if c != m.group("no").lower()]
    return f"{m.group('a') or 'a '}cake{m.group('mid') or ''} with {left[0]} at the bottom and {left[1]} on top"


def read_other_words(text: str) -> tuple[str, list[tuple[str, str]]]:
    """The text with the forms above said as the orders the model reads."""
    changes: list[tuple[str, str]] = []
    text = _DONE_THERE.sub(recorded(lambda m: f"go to {m.group('place')}, then {m.group('act')}", changes), text)
    text = _WHEN_HOME.sub(recorded(lambda m: f"go home, then {m.group('act')}", changes), text)
    text = _SCORE_THEM_IN.sub(recorded(lambda m: "put ", changes), text)
    text = _MANNER.sub(recorded(lambda m: "", changes), text)
    text = _KEEP_AWAY.sub(recorded(lambda m: "", changes), text)
    text = _LAYER_BY_LAYER.sub(recorded(lambda m: "build a cake on " + m.group("plate") + ", " + " then ".join(
        c.lower() for c in (m.group("c1"), m.group("c2"), m.group("c3")) if c) + " from the bottom", changes), text)
    text = _ONE_LAYER_PUT.sub(recorded(lambda m: f"build a 1 layer {m.group('c').lower()} cake on {m.group('plate')}", changes),
                              text)
    text = _RECIPE_AFTER.sub(recorded(lambda m: f"legendary {m.group('cake')} {m.group('on')}", changes), text)
    text = _YOU_TOO.sub(recorded(lambda m: "same thing ", changes), text)
    text = _THEIR_CAKE_FROM.sub(recorded(lambda m: f"the cake {m.group('prep').lower()} their plate "
                                                   + (m.group("n") or ""), changes), text)
    text = _THEIR_SIDE.sub(recorded(lambda m: f"{m.group('steal')}from their plates", changes), text)
    text = _STEALS_BY_PLATES.sub(recorded(lambda m: f"{m.group('verb')} the cake from their plate {m.group('a')} to our plate "
                                                    f"{m.group('b')}, then {m.group('verb')} the cake from their plate "
                                                    f"{m.group('c')} to our plate {m.group('d')}", changes), text)
    text = _PICK_UP_THEIR_CAKE.sub(recorded(lambda m: f"steal the cake from their plate {m.group('n')}", changes), text)
    text = _BOTH_EACH.sub(recorded(lambda m: f"{m.group('both')}, ", changes), text)
    text = _TWO_OF_A_LAYER.sub(recorded(lambda m: f"{m.group('a')}, {m.group('a')} and {m.group('b')}", changes), text)
    text = _LEGENDARY_TURNED.sub(recorded(lambda m: "a cake with pink at the bottom, yellow in the middle and brown on top",
                                          changes), text)
    text = _LEGENDARY_WITHOUT.sub(recorded(_legendary_without, changes), text)
    text = _CAKE_WITH_A_TOP.sub(recorded(lambda m: f"{m.group('a')} cake with {m.group('c1').lower()} at the bottom and "
                                                  f"{m.group('c2').lower()} on top", changes), text)
    text = _ONE_COLOUR_CAKE.sub(recorded(lambda m: f"{m.group('a')} 1 layer {m.group('c').lower()} cake", changes), text)
    text = _COLOURS_ONE.sub(recorded(lambda m: f"{m.group('a')} {m.group('cols')} cake ", changes), text)
    text = _PLACE_THEN_COLOUR.sub(recorded(lambda m: f"{m.group('colour')} at the {m.group('where').lower()}", changes),
                                  text)
    text = _EMPTY_SUPPORT.sub(recorded(lambda m: "collect all the cherries from ", changes), text)
    text = _WITH_A_CHERRY.sub(recorded(lambda m: f"put a cherry on {m.group('what')}", changes), text)
    text = _ALL_THREE_LAYERS.sub(recorded(lambda m: f"three layer cake{m.group('mid') or ''}", changes), text)
    text = _GIVE_IT.sub(recorded(lambda m: "wait ", changes), text)
    text = _AFTER_SECONDS.sub(recorded(lambda m: f"wait {m.group('n')} seconds, then ", changes), text)
    text = _COUNT_FROM_SUPPORT.sub(recorded(lambda m: f"{m.group(1)}{count_text(m.group(2))} cherries from the "
                                                      f"{(m.group(3) or m.group(4)).lower()} support", changes), text)
    return text, changes
