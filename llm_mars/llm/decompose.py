"""Command decomposition: a long command is read sentence by sentence, each with its robot.

The seed paper's proposed next step. The model writes a compact task program for
a command (program.py); its errors grow with the command's length (on the
held-out split it got 95% of the tasks of 1-task commands right, 83% of 6-task
ones: tasks left out, repeated, or given the other robot). Operators give long
orders as several sentences ("Black Samurai, build two legendary cakes on plates
1 and 3. Orange Shogun, fill the basket and be home before the end."), and each
sentence is a short command of the kind the model reads best. So:

1. split the command at sentence ends and semicolons;
2. a sentence that only sets the scene ("We're green.", "They will contest the
   stacks.") names no task: it goes in front of the next part, as in training;
3. a trailing politeness ("thanks", "asap") joins the part before it;
4. a part that names no robot (and no "someone", "both", ...) continues the
   previous part's robot, as does one that starts with "next it ..."; that
   robot's name is put in front of it ("Orange Shogun, next, go get cherries.");
5. each part is generated alone (its own per-command grammar and coverage cues)
   and the programs are joined in order; "any" tasks are allocated over the
   joined program (program.allocate_any).

If any part holds no command on its own (check_command refuses it) the command
is read whole, as before. Measured on the held-out split (120 commands, 20 per
task count): per-task accuracy 93.2% -> 96.6%, 6-task commands 83.3% -> 91.7%;
seed60 structural 92.4% -> 94.7%.
"""
from __future__ import annotations

import re

from .robot_words import FULL_NAME, NAMES_POSSESSIVE, ROBOT_ALTERNATION, ROBOT_SAID, ROBOTS, robot_words

_ROBOT_WORDS: tuple[tuple[str, str], ...] = tuple((robot, robot_words(robot)) for robot in ROBOTS)
_ROBOT = re.compile(r"\b(" + "|".join(p for _, p in _ROBOT_WORDS) + r")\b", re.I)
# Words that give a part to someone other than "the robot we were talking about".
_ANYONE = re.compile(r"\b(either|any|anyone|whichever|whoever|anybody|someone|somebody|a robot|one of the|both|everyone|"
                     r"everybody|each|all robots|robots|one robot|team|you two|u two|the two of you|all of you)\b", re.I)
_PRONOUN_START = re.compile(r"^(?:(?:next|then|and then|later|after that|afterwards|and|also)[ ,]+)?"
                            r"(?:it|he|she)\b", re.I)
_SCENE = re.compile(r"^(we\b|we're|they\b|their\b|the opponents?\b|opponents?\b|the other team|watch out|"
                    r"be careful|good luck|listen|this is the plan|the match|stay away|(green|blue)\b|"
                    r"our colou?r)", re.I)
_STEAL = re.compile(r"\bsteal|\bsnatch|\bmove their|\btake their", re.I)
_POLITE = re.compile(r"^(?:thanks|thank you|please|asap|quickly|ok|okay|go|now)"
                     r"(?:[ ,!]+(?:thanks|thank you|please|asap|quickly|now))*$", re.I)
# "a cherry on each of them", "both cakes": "each" and "both" of things, not of robots.
_NOT_ROBOTS = re.compile(r"\b(?:each|both|all)\s+(?:of\s+)?(?:them|those|these|the\s+cakes|cakes|the\s+plates|plates|"
                         rf"his|her|its|their|{NAMES_POSSESSIVE})\b|\b(?:each|both)\s+(?:cake|plate)s?\b|"
                         r"\b(?:on|onto)\s+(?:each|both|all)\b(?!\s+(?:of\s+)?(?:you|u|ya)\b)|"  # "cherry on both then home"
                         r"\bboth\s+(?:pink|brown|yellow|layers?|colou?rs?|the\s+same)\b|"  # "2 layers, both pink"
                         # "collect two cherries and drop both into our basket": what is carried
                         r"\b(?:drop|dump|put|place|throw|toss|bring|deliver|carry|stick|basket)s?\s+(?:them\s+|em\s+|those\s+)?both\b"
                         r"(?!\s+(?:of\s+)?(?:you|u|ya|robots|bots)\b)|"
                         r"\bany\s+(?:\d|one|two|three|colou?rs?|layers?|cakes?|kind|order|recipe|way|brown|yellow|pink|"
                         r"stack|plate|support)\b", re.I)
# "but first, before anything else, go get the pink layers", "first of all": one "first".
_FIRST_SAID_TWICE = re.compile(r"\bfirst\s*,?\s*(?:before\s+(?:anything|everything)\s+else|of\s+all)\b", re.I)
_PLACE_NOUN = re.compile(r"\b(?:plates?|stacks?|waypoints?|wp|supports?|basket|cent(?:er|re)|middle|home)\b", re.I)
_CAKE_SAID = re.compile(r"\b(?:cakes?|legendary|steal\w*|build\w*)\b", re.I)
# "each" and "both" of the cakes said before, by whichever robot built them
_OF_THINGS = re.compile(r"\b(?:each|both)\b|\ball\s+(?:of\s+)?(?:them|those|these|the\s+cakes|cakes|three|the\s+plates)\b",
                        re.I)
