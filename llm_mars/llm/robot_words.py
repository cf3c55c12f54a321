"""How an operator names our robots, as pieces of regular expressions: one table, every piece built from it.

A robot is said by its full name ("Black Samurai"), its name alone ("samurai") or its initials ("bs");
decompose.py also hears its colour alone ("the black one") and "the black robot". The language passes
(references.py, corrections.py, decompose.py, clause_context.py) build their patterns from these, so a
robot named one more way is added here once. The pieces are uncompiled and ungrouped unless said: each
pass puts them in its own pattern, with its own flags (all of them read case-insensitively).
"""
from __future__ import annotations

# (robot, colour, name, initials)
_WORDS: tuple[tuple[str, str, str, str], ...] = (
    ("black_samurai", "black", "samurai", "bs"),
    ("orange_shogun", "orange", "shogun", "os"),
)

ROBOTS: tuple[str, ...] = tuple(robot for robot, _, _, _ in _WORDS)
# The name said in full, as a command is written to the model: "Black Samurai".
FULL_NAME: dict[str, str] = {robot: f"{colour.title()} {name.title()}" for robot, colour, name, _ in _WORDS}

# Each robot by name, with or without its colour: "black samurai", "samurai".
NAMED: tuple[str, ...] = tuple(rf"(?:{colour}\s+)?{name}" for _, colour, name, _ in _WORDS)
NAMES = "|".join(name for _, _, name, _ in _WORDS)  # the names alone: samurai|shogun
INITIALS = "|".join(initials for _, _, _, initials in _WORDS)  # bs|os
# "samurai's", "samurais": a name alone as the owner of something.
NAMES_POSSESSIVE = "|".join(rf"{name}'?s" for _, _, name, _ in _WORDS)

# Each robot by name (colour optional) or initials, in ROBOTS' order: "(?:black\s+)?samurai|bs".
NAME_OR_INITIALS: tuple[str, ...] = tuple(rf"(?:{colour}\s+)?{name}|{initials}" for _, colour, name, initials in _WORDS)

# THE robot-name alternation: either robot by name (colour optional) or initials.
ROBOT_ALTERNATION = "|".join(NAMED) + "|" + INITIALS  # (?:black\s+)?samurai|(?:orange\s+)?shogun|bs|os
ROBOT = f"(?:{ROBOT_ALTERNATION})"


def robot_words(robot: str) -> str:
    """Every way decompose.py hears one robot named, its colour alone included: black[ _]samurai|samurai|bs|black.

    The colour and name may be joined by an underscore, as the robot's id is written."""
    _, colour, name, initials = next(w for w in _WORDS if w[0] == robot)
    return rf"{colour}[ _]{name}|{name}|{initials}|{colour}"


# A robot said as the subject of a clause, its id's underscore and "the black robot" included.
ROBOT_SAID = ("(?:" + "|".join(rf"{colour}[ _]{name}" for _, colour, name, _ in _WORDS) + f"|{NAMES}|{INITIALS}|"
              + "|".join(f"the {colour} robot" for _, colour, _, _ in _WORDS) + ")")
