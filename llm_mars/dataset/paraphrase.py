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

NUMBER_WORDS: dict[int, str] = {
    0: "zero", 1: "one", 2: "two", 3: "three", 4: "four", 5: "five", 6: "six", 7: "seven", 8: "eight",
    9: "nine", 10: "ten", 11: "eleven", 12: "twelve", 15: "fifteen", 20: "twenty", 30: "thirty",
    40: "forty", 50: "fifty", 60: "sixty", 70: "seventy", 80: "eighty", 90: "ninety",
}
ORDINALS: dict[int, str] = {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth"}

ROBOT_NAMES: dict[str, tuple[str, ...]] = {
    "black_samurai": ("black samurai", "the black samurai", "samurai", "the samurai", "bs", "black",
                      "the black robot", "black_samurai", "Black Samurai", "BS"),
    "orange_shogun": ("orange shogun", "the orange shogun", "shogun", "the shogun", "os", "orange",
                      "the orange robot", "orange_shogun", "Orange Shogun", "OS"),
    "any": ("someone", "one of the robots", "either robot", "any robot", "whichever robot is free",
            "somebody", "one robot", "a robot"),
    "both": ("both robots", "both", "the two robots", "everyone", "all robots", "each robot",
             "both of you", "the team"),
}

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
        "crown the cake on {plate} with a cherry", "add the cherry on top at {plate}",
    ),
    "collect_cherries/count": (
        "collect {count} cherries from {support}", "take {count} cherries from {support}",
        "get {count} cherries from {support}", "grab {count} cherries at {support}",
        "pick up {count} cherries from {support}", "suck up {count} cherries at {support}",
        "load {count} cherries from {support}", "gather {count} cherries from {support}",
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
        "put all cherries into the basket", "bring the cherries to the basket",
    ),
    "steal_cake": (
        "steal the cake from {opp} and put it on {plate}", "take the cake from {opp} to {plate}",
        "move the cake from {opp} to {plate}", "grab the cake on {opp} and bring it to {plate}",
        "steal a cake from {opp}, place it on {plate}", "steal the cake on {opp} and move it to {plate}",
        "bring the cake from {opp} over to {plate}", "snatch the cake from {opp} and put it on {plate}",
        "steal from {opp} to {plate}",
    ),
    "go_to": (
        "go to {place}", "drive to {place}", "move to {place}", "head to {place}", "navigate to {place}",
        "go over to {place}", "travel to {place}", "get to {place}", "drive over to {place}", "make your way to {place}",
    ),
    "return_home": (
        "return home", "go home", "go back home", "come back to the home zone", "return to base",
        "get back to the start zone", "park in the home zone", "drive home", "head back home",
        "finish in the end zone", "go back to base", "return to the home area",
    ),
    "funny_action": (
        "do the funny action", "put on the disguise", "perform the funny action", "do something funny",
        "wear the costume", "do the end of match disguise", "show the funny move", "make the funny action",
        "do the disguise", "put the costume on",
    ),
    "estimate_score/count": (
        "announce a score of {n}", "announce {n} points", "estimate the score as {n}", "say the score is {n}",
        "announce an estimate of {n} points", "declare {n} points",
    ),
    "estimate_score/plain": (
        "estimate the score", "announce the score", "estimate our score", "tell the score estimate",
        "predict the score", "say the score", "announce the estimated score", "give a score estimate",
    ),
    "wait": (
        "wait {n} seconds", "wait for {n} s", "pause for {n} seconds", "hold on for {n} seconds",
        "stay put for {n} seconds", "sleep {n} seconds", "stand still for {n} seconds",
        "do nothing for {n} seconds", "wait {n} sec", "idle for {n} seconds",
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

    def pick(self, key: str, options: tuple[str, ...]) -> tuple[str, str]:
        train, test = family_split(key, len(options), self.seed)
        pool = test if (self.split == "test" and test) else train
        i = int(pool[int(self.rng.integers(len(pool)))])
        return options[i], f"{key}#{i}"

    def choice(self, options: tuple[str, ...]) -> str:
        return options[int(self.rng.integers(len(options)))]

    # values --------------------------------------------------------------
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
        u = self.rng.random()
        if u < 0.12 and n in ORDINALS:
            return f"the {ORDINALS[n]} {color} stack"
        return self.choice(("stack {c} {n}", "the {c} stack {n}", "{c} stack {n}", "{c} stack number {n}",
                            "stack_{c}_{n}", "{c} {n}", "the {c} stack #{n}")).format(c=color, n=self.number(n))

    def support(self, name: str) -> str:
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
