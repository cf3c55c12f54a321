"""Orders said another way than the model was taught, read as the orders they are, before the places are named.

Operators say what a task is worth in passing ("thats 20 pts sitting there": no score to announce),
hedge ("maybe announce 45, i guess"), say the state they want rather than the work ("by the end, plate 2
should have their cake on it", "the cake on plate 1 needs a cherry", "I want a cake on plate 1"), build
their sentences the way another language does ("go until the middle", "the cherry over the cake", "a cake
of three floors", "the cake of Samurai", "the green plate 2"), count cherries loosely ("5 cherry", "one goes
on the cake"), type compass points in a hurry ("sough-wesr", read before the spelling pass would make
"eact" into "each") and chat ("w a cherry", "n", "b4", "smth", "opp plate 1"); orders said in few words are
short_orders.py's. Each rewrite is recorded as (before, after); pure and deterministic.
"""
from __future__ import annotations

import re

from rapidfuzz.distance import OSA

from ..text.words import ORDINAL_VALUE, TENS, UNITS
from .clause_order import read_clause_order
from .edits import recorded
from .other_words import read_other_words
from .robot_words import ROBOT
from .short_orders import read_short_orders
from .typed_slips import read_typed_slips

# "thats like 20 pts sitting there", "hurry thats 20 pts", "it's worth the 5 for the basket": what a task is
# worth, said in passing, is no score to announce (an announcement says so: "announce 20", "say it's 20").
_POINTS_ASIDE = re.compile(
    r"(?P<lead>\s*[,;:-]\s*|\s+)(?:(?:hurry|quick|come on|cuz|because|coz)[,!]?\s+)?(?:that'?s|thats|that is|it'?s|its|"
    r"it is|this is|which is|worth)\s+(?:(?:like|about|around|easily|another|our|the|an?|easy|free|extra|worth|"
    r"good|big|nice)\s+)*\d+\s*(?:pts|points?|pt)?(?:\s+(?:for\s+(?:free|the\s+\w+|us)|sitting\s+there|right\s+there|"
    r"in\s+the\s+bag|on\s+the\s+table|plus\s+\w+|points?|pts|easy|free))*(?P<end>\s*(?:[,.;!?]|$)|(?=\s+(?:dont|don't|so|"
    r"pls|please|then|and|n)\b))", re.I)
_SCORE_SAID = re.compile(r"\b(?:announce|say|says|estimate|call out|calls out|tell|tells|shout|predict|declare)\w*\b"
                         r"[^,.;!?]*$", re.I)


# "sough-wesr quarter", "notrh-eact", "nkrth-wet": a compass point typed in a hurry, read before the spelling
# pass takes "eact" for "each" (the two halves are read together: east or west, whichever is nearer).
_COMPASS_TYPED = re.compile(r"\b([ns][a-z]{3,5})([- ]?)([a-z]{2,5})\b", re.I)


def _compass_typed(m: re.Match[str]) -> str | None:
    first, sep, second = m.group(1).lower(), m.group(2), m.group(3).lower()
    ns = [w for w in ("north", "south") if OSA.distance(first, w) <= 1]
    if len(ns) != 1 or second in ("east", "west"):
        return None
    d_east, d_west = OSA.distance(second, "east"), OSA.distance(second, "west")
    if min(d_east, d_west) > (1 if len(second) <= 3 else 2) or d_east == d_west:
        return None
    return f"{ns[0]}{sep or '-'}{'east' if d_east < d_west else 'west'}"


# Words of another language's build, as non-native operators type them: "put the cherry over the cake" (on),
# "go until the middle" (to), "a cake of three floors" (layers), "you make a cake on the plate 5", "the cake of
# Samurai" (Samurai's cake), "steal the cake of the green plate 2" (a plate by the team's colour).
_OVER = re.compile(r"\b(cherr(?:y|ies)|one|it|them)\s+over\s+(?=(?:the|it|this|that|our|his|her|your|ur|each|both)\b)",
                   re.I)
_UNTIL = re.compile(r"\b(go|goes|going|drive|drives|come|comes|bring|brings|return|returns|it|them|him|back)\s+until\s+"
                    r"(?=(?:the|our|their|plate|home|wp|waypoint|center|basket)\b)", re.I)
_FLOORS = re.compile(r"\b(\d|one|two|three|of)(\s*-?\s*)floors?\b", re.I)
_THE_PLATE_N = re.compile(r"\b(on|to|onto|at|from|of|in)\s+the\s+plate\s+(?=\d\b)", re.I)
_CAKE_OF_ROBOT = re.compile(rf"\bthe\s+cake\s+of\s+(?P<robot>{ROBOT})\b", re.I)
_PLATE_BY_COLOUR = re.compile(r"\b(?:the\s+)?(?P<colour>blue|green)\s+(?P<noun>plates?)\s+(?=\d\b)", re.I)