_SENTENCE_END = re.compile(r"(?<=[.;!?])\s+")
# A sentence addressed at its end ("Drive to waypoint four and wait there, Black Samurai"): every clause of it is
# that robot's, so the name goes in front, where the clause reading carries it to each clause.
# ("go to wp2, then center pls shogun": the robot after a please, with no comma)
_TRAILING_ROBOT = re.compile(rf"^(?P<body>.+?)(?:,\s*|\s+(?:pls|please|plz)\s+)(?P<robot>{ROBOT_ALTERNATION})\s*$", re.I)
# "Samurai takes care of both.", "Orange Shogun, all of that is yours, and announce 45", "Shogun does both
# steals": the orders said before without a robot are that robot's (the rest of the sentence goes on as said).
_HANDOVER = re.compile(
    rf"^(?P<robot>{ROBOT_ALTERNATION})\s*,?\s*(?:(?:all\s+of\s+)?(?:that|this|it)(?:\s+one)?(?:'s|\s+is|\s+are)\s+(?:yours|your|his|"
    r"for\s+you)|"
    r"(?:takes?|will\s+take)\s+care\s+of\s+(?:both|that|this|it|them|those|all\s+of\s+(?:that|it|them))|"
    r"(?:does|do|handles?|will\s+do)\s+(?:both(?:\s+steals|\s+of\s+them)?|that|this|it|them|those|all\s+of\s+(?:that|it|them)|"
    r"the\s+\w+ing)|(?:that'?s|that\s+is)\s+(?:all|it|everything)(?:\s+for\s+(?:you|him|her))?)\b\s*,?\s*(?:and\s+)?"
    r"(?P<rest>.*)$", re.I)
_BEFORE_THAT = re.compile(r"^(?:but\s+)?(?:before (?:that|this)|b4 (?:that|this)|first)\b"
                          r"(?P<filler>\s*,?\s*(?:though|tho|of course|obviously|naturally)\b)?", re.I)
# A question asked in passing ("How are we doing? Anyway, Samurai, go home.") is no order; a request put as a
# question ("Can you build a cake on plate 2?") is one.
_QUESTION = re.compile(r"^(?:(?:uh+|um+|so|ok(?:ay)?|hey|btw|and|oh|also|by the way|just curious|out of curiosity)[, ]*)*(?:how|what|what's|whats|where|why|when|who|"
                       r"which|are|is|isn't|did|do|does|have|has|hows|how's|were|was|any news)\b", re.I)
# Without its "?", only these open a question ("how we lookin btw"): "when X is done, ...", "do the funny
# action", "are you two ready to ..." are orders.
_INTERROGATIVE = re.compile(r"^(?:uh+|um+|so|ok(?:ay)?|hey|btw|and)?[, ]*(?:how|hows|how's|what|what's|whats|where|why|"
                            r"who)\b", re.I)
_REQUEST = re.compile(r"\b(?:can|cn|could|would|will|wud|wld)\s+(?:you|u|ya|(?:one|either|any|each|both)\s+of\s+(?:you|u)|"
                      rf"somebody|someone|anyone|anybody|{ROBOT_SAID})\b|\b(?:are|r)\s+(?:you|u)\s+able\b|"
                      r"\b(?:would|will)\s+it\s+be\s+possible\b|"
                      r"\bis it possible\b|\b(?:do|would) (?:you|u) mind\b|\bplease\b|\bpls\b|\bplz\b", re.I)
_ASIDE = re.compile(r"^(?:never ?mind|nvm|doesn'?t matter|does not matter|no matter|anyway|whatever|forget it|"
                    r"dont answer that|don't answer that|that'?s all|thats all|that is all|that'?s it|thats it|"
                    r"that is it|fast|faster|quick|quickly|asap|hurry(?:\s+up)?|be quick|go go go)\b", re.I)


def _aside(body: str, asked: bool = False) -> bool:
    """A sentence that gives no order: a question in passing, or "never mind", "anyway". ``asked``: the
    sentence ended with a question mark."""
    from .generate import DOMAIN_WORDS
    from .program import tokenize_words

    if _REQUEST.search(body):
        # "Can you build a cake on plate 2?" is an order; "can you hear me?", "can either of you see the
        # opponent?" ask for no task: no order's word, or what a robot perceives and no order's verb.
        return asked and (not any(w in DOMAIN_WORDS for w in tokenize_words(_ROBOT.sub(" ", body)))
                          or bool(_PERCEIVING.search(body)) and not _ORDER_VERB.search(_PERCEIVING.sub(" ", body)))
    if _QUESTION.match(body) and (asked or body.rstrip().endswith("?") or
                                   (_INTERROGATIVE.match(body) and not _ROBOT.search(body))):
        return True
    if _WHO_I_MEANT.match(body):
        return True  # "i mean the black one, sorry": who the orders are for, said after them
    if _TIME_FOR.match(body) or _COMMENTARY.match(body):
        return True  # "both bots: steal time!", "and samurai takes the lead!": about the orders, not one
    if _REMARK.match(body) and not _ORDER_VERB.search(_NOT_AN_ORDER.sub(" ", body)) and not _A_PLACE.search(body) \
            and not _sets_the_scene(body):  # ("We're green.": the scene, said for the orders after it)
        # "Honestly it'll be the prettiest cake on the table": a remark, no order ("I think a legendary cake on
        # plate 2 would be good" wishes for one)
        return True
    return bool(_ASIDE.match(body)) and not any(w in DOMAIN_WORDS for w in tokenize_words(body))


