"""Is a text English? And who is it addressed to? Shared by the command check and the question reader.

A word is of another language when wordfreq finds it far more frequent there than in English
("combien", "viele", "cerises"); only words outside the caller's known words are looked up, so an
English text usually loads no frequency table at all.
"""
from __future__ import annotations

import re
from typing import Iterable

from .words import zipf_frequency

OTHER_LANGUAGES: tuple[str, ...] = ("fr", "es", "de", "it", "pt", "nl")
FOREIGN_MARGIN_ZIPF = 1.5  # how much more frequent elsewhere (log10) makes a word foreign
OTHER_SCRIPT = re.compile(r"[^\x00-\x7f\u2018\u2019\u201c\u201d\u2013\u2014\u00b0\u00e9\u00e8]")
_WORDS = re.compile(r"[a-zà-ÿ'-]+")


def foreign_word(word: str) -> bool:
    """A word of another language: far more frequent in one of OTHER_LANGUAGES than in English.
    Not one of one or two letters ("y/n", "w/"), nor one common in English too ("door", "plus")."""
    if len(word) < 3:
        return False
    en = zipf_frequency(word, "en")
    other = max(zipf_frequency(word, lang) for lang in OTHER_LANGUAGES)
    return en < 3.5 and other >= 3.0 and other - en >= FOREIGN_MARGIN_ZIPF


def not_english(text: str, known: Iterable[str] = ()) -> str | None:
    """Why the text is not English (None: it may be): another script, or mostly words of another language."""
    if len(OTHER_SCRIPT.findall(text)) > max(2, len(text) // 10):
        return "it is not in English (another script)"
    known = frozenset(known)
    words = _WORDS.findall(text.lower())
    unknown = [w for w in words if w not in known and len(w) >= 3]
    # Too few unknown words to be another language: no table (a second to load) is needed.
    if len(unknown) < max(2, len(words) / 3):
        return None
    foreign = sum(1 for w in unknown if foreign_word(w))
    # Names and field words are the same in any language: what counts is the share of the other words.
    if foreign >= 2 and foreign >= len(unknown) / 2:
        return "it is not in English"
    return None