# "legendary on plate 5 + cherry", "cherry it too", "top it with a cherry": a cherry put on that cake.
_PLUS_CHERRY = re.compile(r"\s*\+\s*(?:a\s+)?cherry\b(?!\s+(?:on|onto)\b(?!\s+(?:it|top)\b))(?:\s+on\s+(?:it|top))?", re.I)
_CHERRY_IT = re.compile(r"\b(?:cherry|top)\s+(it|them)(?:\s+(?:off\s+)?with\s+a\s+cherry)?\b", re.I)
# "everybody home by 95": both robots.
_EVERYBODY = re.compile(r"\b(?:everybody|everyone|you\s+all|y'?all)\s+(?=(?:home|go|be|back|return|get|park)\b)", re.I)
# "announce our score - say eighty", "announce our score: 80", "estimate our score, call it 85": the score said
# after it.
_SCORE_SAID_AFTER = re.compile(r"\b(announce|tell\s+us|give\s+us|estimate|guess|predict)\s+(?:our|the)\s+score\s*[.,:;-]+\s*"
                               r"(?:say|like|about|around|roughly|maybe|approximately|call\s+it|make\s+it)?\s*(\d+)\b"
                               r"(?!\s*(?:s\b|sec))", re.I)


# "give a score estimate, say ninety", "make our score estimate: 80": one announcement, its value said after it.
_ESTIMATE_THEN_VALUE = re.compile(r"\b(?:gives?|makes?|do|does|announces?|calls?\s+out)\s+(?:a|an|our|the)\s+(?:score\s+)?(?:estimate|estimation|guess)"
                                  r"(?:\s+of\s+(?:our|the)\s+score)?\s*[,:;-]?\s*(?:say|like|about|of|around|maybe)?\s*(?P<n>\d+)\b"
                                  r"(?:\s*(?:pts|points?))?", re.I)
# "say we got 80", "tell the ref we have 65 pts", "let the referee know we're at 70": a score announced, however
# the teller is named.
_SAY_SCORE = re.compile(r"\b(?:say|says|tell\s+(?:the\s+)?(?:ref|refs|referee|judges?|them)|let\s+(?:the\s+)?(?:ref|referee|judges?|"
                        r"everyone|everybody|us|them|crowd|audience)"
                        r"\s+know)\s+(?:that\s+)?(?:we\s*(?:'ve|'re|'ll|\s+have|\s+got|\s+are|\s+will|\s+should)?\s*"
                        r"(?:got|get|have|scored|score|be|at|are\s+at|make|made|expect|reach)?\s+)?(?:about\s+|like\s+|around\s+|roughly\s+)?"
                        r"(?P<n>\d+)\b(?!\s*(?:cherr|sec|s\b|layers?|cakes?|times))(?:\s*(?:pts|points?))?", re.I)
# "shogun - whats the time btw? - just go park at wp4", "(how long have we got?)": a question set off inside
# an order, which is no part of it.
_QUESTION_SET_OFF = re.compile(r"\s+-+\s+[^-.;!?]*\?\s*-+\s+|\s*\([^()]*\?\s*\)", re.I)
# "Black Samurai makes a legendary one on plate 4 and Orange Shogun a two-tier one on plate 3": the verb said
# once for both robots.
_GAPPED = re.compile(rf"\b(?P<r1>{ROBOT})\s+(?P<verb>makes|builds|bakes|takes|grabs|steals|collects|puts|gets)\s+[^,.;!?]*?"
                     rf"(?:,\s*|\s+)(?:and|while|n)\s+(?P<r2>{ROBOT})\s+(?=(?:an?|one|the|two|three|four|five|six|\d+)\b)", re.I)