# "this one's all yours, Shogun is sitting it out": a robot given nothing, which is no order and not the
# robot the orders after it are for.
_SITS_OUT = re.compile(rf"\s*[,;:]?\s*(?:and\s+|while\s+|but\s+)?(?:the\s+)?{ROBOT_SAID}\s+(?:(?:is|'s|will\s+be|can)\s+)?"
                       r"(?:(?:sitting|sits?)\s+(?:this\s+one|this|it)\s+out|resting|idle|off\s+duty|on\s+(?:a\s+)?break|"
                       r"(?:is|'s)?\s*(?:not|n't)\s+needed|does\s+nothing|(?:takes?|taking|gets?|getting)\s+a\s+(?:break|rest))\b"
                       r"(?:\s+(?:for\s+)?(?:this\s+time|this\s+one|this\s+match|this|now|today))?", re.I)
# "each of you puts your four cherries in our basket, the Samurai first": the order between the robots, which
# a program does not say.
_WHO_FIRST = re.compile(rf"\s*,\s*(?:with\s+)?(?:the\s+)?{ROBOT_SAID}\s+(?:goes\s+|going\s+)?first\s*$", re.I)
# "say we got 80, i dunno which of u is closer to the mic lol": what the speaker thinks, said after the orders.
_TRAILING_REMARK = re.compile(r"\s*[,;-]\s*(?:but\s+|and\s+|tho\s+)?(?:i|we)\s*(?:dunno|don'?t\s+know|do\s+not\s+know|"
                              r"have\s+no\s+idea|(?:'m|\s+am)\s+not\s+sure|not\s+sure|guess|suppose|know|think|hope|bet)\b"
                              r"(?P<said>[^,.;!?]*)$", re.I)
# A sentence that opens with a speaker's or a thing's statement ("Sneaky, I know, but it's all within the
# rules", "ya i know its random, just trust the plan") and has no order's verb but the ones a statement uses.
_REMARK = re.compile(r"^(?:[a-z]+(?:\s+[a-z]+){0,2}\s*,\s*)?"  # "Nice and steady, it's our signature move"
                     r"(?:(?:ok(?:ay)?|so|oh|and|but|well|honestly|seriously|sneaky|nice|cool|great|ya|yeah|yep|yes|lol|"
                     r"haha|trust\s+me)\b[\s,!]*)*(?:it|its|that|this(?:\s+one)?|i|we)(?:'ll|'s|'re|'ve|'m|'d|\s+(?:will|is|are|"
                     r"was|were|know|knew|think|guess|have|has|had|got|should|would|might|may|can|could))\b", re.I)
_TIME_FOR = re.compile(r"^(?:[\w' ]{0,25}[,:-]\s*)?(?:ok(?:ay)?\s+|alright\s+|right\s+)?(?:it'?s\s+)?(?:steal(?:ing)?|cake|cherry|"
                       r"cherries|game|show|go|party|crunch|action|basket)\s+time\W*$", re.I)
_COMMENTARY = re.compile(rf"^(?:and\s+|oh\s+|wow\s+|look\s+)?(?:(?:the\s+)?{ROBOT_SAID}|we|they)\s+(?:takes?|has|have|is|are)\s+"
                         r"(?:the\s+lead|in\s+the\s+lead|on\s+fire|ahead|winning|flying)\W*$", re.I)
_A_PLACE = re.compile(r"\d|\b(?:plates?|stacks?|supports?|basket|home|waypoints?|wp|center|centre|middle)\b", re.I)
_NOT_AN_ORDER = re.compile(r"\b(?:be|do|does|get|gets|got|say|says|end|stand|hold)\b|"
                           r"\b(?:our|a|the|my|your|his|her|signature|good|nice|smart)\s+(?:move|end|stand|drive|visit|load)\b", re.I)
_WHO_I_MEANT = re.compile(rf"^\W*(?:(?:i\s+mean[t]?|sorry|oh|um+|uh+|that'?s|that\s+is|for)\W+)*(?:the\s+)?{ROBOT_SAID}"
                          r"(?:\W+(?:sorry|please|pls|thanks|thank\s+you|ok|okay))*\W*$", re.I)


def robots_named(text: str) -> set[str]:
    """The robots a text names ("Samurai", "the orange one" aside: by name or initials)."""
    return {robot for robot, pattern in _ROBOT_WORDS if re.search(rf"\b(?:{pattern})\b", text, re.I)}


def said_to_both(text: str) -> bool:
    """The text gives an order to both robots ("both home at the end"; "a cherry on both" is of cakes)."""
    return bool(_BOTH.search(_NOT_ROBOTS.sub("", text)))


def cake_robots(text: str) -> set[str]:
    """The robots a part gives cakes to (builds, steals), by name."""
    return robots_addressed(text) if _CAKE_SAID.search(text) else set()


def robots_addressed(text: str) -> set[str]:
    """The robots a text names as doers: "Shogun's cake" names no doer."""
    return robots_named(_POSSESSIVE.sub("", text))


