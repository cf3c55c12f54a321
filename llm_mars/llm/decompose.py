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

_ROBOT_WORDS: tuple[tuple[str, str], ...] = (
    ("black_samurai", r"black[ _]samurai|samurai|bs|black"),
    ("orange_shogun", r"orange[ _]shogun|shogun|os|orange"),
)
_ROBOT = re.compile(r"\b(" + "|".join(p for _, p in _ROBOT_WORDS) + r")\b", re.I)
_SAY = {"black_samurai": "Black Samurai", "orange_shogun": "Orange Shogun"}
# Words that give a part to someone other than "the robot we were talking about".
_ANYONE = re.compile(r"\b(either|any|anyone|whichever|whoever|anybody|someone|somebody|a robot|one of the|both|everyone|"
                     r"everybody|each|all robots|robots|one robot|team)\b", re.I)
_PRONOUN_START = re.compile(r"^(?:(?:next|then|and then|later|after that|afterwards|and|also)[ ,]+)?"
                            r"(?:it|he|she)\b", re.I)
_SCENE = re.compile(r"^(we\b|we're|they\b|their\b|the opponents?\b|opponents?\b|the other team|watch out|"
                    r"be careful|good luck|listen|this is the plan|the match|stay away|(green|blue)\b|"
                    r"our colou?r)", re.I)
_STEAL = re.compile(r"\bsteal|\bsnatch|\bmove their|\btake their", re.I)
_POLITE = re.compile(r"^(?:thanks|thank you|please|asap|quickly|ok|okay|go|now)"
                     r"(?:[ ,!]+(?:thanks|thank you|please|asap|quickly|now))*$", re.I)
_SENTENCE_END = re.compile(r"(?<=[.;!?])\s+")
# A question asked in passing ("How are we doing? Anyway, Samurai, go home.") is no order; a request put as a
# question ("Can you build a cake on plate 2?") is one.
_QUESTION = re.compile(r"^(?:uh+|um+|so|ok(?:ay)?|hey|btw|and)?[, ]*(?:how|what|what's|whats|where|why|when|who|"
                       r"which|are|is|isn't|did|do|does|have|has|hows|how's|were|was|any news)\b", re.I)
_REQUEST = re.compile(r"\b(?:can|could|would|will)\s+(?:you|u)\b", re.I)
_ASIDE = re.compile(r"^(?:never ?mind|nvm|doesn'?t matter|does not matter|no matter|anyway|whatever|forget it|"
                    r"dont answer that|don't answer that)\b", re.I)


def _aside(body: str) -> bool:
    """A sentence that gives no order: a question in passing, or "never mind", "anyway"."""
    from .generate import DOMAIN_WORDS
    from .program import tokenize_words

    if _REQUEST.search(body):
        return False
    if _QUESTION.match(body) and (body.rstrip().endswith("?") or not _ROBOT.search(body)):
        return True
    return bool(_ASIDE.match(body)) and not any(w in DOMAIN_WORDS for w in tokenize_words(body))


def _last_robot(text: str) -> str | None:
    """The robot named last in a text (the subject of its last clause, usually)."""
    found = None
    for m in _ROBOT.finditer(text):
        word = m.group(1).lower()
        found = next(robot for robot, pattern in _ROBOT_WORDS if re.fullmatch(pattern, word))
    return found


def _sets_the_scene(body: str) -> bool:
    return bool(_SCENE.match(body)) and not _ROBOT.search(body) and not _STEAL.search(body)


def split_command(command: str) -> list[str]:
    """The parts of a command, each a sentence the model can read alone (see module doc).

    A command of one sentence is one part, unchanged."""
    sentences = [s.strip() for s in _SENTENCE_END.split(command.strip()) if s.strip()]
    parts: list[str] = []
    scene = ""
    asides = 0
    for sentence in sentences:
        body = sentence.rstrip(".;!? ")
        if not body:
            continue
        if _aside(body) and len(sentences) > 1:
            asides += 1
            continue
        if _sets_the_scene(body):
            scene += sentence.rstrip(";") + (" " if sentence[-1] in ".!?" else ". ")
            continue
        if parts and (_POLITE.match(body) or len(body.split()) < 2):
            parts[-1] = f"{parts[-1][:-1]}, {body}."
            continue
        unnamed = not _ROBOT.search(body) and not _ANYONE.search(body)
        if parts and (unnamed or _PRONOUN_START.match(body)):
            robot = _last_robot(parts[-1])
            if robot is not None:
                body = f"{_SAY[robot]}, {body[0].lower()}{body[1:]}"
        parts.append(scene + body + ".")
        scene = ""
    if len(parts) <= 1:
        return [scene + parts[0] if parts else command.strip()] if asides else [command.strip()]
    if scene:  # the scene was set last ("..., good luck!"): it belongs to the last part
        parts[-1] = f"{parts[-1]} {scene.strip()}"
    return parts