# "samurai steal 2 cakes frm them, whatever plates, first onto our 1 then our 2", "..., 1st onto p1 then the other
# onto p3": two steals, one a plate.
_TWO_STEALS_ONTO = re.compile(r"\b(?P<verb>steal|steals|nick|snatch|pinch|snag)\s+(?:2|two|both)\s+(?:of\s+their\s+)?cakes\b"
                              r"(?P<mid>[^.;!?]*?)\s*,?\s*(?:(?:and\s+)?(?:put|place|drop|set)\s+(?:them\s+)?(?=\S+\s+(?:one\s+)?(?:onto|to|on)\b))?"
                              r"(?:(?:first|1st|1)\s+(?:one\s+)?|one\s+)?(?:onto|to|on)\s+(?:our\s+)?(?:plates?\s+)?(?P<a>[1-5])"
                              r"(?:\s*,?\s*(?:then|and|&|n)\s+(?:then\s+)?|\s*,?\s*(?=(?:the\s+)?(?:other|second|2nd|next|one)\s))"
                              r"(?:(?:the\s+)?(?:other|second|2nd|next)(?:\s+one)?\s+|one\s+)?"
                              r"(?:(?:onto|to|on)\s+)?(?:our\s+)?(?:plate\s+)?(?P<b>[1-5])\b(?!\s*(?:-|layers?|cherr|sec|s\b))", re.I)


def _two_steals_onto(m: re.Match[str]) -> str:
    verb = "steal" if m.group("verb").lower() == "snag" else m.group("verb")  # ("snag" takes cherries too)
    return f"{verb} a cake{m.group('mid')} onto our plate {m.group('a')}, then {verb} a cake onto our plate {m.group('b')}"


# "steal the cakes from their plates 1 and 3 and put them on our plates 1 and 2 respectively": two steals, each
# source to its destination in the order said.
_STEALS_RESPECTIVELY = re.compile(
    r"\b(?P<verb>steal|steals|nick|snatch|pinch)\s+(?:the\s+|both\s+|their\s+|both\s+of\s+their\s+)?cakes\s+(?:from|off|on)\s+"
    r"(?:their|opponent|the\s+opponents?'?s?|the\s+opponents')?\s*plates\s+"
    r"(?P<a>[1-5])\s*(?:,|and|&|n)\s*(?P<b>[1-5])\s*,?\s+(?:and\s+)?(?:then\s+)?(?:(?:put|bring|move|take|carry|drop)\s+(?:them|em)\s+)?"
    r"(?:on|onto|to)\s+(?:our\s+)?plates\s+(?P<c>[1-5])\s*(?:,|and|&|n)\s*(?P<d>[1-5])\b(?:\s*,?\s*respectively)?", re.I)
# "announce we're at 85", "say we have about 70": the score said ("announce that we are at 85" the model reads).
_SCORE_WE_ARE_AT = re.compile(r"\b(?:announce|say|tell\s+(?:us|them|everyone))\s+(?:we'?re|we\s+are|we\s+have|"
                              r"we'?ve\s+got|we\s+got)\s+(?:at\s+)?(?:about\s+|around\s+|like\s+|roughly\s+)?(?P<n>\d+)\b"
                              r"(?:\s*(?:points?|pts))?(?!\s*(?:s\b|sec|cherr|cakes?|layers?))", re.I)
# "take the brown layers from stacks 1 and 2", "brown stack 1 n stack 2": two takes of that colour, each said
# whole (the second number alone reads as a plate).
_STACK_PAIR = re.compile(r"\b(?P<col>brown|yellow|pink)\s+(?:layers?\s+)?(?:from\s+)?(?:the\s+)?stacks?\s+(?P<a>[1-4])"
                         r"(?:\s*,\s*|\s+)(?:and|n|&|plus)\s+(?:the\s+)?(?:stack\s+)?(?P<b>[1-4])\b"
                         r"(?!\s*(?:-|cherr|layers?|sec|s\b|points?|pts))", re.I)
# "grab brwn, yel n pink frm the #1 stacks", "brown and pink from stack 2": each colour from its stack of that
# number (each colour has a stack 1..4).
_COLOURS_FROM_STACKS = re.compile(
    r"(?:\bthe\s+)?\b(?P<cols>(?:brown|yellow|pink)(?:\s*(?:,|and|n|&|\+)\s*(?:(?:and|n|&)\s+)?(?:the\s+)?"
    r"(?:brown|yellow|pink)){1,2})\s+(?:layers?\s+|ones\s+)?(?:from|off|of)\s+(?:the\s+)?"
    r"(?:(?:#|number\s+|no\.?\s*)?(?P<a>[1-4])\s*(?:stacks|ones)|stacks?\s+(?:#|number\s+)?(?P<b>[1-4](?:\s*(?:,|and|n|&)\s*[1-4])*))"
    r"(?:\s+respectively)?\b", re.I)


def _colours_from_stacks(m: re.Match[str]) -> str | None:
    """Each colour from the stack of the one number said, or of its own number in a list as long."""
    colours = [c.lower() for c in re.findall(r"brown|yellow|pink", m.group("cols"), re.I)]
    numbers = re.findall(r"[1-4]", m.group("a") or m.group("b"))
    if len(numbers) == 1:
        numbers *= len(colours)
    if len(numbers) != len(colours):
        return None
    takes = [f"the {c} stack {n}" for c, n in zip(colours, numbers)]
    return ", ".join(takes[:-1]) + f" and {takes[-1]}"


