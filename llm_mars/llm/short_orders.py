"""Orders said in few words, and steals said by their plates, read as the orders they are.

Operators shorten what they order: "fill the basket with 5 from the south dispenser" (the cherries are collected
there first), "somebody say 60", "... . That one's for Black Samurai", "finish w both dancing", "build smth on
plate 3, dont care which colours", "put 1 on the cake on plate 5 n the other in the basket", "a legendary one
on each of plates 1 and 3", "bs legendary on 5 n on 4"; and they say a steal by the plates it goes between:
"steal their cake off plate 2", "their plate 1 goes to our plate 2", "the cakes from their plates 1 and 3 ...
on our plates 1 and 2", "put it on ours". Read after the numbers are digits and before the places are named;
each rewrite is recorded as (before, after); pure and deterministic.
"""
from __future__ import annotations

import re

from ..text.words import COUNT, count_text
from .edits import recorded
from .robot_words import ROBOT

# "Could one of you steal the cake the other team built? Put it on our plate 4.": where the stolen cake goes,
# said in the next sentence, is the steal's own.
_STEAL_THEN_IT = re.compile(r"\b(?P<steal>(?:steal|steals|snatch|nick|grab)\s+[^.?!]*?\bcake\b[^.?!]*?)\s*[.?!]+\s+"
                            r"(?:and\s+|then\s+)?(?P<put>(?:put|bring|take|drop|place|move|carry)\s+it\s+(?:on|onto|to)\s+"
                            r"(?:our\s+)?plate\b)", re.I)

# "steal the cake off their plate 5, drop it on plate 4": the same, said after a comma.
_STEAL_COMMA_IT = re.compile(r"\b(?P<steal>(?:(?:steal|steals|snatch|nick)\s+|(?:grab|take)\s+[^.?!,;]*?\bcake\b)[^.?!,;]*?"
                             r"\b(?:their|opponent)\s+plate\s+[1-5])\s*,\s*(?:and\s+|then\s+|n\s+)?(?:put|bring|take|drop|place|move|carry)\s+it\s+"
                             r"(?:on|onto|to)\s+(?:our\s+plate|plate|our)\s+(?P<to>[1-5])\b", re.I)

# "fill the basket with 5 cherries from the south support", "fill our basket using cherries from ...", "fill the
# basket from the north support": the cherries are collected there first.
_FILL_FROM = re.compile(r"\b(?P<verb>fill|fills|filling)\s+(?:up\s+)?(?:the|our)\s+basket\s+(?:up\s+)?(?:(?:with|using)\s+)?"
                        rf"(?:(?P<n>{COUNT})\s+)?(?:the\s+)?"
                        r"(?:cherries|cherrys|cherry)?\s*(?P<src>from\s+(?:the|our|their)\s+"
                        r"(?:[a-z-]+\s+){0,3}?(?:support|rack)(?:_\w+)?)\b", re.I)


def _fill_from(m: re.Match[str]) -> str:
    said = m.group("n")
    n = f"{count_text(said)} " if said else ""
    verb = {"fill": "collect", "fills": "collects", "filling": "collecting"}[m.group("verb").lower()]
    what = "cherry" if n == "1 " else "cherries"
    return f"{verb} {n}{what} {m.group('src')} and put {'it' if n == '1 ' else 'them'} in the basket"


# "grab 4 cherries off the south support": from it.
_OFF_THE = re.compile(r"\b(?P<what>cherries|cherrys|cherry|layers|cake|them|it|em|ones?|all|\d+)\s+off\s+(?:of\s+)?(?=(?:the|our|their)\s+(?:[a-z-]+\s+){0,2}?(?:support|rack|stack|plate)\b)", re.I)
# "then somebody say 60", "bs shout 50 at some point": a score said, no count of anything else.
_SAY_A_SCORE = re.compile(r"\b(?:say|says|shout|shouts|yell|yells|holler|scream)\s+(?:out\s+)?(?P<n>\d+)\b"
                          r"(?!\s*(?:s|secs?|seconds?|cherr\w*|layers?|cakes?|times?|%|more|of)\b)", re.I)
