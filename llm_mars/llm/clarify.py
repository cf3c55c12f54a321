"""One short question back, when a command holds something the model cannot read.

The model reads words it was built from; the normaliser maps misspellings and
operator words onto them. What is left can be asked about instead of guessed:

- a word that is neither the model's nor common English ("Samurai, grab the
  glorbs") after normalisation: "I don't know 'glorbs': what do you mean?";
- a plate, stack or waypoint number the field does not have ("plate 7").

The answer replaces the word (or the number), and the command is read again
(``apply_answer``); "go on" / "yes" keeps the best guess. A low token
probability alone was measured not to tell right programs from wrong ones, so
it does not make the model ask. ``llm-mars generate`` and ``chat`` ask;
``--no-clarify`` and evaluation take the best guess.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from ..text.words import COMMON_ZIPF, zipf_frequency
from .normalize import normalize_command
from .program import N_PLATES, N_STACKS, N_WAYPOINTS, tokenize_words

_KEEP_GUESS = re.compile(r"^\s*(?:yes|y|yeah|yep|ok|okay|go on|go ahead|fine|whatever|never mind|nvm|skip)\s*[.!]*\s*$",
                         re.I)
_LIMITS = {"plate": N_PLATES, "plates": N_PLATES, "stack": N_STACKS, "waypoint": N_WAYPOINTS, "wp": N_WAYPOINTS}
_OUT_OF_RANGE = re.compile(r"\b(plates?|stack|waypoint|wp)\s+(\d+)\b", re.I)


@dataclass(frozen=True)
class Clarification:
    question: str
    said: str  # what the question is about, as the command said it
    kind: str  # unknown_word | no_such_place


def clarification(command: str, team: str, vocabulary: set[str] | frozenset[str]) -> Clarification | None:
    """The question to ask about a command before reading it, or None when there is nothing to ask."""
    from .decompose import split_command

    text = " ".join(split_command(normalize_command(command, team).text))  # questions in passing left out
    for m in _OUT_OF_RANGE.finditer(text):
        kind, n = m.group(1).lower(), int(m.group(2))
        if not 1 <= n <= _LIMITS[kind]:
            what = kind.rstrip("s")
            return Clarification(f"There is no {what} {n} (they are numbered 1 to {_LIMITS[kind]}): which {what} "
                                 f"do you mean?", m.group(0), "no_such_place")
    for word in tokenize_words(text):
        if (word.isalpha() and len(word) >= 4 and word not in vocabulary
                and zipf_frequency(word, "en") < COMMON_ZIPF):
            return Clarification(f"I don't know the word '{word}': what do you mean by it?", word, "unknown_word")
    return None


def apply_answer(command: str, asked: Clarification, answer: str) -> str | None:
    """The command with the answer in place of what was asked about; None keeps the command as it is."""
    answer = answer.strip()
    if not answer or _KEEP_GUESS.match(answer):
        return None
    if asked.kind == "no_such_place":
        kind = asked.said.split()[0]
        number = re.search(r"\d+", answer)
        replacement = f"{kind} {number.group(0)}" if number else answer
        pattern = re.compile(re.escape(asked.said), re.I)
        replaced = pattern.sub(replacement, command, count=1)
        return replaced if replaced != command else normalize_command(command).text.replace(asked.said, replacement, 1)
    pattern = re.compile(rf"\b{re.escape(asked.said)}\b", re.I)
    if pattern.search(command):
        return pattern.sub(answer, command, count=1)
    # The word was the normaliser's: ask on its text.
    return pattern.sub(answer, normalize_command(command).text, count=1)