# "wait, say, 15 seconds", "wait there for a little while, say 8 seconds": "say" hedges the duration that
# follows it (a score is said in points, or with no unit).
_SAY_DURATION = re.compile(r"(?P<wait>\b(?:wait|waits|pause|pauses|stay|stays|there|while|bit|moment)\b)"
                           r"(?:\s+for\s+a\s+(?:little\s+|short\s+)?(?:while|bit|moment|sec)\b)?\s*,?\s*\b(?:say|like)\b\s*,?\s*"
                           r"(?=\d+\s*(?:seconds?|secs?|s)\b)", re.I)
# "to make his way over to the middle": a drive.
_MAKE_WAY = re.compile(r"\bmakes?\s+(?:his|her|its|your|ur|their|the)\s+way\s+(?:over\s+|back\s+|across\s+|down\s+|up\s+)?"
                       r"(?:to|towards?|into)\b", re.I)
# "samurai's gonna grab pink stack 2 n build on plate 4", "Shogun will take four cherries": what a robot is to do,
# told about it: an order to it, for every clause that follows.
_WILL_DO = r"(?:'s\s+gonna|\s+is\s+gonna|\s+is\s+going\s+to|\s+will|'ll)\s+"  # (after who is to do it)
_ROBOT_WILL = re.compile(rf"\b(?P<robot>(?:the\s+)?{ROBOT}){_WILL_DO}"
                         r"(?!be\b|have\b|need\b|get\s+(?:there|home\s+first)\b)", re.I)
# "then come back to the middle of the field": a drive to that place (back home is a return home).
_BACK_TO = re.compile(r"\b(?:(?:come|comes|coming|get|gets|head|heads|go|goes|drive|drives|move|moves)|(?<=then\s)|(?<=and\s))"
                      r"\s*back\s+"
                      r"(?=to\s+(?:the\s+|our\s+|their\s+)?(?:center|centre|middle|waypoint|wp|plate|stack|support|basket|"
                      r"opponent|brown|yellow|pink|north|south|blue|green)\b)", re.I)
# "shogun go to the blue dispenser take 2 cherries": a drive and the order after it, said without "and".
_GO_THEN_VERB = re.compile(r"\b(?P<go>(?:go|goes|drive|drives|head|heads)\s+to\s+(?:the\s+|our\s+|their\s+)?"
                           r"(?:(?:blue|green|north|south)\s+support|support_[a-z]+|(?:brown|yellow|pink)\s+stack\s+\d|"
                           r"stack_[a-z]+_\d|(?:opponent\s+)?plate\s+\d|waypoint\s+\d|wp\s*\d|center|centre|basket))\s+"
                           r"(?=(?:take|takes|grab|grabs|get|gets|collect|collects|pick|picks|steal|steals|build|builds|put|puts|"
                           r"drop|drops|wait|waits)\b)", re.I)
# "... from yellow stack 2, bs funny action at the end": a robot after a comma, with a task of its own but no
# verb, starts its own order.
_ROBOT_TASK_AFTER_COMMA = re.compile(rf"\s*,\s+(?=(?:{ROBOT})\s*:?\s+(?:the\s+|a\s+)?(?:funny|dance|legendary|cakes?|"
                                     r"cherr\w*|home|wp\s*\d|waypoint|estimate|announce)\b)", re.I)
# "samurai go home shogun go to center": the next robot's order, said without a stop, after an order that began
# with its own robot ("no wait shogun does plate 3", "but first bs builds ..." go on as said; "samurai does 1
# shogun does 4" shares plates out).
_A_ROBOTS_VERB = (r"(?:go|goes|build|builds|make|makes|take|takes|grab|grabs|collect|collects|steal|steals|wait|waits|put|puts|"
                  r"fill|fills|announce|announces|return|returns|drive|drives|head|heads)\b")
_NEXT_ROBOT_ORDER = re.compile(rf"(?<=[a-z0-9])\s+(?=(?:{ROBOT})\s+{_A_ROBOTS_VERB})", re.I)
_ORDER_OF_A_ROBOT = re.compile(rf"^\s*(?:{ROBOT})\s*[,:]?\s+{_A_ROBOTS_VERB}[^,;:]*?\s(?:plate|stack|support|home|center|centre|"
                               r"middle|basket|wp|waypoint|cherr\w*|cake|\d)\w*$", re.I)