def _last_robot(text: str) -> str | None:
    """The robot named last in a text (the subject of its last clause, usually)."""
    found = None
    for m in _ROBOT.finditer(text):
        word = m.group(1).lower()
        found = next(robot for robot, pattern in _ROBOT_WORDS if re.fullmatch(pattern, word))
    return found


def _sets_the_scene(body: str) -> bool:
    return bool(_SCENE.match(body)) and not _ROBOT.search(body) and not _STEAL.search(body)


def _named_at_the_end(parts: list[str], named_at_end: set[int]) -> list[str]:
    """The parts before the first one that names a robot, when that one named it at its end ("First pick up
    cherries at the south support, then take ... . Finish with a cherry on that cake, Samurai."): that robot's
    too, the name said once after all of its orders."""
    first = next((i for i, p in enumerate(parts) if _ROBOT.search(p) or _ANYONE.search(_NOT_ROBOTS.sub("", p))), None)
    if not first or first not in named_at_end or not _ROBOT.search(parts[first]):
        return parts
    robot = _last_robot(parts[first])
    if robot is None:
        return parts
    return [f"{FULL_NAME[robot]}, {p[0].lower()}{p[1:]}" for p in parts[:first]] + parts[first:]


def split_command(command: str) -> list[str]:
    """The parts of a command, each a sentence the model can read alone (see module doc).

    A command of one sentence is one part, unchanged."""
    sentences = [s.strip() for s in _SENTENCE_END.split(command.strip()) if s.strip()]
    parts: list[str] = []
    scene = ""
    asides = 0
    addressed: str | None = None
    moved = False  # a robot named at a sentence's end was put in front
    said_last: str | None = None  # the robot the sentences so far named last, in the order they were said
    aside_robots: set[str] = set()  # the robots named in sentences that hold no order
    named_at_end: set[int] = set()  # the parts whose robot was named at their sentence's end
    for sentence in sentences:
        body = _SITS_OUT.sub("", sentence.rstrip(".;!? ")).strip(" ,;:")
        body = _EACH_OF_THEM.sub(lambda m: "then both robots " if m.group("then") else "both robots ", body)
        body = _WHO_FIRST.sub("", body)
        if (remark := _TRAILING_REMARK.search(body)) is not None and not _ORDER_VERB.search(remark.group("said")):
            body = body[:remark.start()]
        if body != sentence.rstrip(".;!? "):
            asides += 1  # the command as said is not one part
        if not body:
            continue
        trailing = _TRAILING_ROBOT.match(body)
        if trailing and not _ROBOT.match(body):  # "Drive to waypoint 4, then wait, Black Samurai."
            said = trailing.group("body")
            body = f"{trailing.group('robot')}, {said[0].lower()}{said[1:]}"
            moved = True
            named_at_end.add(len(parts))
        handover = _HANDOVER.match(body)
        if handover and parts and not _ROBOT.search(parts[-1]) and not _ANYONE.search(_NOT_ROBOTS.sub("", parts[-1])):
            robot = _last_robot(handover.group("robot"))
            if robot is not None:
                # every order said before it with no robot ("Build a cake on plate 3. Do the same on plate 1.
                # That's all for you, Samurai.")
                k = len(parts) - 1
                while k >= 0 and not _ROBOT.search(parts[k]) and not _ANYONE.search(_NOT_ROBOTS.sub("", parts[k])):
                    parts[k] = f"{FULL_NAME[robot]}, {parts[k][0].lower()}{parts[k][1:]}"
                    k -= 1
                said_last, moved = robot, True
                if not handover.group("rest").strip():
                    continue
                body = f"{FULL_NAME[robot]}, {handover.group('rest')}"
        if _aside(body, sentence.endswith("?")) and len(sentences) > 1:
            asides += 1
            addressed = _last_robot(body) or addressed  # "Samurai, can you hear me? Wait 4 seconds."
            if parts and (called := re.match(rf"\s*{ROBOT_SAID}\s*[,:]", body, re.I)) is not None:
                # "Shogun, go home. Samurai, can you hear me? Build a cake": the next orders are the one called's
                said_last = _last_robot(called.group(0)) or said_last
            aside_robots |= robots_addressed(body)
            continue
        if _sets_the_scene(body):
            scene += sentence.rstrip(";") + (" " if sentence[-1] in ".!?" else ". ")
            continue
        if parts and (_POLITE.match(body) or len(body.split()) < 2):
            parts[-1] = f"{parts[-1][:-1]}, {body}."
            continue
        other = _THE_OTHER.match(body)
        if parts and other and _last_robot(parts[-1]) is not None:
            robot = "orange_shogun" if _last_robot(parts[-1]) == "black_samurai" else "black_samurai"
            body = f"{FULL_NAME[robot]}, {body[other.end():].lstrip(' ,:')}"
        first = _BEFORE_THAT.match(body)  # "... . Before that, though, pick up 4 cherries": this part goes first
        if first and first.group("filler"):
            body = body[:first.start("filler")] + body[first.end("filler"):]
        unnamed = not _ROBOT.search(_POSSESSIVE.sub("", _TEAMMATE_WAIT.sub("", body))) and not _ANYONE.search(_NOT_ROBOTS.sub("", body))
        # ("Samurai legendary on 5, Shogun legendary on 3. A cherry on each of them": cakes both robots were
        # given, so neither is carried; the cherries go to each cake's robot)
        of_both = unnamed and _OF_THINGS.search(body) is not None and \
            len({r for p in parts for r in cake_robots(p)}) > 1
        if parts and (unnamed or _PRONOUN_START.match(body)) and not of_both:
            # the robot of the sentence said just before ("First, Shogun, ... . Then put a cherry on it"),
            # which is not the part before when "first" or "before that" moved one
            robot = said_last
            if robot is not None:
                body = f"{FULL_NAME[robot]}, {body[0].lower()}{body[1:]}"
        elif not parts and unnamed and addressed is not None:
            body = f"{FULL_NAME[addressed]}, {body[0].lower()}{body[1:]}"
        if parts and first:
            parts.insert(len(parts) - 1, scene + body + ".")  # "... at the end. Before that, X": X first
        else:
            parts.append(scene + body + ".")
        said_last = _last_robot(_TEAMMATE_WAIT.sub("", body)) or said_last
        scene = ""
    parts = _to_the_one_named(_named_at_the_end(parts, named_at_end), aside_robots)
    if len(parts) <= 1:
        return [scene + parts[0] if parts else command.strip()] if asides or moved else [command.strip()]
    if scene:  # the scene was set last ("..., good luck!"): it belongs to the last part
        parts[-1] = f"{parts[-1]} {scene.strip()}"
    elif (end := _AT_THE_END.search(parts[-1])) is not None and _ORDER_VERB.search(parts[-1][:end.start()]):
        # "... . both wait 5 sec at the end": the last part is at the end as said (the model reads the words as a
        # trip home)
        parts[-1] = parts[-1][:end.start()] + "."
    return parts


