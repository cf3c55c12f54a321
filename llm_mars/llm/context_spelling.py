"""Slips that make another English word, told by the words around them.

The spelling pass leaves an English word as it stands: "back" may be meant, and so may "seal", "tale",
"came" or "brow". But "back samurai", "seal the cake", "tale the pink stack", "a came on plate 2" are
slips of "black", "steal", "take" and "cake": the word is one edit from a word of the orders, and the
words beside it are often seen beside that word and never beside the typed one. Which words go
together is counted over the commands people wrote to train the adapter (``data/train``): a typed
word becomes the order word when its neighbours were seen with the order word at least
``MIN_SEEN`` times, and never with the typed word. The same reading settles what the word-by-word pass
left: a word equally close to two order words, a three-letter slip that nobody writes ("pik stack",
"tae the", "wit 5"; "for" and "one" are written, so they stand), and a word two slips from an order word
("billd", itself short for "build"), which must be no English word and win by a clear margin.

Pure: the counts are read once from the package's data; the same text gives the same result.
"""
from __future__ import annotations

import json
import re
from collections import Counter
from functools import lru_cache
from pathlib import Path

from rapidfuzz.distance import OSA

from ..text.words import TENS, UNITS, one_slip, zipf_frequency

_TRAIN = Path(__file__).resolve().parent.parent / "data" / "train"
_TOKEN = re.compile(r"[a-z]+|\d+", re.I)
MIN_SEEN = 3  # times the neighbours were seen beside the order word
MIN_WORD_COUNT = 20  # an order word is one the written commands use at least this often
TWO_SLIP_ZIPF = 2.0  # a word rarer than this in English may be two slips from an order word
COMMON_ZIPF = 5.5  # "there", "then", "free": words this common are meant as typed, but after ...
_NUMBERED = frozenset({"plate", "plates", "stack", "stacks", "waypoint", "waypoints", "wp"})  # ... these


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
            classed = [_neighbour(t) for t in tokens]
            pairs.update(zip(classed, classed[1:]))
    return pairs, words


_NUMBER = "<number>"


def _neighbour(token: str) -> str:
    """A token as a neighbour: every number is one ("80 points", "eighty points" and "5 points" go together)."""
    return _NUMBER if token.isdigit() or token in UNITS or token in TENS else token


def written_counts(words: tuple[str, ...]) -> tuple[tuple[str, int], ...]:
    """How often the written commands use each of ``words`` (those they use), for the spelling pass's ties."""
    _, counts = _counts()
    return tuple((w, counts[w]) for w in words if counts[w])


@lru_cache(maxsize=1)
def _order_words(targets: tuple[str, ...]) -> tuple[str, ...]:
    _, words = _counts()
    return tuple(sorted(w for w in targets if len(w) >= 4 and words[w] >= MIN_WORD_COUNT))


def _seen(pairs: Counter[tuple[str, str]], before: str | None, word: str, after: str | None) -> int:
    word = _neighbour(word)
    return (pairs[(before, word)] if before else 0) + (pairs[(word, after)] if after else 0)


@lru_cache(maxsize=1)
def _written_words() -> tuple[str, ...]:
    """The words the written commands use more than by chance (at least ``MIN_SEEN`` times)."""
    _, words = _counts()
    return tuple(sorted(w for w, n in words.items() if n >= MIN_SEEN and w.isalpha()))


def _best_supported(pairs: Counter[tuple[str, str]], before: str | None, after: str | None,
                    candidates: list[str], margin: int, typed_is_written: bool = False) -> str | None:
    """The candidate the neighbours were seen beside most (at least ``MIN_SEEN`` times, and ``margin`` times
    as often as the next), or None.

    A word seen beside both neighbours beats one seen beside one of them, however often: "one of they
    cakes" is "of their cakes", though "of them" was written more often than "of their". A word people
    write ("there", "they") is replaced only by one seen often beside each of its neighbours; nor is a
    number word taken on one side ("stay put there" is no "put 3"), as every number counts as one."""
    def each_side(d: str, least: int) -> bool:
        n = _neighbour(d)
        return (before is None or pairs[(before, n)] >= least) and (after is None or pairs[(n, after)] >= least)

    both = [d for d in candidates if before and after and each_side(d, 1)]
    strict = [d for d in candidates if each_side(d, MIN_SEEN)]
    pool = [d for d in (both or candidates)
            if (not typed_is_written and _neighbour(d) != _NUMBER) or d in strict]
    scored = sorted(((_seen(pairs, before, d, after), d) for d in pool), reverse=True)
    if not scored or scored[0][0] < MIN_SEEN:
        return None
    if len(scored) > 1 and (scored[0][0] == scored[1][0] or scored[0][0] < margin * scored[1][0]):
        return None
    return scored[0][1]