# "go to wp4 wait 3 secs then over to plate 4. orange one thats for u": the robot named, then told the orders are its.
_YOURS = re.compile(rf"(?P<orders>(?:^|(?<=[.!?]\s))[^.!?]+?)\s*[.!?]+\s+(?P<robot>{ROBOT})\s*,?\s+(?:that'?s|thats|this\s+is|"
                    r"those\s+are)\s+(?:for\s+(?:you|u|ya)|yours|your\s+job)\s*(?:[.!]+|$)", re.I)
# "os takes 10 cherries from our support, 7 go in the basket": those cherries put in it.
_N_GO_IN = re.compile(r"(?P<lead>,\s*|\band\s+)(?P<n>\d+|all(?:\s+of\s+them)?)\s+(?:go|goes)\s+(?=(?:in|into)\s+the\s+basket\b)", re.I)
# "Wait 5 seconds, then drive to waypoint 4. That one's for Black Samurai.": the robot named after its orders.
_THAT_IS_FOR = re.compile(rf"(?P<orders>(?:^|(?<=[.!?]\s))[^.!?]+?)\s*[.!?]+\s+(?:that|this|those|these)(?:\s+ones?)?"
                          rf"(?:'s|'re|s|\s+is|\s+are)?\s+(?:for|to|on|yours|up\s+to)\s+(?P<robot>{ROBOT})\s*(?:[.!]+|$)", re.I)


def _that_is_for(m: re.Match[str]) -> str | None:
    if re.search(rf"\b{ROBOT}\b", m.group("orders"), re.I):
        return None
    orders = m.group("orders").strip()
    return f"{m.group('robot')}, {orders[0].lower() + orders[1:]}."


# "finish w both dancing", "end with a bit of dancing": the funny action.
_DANCING = re.compile(r"\b(?:a\s+bit\s+of\s+|some\s+)?(?:dancing|wiggling|boogieing|celebrating)\b(?!\s+(?:floor|move))", re.I)


# "build something on plate 3", "make whatever you like on plate 2": a cake, its recipe not said; "dont care
# which colours": any.
_BUILD_SOMETHING = re.compile(r"\b(?P<verb>build|builds|make|makes|bake|bakes|stack|stacks)\s+(?:something|anything|"
                              r"whatever(?:\s+you\s+(?:like|want))?)(?=\s+(?:on|onto|at|for)\s+(?:our\s+|the\s+)?"
                              r"(?:plate|home))", re.I)
_ANY_COLOURS = re.compile(r"\b(?:i\s+)?(?:don'?t|do\s+not)\s+care\s+(?:which|what|about\s+the|about)\s+"
                          r"(?P<what>colou?rs?|recipe|layers|flavou?rs?)\b", re.I)


# "a legendary one on each of plates 1 and 3": a cake on each plate.
_ONE_ON_EACH = re.compile(r"\b(?:a|an|one)\s+(?P<kind>(?:[a-z]+-?layer\s+|legendary\s+)?)(?:one|cake)\s+(?:on|onto|at)\s+"
                          r"each\s+of\s+(?:the\s+|our\s+)?plates\s+(?=\d)", re.I)


# "put 1 on the cake on plate 5 and the other in the basket": a cherry on the cake, the rest in the basket.
_PUT_ONE_ON = re.compile(r"\b(?P<verb>put|puts|drop|drops|place|places|stick|sticks)\s+(?:1|one)\s+(?=on\s+(?:the|that|their|our|its|ur|your)\s+cake)", re.I)
_AND_THE_REST = re.compile(r"\b(?P<join>and|then|,)\s+(?P<rest>the\s+(?:other|others|rest)(?:\s+\d+)?(?:\s+(?:ones|of\s+them))?)\s+"
                           r"(?=(?:in|into)\s+the\s+basket)", re.I)