_AT_THE_END = re.compile(r"\s*,?\s*\b(?:at\s+the\s+(?:very\s+)?end(?:\s+of\s+the\s+match)?|to\s+finish|last\s+of\s+all)\s*[.!]*$",
                         re.I)


_YOU = re.compile(r"\b(?:you|u|ya|your|ur)\b", re.I)


def _to_the_one_named(parts: list[str], also_named: set[str]) -> list[str]:
    """A command that names one robot only, and no one else, and says "you" speaks to that robot: "Could you
    go to the south-west quarter first? Then take the pink layers ... And come home at the end, Shogun." Its
    parts that name no robot are that robot's."""
    named = {r for p in parts for r in robots_addressed(p)} | also_named
    if len(named) != 1 or any(_ANYONE.search(_NOT_ROBOTS.sub("", p)) for p in parts) or \
            not any(_YOU.search(p) for p in parts):
        return parts
    from .generate import DOMAIN_WORDS
    from .program import tokenize_words

    (robot,) = named
    return [f"{FULL_NAME[robot]}, {p[0].lower()}{p[1:]}" if not robots_addressed(p) and
            any(w in DOMAIN_WORDS for w in tokenize_words(p)) else p for p in parts]  # ("sorry if that's weird": none)


# ---------------------------------------------------------------- clauses
# A long sentence of an operator holds several orders: "Samurai, collect 10 cherries, put 9 in the basket,
# then go home, but before that do the funny action." The model reads short orders best, so a part is cut
# into clauses at ordering words and at a comma or "and" before an order's verb; each clause carries the
# robot said last. A clause that refers back with "it" ("steal their cake and put it on plate 2", "go to
# plate 1 and build it") stays with the clause before it: alone it would lose what "it" is.
_VERBS = (r"build|builds|make|makes|put|puts|place|places|drop|drops|take|takes|grab|grabs|pick|picks|collect|"
          r"collects|fill|fills|go|goes|drive|drives|head|heads|return|returns|come|comes|steal|steals|nick|do|"
          r"does|perform|performs|announce|announces|estimate|estimates|say|says|tell|wait|waits|pause|pauses|"
          r"hold|stay|stays|park|parks|bring|brings|deliver|delivers|get|gets|fetch|fetches|finish|finishes|move|moves|"
          r"travel|navigate|snatch|load|loads|gather|harvest|visit|be|end|stand|stick|sticks")
_ORDER_VERB = re.compile(rf"\b(?:{_VERBS})\b", re.I)
# "...; each of them then puts those five cherries in our basket": both robots, said as the doers of a verb
# ("a cherry on each of them" is of cakes).
_EACH_OF_THEM = re.compile(rf"\b(?:each|both|all)\s+of\s+them\s+(?P<then>then\s+)?(?=(?:also\s+)?(?:{_VERBS})\b)", re.I)
_PERCEIVING = re.compile(r"\b(?:see|sees|seeing|hear|spot|notice|know|tell\s+(?:me|us)|find|track|watch)\b", re.I)
_FILLER = r"(?:(?:just|also|please|quickly|simply)\s+)?"  # "announce 80 and just wait 10 seconds"
_CLAUSE_CUT = re.compile(
    rf"\s*(?:->|→|=>)\s*|"  # "os -> 10 cherries north rack -> basket": an arrow is a "then"
    rf"\s+-\s+(?={ROBOT_SAID}\b)|"  # "- bs: ... - os: ...": a list of orders by robot
    rf"\s*[,;]?\s*\b(?:and then|then|after that|afterwards|and after that|and finally|finally|next|once done|"
    rf"when done|followed by|but first|but before that|before that|and at the end|at the end(?! of)|"
    rf"(?:once|when|after)\s+(?:that'?s|thats|it'?s|its|that\s+is|it\s+is)\s+(?:done|finished|built|ready|there|over))\b[\s,:]*|"
    rf"\s*[,;]\s*(?:and\s+|n\s+)?{_FILLER}(?=(?:{_VERBS})\b)|\s+(?:and|n|&)\s+{_FILLER}(?=(?:{_VERBS})\b)|"
    rf"\s*[,;]?\s+(?:and|n|&|while|meanwhile)\s+(?:also\s+)?(?={ROBOT_SAID}\b)|\s*,\s*(?={ROBOT_SAID}\s+(?:too|as well|also)\b)|\s*[,;]\s*(?=(?:the )?other (?:one|robot)\b)|\s*[,;]\s*(?={ROBOT_SAID}\b\s*[,:]?\s*(?:(?:uh+|um+|er+|erm|pls|please|plz|now|just|also)\s*,?\s*)?"
    rf"(?:{_VERBS}|u|you|legendary|an?\s+(?:legendary\s+)?cake|same)\b)",
    re.I)