def _next_robot_order(m: re.Match[str]) -> str | None:
    said = m.string[max(m.string.rfind(c, 0, m.start()) for c in ".;!?,:") + 1:m.start()]
    return ". " if _ORDER_OF_A_ROBOT.match(said) else None


# "bs 10 cherries north, dump in basket": the support said by its name alone.
_CHERRIES_THEN_SUPPORT = re.compile(r"\b(?P<n>\d+)\s+(?P<what>cherries|cherrys|cherry)\s+(?:at\s+|from\s+)?(?:the\s+)?"
                                    r"(?P<s>north|south|blue|green)\b(?!\s+(?:support|dispenser|rack|one|side|edge|plate|stack))",
                                    re.I)
# "..., but before that it is going to wait 3 seconds": the robot said before, what it is to do.
_PRONOUN_WILL = re.compile(rf"\b(?:it|he|she){_WILL_DO}(?!be\b|have\b|need\b|not\b)", re.I)
# "but before any of that": before the orders said so far.
_BEFORE_ANY_OF_THAT = re.compile(r"\bbefore\s+(?:any|all)\s+of\s+(?:that|this|it)\b", re.I)
# "take layers from the brown stack 3. Wait, no, the second one": the stack of that colour by that number.
_NTH_ONE_AGAIN = re.compile(r"(?P<m>\b(?:no|nah|nope|actually|wait|sorry|i\s+mean)\b[,.]?\s*(?:(?:no|wait|sorry)\b[,.]?\s*)*)"
                            r"the\s+(?P<ord>first|second|third|fourth|1st|2nd|3rd|4th)\s+(?:one|pile|stack)\b", re.I)
_STACK_SAID = re.compile(r"\b(?:(brown|yellow|pink)\s+(?:stack|pile)\s+[1-4]|(?:first|second|third|fourth|1st|2nd|3rd|4th)\s+"
                         r"(brown|yellow|pink)\s+(?:stack|pile))\b", re.I)
# "Ten cherries from our dispenser, then all of them in the basket. Shogun.": the robot the orders before were for,
# named alone after them.
_NAME_ALONE_AT_END = re.compile(rf"^(?P<orders>.+?[.!?])\s*(?P<robot>(?:the\s+)?{ROBOT})\s*[.!]*\s*$", re.I | re.S)
# "collect cherries from the north support, 4 pcs": the count said after them.
_PIECES = re.compile(r"\bcherr(?:y|ies)\b(?P<mid>[^.;!?\d]{0,40}?)\s*,?\s*(?P<n>\d+)\s*(?:pcs|pieces)\b", re.I)
# "collects five cherries on the green support": from it.
_CHERRIES_ON_SUPPORT = re.compile(r"\b((?:collect|collects|take|takes|grab|grabs|get|gets|pick\s+up|picks\s+up|harvest|harvests|"
                                  r"gather|gathers|scoop\s+up|scoops\s+up|hoover\s+up|vacuum)\s+"
                                  r"(?:\d+\s+|some\s+|all\s+(?:the\s+)?|the\s+|every\s+|each\s+)?cherr(?:y|ies))\s+(?:on|at|in)\s+"
                                  r"(?=(?:the\s+)?(?:(?:north|south|blue|green)\s+)?(?:support|dispenser|rack)\b)", re.I)
# "the cake which stands on plate 2", "the one that is on plate 4": the cake on that plate.
_WHICH_STANDS = re.compile(r"\b(cake|one)\s+(?:which|that)\s+(?:stands|is|sits|lies|stays|is\s+standing|is\s+sitting)\s+"
                           r"(?:already\s+)?(on|at)\s+(?=(?:our\s+|their\s+)?plate\b)", re.I)
# "take 5 cherry" ("cherrys" is one slip from "cherry"): more than one is cherries, as the model reads a count.
_MANY_CHERRY = re.compile(r"\b([2-9]|[1-9]\d)\s+cherry\b", re.I)
# "one goes on the cake on plate 1, the rest in the basket": a cherry put on it.
_ONE_GOES_ON = re.compile(r"\b(?:one|1|a\s+cherry)\s+(?:goes|go)\s+(?=on\b|onto\b)", re.I)
# "ok you two whoevers free, get 12 cherries in the basket": one of them, not both.
_YOU_TWO_WHOEVER = re.compile(r"\b(?:you|u)\s+(?:two|2|guys)\s*,?\s+(?=whoever)", re.I)
# "take whatever cake they've managed to build": theirs, stolen.
_THEIR_CAKE = re.compile(r"\b(?:take|grab|nick|pinch|snatch|pull)\s+whatever\s+cakes?\s+(?:they'?ve|they\s+have|they'?d|"
                         r"they|there)\s+(?:managed\s+to\s+|got\s+(?:out|there)?\s*|(?:built|made|got)\s*)?(?:build|make|bake)?\b",
                         re.I)


