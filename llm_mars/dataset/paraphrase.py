"""Phrasings of tasks, robots, wrappers and connectors, grouped into families.

Every list of alternatives has a key; its entries are the families. A seeded
split (``family_split``) keeps some families of every list for the held-out
set only, so evaluation measures phrasings the model never trained on. Robot
names, number words and value renderings are shared by both splits: they are
vocabulary, not phrasing.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

from ..text.words import NUMBER_WORDS, ORDINALS

# Task phrasings: imperative verb phrases with slots. Key = task variant.
TASK_TEMPLATES: dict[str, tuple[str, ...]] = {
    "take_layers/color": (
        "take the {color} layers", "grab {color} layers", "pick up a {color} stack",
        "get some {color} cake layers", "collect the {color} layers", "fetch {color} layers",
        "take {color}", "load the {color} layers", "go get the nearest {color} stack",
        "pick up some {color} layers", "grab a {color} cake stack", "bring {color} layers",
    ),
    "take_layers/stack": (
        "take {stack}", "grab the layers from {stack}", "pick up {stack}", "go to {stack} and take its layers",
        "collect {stack}", "get the cake layers at {stack}", "fetch {stack}", "take the layers of {stack}",
        "grab {stack}", "load {stack}", "pick up the cake from {stack}", "empty {stack}",
    ),
    "build_cake/legendary": (
        "build a legendary cake on {plate}", "make a legendary cake and put it on {plate}",
        "restack the layers into a legendary cake on {plate}", "assemble a brown yellow pink cake on {plate}",
        "put a legendary recipe cake on {plate}", "stack the layers in the legendary order on {plate}",
        "make the legendary cake at {plate}", "restack and place the cake on {plate}",
        "build the legendary recipe on {plate}", "create a legendary cake on {plate}",
    ),
    "build_cake/any": (
        "build a cake on {plate}", "put a cake on {plate}", "place the cake on {plate}",
        "drop the layers on {plate}", "set the cake down on {plate}", "deliver a cake to {plate}",
        "make a cake on {plate}", "put the layers down on {plate}", "place a cake at {plate}",
        "leave the cake on {plate}", "build a cake at {plate}",
    ),
    "cherry_on_cake": (
        "put a cherry on the cake on {plate}", "put a cherry on top of the cake at {plate}",
        "add a cherry to the cake on {plate}", "drop a cherry on {plate}", "top the cake on {plate} with a cherry",
        "finish the cake on {plate} with a cherry", "place a cherry on {plate}", "cherry on the cake at {plate}",
        "crown the cake on {plate} with a cherry", "add the cherry on top at {plate}", "put one on the cake at {plate}",
        "put a cherry on the {plate} cake",
    ),
    "collect_cherries/count": (
        "collect {count} cherries from {support}", "take {count} cherries from {support}",
        "get {count} cherries from {support}", "grab {count} cherries at {support}",
        "pick up {count} cherries from {support}", "suck up {count} cherries at {support}",
        "load {count} cherries from {support}", "gather {count} cherries from {support}",
    ),
    "collect_cherries/nosupport": (
        "collect some cherries", "grab a few cherries", "pick up some cherries", "get cherries", "collect cherries",
        "gather some cherries", "go get cherries",
    ),
    "collect_cherries/nosupport_count": (
        "collect {count} cherries", "grab {count} cherries", "pick up {count} cherries", "get {count} cherries",
    ),
    "collect_cherries/plain": (
        "collect cherries from {support}", "grab cherries at {support}", "pick up the cherries from {support}",
        "suck up cherries at {support}", "go to {support} and collect the cherries", "get the cherries at {support}",
        "take the cherries from {support}", "gather cherries from {support}", "harvest {support}",
        "collect the cherries of {support}",
    ),
    "fill_basket/count": (
        "drop {count} cherries into the basket", "put {count} cherries in the basket",
        "put {count} cherries into our basket", "fill the basket with {count} cherries",
        "deposit {count} cherries in the basket", "load {count} cherries into the basket",
    ),
    "fill_basket/plain": (
        "fill the basket", "put the cherries in the basket", "empty the cherries into our basket",
        "load the basket", "deposit the cherries in the basket", "fill our basket", "dump the cherries in the basket",
        "put all cherries into the basket", "bring the cherries to the basket", "fill the basket with cherries",
        "drop cherries into our basket",
    ),
    "steal_cake": (
        "steal the cake from {opp} and put it on {plate}", "take the cake from {opp} to {plate}",
        "move the cake from {opp} to {plate}", "grab the cake on {opp} and bring it to {plate}",
        "steal a cake from {opp}, place it on {plate}", "steal the cake on {opp} and move it to {plate}",
        "bring the cake from {opp} over to {plate}", "snatch the cake from {opp} and put it on {plate}",
        "steal from {opp} to {plate}", "steal the cake on {opp} onto {plate}", "move their cake from {opp} to {plate}",
        "the cake on {opp}: steal it and put it on {plate}", "take their cake on {opp} over to {plate}",
    ),
    "go_to": (
        "go to {place}", "drive to {place}", "move to {place}", "head to {place}", "navigate to {place}",
        "go over to {place}", "travel to {place}", "get to {place}", "drive over to {place}", "make your way to {place}",
        "go and stand on {place}", "visit {place}", "stand at {place}", "go and wait at {place}", "roll to {place}",
        "pass by {place}",
    ),
    "return_home": (
        "return home", "go home", "go back home", "come back to the home zone", "return to base",
        "get back to the start zone", "park in the home zone", "drive home", "head back home",
        "finish in the end zone", "go back to base", "return to the home area", "be home when the match ends",
        "be back home before the end", "come home", "come back home", "end the match at home", "finish at home",
        "get home at the end",
    ),
    "funny_action": (
        "do the funny action", "put on the disguise", "perform the funny action", "do something funny",
        "wear the costume", "do the end of match disguise", "show the funny move", "make the funny action",
        "do the disguise", "put the costume on", "do your funny action", "finish with the funny action",
        "perform the disguise",
    ),
    "estimate_score/count": (
        "announce a score of {n}", "announce {n} points", "estimate the score as {n}", "say the score is {n}",
        "announce an estimate of {n} points", "declare {n} points",
    ),
    "estimate_score/plain": (
        "estimate the score", "announce the score", "estimate our score", "tell the score estimate",
        "predict the score", "say the score", "announce the estimated score", "give a score estimate",
        "tell us what you think the score is", "work out our score and announce it", "announce our score",
        "guess our score out loud", "report the expected score",
    ),
    "wait": (
        "wait {n} seconds", "wait for {n} s", "pause for {n} seconds", "hold on for {n} seconds",
        "stay put for {n} seconds", "sleep {n} seconds", "stand still for {n} seconds",
        "do nothing for {n} seconds", "wait {n} sec", "idle for {n} seconds", "hold still for {n} seconds",
        "stop for {n} seconds", "wait there {n} seconds",
    ),
}

WRAPPER_TEMPLATES: dict[str, tuple[str, ...]] = {
    "retry": (
        "try up to {n} times to {vp}", "{vp}, retry up to {n} times if it fails", "{vp} and retry {n} times on failure",
        "keep trying to {vp}, at most {n} attempts", "{vp} (up to {n} attempts)", "make {n} attempts to {vp}",
        "{vp}, with {n} tries", "attempt {n} times to {vp}", "{vp} - retry {n} times",
    ),
    "fallback": (
        "{vp}, or if that fails {vp2}", "{vp}; if that doesn't work, {vp2}", "try to {vp}, otherwise {vp2}",
        "{vp} and if it fails, {vp2} instead", "{vp}, else {vp2}", "attempt to {vp}, falling back to {vp2}",
        "{vp}, if not possible {vp2}", "{vp} or else {vp2}",
    ),
    "if_time_left": (
        "if at least {n} seconds are left, {vp}", "{vp} if there are {n} seconds or more left",
        "when {n} seconds remain, {vp}", "provided at least {n} s remain, {vp}", "{vp} but only if {n} seconds remain",
        "if there is still {n} seconds of time, {vp}", "{vp} only with {n} seconds left",
        "as long as {n} seconds are left, {vp}",
    ),
}

# How a clause names its robot: {r} robot phrase, {vp} verb phrase.
SUBJECT_TEMPLATES: tuple[str, ...] = (
    "{r}, {vp}", "{r} should {vp}", "{r} will {vp}", "{r} must {vp}", "{r}: {vp}", "let {r} {vp}",
    "i want {r} to {vp}", "have {r} {vp}", "{r} needs to {vp}", "{r} has to {vp}", "{vp}, {r}",
    "{r} is to {vp}", "{r} please {vp}", "tell {r} to {vp}", "{r} can {vp}",
)
SUBJECT_3RD_TEMPLATES: tuple[str, ...] = ("{r} {vp3}", "{r} then {vp3}", "{r} first {vp3}", "{r} {vp3}")
CONTINUE_3RD_TEMPLATES: tuple[str, ...] = ("then {vp3}", "and {vp3}", "and then {vp3}", "after that {vp3}",
                                          "{vp3}", "next it {vp3}", "afterwards {vp3}")
# An "any" clause without a robot, or with the choice left open at its end.
ANY_TEMPLATES: tuple[str, ...] = ("{vp}", "{vp}", "{vp}", "{vp}, whichever robot is closer", "{vp}, either robot",
                                  "{vp}, one of you", "we need to {vp}", "i want you to {vp}", "someone {vp}")
# A following clause of the same robot.
CONTINUE_TEMPLATES: tuple[str, ...] = (
    "then {vp}", "and {vp}", "after that {vp}", "next, {vp}", "afterwards {vp}", "and then {vp}",
    "then it should {vp}", "after that it must {vp}", "and after that, {vp}", "{vp}", "later {vp}",
    "once done, {vp}", "when finished {vp}",
)
# Between clauses.
JOINERS: tuple[str, ...] = (", ", ". ", "; ", " ", ", and ", " and ")
# Between the groups of two robots.
GROUP_JOINERS: tuple[str, ...] = (". ", "; ", ", while ", ". meanwhile, ", ". at the same time ", " and ", ", ")
OPENERS: tuple[str, ...] = ("", "", "", "please ", "ok, ", "hey team, ", "alright: ", "plan: ", "robots, ",
                            "could you do this: ", "i'd like this: ", "new orders: ")
CLOSERS: tuple[str, ...] = ("", "", "", ".", " please", ", thanks", ". thank you", "!", " asap", " quickly.")


def stable_hash(text: str) -> int:
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:4], "little")


def family_split(key: str, n: int, seed: int, test_fraction: float = 0.25) -> tuple[list[int], list[int]]:
    """(train, test) indices of a list's families; lists under 3 long are train-only."""
    if n < 3:
        return list(range(n)), []
    order = np.random.default_rng([seed, stable_hash(key)]).permutation(n).tolist()
    k = max(1, int(round(n * test_fraction)))
    return sorted(order[k:]), sorted(order[:k])