# "once Samurai's cake is there", "once all of Samurai's cakes are done", "after Samurai's cake on plate 1 is
# finished": a wait on the teammate, which the program cannot say (the cherry's robot waits for a cake its
# teammate's tree puts there anyway); left out of the clause so that the teammate's name does not take the order.
_TEAMMATE_WAIT = re.compile(rf"\s*,?\s*\b(?:once|when|after|as soon as)\s+(?:(?:all|both)\s+(?:of\s+)?)?(?:the\s+)?"
                            rf"{ROBOT_SAID}(?:'s|s)?\s+"
                            rf"(?:cakes?\s+(?:on\s+(?:our\s+)?plate\s+\d\s+)?(?:is|are|has been|have been)\s+|has\s+|is\s+)?"
                            rf"(?:there|ready|done|finished|built|standing|delivered it|put [a-z ]+ down|[a-z]+ed|"
                            r"home|back(?:\s+home)?|parked|in\s+place)\b"
                            # "once Samurai has that stolen cake on plate 1, put a cherry on it": up to the order
                            rf"(?:[^,.;!?]{{0,50}}(?=,\s*(?:and\s+)?(?:then\s+)?(?:{_VERBS})\b))?|"
                            # "once the Shogun's cherries are in", "after samurai drops that cake", "wait until the
                            # Samurai is home", "once samurai's done waiting"
                            rf"\s*,?\s*\b(?:once|when|after|as soon as)\s+(?:the\s+)?{ROBOT_SAID}(?:'s|s)\s+(?:cakes?|cherries|cherry|"
                            r"layers?|steal|job)\s+(?:is|are|has\s+been|have\s+been|'s|'re)\s+(?:in|done|there|down|on|ready|"
                            r"finished|placed|built)\b\s*,?|"
                            rf"\s*,?\s*\b(?:once|when|after|as soon as)\s+(?:the\s+)?{ROBOT_SAID}\s+(?:drops|places|puts\s+down|puts|"
                            r"lands|delivers|brings|builds|steals)\s+(?:(?:that|the|its|his|her|this|those|these)\s+(?:cakes?|ones?|"
                            r"cherry|stack)|them|em|it|each(?:\s+one)?)\b"
                            r"(?:\s+(?:down|there|on\s+(?:our\s+)?plate\s+\d))?\s*,?|"
                            rf"\s*,?\s*\b(?:once|when|after|as soon as)\s+(?:the\s+)?{ROBOT_SAID}(?:'s|\s+is)\s+done\s+"
                            r"(?:waiting|with\s+(?:that|it|the\s+\w+))\b\s*,?|"
                            rf"\s*,?\s*\bwait\s+(?:until|till|til|for)\s+(?:the\s+)?{ROBOT_SAID}\s+(?:is|'s|has|gets?|got|finishes|"
                            r"finished)\b[^,.;!?]*?(?=\s*,|\s+then\b|\s*$)|"
                            r"\s*,?\s*\bwait\s+for\s+(?:it|that|the\s+cake|him|her|them)\b(?=\s*,|\s+then\b|\s*$)|"
                            # "when shogun finish the cake put cherry on it"
                            rf"\s*,?\s*\b(?:once|when|after|as soon as)\s+(?:the\s+)?{ROBOT_SAID}\s+(?:finish|finishes|completes?|"
                            r"is\s+done\s+with|(?:has|is)\s+finished)\s+(?:the|his|her|its|that|their)\s+(?:cakes?|steal|job|work|"
                            r"task)\b\s*,?|"
                            rf"\s*,?\s*\b(?:once|when|after|as soon as)\s+(?:the\s+)?{ROBOT_SAID}\s+(?:has|have|gets|got)\s+"
                            rf"(?:that|the|this|his|her|its|their)\b[^,.;!?]{{0,50}}(?=,\s*(?:and\s+)?(?:then\s+)?(?:{_VERBS})\b)",
                            re.I)