# Hedges around an order ("then maybe announce 45, i guess", "perhaps go home, if ok"): the order stands.
_HEDGE_AFTER = re.compile(r"\s*,?\s*\b(?:i\s+guess|i\s+suppose|i\s+think|if\s+(?:ok|okay|possible|you\s+can|you\s+don'?t\s+mind|"
                          r"that'?s\s+ok(?:ay)?))\b(?=\s*(?:[,.;!?]|$))", re.I)
_HEDGE_BEFORE = re.compile(r"\b(?:maybe|perhaps|possibly)\s+(?=(?:go|goes|take|takes|build|builds|make|makes|put|puts|"
                           r"announce|announces|wait|waits|collect|collects|grab|grabs|steal|steals|do|does|come|comes|drive|"
                           r"drives|bring|brings|fill|fills|a\s+cake|a\s+cherry)\b)", re.I)
# "by the end, plate 2 should have their cake on it", "our plate 3 should hold the cake from their plate 1": a
# steal said by the state it leaves; "the cake on our plate 1 needs a cherry": a cherry put on it.
_SHOULD_HOLD = re.compile(r"\b(?:our\s+)?plate\s+(?P<to>\d)\s+(?:should|must|needs?\s+to)\s+(?:hold|have|get)\s+"
                          r"(?:the\s+cake\s+from\s+their\s+plate\s+(?P<from>\d)|their\s+cake|one\s+of\s+their\s+cakes)"
                          r"(?:\s+on\s+it)?", re.I)
# "I want a legendary cake on plate 2", "we need two cakes": an order to build them; "by the end, ..." orders
# nothing by itself (what follows it is the order).
_WANT_A_CAKE = re.compile(r"\b(?:i|we)\s+(?:want|need|'d\s+like|would\s+like)\s+(?=(?:a|an|two|three|\d)\s+(?:[\w-]+\s+){0,3}"
                          r"cakes?\b)", re.I)
_BY_THE_END = re.compile(r"(?:^|(?<=[.;!?]\s))(?:(?:by|before)\s+the\s+(?:end(?:\s+of\s+the\s+match)?|final\s+whistle)|"
                         r"when\s+(?:the\s+)?time\s+(?:runs?\s+out|is\s+up))\s*,\s*", re.I)
_NEEDS_A_CHERRY = re.compile(r"\b(?P<cake>the\s+cake\s+(?:on|at)\s+(?:our\s+)?plate\s+\d)\s+(?:needs|should\s+get|should\s+have|"
                             r"gets|must\s+get)\s+a\s+cherry(?:\s+on\s+(?:it|top))?", re.I)


def _hedges_and_states(text: str) -> tuple[str, list[tuple[str, str]]]:
    changes: list[tuple[str, str]] = []
    text = _HEDGE_AFTER.sub(recorded(lambda m: "", changes), text)
    text = _HEDGE_BEFORE.sub(recorded(lambda m: "", changes), text)
    text = _SHOULD_HOLD.sub(recorded(lambda m: f"steal the cake from their plate {m.group('from')} and put it on our plate "
                                               f"{m.group('to')}" if m.group("from") else
                                               f"steal their cake and put it on our plate {m.group('to')}", changes), text)
    text = _NEEDS_A_CHERRY.sub(recorded(lambda m: f"put a cherry on {m.group('cake')}", changes), text)
    text = _WANT_A_CAKE.sub(recorded(lambda m: "build ", changes), text)
    text = _BY_THE_END.sub(recorded(lambda m: "", changes), text)
    return text, changes


def _non_native(text: str, team: str) -> tuple[str, list[tuple[str, str]]]:
    changes: list[tuple[str, str]] = []
    text = _OVER.sub(recorded(lambda m: f"{m.group(1)} on ", changes), text)
    text = _UNTIL.sub(recorded(lambda m: f"{m.group(1)} to ", changes), text)
    text = _FLOORS.sub(recorded(lambda m: f"{m.group(1)}{m.group(2)}{'layer' if m.group(1).lower() in ('1', 'one') else 'layers'}",
                                changes), text)
    text = _THE_PLATE_N.sub(recorded(lambda m: f"{m.group(1)} plate ", changes), text)
    text = _CAKE_OF_ROBOT.sub(recorded(lambda m: f"{m.group('robot')}'s cake", changes), text)
    text = _PLATE_BY_COLOUR.sub(recorded(
        lambda m: f"{'our' if m.group('colour').lower() == team else 'their'} {m.group('noun')} ", changes), text)
    return text, changes