@dataclass
class Phraser:
    """Picks phrasings from the families of one split."""

    rng: np.random.Generator
    split: str  # "train" | "test"
    seed: int
    typo_rate: float = 0.03
    team: str = "blue"

    def pick(self, key: str, options: tuple[str, ...]) -> tuple[str, str]:
        train, test = family_split(key, len(options), self.seed)
        pool = test if (self.split == "test" and test) else train
        i = int(pool[int(self.rng.integers(len(pool)))])
        return options[i], f"{key}#{i}" + ("" if test else "~shared")  # lists too short to split are shared

    def choice(self, options: tuple[str, ...]) -> str:
        return options[int(self.rng.integers(len(options)))]

    # values --------------------------------------------------------------
    def count(self, n: int) -> str:
        u = self.rng.random()
        if u < 0.2:
            return f"at least {self.number(n)}"
        if u < 0.27:
            return f"{self.number(n)} or more"
        return self.number(n)

    def number(self, n: int) -> str:
        if n in NUMBER_WORDS and self.rng.random() < 0.3:
            return NUMBER_WORDS[n]
        return str(n)

    def plate(self, n: int) -> str:
        u = self.rng.random()
        if u < 0.12 and n in ORDINALS:
            return f"our {ORDINALS[n]} plate"
        return self.choice(("plate {}", "plate {}", "plate number {}", "our plate {}", "the plate {}",
                            "plate #{}", "plate_{}")).format(self.number(n))

    def opp_plate(self, n: int) -> str:
        return self.choice(("opponent plate {}", "their plate {}", "the enemy plate {}", "the opponent's plate {}",
                            "the other team's plate number {}", "opponent_plate_{}", "opponent's plate {}",
                            "the opponent plate {}")).format(self.number(n))

    def stack(self, color: str, n: int) -> str:
        near_home = 3 if self.team == "blue" else 4  # yellow and pink stacks beside the home plate
        if color in ("yellow", "pink") and n == near_home and self.rng.random() < 0.3:
            return self.choice(("the {c} stack next to home", "the {c} stack by home", "the {c} stack near home",
                                "the {c} stack closest to home", "the {c} stack beside our home")).format(c=color)
        u = self.rng.random()
        if u < 0.12 and n in ORDINALS:
            return f"the {ORDINALS[n]} {color} stack"
        return self.choice(("stack {c} {n}", "the {c} stack {n}", "{c} stack {n}", "{c} stack number {n}",
                            "stack_{c}_{n}", "{c} {n}", "the {c} stack #{n}")).format(c=color, n=self.number(n))

    def support(self, name: str) -> str:
        other = "green" if self.team == "blue" else "blue"
        if name in (self.team, other) and self.rng.random() < 0.3:
            if name == self.team:
                return self.choice(("the support on our side", "our support", "our own cherry support",
                                    "the support on our side of the field"))
            return self.choice(("the support on their side", "their support", "the opponent's support",
                                "the cherry support on their side"))
        return self.choice(("the {s} support", "support {s}", "the {s} cherry support", "the {s} side",
                            "support_{s}", "the {s} cherries", "the {s} rack")).format(s=name)

    def place(self, place: str) -> str:
        if place.startswith("plate_"):
            return self.plate(int(place.split("_")[1]))
        if place.startswith("opponent_plate_"):
            return self.opp_plate(int(place.rsplit("_", 1)[1]))
        if place.startswith("stack_"):
            _, c, n = place.split("_")
            return self.stack(c, int(n))
        if place.startswith("support_"):
            return self.support(place[8:])
        if place.startswith("wp_"):
            return self.choice(("waypoint {}", "wp {}", "way point {}", "waypoint number {}",
                                "wp_{}")).format(self.number(int(place[3:])))
        if place == "center":
            return self.choice(("the center", "the centre", "the middle of the field", "center", "the field center"))
        if place == "basket":
            return self.choice(("the basket", "our basket", "basket"))
        return place

    # noise ---------------------------------------------------------------
    def typo(self, word: str) -> str:
        if len(word) < 4 or not word.isalpha() or self.rng.random() >= self.typo_rate:
            return word
        i = int(self.rng.integers(1, len(word) - 1))
        kind = int(self.rng.integers(3))
        if kind == 0:  # swap
            return word[:i] + word[i + 1] + word[i] + word[i + 2:]
        if kind == 1:  # drop
            return word[:i] + word[i + 1:]
        return word[:i] + word[i] + word[i:]  # double