# "grab a cherry from the support and put it on ur cake": the cherry goes on the cake (no steal: the cake is ours).
_CHERRY_PUT_IT = re.compile(r"\b(?P<cherry>cherry|cherries)\b(?P<mid>[^.;!?]*?\b(?:put|puts|drop|drops|place|places|stick|sticks|"
                            r"pop|pops)\s+)(?:it|that\s+one|the\s+cherry)\s+(?=(?:on|onto)\s+(?:your|ur|his|her|its|the|that|"
                            r"our)\s+(?:own\s+)?cake\b)", re.I)


def _the_rest(m: re.Match[str]) -> str:
    rest = m.group("rest")
    return f"{m.group('join')} put {'1' if rest.lower() == 'the other' else rest} "


# Steals said by their plates: "steal their cake off plate 2" (theirs), "their plate 1 goes to our plate 2",
# "the one on their plate 3 comes to our plate 4", "steal the cakes from their plates 1 and 3 and put them on our
# plates 1 and 2", "take the cake from their plate 5 and put it on ours" (our plate of that number).
_STEAL_VERB = r"(?:steal|steals|nick|nicks|snatch|snatches|pinch|take|takes|grab|grabs)"
_THEIR_CAKE_OFF = re.compile(rf"\b(?P<verb>{_STEAL_VERB})\s+(?:their|the\s+opponents?'?s?)\s+cake\s+(?:off|from|on)\s+"
                             r"(?:of\s+)?plate\s+(?=\d)", re.I)
_GOES_TO_OURS = re.compile(r"\b(?:the\s+(?:one|cake)\s+(?:on|from|off)\s+)?(?:their|opponent)\s+plate\s+(?P<a>\d)\s+(?:goes|comes|"
                           r"moves|should\s+go|go)\s+(?:to|on|onto)\s+(?:our\s+)?plate\s+(?P<b>\d)\b", re.I)
_CAKES_FROM_PLATES = re.compile(
    rf"\b(?P<verb>{_STEAL_VERB})\s+(?:the|their|both|two|2)\s+cakes\s+(?:from|off|on)\s+their\s+plates?\s+(?P<a>\d)\s+"
    r"(?:and|&|n)\s+(?:their\s+)?(?:plate\s+)?(?P<b>\d)\s*,?\s+(?:and\s+)?(?:put|bring|move|drop|take)\s+them\s+(?:on|onto|to)\s+"
    r"(?:our\s+)?plates?\s+(?P<c>\d)\s+(?:and|&|n)\s+(?:plate\s+)?(?P<d>\d)(?:\s*,?\s*(?:in\s+that\s+order|respectively))?", re.I)
_ON_OURS = re.compile(r"\b(?P<lead>(?:their|opponent)\s+plate\s+(?P<n>\d)\b[^.;!?]*?\b(?:on|onto|to)\s+)ours\b", re.I)
# "bring it home to plate 4" ("home" read as "to plate 5" by the aliases): the plate said is where it goes.
_HOME_TO_PLATE = re.compile(r"\bto\s+plate\s+5\s+(?=(?:to|on|onto)\s+(?:our\s+)?plate\s+\d)", re.I)


# "bs legendary on 5 n on 4": plates by their number alone, after a cake said with "on".
_ON_A_NUMBER = re.compile(r"\b(?P<lead>(?:legendary|cakes?|one)\s+(?:on|onto)|(?:and|n|&|,)\s+(?:on|onto))\s+(?P<n>[1-5])\b"
                          r"(?!\s*(?:s\b|secs?|seconds?|cherr\w*|layers?|points?|pts|min\w*|more|of|and\s+[1-5]\s+(?:s|sec)))", re.I)


