"""An operator's words, as both readers of text need them: the command normaliser (llm/normalize.py)
and the question reader (qa/reading.py).

Word frequencies (wordfreq), spelling correction against a lexicon (edit distances, rapidfuzz), number
words and their values. Pure functions of their arguments; no data files are read here (each reader
loads its own lexicon).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from rapidfuzz.distance import OSA, Indel
from rapidfuzz.process import extract

from .english_zipf import ZIPF_EN

# Zipf frequency (log10 per billion words) from which a word is English as it stands: "wanna" 5.0, "icing"
# 3.5, "goto" 3.1; typos sit below ("neer" 2.1, "legendry" 1.3, "smaurai" 0).
COMMON_ZIPF = 3.0
# Three-letter typos of task words ("hme", "cae", "gra"), when no English word: corrected to task words only.
RARE_ZIPF = 2.5

UNITS = {"zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
         "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13, "fourteen": 14, "fifteen": 15,
         "sixteen": 16, "seventeen": 17, "eighteen": 18, "nineteen": 19}
TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70, "eighty": 80,
        "ninety": 90}
# The number words the training data's paraphrases write ("plate four", "forty points") and the ordinals
# ("our second plate"); the command grammar accepts them where the program has a number.
NUMBER_WORDS: dict[int, str] = {
    0: "zero", 1: "one", 2: "two", 3: "three", 4: "four", 5: "five", 6: "six", 7: "seven", 8: "eight",
    9: "nine", 10: "ten", 11: "eleven", 12: "twelve", 15: "fifteen", 20: "twenty", 30: "thirty",
    40: "forty", 50: "fifty", 60: "sixty", 70: "seventy", 80: "eighty", 90: "ninety",
}
ORDINALS: dict[int, str] = {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth"}
ORDINAL_VALUE: dict[str, int] = {**{w: n for n, w in ORDINALS.items()}, "1st": 1, "2nd": 2, "3rd": 3, "4th": 4, "5th": 5}


@dataclass(frozen=True)
class Lexicon:
    aliases: tuple[tuple[str, str], ...]  # (phrase, replacement), longest phrase first
    targets: tuple[str, ...]  # the words a misspelt word may become
    known: frozenset[str]  # words never corrected (the targets, the keep list), beside common English
    task_words: tuple[str, ...] = ()  # the words a three-letter slip may become (the task words of 4+ letters)
    # Frequencies from which a word counts as English as it stands (3 letters; 4 and more): a lexicon for
    # typed orders sets them higher, where a slip that makes a rare word ("hoe", "garb") is still a slip.
    rare_zipf: float = RARE_ZIPF
    common_zipf: float = COMMON_ZIPF
    # Ties between equally close targets broken by the typing slip (a neighbouring key, a word cut short).
    typing_ties: bool = False
    # How often people wrote each target (word, count): of two equally close targets the one written far
    # more often is the likelier meant ("plats" is "plate", "balck" "black", "baset" "basket").
    counts: tuple[tuple[str, int], ...] = ()


@lru_cache(maxsize=8192)
def zipf_frequency(word: str, lang: str = "en") -> float:
    """wordfreq's frequency of a word (log10 per billion words + 9). The most frequent English words are
    held in ``english_zipf``; wordfreq is imported for any other word, as its tables are slow to load."""
    if lang == "en" and word in ZIPF_EN:
        return ZIPF_EN[word]
    from wordfreq import zipf_frequency as zipf

    return zipf(word, lang)


# Before a number, a word is one of these, even when the typo made it English ("plat 3", "plage 2", "walt 5").
_BEFORE_A_NUMBER = ("plate", "plates", "stack", "stacks", "waypoint", "wait", "announce", "estimate")


_DRAWN_OUT = re.compile(r"(.)\1{2,}")


def correct_word(word: str, lex: Lexicon, before_number: bool = False) -> str | None:
    """The lexicon word a misspelt word stands for, or None (known, too short, none close, or a tie).
    ``before_number``: the word stands before a number, where only the words that name one are candidates."""
    low = word.lower()
    if _DRAWN_OUT.search(low):
        # "samuraiiii", "goooo": a letter held down; the word with it once, or twice, when that is a word
        for held in (_DRAWN_OUT.sub(r"\1", low), _DRAWN_OUT.sub(r"\1\1", low)):
            if held in lex.known:
                return held
        low = _DRAWN_OUT.sub(r"\1\1", low)
    if before_number and low not in _BEFORE_A_NUMBER and len(low) >= 3:
        found = extract(low, _BEFORE_A_NUMBER, scorer=OSA.distance, score_cutoff=1, limit=None)
        found = [w for w, _, _ in found if w[0] == low[0]]
        if len(found) == 1:
            return found[0]
        if not found and lex.typing_ties and low not in lex.known and zipf_frequency(low, "en") < lex.common_zipf:
            # Two slips in a word before a number ("stka 4": "stak" typed in a hurry, "plta 5") name it too,
            # when only one of the words that take a number is that close.
            far = extract(low, _BEFORE_A_NUMBER, scorer=OSA.distance, score_cutoff=2, limit=None)
            far = [w for w, _, _ in far if w[0] == low[0] and w[-1] != "s"]
            if len(far) == 1:
                return far[0]
    if low in lex.known or len(low) < 3:
        return None
    if len(low) == 3:
        targets: tuple[str, ...] | list[str] = lex.task_words
        limit, common = 1, lex.rare_zipf
    else:
        targets, limit, common = lex.targets, (1 if len(low) <= 5 else 2), lex.common_zipf
    found = extract(low, targets, scorer=OSA.distance, score_cutoff=limit, limit=None)
    # A typo rarely hits the first letter (or it swaps the first two): "your" is not "four", nor "wear"
    # "near". Two candidates equally close: the word is left as it is.
    found = [(w, d) for w, d, _ in found if w[0] == low[0] or (w[:2] == low[1::-1])]
    # An English word is no typo ("your", "hat"): asked last, as the frequency table is slow to load.
    if not found or zipf_frequency(low, "en") >= common:
        return None
    best = min(d for _, d in found)
    winners = sorted({w for w, d in found if d == best})
    if len(winners) > 1 and lex.typing_ties:
        # A shorthand and the word it stands for are one candidate ("blck": "blk" is "black").
        alias = _alias_map(lex.aliases)
        winners = sorted({alias[w].lower() if alias.get(w, "").lower() in winners else w for w in winners})
    if len(winners) > 1 and lex.typing_ties:
        # One slip of a finger (a letter dropped, doubled, a neighbouring key, two letters swapped) makes
        # the typed word from some targets and not others: "wich" is "which" (h dropped), not "with".
        slipped = [w for w in winners if one_slip(low, w)]
        winners = slipped or winners
    if len(winners) > 1 and lex.counts:
        winners = _most_written(winners, _count_map(lex.counts))
    if len(winners) > 1:
        # A letter dropped or doubled is a likelier typo than one replaced: "stak" is "stack", not "stay".
        indel = {w: Indel.distance(low, w) for w in winners}
        winners = [w for w in winners if indel[w] == min(indel.values())]
    if len(winners) > 1 and lex.typing_ties:
        # A letter replaced by its neighbour on the keyboard ("pimk" is "pink", not "pick"); then the word
        # it begins like for longest ("baske" is "basket", not "base").
        keyed = [w for w in winners if _neighbour_slip(low, w)]
        winners = keyed or winners
        prefix = {w: _common_prefix(low, w) for w in winners}
        winners = [w for w in winners if prefix[w] == max(prefix.values())]
    return winners[0] if len(winners) == 1 else None


# A target wins a tie on how often it was written when it was written this many times more than any other.
WRITTEN_RATIO = 3


def _most_written(winners: list[str], counts: dict[str, int]) -> list[str]:
    ranked = sorted(winners, key=lambda w: -counts.get(w, 0))
    top, rest = counts.get(ranked[0], 0), counts.get(ranked[1], 0)
    return ranked[:1] if top >= WRITTEN_RATIO * max(rest, 1) else winners


@lru_cache(maxsize=8)
def _count_map(counts: tuple[tuple[str, int], ...]) -> dict[str, int]:
    return dict(counts)


@lru_cache(maxsize=8)
def _alias_map(aliases: tuple[tuple[str, str], ...]) -> dict[str, str]:
    return dict(aliases)


KEYBOARD_ROWS = ("qwertyuiop", "asdfghjkl", "zxcvbnm")


def _keyboard_neighbours() -> dict[str, str]:
    out: dict[str, str] = {}
    for row_i, row in enumerate(KEYBOARD_ROWS):
        for col, ch in enumerate(row):
            near = [row[j] for j in (col - 1, col + 1) if 0 <= j < len(row)]
            for other in (row_i - 1, row_i + 1):
                if 0 <= other < len(KEYBOARD_ROWS):
                    near += [KEYBOARD_ROWS[other][j] for j in (col - 1, col, col + 1)
                             if 0 <= j < len(KEYBOARD_ROWS[other])]
            out[ch] = "".join(near)
    return out


KEYBOARD_NEIGHBOURS: dict[str, str] = _keyboard_neighbours()  # a letter -> the keys around it (QWERTY)


def _neighbour_slip(typed: str, word: str) -> bool:
    """Whether ``typed`` is ``word`` with one letter replaced by a key next to it."""
    if len(typed) != len(word):
        return False
    diff = [(a, b) for a, b in zip(typed, word) if a != b]
    return len(diff) == 1 and diff[0][0] in KEYBOARD_NEIGHBOURS.get(diff[0][1], "")


def one_slip(typed: str, word: str) -> bool:
    """Whether ``typed`` is ``word`` with one slip of a finger: a letter dropped or doubled, two neighbouring
    letters swapped, or a letter replaced by a key next to it."""
    if len(typed) == len(word) - 1:
        return any(word[:i] + word[i + 1:] == typed for i in range(len(word)))
    if len(typed) == len(word) + 1:
        return any(typed[:i] + typed[i + 1:] == word and typed[i] in (typed[i - 1:i] + typed[i + 1:i + 2])
                   for i in range(len(typed)))
    if len(typed) != len(word):
        return False
    diff = [i for i, (a, b) in enumerate(zip(typed, word)) if a != b]
    if len(diff) == 2 and diff[1] == diff[0] + 1:
        i = diff[0]
        return typed[i] == word[i + 1] and typed[i + 1] == word[i]
    return _neighbour_slip(typed, word)


def _common_prefix(a: str, b: str) -> int:
    n = 0
    for x, y in zip(a, b):
        if x != y:
            break
        n += 1
    return n


# A count as operators write it: digits or one number word ("5", "five", "twenty").
COUNT = rf"(?:\d+|{'|'.join(sorted([*UNITS, *TENS], key=len, reverse=True))})"


def count_text(said: str) -> str | None:
    """A COUNT as the program writes it: "5" -> "5", "five" -> "5"; None for anything else."""
    if said.isdigit():
        return said
    value = number_value(said)
    return None if value is None else str(value)


def number_value(words: str) -> int | None:
    """"four" -> 4, "forty two"/"forty-two" -> 42; None for anything else."""
    parts = re.split(r"[ -]+", words.strip().lower())
    if len(parts) == 1:
        return UNITS.get(parts[0], TENS.get(parts[0]))
    if len(parts) == 2 and parts[0] in TENS and 0 < UNITS.get(parts[1], 0) < 10:
        return TENS[parts[0]] + UNITS[parts[1]]
    return None
