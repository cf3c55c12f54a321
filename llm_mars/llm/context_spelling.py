"""Slips that make another English word, told by the words around them.

The spelling pass leaves an English word as it stands: "back" may be meant, and so may "seal", "tale",
"came" or "brow". But "back samurai", "seal the cake", "tale the pink stack", "a came on plate 2" are
slips of "black", "steal", "take" and "cake": the word is one edit from a word of the orders, and the
words beside it are often seen beside that word and never beside the typed one. Which words go
together is counted over the commands people wrote to train the adapter (``data/train``): a typed
word becomes the order word when its neighbours were seen with the order word at least
``MIN_SEEN`` times, and never with the typed word.

Pure: the counts are read once from the package's data; the same text gives the same result.
"""
from __future__ import annotations

import json
import re
from collections import Counter
from functools import lru_cache
from pathlib import Path

from rapidfuzz.distance import OSA

_TRAIN = Path(__file__).resolve().parent.parent / "data" / "train"
_TOKEN = re.compile(r"[a-z]+|\d+", re.I)
MIN_SEEN = 3  # times the neighbours were seen beside the order word
MIN_WORD_COUNT = 20  # an order word is one the written commands use at least this often


@lru_cache(maxsize=1)
def _counts() -> tuple[Counter[tuple[str, str]], Counter[str]]:
    pairs: Counter[tuple[str, str]] = Counter()
    words: Counter[str] = Counter()
    for path in sorted(_TRAIN.glob("written_*.jsonl")):
        for line in path.read_text(encoding="utf-8").splitlines():
            if not line.strip():
                continue
            tokens = _TOKEN.findall(str(json.loads(line)["command"]).lower())
            words.update(tokens)
            pairs.update(zip(tokens, tokens[1:]))
    return pairs, words


@lru_cache(maxsize=1)
def _order_words(targets: tuple[str, ...]) -> tuple[str, ...]:
    _, words = _counts()
    return tuple(sorted(w for w in targets if len(w) >= 4 and words[w] >= MIN_WORD_COUNT))


def _seen(pairs: Counter[tuple[str, str]], before: str | None, word: str, after: str | None) -> int:
    return (pairs[(before, word)] if before else 0) + (pairs[(word, after)] if after else 0)


def correct_in_context(text: str, targets: tuple[str, ...]) -> tuple[str, list[tuple[str, str]]]:
    """The text with each slip-made English word replaced by the order word its neighbours belong with;
    each change as (before, after). ``targets``: the lexicon's order words."""
    pairs, _ = _counts()
    order_words = _order_words(targets)
    matches = list(_TOKEN.finditer(text))
    low = [m.group(0).lower() for m in matches]
    changes: list[tuple[str, str]] = []
    out, pos = [], 0
    for i, m in enumerate(matches):
        w = low[i]
        best = None
        if len(w) >= 4 and not w.isdigit():  # "one", "for", "the": too short to tell a slip by
            before = low[i - 1] if i > 0 else None
            after = low[i + 1] if i + 1 < len(low) else None
            if _seen(pairs, before, w, after) == 0:
                scored = [(_seen(pairs, before, d, after), d) for d in order_words
                          if (d[0] == w[0] or d[:2] == w[1::-1]) and OSA.distance(w, d, score_cutoff=1) <= 1
                          and d != w + "s" and w != d + "s"]  # a plural said is meant
                scored = [s for s in scored if s[0] >= MIN_SEEN]
                if scored:
                    top = max(s for s, _ in scored)
                    winners = [d for s, d in scored if s == top]
                    best = winners[0] if len(winners) == 1 else None
        if best is not None:
            word = m.group(0)
            new = best.capitalize() if word[:1].isupper() else best
            out.append(text[pos:m.start()] + new)
            changes.append((word, new))
            pos = m.end()
    out.append(text[pos:])
    return "".join(out), changes