def _on_a_number(m: re.Match[str]) -> str | None:
    if m.group("lead")[0].isalpha() and m.group("lead").split()[0].lower() in ("and", "n") and \
            not re.search(r"\b(?:legendary|cakes?)\s+on\s+(?:plate\s+)?[1-5]\b[^.;!?]{0,12}$", m.string[:m.start()], re.I):
        return None  # "... and on 4" is a plate only after a cake said on one
    return f"{m.group('lead')} plate {m.group('n')}"


# Cakes said by a list of plates the way people type one: "plates 1 2 and 3" (no commas), "plate 3 n plate 1"
# (the noun said twice), "2 cakes, plates 3 and 1" (no "on"), "..., 2 layers each" (a size said after the list,
# which the model took for one more cake: "any" cakes are a full load, more layers than any size said).
_NOT_A_PLATE = r"(?!\s*-?\s*(?:layers?|cherr\w*|sec\w*|s\b|points?|pts|times|cakes?|min\w*))"
_PLATES_SPACED = re.compile(rf"\bplates\s+[1-5](?:(?:\s*,\s*(?:and\s+)?|\s+(?:and|n|&)\s+|\s+)[1-5]\b{_NOT_A_PLATE})+", re.I)
_PLATE_AND_PLATE = re.compile(rf"(?<=\bcakes)(?P<lead>[^.;!?]*?)\bplate\s+(?P<a>[1-5])\s+(?:and|n|&)\s+plate\s+"
                              rf"(?P<b>[1-5])\b{_NOT_A_PLATE}", re.I)
_CAKES_ON_NUMBERS = re.compile(rf"\b(?P<lead>cakes\s+(?:on|onto|at))\s+(?P<list>[1-5](?:(?:\s*,\s*(?:and\s+)?|\s+(?:and|n|&)\s+)"
                               rf"[1-5]\b{_NOT_A_PLATE})+)", re.I)
_CAKES_THEN_PLATES = re.compile(r"\b(?P<cakes>cakes)\s*(?:\s(?:pls|please|plz))?\s*[,:]\s*(?=plates\s+[1-5]\b)", re.I)
# "cakes on plates 1, 2 and 4" once the lists above are read
_CAKES_ON_PLATES = r"cakes\s+(?:on|at|onto)\s+plates\s+[1-5](?:\s*(?:,|and|&|n)\s*[1-5])+"
_SIZE_EACH = re.compile(rf"(?P<list>\b{_CAKES_ON_PLATES})\s*,?\s*"
                        r"(?:(?:pls|please|plz)\s*,?\s*)?(?:(?:with|just|only)\s+)?"
                        r"[1-3]\s*-?\s*layers?\s+(?:each|apiece|per\s+cake)\b(?!\s*,?\s*(?:brown|yellow|pink|sponge|cream|icing))",
                        re.I)

# "cherry on both then home", "..., n home": a trip home said by its place alone, after another order.
_THEN_HOME = re.compile(r"\b(?P<join>then|and\s+then|n\s+then|after\s+that|,\s*then)\s+(?:back\s+)?(?:home|hme)\b"
                        r"(?=\s*(?:[.;!?,]|$|\s+(?:before|by|at|pls|please|plz)\b))", re.I)
# "cakes on plates 1 and 2, legendary both", "three cakes on plates 1, 2 and 4, legendary all of them": the
# recipe said after the list is every cake's.
_LEGENDARY_AFTER_LIST = re.compile(
    rf"\b(?P<cakes>{_CAKES_ON_PLATES})\s*,?\s*(?:(?:pls|please|plz)\s*,?\s*)?"
    r"(?:(?:both|all|all\s+of\s+them|each|every\s+one)\s+)?legendary(?:\s+(?:both|all|all\s+of\s+them|each|ones|every\s+one|"
    r"pls|please))?\b(?=\s*(?:[,.;!?]|$|\s+(?:then|and|n|with)\b))", re.I)


def _plates_listed(m: re.Match[str], listed: str | None = None) -> str | None:
    listed = m.group(0) if listed is None else listed
    numbers = re.findall(r"[1-5]", listed[len("plates"):])
    said = f"plates {', '.join(numbers[:-1])} and {numbers[-1]}"
    return None if said == m.group(0) else said


