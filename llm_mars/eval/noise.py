"""Seeded typing noise for benchmark commands: one typo in every content word.

A command typed in a hurry: each word of four letters or more that is not a
function word gets exactly one typo — two neighbouring letters swapped, a letter
dropped, a letter doubled, or a letter replaced by a neighbour on the keyboard —
drawn from ``numpy.random.default_rng([seed, NOISE_STAGE_ID, item index])``, so
the same seed always gives the same noisy set. Digits, robot keywords written
with underscores and punctuation are left as they are. ``llm-mars eval --noise
SEED`` grades the noisy form beside the clean one.
"""
from __future__ import annotations

import re

import numpy as np

from ..text.words import KEYBOARD_NEIGHBOURS

NOISE_STAGE_ID = 907
_WORD = re.compile(r"(?<![\w_])[A-Za-z]{4,}(?![\w_])")
_FUNCTION_WORDS = frozenset("""
    that this then them they their there these those with from into onto have when what will your were been
    also just only over some once each both than very much more most such same other about after before
    while until where which would could should must shall here make sure please thanks okay alright
""".split())
def typo(word: str, rng: np.random.Generator) -> str:
    """The word with one typo (never the first letter: people rarely miss it)."""
    i = int(rng.integers(1, len(word)))
    kind = int(rng.integers(0, 4))
    if kind == 0 and i < len(word) - 1:
        return word[:i] + word[i + 1] + word[i] + word[i + 2:]  # swap
    if kind == 1:
        return word[:i] + word[i + 1:]  # drop
    if kind == 2:
        return word[:i] + word[i] + word[i:]  # double
    low = word[i].lower()
    near = KEYBOARD_NEIGHBOURS.get(low, low)
    ch = near[int(rng.integers(0, len(near)))]
    return word[:i] + (ch.upper() if word[i].isupper() else ch) + word[i + 1:]  # a neighbouring key


def noisy(command: str, seed: int, index: int) -> str:
    """The command with one typo in each content word, the same for the same (seed, index)."""
    rng = np.random.default_rng([seed, NOISE_STAGE_ID, index])
    return _WORD.sub(lambda m: m.group(0) if m.group(0).lower() in _FUNCTION_WORDS else typo(m.group(0), rng),
                     command)