def _points_aside(m: re.Match[str]) -> str | None:
    if _SCORE_SAID.search(m.string[:m.start()]):
        return None  # "announce that it's 60 points"
    end = m.group("end") or ""
    return end if end.strip() else (" " if end else "")


# Chat shorthand, read before the spelling pass would take "w" or "opp" for another word: "a cake w a cherry",
# "grab ten n dump em", "home b4 95", "build smth", "their cake on opp plate 1". A single letter that is a
# compass point ("the n support", "the w side") stays.
_PLACE_NOUN = r"(?:side|half|end|edge|wall|corner|support|dispenser|rack|stack|pile|plate|quarter|waypoint|wp|one)s?"
_CHAT_LETTER = re.compile(rf"(?<![\w'/-])(?<!\bthe )(?<!\bour )(?<!\btheir )(?<!\bthat )(?P<letter>[wn])(?P<slash>/)?"
                          rf"(?=\s+[a-z])(?!\s+{_PLACE_NOUN}\b)", re.I)
_CHAT_WORDS = {"b4": "before", "smth": "something", "sth": "something", "smthg": "something", "bc": "because",
               "cuz": "because", "coz": "because", "wd": "would", "opp": "their", "opps": "their", "opp's": "their",
               # ("any1 estimate 50": the 1 is no score)
               "any1": "anyone", "some1": "someone", "every1": "everyone", "no1": "no one"}
_CHAT_WORD = re.compile(rf"(?<![\w'])(?P<word>{'|'.join(sorted(map(re.escape, _CHAT_WORDS), key=len, reverse=True))})"
                        rf"(?![\w'])(?<!b4(?=\s+(?:\d|{'|'.join([*UNITS, *TENS])})\b))", re.I)  # ("b4 70s": a
# deadline, which no program says: the model reads it as a wait)


# "onto our p2", "um actually p3": a plate by its letter and number.
_P_PLATE = re.compile(r"(?<![\w-])p([1-5])\b(?![.\-]\d)", re.I)


def chat_shorthand(text: str) -> tuple[str, list[tuple[str, str]]]:
    changes: list[tuple[str, str]] = []
    text = _P_PLATE.sub(recorded(lambda m: f"plate {m.group(1)}", changes), text)
    text, slips = read_typed_slips(text)
    changes += slips
    text = _CHAT_LETTER.sub(recorded(lambda m: "with" if m.group("letter").lower() == "w" else
                                     (None if m.group("slash") else "and"), changes), text)
    text = _CHAT_WORD.sub(recorded(lambda m: _CHAT_WORDS[m.group("word").lower()], changes), text)
    return text, changes


def compass_typed(text: str) -> tuple[str, list[tuple[str, str]]]:
    changes: list[tuple[str, str]] = []
    return _COMPASS_TYPED.sub(recorded(_compass_typed, changes), text), changes


def _robot_will(m: re.Match[str]) -> str | None:
    # "..., but before that, Shogun will announce 60": the order said first, as it is read already
    if re.search(r"\bbefore\s+(?:that|this|it|any\s+of\s+that)\s*,?\s*$", m.string[max(0, m.start() - 30):m.start()], re.I):
        return None
    return f"{m.group('robot')}, "


def _nth_one_again(text: str, changes: list[tuple[str, str]]) -> str:
    """The stack said last, by the number said again after it; the correction is then said."""
    for m in reversed(list(_NTH_ONE_AGAIN.finditer(text))):
        lo = max(0, m.start() - 80)
        said = list(_STACK_SAID.finditer(text, lo, m.start()))
        if not said or re.search(r"\bplates?\b", text[said[-1].end():m.start()], re.I):
            continue  # the thing said last is no stack
        old = said[-1]
        new = f"{(old.group(1) or old.group(2)).lower()} stack {ORDINAL_VALUE[m.group('ord').lower()]}"
        changes.append((text[old.start():m.end()], new))
        text = text[:old.start()] + new + text[old.end():m.start()].rstrip(" ,;.") + text[m.end():]
    return text


def _name_alone_at_end(m: re.Match[str]) -> str | None:
    if re.search(rf"\b(?:{ROBOT}|both|each|either|you\s+two|one\s+of\s+you)\b", m.group("orders"), re.I):
        return None  # the orders say who does them
    return f"{m.group('robot')}, {m.group('orders')}"