_IT_IS_THERE = re.compile(r"\s*,?\s*\b(?:once|when|as soon as)\s+(?:it'?s|it is|they'?re|they are|it has been|"
                          r"(?:all\s+)?(?:both|the|the two|our|(?:the\s+)?(?:[2-5]|two|three|four|five)|(?:of\s+)?(?:the|those|these|them|em))"
                          r"(?:\s+(?:cakes|steals|stolen\s+cakes|ones))?\s+(?:are|have been)|"
                          r"(?:that|the|this)\s+(?:(?:stolen|first|second|other|new)\s+)?(?:cake|one)\s+(?:is|has been))\s+"
                          # ("once the first cake is on plate 3, put a cherry on it": a wait, not a cake to build)
                          r"(?:there|ready|done|built|finished|standing|in place|on\s+(?:our\s+)?plate\s+\d)\b|"
                          # "then on p2 after that one lands"
                          r"\s*,?\s*\b(?:once|when|after|as soon as)\s+(?:it|that\s+one|that\s+cake|the\s+cake|this\s+one)\s+"
                          r"(?:lands|landed|is\s+down|is\s+placed|gets\s+there)\b", re.I)
# ("then the other onto plate 3" after two steals is the other cake: a robot is "the other" only before its order)
_THE_OTHER = re.compile(r"^\s*(?:and\s+|n\s+)?(?:(?:the\s+)?other\s+(?:one|robot|bot|guy)|the\s+other)\b"
                        r"(?!\s+(?:onto|on|to|into|from|off|at|in|cake|stack|plate|support|one\s+(?:onto|on|to|into|from)))", re.I)
_ROBOT_PAIR = re.compile(rf"(?:^|[\s,:]){ROBOT_SAID}\s*$", re.I)
_ONLY_A_NAME = re.compile(rf"^\s*(?:ok|okay|so|uh|um|and|now)?[\s,]*{ROBOT_SAID}\s*[,:]?\s*(?:first(?:\s+of\s+all)?|then|next|now)?\s*$",
                          re.I)  # ("Orange Shogun: first, take the yellow stack 2")
_POSSESSIVE = re.compile(rf"\b{ROBOT_SAID}(?:'s|s)\b", re.I)
_FIRST = re.compile(r"^\s*(?:but\s+)?(?:first|before that|but before that)\b", re.I)
_LAST = re.compile(r"^\s*(?:and\s+)?(?:finally|at the end|finish(?:es|ing)? (?:with|by)|ends? with)\b|\b(?:at the end|to finish|"
                   r"last of all)\s*[.!]?\s*$", re.I)
_BACK_REFERENCE = re.compile(r"\b(?:it|there)\b|^\s*(?:and\s+)?(?:put|puts|bring|brings|carry|carries|move|moves|place|"
                             r"places|drop|drops|take|takes|deliver|delivers|set|sets)\s+(?:it\s+|them\s+)?"
                             r"(?:down\s+)?(?:to|on|onto|over|into|in)\b", re.I)
_CUE_WORDS = re.compile(r"^\s*(?:and then|then|after that|afterwards|and after that|and finally|finally|next|"
                        r"once done|when done|followed by|but first|but before that|before that|and at the end|"
                        r"at the end)\b[\s,:]*", re.I)
_BOTH = re.compile(r"\b(?:both|you two|u two|the two of you|each of you|each of u|everyone|all of you|they each|"
                   rf"they both)\b|^\s*(?:then\s+|and\s+)?each\s+(?=(?:then\s+)?(?:(?:{_VERBS})\b|[a-z]+\s+(?:them|em|it|the|their|a|one)\b))",
                   re.I)


def _cut(part: str) -> list[tuple[str, str]]:
    """(ordering words, clause) pairs of a part, in order."""
    pieces: list[tuple[str, str]] = []
    pos, cue = 0, ""
    for m in _CLAUSE_CUT.finditer(part):
        if m.start() <= pos and pieces:
            if _LAST.match(cue) and _FIRST.match(m.group(0).strip(" ,;:")):
                # "the funny action at the end, but first ...": the end is the order before's; the next goes first
                pieces[-1] = (pieces[-1][0], f"{pieces[-1][1]} {cue}")
                cue, pos = m.group(0).strip(" ,;:"), m.end()
            continue
        if _ROBOT_PAIR.search(part[pos:m.start()]) and re.match(rf"\s*(?:and|n|&)\s+{ROBOT_SAID}\b", m.group(0) +
                                                                 part[m.end():m.end() + 20], re.I):
            continue  # "samurai and shogun, ...": both robots, one order
        pieces.append((cue, part[pos:m.start()]))
        cue, pos = m.group(0).strip(" ,;:"), m.end()
    pieces.append((cue, part[pos:]))
    pieces = [(c, re.sub(r"\s+(?:and|n|&)\s*$", "", p.strip(" ,;"))) for c, p in pieces]
    return [(c, p) for c, p in pieces if p.strip(" ,;.")]