# Taking layers and putting them down as a cake, said as one phrase ("put brown stack 1 on plate 3"):
# the tasks take_layers + build_cake (any recipe). Key = the take's variant.
DELIVER_TEMPLATES: dict[str, tuple[str, ...]] = {
    "deliver/stack": (
        "put {stack} on {plate}", "bring {stack} to {plate}", "move {stack} to {plate}", "take {stack} to {plate}",
        "carry {stack} over to {plate}", "move {stack} onto {plate}", "bring {stack} over to {plate}",
        "place {stack} on {plate}", "take {stack} over to {plate}", "deliver {stack} to {plate}",
        "put the layers of {stack} on {plate}", "move the layers from {stack} to {plate}",
        "take {stack} and put it on {plate}", "grab {stack} and bring it to {plate}",
        "pick up {stack} and place it on {plate}", "get {stack} and drop it on {plate}",
    ),
    "deliver/color": (
        "put {color} layers on {plate}", "bring {color} layers to {plate}", "put some {color} layers on {plate}",
        "bring a {color} stack to {plate}", "move a {color} stack to {plate}", "take a {color} stack to {plate}",
        "place a {color} stack on {plate}", "deliver {color} layers to {plate}",
        "grab a {color} stack and put it on {plate}", "take {color} layers and bring them to {plate}",
        "carry some {color} layers over to {plate}", "put a {color} stack down on {plate}",
    ),
}