def read_plainly(text: str, team: str) -> tuple[str, list[tuple[str, str]]]:
    """The command with the forms above said as the orders the model reads (numbers already digits)."""
    changes: list[tuple[str, str]] = []
    text, ordered = read_clause_order(text)
    changes += ordered
    text = _POINTS_ASIDE.sub(recorded(_points_aside, changes), text)
    text = _MANY_CHERRY.sub(recorded(lambda m: f"{m.group(1)} cherries", changes), text)
    text = _ONE_GOES_ON.sub(recorded(lambda m: "put a cherry ", changes), text)
    text = _YOU_TWO_WHOEVER.sub(recorded(lambda m: "", changes), text)
    text = _THEIR_CAKE.sub(recorded(lambda m: "steal their cake", changes), text)
    text = _PLUS_CHERRY.sub(recorded(lambda m: " and put a cherry on it", changes), text)
    text = _CHERRY_IT.sub(recorded(lambda m: f"put a cherry on {m.group(1)}", changes), text)
    text = _EVERYBODY.sub(recorded(lambda m: "both of you ", changes), text)
    text = _SCORE_SAID_AFTER.sub(recorded(lambda m: f"announce {m.group(2)} points", changes), text)
    text = _QUESTION_SET_OFF.sub(recorded(lambda m: " " if m.group(0).strip().startswith("-") else "", changes), text)
    text = _STEALS_RESPECTIVELY.sub(recorded(lambda m: f"{m.group('verb')} the cake from their plate {m.group('a')} to our "
                                                       f"plate {m.group('c')}, then {m.group('verb')} the cake from their "
                                                       f"plate {m.group('b')} to our plate {m.group('d')}", changes), text)
    text = _SCORE_WE_ARE_AT.sub(recorded(lambda m: f"announce {m.group('n')} points", changes), text)
    text = _TWO_STEALS_ONTO.sub(recorded(_two_steals_onto, changes), text)
    text = _NEXT_ROBOT_ORDER.sub(recorded(_next_robot_order, changes), text)
    text = _CHERRIES_THEN_SUPPORT.sub(recorded(lambda m: f"{m.group('n')} {m.group('what')} from the {m.group('s').lower()} support",
                                               changes), text)
    text = _ROBOT_TASK_AFTER_COMMA.sub(recorded(lambda m: ". ", changes), text)
    text = _GO_THEN_VERB.sub(recorded(lambda m: f"{m.group('go')} and ", changes), text)
    text = _BACK_TO.sub(recorded(lambda m: "go ", changes), text)
    text = _nth_one_again(text, changes)
    text = _NAME_ALONE_AT_END.sub(recorded(_name_alone_at_end, changes), text)
    text = _ROBOT_WILL.sub(recorded(_robot_will, changes), text)
    if re.search(rf"\b{ROBOT}\b", text, re.I):  # ("it" is a robot only where one was named)
        text = _PRONOUN_WILL.sub(recorded(lambda m: "", changes), text)
    text = _BEFORE_ANY_OF_THAT.sub(recorded(lambda m: "before that", changes), text)
    text = _MAKE_WAY.sub(recorded(lambda m: "go to", changes), text)
    text = _SAY_DURATION.sub(recorded(lambda m: f"{m.group('wait')} for ", changes), text)
    text = _COLOURS_FROM_STACKS.sub(recorded(_colours_from_stacks, changes), text)
    text = _STACK_PAIR.sub(recorded(lambda m: f"{m.group('col')} stack {m.group('a')} and {m.group('col')} stack "
                                              f"{m.group('b')}", changes), text)
    text = _PIECES.sub(recorded(lambda m: f"{m.group('n')} cherries{m.group('mid')}", changes), text)
    text = _GAPPED.sub(recorded(lambda m: f"{m.group(0)}{m.group('verb')} ", changes), text)
    text, other = read_other_words(text)
    changes += other
    text = _CHERRIES_ON_SUPPORT.sub(recorded(lambda m: f"{m.group(1)} from ", changes), text)
    text = _WHICH_STANDS.sub(recorded(lambda m: f"{m.group(1)} {m.group(2)} ", changes), text)
    text = _ESTIMATE_THEN_VALUE.sub(recorded(lambda m: f"announce {m.group('n')} points", changes), text)
    text = _SAY_SCORE.sub(recorded(lambda m: f"announce {m.group('n')} points", changes), text)
    text, native = _non_native(text, team)
    text, stated = _hedges_and_states(text)
    text, short = read_short_orders(text)
    return text, changes + native + stated + short