# "brown than yellow", "and than back home": "then", but for a comparison ("more than", "later than").
_THAN = re.compile(r"\b(?P<prev>\w+)(?P<gap>[\s,]+)(?P<than>than)\b", re.I)
_COMPARING = re.compile(r"(?:more|less|rather|other|fewer|\w{2,}er)$", re.I)


def _then_for_than(text: str, changes: list[tuple[str, str]]) -> str:
    def sub(m: re.Match[str]) -> str:
        if _COMPARING.fullmatch(m.group("prev")):
            return m.group(0)
        new = "Then" if m.group("than")[0].isupper() else "then"
        changes.append((m.group("than"), new))
        return m.group("prev") + m.group("gap") + new

    return _THAN.sub(sub, text)


def correct_in_context(text: str, targets: tuple[str, ...]) -> tuple[str, list[tuple[str, str]]]:
    """The text with each slip the spelling pass left (an English word, a word equally close to two order
    words, a three-letter slip) replaced by the order word its neighbours belong with; each change as
    (before, after). ``targets``: the lexicon's order words."""
    pairs, words = _counts()
    order_words = _order_words(targets)
    matches = list(_TOKEN.finditer(text))
    low = [m.group(0).lower() for m in matches]
    near_by = [_neighbour(w) for w in low]
    changes: list[tuple[str, str]] = []
    out, pos = [], 0
    for i, m in enumerate(matches):
        w = low[i]
        best = None
        # A three-letter word only when the writers never use it: "for", "one", "let" are meant as typed,
        # while "pik stack", "tae the" and "wit 5" are slips ("one after another" must not become "once").
        if _neighbour(w) != _NUMBER and (len(w) >= 4 or (len(w) == 3 and words[w] < MIN_SEEN)):
            before = near_by[i - 1] if i > 0 else None
            after = near_by[i + 1] if i + 1 < len(low) else None
            if _seen(pairs, before, w, after) == 0:
                # An English word stands for an order word only by one slip of a finger ("seal" steal,
                # "came" cake, "back" black), not by any letter changed ("care" is no "cake", "wall" no "will").
                english = words[w] >= MIN_SEEN or zipf_frequency(w) >= TWO_SLIP_ZIPF
                near = [d for d in order_words
                        if (d[0] == w[0] or d[:2] == w[1::-1]) and OSA.distance(w, d, score_cutoff=1) <= 1
                        and d != w + "s" and w != d + "s"  # a plural said is meant
                        and (not english or one_slip(w, d))
                        # A word of the commonest English is a number only after what takes one ("plate
                        # there" may be "plate three"; not "the yellow one there", "the stack up there").
                        and not (_neighbour(d) == _NUMBER and zipf_frequency(w) >= COMMON_ZIPF
                                 and before not in _NUMBERED)]
                best = _best_supported(pairs, before, after, near, margin=1, typed_is_written=words[w] >= MIN_SEEN)
                # Two slips in one word ("billd" for "bild", itself short for "build"; "yeloe", "bastk"):
                # only in a word nobody writes and no English one, and by a clear margin.
                if best is None and len(w) >= 4 and words[w] < MIN_SEEN and zipf_frequency(w) < TWO_SLIP_ZIPF:
                    far = [d for d in order_words if d[0] == w[0] and _neighbour(d) != _NUMBER
                           and OSA.distance(w, d, score_cutoff=2) == 2]
                    # Words people write that are one slip away compete: "anything is fien" is "fine",
                    # which the neighbours know, not "five"; such a win leaves the word as typed.
                    rivals = [d for d in _written_words() if d[0] == w[0] and d not in order_words
                              and OSA.distance(w, d, score_cutoff=1) <= 1]
                    best = _best_supported(pairs, before, after, far + rivals, margin=3) if far else None
                    best = best if best in far else None
        if best is not None:
            word = m.group(0)
            new = best.capitalize() if word[:1].isupper() else best
            out.append(text[pos:m.start()] + new)
            changes.append((word, new))
            pos = m.end()
    out.append(text[pos:])
    return _then_for_than("".join(out), changes), changes