# Verbless noun phrases for terse lists ("bs: stack pink 2, plate 1, then home").
TERSE_TEMPLATES: dict[str, tuple[str, ...]] = {
    "take_layers/color": ("a {color} stack", "{color} layers", "any {color} stack"),
    "take_layers/stack": ("{stack}", "the layers of {stack}"),
    "build_cake/legendary": ("a legendary cake on {plate}", "legendary cake at {plate}"),
    "build_cake/any": ("a cake on {plate}", "cake on {plate}"),
    "cherry_on_cake": ("a cherry on the cake at {plate}", "cherry on {plate}"),
    "collect_cherries/count": ("{count} cherries from {support}", "{count} cherries at {support}"),
    "collect_cherries/plain": ("cherries from {support}", "the cherries at {support}"),
    "collect_cherries/nosupport": ("some cherries", "cherries"),
    "collect_cherries/nosupport_count": ("{count} cherries",),
    "fill_basket/count": ("{count} cherries into the basket", "{count} in the basket"),
    "fill_basket/plain": ("the basket", "cherries into the basket"),
    "steal_cake": ("the cake from {opp} to {plate}",),
    "go_to": ("{place}", "to {place}"),
    "return_home": ("home", "back home", "the home zone"),
    "funny_action": ("the funny action", "the disguise"),
    "estimate_score/count": ("a score of {n}",),
    "estimate_score/plain": ("the score", "a score estimate", "the score announcement"),
    "wait": ("a {n} second wait", "{n} seconds of waiting"),
}
# A task that refers back to the previous one of the same robot.
ANAPHORA_TEMPLATES: dict[str, tuple[str, ...]] = {
    "cherry_after_cake": ("put a cherry on it", "top it with a cherry", "add a cherry on top", "put a cherry on that cake",
                          "crown it with a cherry", "finish it with a cherry"),
    "basket_after_collect": ("drop them in the basket", "put them in the basket", "bring them to the basket",
                             "deliver them to our basket", "empty them into the basket"),
    "cake_after_takes": ("turn them into a legendary cake on {plate}", "make a legendary cake of them on {plate}",
                         "stack them into a legendary cake on {plate}"),
    "deliver_after_take": ("put it on {plate}", "put them on {plate}", "place it on {plate}", "bring it to {plate}",
                           "drop it on {plate}", "set it down on {plate}", "take it to {plate}", "deliver it to {plate}",
                           "move it to {plate}", "put it down on {plate}", "bring them over to {plate}",
                           "carry it to {plate}"),
    "anycake_after_takes": ("build a cake on {plate} out of them", "put them down as a cake on {plate}",
                            "use them for a cake on {plate}"),
}
# Words that set the scene but ask for nothing.
CONTEXT_SENTENCES: tuple[str, ...] = (
    "the opponents are patrolling.", "they will contest the stacks.", "watch out, they patrol.",
    "opponents on patrol.", "their robots are aggressive today.", "be careful out there.", "good luck!",
    "the match starts now.", "we have little time.", "they will fight us for the cherries.", "listen up.",
    "this is the plan.", "the opponents are slow today.", "stay away from their robots.",
)
TEAM_SENTENCES: tuple[str, ...] = ("we are the {team} team today.", "{team} team.", "we're {team}.",
                                   "{team} side this match.", "we play {team}.", "our colour is {team}.")
_IRREGULAR = {"go": "goes", "do": "does", "have": "has", "be": "is"}
VERBS_3RD_OK = frozenset("""take grab pick get collect fetch load go bring build make restack assemble put stack create
place drop set deliver carry leave add top finish crown suck gather harvest fill empty deposit dump steal move snatch drive
head navigate travel return come park do perform show wear estimate announce tell predict say give declare wait pause
hold stay sleep stand idle visit roll pass try keep attempt end guess report stop work turn use""".split())


def third_person(vp: str) -> str:
    """"take the stack" -> "takes the stack" (first word only, when it is one of our verbs)."""
    head, _, rest = vp.partition(" ")
    if head not in VERBS_3RD_OK:
        return vp
    if head in _IRREGULAR:
        verb = _IRREGULAR[head]
    elif head.endswith(("s", "sh", "ch", "x", "z")):
        verb = head + "es"
    elif head.endswith("y") and head[-2:-1] not in "aeiou":
        verb = head[:-1] + "ies"
    else:
        verb = head + "s"
    return verb + (" " + rest if rest else "")