def split_clauses(part: str, cakes_by: frozenset[str] = frozenset()) -> list[str]:
    """The orders of one part (a sentence with its robot, from split_command), each as a short command,
    those introduced by "but first" / "before that" moved in front of the order before them, and those by
    "finally" / "at the end" behind the robot's others. ``cakes_by``: the robots earlier parts gave cakes
    (a cherry "on both" after cakes of both robots is no one robot's)."""
    from .generate import DOMAIN_WORDS
    from .program import tokenize_words

    scene, body = "", part
    if (cut := body.rfind(". ", 0, len(body) - 1)) >= 0:  # "We're green. Samurai, ...": the scene stays whole
        scene, body = body[:cut + 2], body[cut + 2:]
    body = _IT_IS_THERE.sub("", _TEAMMATE_WAIT.sub("", body)).lstrip(" ,")
    body = _FIRST_SAID_TWICE.sub("first", body)
    pieces = _cut(body.rstrip("."))
    if len(pieces) <= 1:
        return [scene + body]
    merged: list[tuple[str, str]] = []
    vocative = ""
    for cue, clause in pieces:
        if _ONLY_A_NAME.match(clause):  # "Samurai, go home": the name goes with the order after it
            vocative = clause.strip(" ,:") + ", "
            continue
        clause, vocative = vocative + clause, ""
        words = tokenize_words(clause)
        # ("put a cherry on it" is an order of its own; "put it on plate 1, cherry on top" refers back)
        # (an order that opens with a robot's name is that robot's own: "Shogun, there's a cake on plate 2, ...",
        # "and Shogun will finish it off with a cherry")
        # ("go to waypoint 1, need u there before 20s": "there" is the place said before it in the clause)
        refers_back = (back := _BACK_REFERENCE.search(clause)) is not None and \
            not re.search(r"\bcherr", clause[:back.start()], re.I) and \
            not (back.group(0).lower() == "there" and _PLACE_NOUN.search(clause[:back.start()])) and \
            not re.match(rf"\s*(?:(?:and|n|then)\s+)?{ROBOT_SAID}\b(?!'s)", clause, re.I)  # "and Shogun will finish it"
        arrow = cue in ("->", "→", "=>")  # "... -> home": one word is a whole step
        if merged and (refers_back or not any(w in DOMAIN_WORDS for w in words) or (len(words) < 2 and not arrow)):
            last_cue, last = merged[-1]
            merged[-1] = (last_cue, f"{last} {cue + ' ' if cue else ''}and {clause}" if not cue else
                          f"{last}, {cue} {clause}")
            continue
        merged.append((cue, clause))
    if len(merged) <= 1:
        return [scene + body]
    clauses: list[tuple[str, str, str | None]] = []  # (cue, clause, robot)
    robot: str | None = None
    both = False
    said_by: set[str] = set(cakes_by)  # the robots the clauses so far give cakes
    bodies: list[str] = []  # each clause as said, before a robot was carried into it
    for cue, clause in merged:
        handover = _HANDOVER.match(clause.strip(" ,")) if clauses else None
        if handover and (given := _last_robot(handover.group("robot"))) is not None:
            # "cherries on both cakes, shogun does that, ...": the order before is that robot's
            clauses[-1] = (clauses[-1][0], f"{FULL_NAME[given]}, {bodies[-1]}", given)
            robot, both = given, False
            clause = handover.group("rest")
            if not clause.strip(" ,.;"):
                continue
        other = _THE_OTHER.match(clause)
        if other and robot is not None:
            robot = "orange_shogun" if robot == "black_samurai" else "black_samurai"
            clause = f"{FULL_NAME[robot]}, {clause[other.end():].lstrip(' ,:')}"
        named = _last_robot(_POSSESSIVE.sub("", clause))
        said_by |= cake_robots(clause)
        if named is not None:
            robot, both = named, False
        to_both = bool(_BOTH.search(_NOT_ROBOTS.sub("", clause)))  # ("legendary both", "a cherry on both": cakes)
        if named is None and to_both:
            robot, both = None, True
        # "cherry on each one of them" after both robots' cakes: of the cakes, whoever built them, so no robot
        # is carried into it
        of_things = named is None and not to_both and bool(_OF_THINGS.search(clause)) and len(said_by) > 1
        who = None if of_things else "Both robots" if both and named is None and not to_both else \
            (FULL_NAME[robot] if named is None and robot is not None and not to_both else None)
        text = f"{who}, {clause}" if who else clause
        clauses.append((cue, text, "both" if both else robot))
        bodies.append(clause)
    order: list[tuple[str, str, str | None]] = []
    for cue, text, who in clauses:
        if _FIRST.match(cue) and order:
            # Before the robot's orders said just before it, all of them ("collect ten and put 8 in the
            # basket, but first announce 60": the announcement comes before both).
            at = max((i for i, (_, _, w) in enumerate(order) if w == who), default=len(order) - 1)
            while at > 0 and order[at - 1][2] == who and order[at - 1][2] is not None:
                at -= 1
            order.insert(at, (cue, text, who))
        else:
            order.append((cue, text, who))
    last = [c for c in order if _LAST.match(c[0]) or _LAST.search(c[1])]
    # "at the end, come home and do the funny action": what the end's order is joined to comes at the end too
    for i, c in enumerate(order):
        if i and order[i - 1] in last and c not in last and c[0].lower() in ("and", "and then", "then") \
                and c[2] == order[i - 1][2]:
            last.append(c)
    last.sort(key=order.index)
    order = [c for c in order if c not in last] + last
    # (a clause whose wait on the teammate was left out may end on its comma: "put a cherry on it, and")
    out = [re.sub(r"(?:\s*,)?(?:\s+(?:and|then|n))?\s*,?\s*$", "", text.rstrip(".")) + "." for _, text, _ in order]
    return [scene + out[0]] + out[1:] if scene else out