def read_short_orders(text: str) -> tuple[str, list[tuple[str, str]]]:
    """The command with the orders above said in full (numbers already digits)."""
    changes: list[tuple[str, str]] = []
    text = _CAKES_ON_NUMBERS.sub(recorded(lambda m: f"{m.group('lead')} {_plates_listed(m, 'plates ' + m.group('list'))}",
                                          changes), text)
    text = _PLATES_SPACED.sub(recorded(_plates_listed, changes), text)
    text = _PLATE_AND_PLATE.sub(recorded(lambda m: f"{m.group('lead')}plates {m.group('a')} and {m.group('b')}", changes), text)
    text = _CAKES_THEN_PLATES.sub(recorded(lambda m: f"{m.group('cakes')} on ", changes), text)
    text = _SIZE_EACH.sub(recorded(lambda m: m.group("list"), changes), text)
    text = _LEGENDARY_AFTER_LIST.sub(recorded(lambda m: f"legendary {m.group('cakes')}", changes), text)
    text = _THEN_HOME.sub(recorded(lambda m: f"{m.group('join')} go home", changes), text)
    text = _FILL_FROM.sub(recorded(_fill_from, changes), text)
    text = _STEAL_COMMA_IT.sub(recorded(lambda m: f"{m.group('steal')} and put it on our plate {m.group('to')}", changes), text)
    text = _STEAL_THEN_IT.sub(recorded(lambda m: f"{m.group('steal')} and {m.group('put').lower()}", changes), text)
    text = _OFF_THE.sub(recorded(lambda m: f"{m.group('what')} from ", changes), text)
    text = _SAY_A_SCORE.sub(recorded(lambda m: f"announce {m.group('n')} points", changes), text)
    text = _THAT_IS_FOR.sub(recorded(_that_is_for, changes), text)
    text = _YOURS.sub(recorded(_that_is_for, changes), text)
    text = _N_GO_IN.sub(recorded(lambda m: f"{m.group('lead')}put {m.group('n')} ", changes), text)
    text = _BUILD_SOMETHING.sub(recorded(lambda m: f"{m.group('verb')} a cake", changes), text)
    text = _ANY_COLOURS.sub(recorded(lambda m: f"any {m.group('what').lower()}", changes), text)
    text = _DANCING.sub(recorded(lambda m: "doing the funny action", changes), text)
    text = _CHERRY_PUT_IT.sub(recorded(lambda m: f"{m.group('cherry')}{m.group('mid')}a cherry ", changes), text)
    text = _PUT_ONE_ON.sub(recorded(lambda m: f"{m.group('verb')} a cherry ", changes), text)
    text = _AND_THE_REST.sub(recorded(_the_rest, changes), text)
    text = _THEIR_CAKE_OFF.sub(recorded(lambda m: f"{m.group('verb')} the cake from their plate ", changes), text)
    text = _CAKES_FROM_PLATES.sub(recorded(
        lambda m: f"{m.group('verb')} the cake from their plate {m.group('a')} and put it on our plate {m.group('c')}, and "
                  f"steal the cake from their plate {m.group('b')} and put it on our plate {m.group('d')}", changes), text)
    text = _GOES_TO_OURS.sub(recorded(
        lambda m: f"steal the cake from their plate {m.group('a')} and put it on our plate {m.group('b')}", changes), text)
    text = _ON_OURS.sub(recorded(lambda m: f"{m.group('lead')}our plate {m.group('n')}", changes), text)
    text = _HOME_TO_PLATE.sub(recorded(lambda m: "", changes), text)
    text = _ON_A_NUMBER.sub(recorded(_on_a_number, changes), text)
    text = _ONE_ON_EACH.sub(recorded(lambda m: f"{m.group('kind')}cakes on plates ", changes), text)
    return text, changes
