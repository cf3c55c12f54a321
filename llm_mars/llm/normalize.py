"""Operator words -> the words the model knows, before it reads a command.

The model's tokenizer is word-level: a word it was not built from is ``<unk>``,
and its meaning is lost ("smaurai", "sponge at the bottom", "goto"). The
normaliser rewrites a command in three passes, each recorded as an ``Edit``:

1. aliases (``data/lexicon.json``, kept as data beside ``field.json``): whole
   phrases an operator uses for a field name ("the middle of the table" ->
   "center", "icing" -> "pink", "the dispenser on our side" -> "support_blue");
2. spelling: a word of four letters or more that is neither a lexicon word nor
   a common English one (wordfreq's frequency table: "your" and "seal" are
   words, "smaurai" and "legendry" are not) becomes the one lexicon word within
   a small edit distance (optimal string alignment, so a swap of two letters is
   one edit; one edit up to six letters, two beyond) that keeps its first
   letter; of two equally close candidates, the one a single slip of a finger
   makes the typed word from wins, then the one people wrote far more often
   (counted over the written training commands), else the word is left alone
   for the context pass (``context_spelling``: its neighbours decide, also for
   three-letter slips and words two slips away); digits are never touched;
3. numbers: a number said in words next to what it counts or names ("plate
   four", "plates one and three", "forty two points") becomes digits, as the
   program writes them; "one" in "the other one", "one by one" stays a word.

Self-corrections are applied before the numbers (``corrections.py``); after them, orders said another
way or in few words are said as the model reads them (``phrasing.py``, ``short_orders.py``), places are named (``places.py``; the corrections
are read again, for a value that was a place named by a landmark), a cake order said once for both robots
with a plate each is said once a robot (``each_orders.py``), cherry collections said in shared or clipped
words are said out one by one (``collect_orders.py``) and references resolved (``references.py``).

It is a pure function of the text and the team: the same command always reads
the same, live and in evaluation.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Callable

from rapidfuzz.distance import OSA

from ..text.words import TENS, UNITS, Lexicon, correct_word, number_value, zipf_frequency
from .context_spelling import correct_in_context, written_counts
from .corrections import resolve_corrections
from .edits import recorded
from .phrasing import chat_shorthand, compass_typed, read_plainly
from .places import name_waypoints, resolve_places
from .program import COLORS
from .references import resolve_references
from .collect_orders import read_collect_orders
from .each_orders import read_each_orders
from .decompose import robots_named
from .robot_words import ROBOT, ROBOT_ALTERNATION

_DATA = Path(__file__).resolve().parent.parent / "data" / "lexicon.json"
_WORD = re.compile(r"[^\W\d_]+")
_ORDINAL = {"first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5}
# Nouns a number names ("plate four") and nouns it counts ("four cherries").
_NAMED_BY = ("plate", "plates", "stack", "stacks", "waypoint", "wp", "number", "#")
_COUNTING = ("cherry", "cherries", "seconds", "second", "secs", "sec", "s", "points", "point", "pts", "times",
             "tries", "attempts", "layers", "layer", "cakes", "of them", "of those", "of the cherries")
# A deadline or a wait: "home before ninety", "b4 eighty", "wait ten".
_BEFORE_NUMBER = ("before", "by", "b4", "until", "under", "within", "wait", "for", "least", "most", "exactly",
                  "make it", "make that")
_SCORE_VERBS = ("announce", "announces", "announcing", "estimate", "estimating", "declare", "declaring", "say",
                "saying", "predict", "guess", "call out", "calls out", "calling out", "shout out", "shouts out")
_NUMBER_WORD = "|".join(sorted(list(UNITS) + list(TENS), key=len, reverse=True))
_NUMBER = rf"(?:(?:{'|'.join(TENS)})(?:[ -](?:{'|'.join(k for k in UNITS if 0 < UNITS[k] < 10)}))?|{_NUMBER_WORD})"
_LIST_SEP = r"(?:\s*,\s*|\s+and\s+|\s+n\s+|\s+or\s+|\s*&\s*|\s*,\s*and\s+)"


# Frequencies below which a typed word near a lexicon word is taken for a slip (3 letters; 4 and more): above
# the question reader's, as an order's rare words are slips far more often than meant ("hoe" 3.25, "garb" 3.0,
# while "came" 5.5, "back" 5.6 stay words).
TYPED_RARE_ZIPF = 3.3
TYPED_COMMON_ZIPF = 3.4


@dataclass(frozen=True)
class Edit:
    kind: str  # alias | spelling | number | phrasing | correction | place | reference
    before: str
    after: str

    def as_dict(self) -> dict[str, str]:
        return {"kind": self.kind, "before": self.before, "after": self.after}


@dataclass(frozen=True)
class Normalized:
    text: str
    edits: tuple[Edit, ...] = ()


def load_lexicon(path: Path = _DATA) -> Lexicon:
    """The lexicon file, and the task words of the command check (``generate.DOMAIN_WORDS``) as targets."""
    from .generate import DOMAIN_WORDS

    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        raise ValueError(f"{path}: cannot read the normaliser's lexicon ({e})") from None
    aliases = data.get("aliases", {})
    if not isinstance(aliases, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in aliases.items()):
        raise ValueError(f"{path}: 'aliases' must map phrases to replacements")
    # One-word aliases are targets too: "dispencer" -> "dispenser", which the next alias pass reads.
    one_word = {k.lower() for k in aliases if _WORD.fullmatch(k)}
    targets = sorted(set(DOMAIN_WORDS) | {w.lower() for w in data.get("words", [])} | one_word)
    known = frozenset(targets) | frozenset(w.lower() for w in data.get("keep", [])) | frozenset(UNITS) | frozenset(TENS)
    ordered = tuple(sorted(((k.lower(), v) for k, v in aliases.items()), key=lambda kv: (-len(kv[0]), kv[0])))
    # Typed orders: a slip that makes a rare English word ("hoe", "tak", "garb") is still taken for one.
    # Three-letter slips become task words, or the lexicon's four-letter words ("fou" four, "rac" rack).
    short = sorted({w for w in DOMAIN_WORDS if len(w) >= 4} | {w for w in targets if len(w) == 4})
    return Lexicon(ordered, tuple(targets), known, tuple(short),
                   rare_zipf=TYPED_RARE_ZIPF, common_zipf=TYPED_COMMON_ZIPF, typing_ties=True,
                   counts=written_counts(tuple(targets)))


@lru_cache(maxsize=4)
def _alias_patterns(aliases: tuple[tuple[str, str], ...]) -> tuple[tuple[re.Pattern[str], str], ...]:
    return tuple((re.compile(r"(?<![\w-])" + re.escape(k) + r"(?![\w-])", re.I), v) for k, v in aliases)


_PLATE_TWICE = re.compile(r"\b(plate \d) plate\b", re.I)


def _apply_aliases(text: str, lex: Lexicon, team: str, edits: list[Edit]) -> str:
    if not lex.aliases:
        return text
    their = "green" if team == "blue" else "blue"
    # Longest phrase first, each over the whole text: "the middle of the table" is "center", not "the
    # center of the table" (a single alternation would take the leftmost match, "the middle").
    for pattern, replacement in _alias_patterns(lex.aliases):
        after = replacement.replace("{our}", team).replace("{their}", their)

        def sub(m: re.Match[str], after: str = after) -> str:
            edits.append(Edit("alias", m.group(0), after))
            return after

        text = pattern.sub(sub, text)
    # "carry it back to our home plate": the longer phrase "carry it back to our home" left "plate" behind
    return _PLATE_TWICE.sub(r"\1", text)


def _correct_spelling(text: str, lex: Lexicon, edits: list[Edit]) -> str:
    def sub(m: re.Match[str]) -> str:
        fixed = correct_word(m.group(0), lex, before_number=bool(re.match(r"\s*#?\s*\d", text[m.end():])))
        if fixed is None:
            return m.group(0)
        edits.append(Edit("spelling", m.group(0), fixed))
        return fixed

    return _WORD.sub(sub, text)


_NUMBER_RE = re.compile(_NUMBER, re.I)
# "plate four", "plates one and three", "stack number two": the nouns a number names, then a list.
_NAMED = re.compile(rf"\b((?:{'|'.join(map(re.escape, _NAMED_BY))})\s+)({_NUMBER}(?:{_LIST_SEP}{_NUMBER})*)\b", re.I)
# "four cherries", "forty two points", "five seconds", "three times".
_COUNTED = re.compile(rf"(?<!\beach )(?<!\bevery )\b({_NUMBER})(?=\s+(?:more\s+|extra\s+|of\s+the\s+)?(?:{'|'.join(_COUNTING)})\b)",
                      re.I)  # ("a cherry on each one of them": no count)
# "announce forty two", "estimate sixty", "estimate the score seventy".
_ANNOUNCED = re.compile(rf"\b((?:{'|'.join(_SCORE_VERBS)})\s+(?:a\s+score\s+of\s+|that\s+we\s+have\s+|an?\s+estimate\s+of\s+|"
                       r"(?:that\s+)?(?:we|we'll|we\s+will|we'?re\s+gonna|we\s+should)\s+(?:get|score|make|have)\s+|"
                       rf"(?:the\s+|our\s+)?score\s+(?:of\s+|\s*[-,:]\s*(?:say\s+|like\s+)?)?|that\s+(?:we'?re|we\s+are)\s+at\s+)?"
                       rf"(?:like\s+|about\s+|around\s+)?)({_NUMBER})\b", re.I)
# "call out our score first, ninety five": the score's number said a few words after it.
_SCORE_THEN = re.compile(rf"\b(score(?:\s+(?:estimation|estimate|guess|prediction))?\b(?:\s*[-,:]?\s*(?:first|now|then|like|about|around|maybe|roughly|of|is|at|be|say|which|should|would|will|probably|"
                         r"approximately|close|to|something|somewhere|call\s+it|make\s+it|put\s+it\s+at)\b)*"
                         rf"\s*[-,:]?\s*)({_NUMBER})\b(?!\s*(?:of\s+(?:you|u|us)|robots?))", re.I)
# "grab cherries from the south support, like four": a count said after the cherries, hedged.
_COUNT_AFTER = re.compile(rf"(\bcherr\w*\b[^.;!?\d]{{0,40}}?,\s*(?:like|about|around|maybe|roughly|say)\s+)({_NUMBER})\b"
                          r"(?!\s*(?:of\s+(?:you|u|us|them)|robots?|sec\w*|s\b|points?|pts))", re.I)
# "home before ninety", "wait ten", "at least eight".
_PRECEDED = re.compile(rf"\b((?:{'|'.join(_BEFORE_NUMBER)})\s+)({_NUMBER})\b(?!\s*(?:of\s+(?:you|u|us)|robots?))", re.I)
# "say 80 points", "tell them 55 pts": an announcement.
_SAY = re.compile(r"\b(?:say|says|tell|tells|call|calls|shout)\s+(?:them\s+|us\s+|out\s+)?(\d+)\s+(?:points?|pts)\b|"
                  r"\b(?:call|calls|shout|shouts|yell|yells|sing|sings)\s+out\s+(?:(?:a\s+)?score\s+of\s+)?(\d+)\b(?!\s*(?:s|sec\w*)\b)",
                  re.I)
# "their 4th plate" -> "their plate 4".
_NTH = re.compile(r"\b(\d)\s*(?:st|nd|rd|th)\s+(plate|stack)\b", re.I)
# "the second plate", "their third plate" -> "plate 2": the form the program writes.
_ORDINAL_OF = re.compile(r"\b(first|second|third|fourth|fifth)\s+(plate|stack)\b", re.I)


# "a hundred and ten points", "one hundred twenty": scores past 99.
# ("estimate score hundred n ten": a score said without its "one")
_HUNDRED = re.compile(rf"\b(?:(?:a|one|1)\s+|(?<=score )|(?<=estimate )|(?<=announce )|(?<=say ))hundred(?:\s+(?:and\s+)?(?P<rest>{_NUMBER}|\d{{1,2}}))?\b", re.I)


def _hundreds(m: re.Match[str]) -> str | None:
    rest = m.group("rest")
    if rest is None:
        return "100"
    n = int(rest) if rest.isdigit() else number_value(rest)
    return None if n is None or not 0 <= n < 100 else str(100 + n)


def _numbers_to_digits(text: str) -> tuple[str, list[tuple[str, str]]]:
    changes: list[tuple[str, str]] = []
    text = _HUNDRED.sub(recorded(_hundreds, changes), text)

    def value(m: re.Match[str]) -> str | None:
        n = number_value(m.group(0))
        return None if n is None else str(n)

    digits = recorded(value, changes)

    def in_tail(m: re.Match[str]) -> str:  # the number words after a lead-in ("plates ", "announce ")
        return m.group(1) + _NUMBER_RE.sub(digits, m.group(2))

    text = _NAMED.sub(in_tail, text)
    text = _COUNTED.sub(digits, text)
    text = _ANNOUNCED.sub(in_tail, text)
    text = _SCORE_THEN.sub(lambda m: m.group(0) if m.group(2).lower() == "one" else in_tail(m), text)
    text = _COUNT_AFTER.sub(lambda m: m.group(0) if m.group(2).lower() == "one" else in_tail(m), text)
    # ("one" is left: "one by one", "wait for one of them".)
    text = _PRECEDED.sub(lambda m: m.group(0) if m.group(2).lower() == "one" else in_tail(m), text)
    text = _SAY.sub(recorded(lambda m: f"announce {m.group(1) or m.group(2)} points", changes), text)
    text = _NTH.sub(recorded(lambda m: f"{m.group(2)} {m.group(1)}", changes), text)
    text = _ORDINAL_OF.sub(recorded(lambda m: f"{m.group(2)} {_ORDINAL[m.group(1).lower()]}", changes), text)
    return text, changes


@lru_cache(maxsize=1)
def default_lexicon() -> Lexicon:
    return load_lexicon()


# Cached: one command is normalised by the command check, by each part's grammar and by the clarifier,
# and a pure function of its arguments need not run again.
@lru_cache(maxsize=4096)
def normalize_command(text: str, team: str = "blue", lexicon: Lexicon | None = None) -> Normalized:
    """The command in the words the model knows, and what was changed (see the module doc)."""
    lex = lexicon if lexicon is not None else default_lexicon()
    edits: list[Edit] = []
    out = _rewrite(compass_typed, text, "spelling", edits)
    out = _rewrite(chat_shorthand, out, "alias", edits)
    out = _apply_aliases(out, lex, team, edits)
    out = _correct_spelling(out, lex, edits)
    out = _rewrite(lambda t: correct_in_context(t, lex.targets), out, "spelling", edits)
    out = _apply_aliases(out, lex, team, edits)  # a corrected word may complete an alias ("dispensr" ...)
    out = _apply_aliases(out, lex, team, edits)  # ... and an alias another one ("r side rck": "our side rack")
    out = _rewrite(_two_for_to, out, "alias", edits)
    out = _rewrite(_list_items, out, "alias", edits)
    out = _rewrite(resolve_corrections, out, "correction", edits)
    out = _rewrite(lambda t: name_waypoints(t, team), out, "place", edits)
    out = _rewrite(_numbers_to_digits, out, "number", edits)
    out = _rewrite(lambda t: read_plainly(t, team), out, "phrasing", edits)
    out = _rewrite(lambda t: resolve_places(t, team), out, "place", edits)
    # A correction whose value is a place named by a landmark ("scratch that: on our plate by the blue
    # dispenser") is one once the place has its name.
    out = _rewrite(resolve_corrections, out, "correction", edits)
    out = _rewrite(read_each_orders, out, "phrasing", edits)
    out = _rewrite(read_collect_orders, out, "phrasing", edits)
    out = _rewrite(resolve_references, out, "reference", edits)
    return Normalized(out, tuple(edits))


# "go 2 the south rack", "bring it 2 r plate 2": "to", as people type it (never a count: no noun follows).
_TWO_FOR_TO = re.compile(r"\b(go|goes|going|drive|drives|head|heads|come|comes|get|gets|move|moves|back|over|it|them|"
                         r"em)\s+2\s+(?=(?:the|our|r|their|there|home|hme|plate|plt|wp|waypoint|center|basket|it|pink|brown|yellow|"
                         r"stack|support|middle|north|south|blue|green)\b|wp\d)", re.I)


def _two_for_to(text: str) -> tuple[str, list[tuple[str, str]]]:
    changes: list[tuple[str, str]] = []
    text = _ARROW.sub(recorded(_arrow, changes), text)
    text = _WAIT_AFTER.sub(recorded(lambda m: f"{m.group(1)}, ", changes), text)
    text = _PLACE_LIST.sub(recorded(_place_list, changes), text)
    text = _REASON.sub(recorded(lambda m: "", changes), text)
    text = _REASON_SO.sub(recorded(lambda m: m.group("prev"), changes), text)
    text = _LAYERS_DIRECTED.sub(recorded(_layers_placed, changes), text)
    text = _SLASHED_NUMBERS.sub(recorded(lambda m: re.sub(r"\s*/\s*", " and ", m.group(0)), changes), text)
    text = _SLASHED_COLOURS.sub(recorded(lambda m: re.sub(r"\s*/\s*", ", ", m.group(0)), changes), text)
    text = _TWO_FOR_TO.sub(recorded(lambda m: f"{m.group(1)} to ", changes), text)
    text = _TREE.sub(recorded(lambda m: f"{m.group(1) or ''}three", changes), text)
    text = _SIT.sub(recorded(lambda m: f"wait {m.group(1)}", changes), text)
    text = _AFTER_THEN.sub(recorded(lambda m: f"{m.group(1)} then ", changes), text)
    text = _CAKE_OF.sub(recorded(lambda m: f"{m.group(1)} on ", changes), text)
    text = _FUNNY_SLIP.sub(recorded(_funny_slip, changes), text)
    text = _DANCE.sub(recorded(_dance, changes), text)
    text = _AT_LAST.sub(recorded(lambda m: "at least ", changes), text)
    text = _ON_HOME.sub(recorded(lambda m: f"{m.group(1)} plate 5", changes), text)
    text = _GOT_TO.sub(recorded(lambda m: "go to ", changes), text)
    text = _GO_NO_TO.sub(recorded(lambda m: f"{m.group(1)} to ", changes), text)
    text = _THERE_SECONDS.sub(recorded(lambda m: "three", changes), text)
    text = _WIT.sub(recorded(lambda m: "wait", changes), text)
    text = _PLATE_SLOT.sub(recorded(_plate_number, changes), text)
    text = _SOUNDS_LIKE.sub(recorded(_sounded_number, changes), text)
    text = _TOO_MANY.sub(recorded(lambda m: "two", changes), text)
    text = _FOR_MANY.sub(recorded(lambda m: f"{m.group(1)}four", changes), text)
    text = _TENS_SOUNDED.sub(recorded(lambda m: f"{m.group(1)} {_HOMOPHONES[m.group(2).lower()]}", changes), text)
    text = _EACH_ON.sub(recorded(_each_on, changes), text)
    return _PAIR.sub(recorded(_pair, changes), text), changes


# "samurai and shogun both go to the center", "Samurai and Shogun, go home": an order for both robots.
_PAIR = re.compile(rf"(?:(?<=^)|(?<=[.,;:!?]\s)|(?<=\bthen\s)|(?<=\bfirst\s)|(?<=\bok\s)|(?<=\bso\s))(?:both\s+)?"
                   rf"(?P<a>{ROBOT})\s+(?:and|&|n|\+)\s+(?P<b>{ROBOT})\s*(?:,\s*)?(?:both\s+)?(?=[^\W\d_])", re.I)


def _pair(m: re.Match[str]) -> str | None:
    return "both of you " if robots_named(m.group("a")) != robots_named(m.group("b")) else None


# "both of you make one legendary cake each, Samurai on plate 5 and Shogun on plate 3": one order per robot.
_EACH_ON = re.compile(
    rf"(?:(?:both of you|you two|u two|each of you|both)\s*[,:]?\s+)?(?:(?P<verb>make|makes|build|builds|bake|bakes)\s+)?"
    rf"(?P<obj>(?:one|a|an)\s+(?:[^\W\d_]+\s+)?cake)\s+each\s*[,:]?\s*(?P<a>{ROBOT})\s+(?:on|at)\s+"
    rf"(?:plate\s+)?(?P<pa>[1-5]|{_NUMBER})\s*(?:,\s*|\s+and\s+|\s+n\s+|\s*&\s*|\s+)+(?P<b>{ROBOT})\s+(?:on|at)\s+"
    rf"(?:plate\s+)?(?P<pb>[1-5]|{_NUMBER})\b(?!\s*(?:-|layers?|cherr|sec|s\b))", re.I)


def _each_on(m: re.Match[str]) -> str:
    verb = (m.group("verb") or "build").lower().rstrip("s")  # "makes" -> "make"; "one cake each: ..." -> "build"
    return (f"{m.group('a')}, {verb} {m.group('obj')} on plate {m.group('pa')}, and {m.group('b')}, {verb} "
            f"{m.group('obj')} on plate {m.group('pb')}")


# "plate treee", "plates one and trew": a plate's number typed two slips off ("three" is the only number word
# of a plate that close); a word the lexicon knows or a common one ("plate then", "plate for") is no number.
_PLATE_SLOT = re.compile(rf"\b(plates?\s+(?:(?:\d|{_NUMBER}){_LIST_SEP})*)([^\W\d_]{{3,6}})\b", re.I)
_PLATE_NUMBERS = ("one", "two", "three", "four", "five")


def _plate_number(m: re.Match[str]) -> str | None:
    word = m.group(2).lower()
    if word in _PLATE_NUMBERS or word in default_lexicon().known or zipf_frequency(word) >= 4.5:
        return None  # "plate for me", "plate then": words meant as they are
    far = {n: OSA.distance(word, n) for n in _PLATE_NUMBERS if n[0] == word[0]}
    if not far:
        return None
    best = min(far.values())
    winners = [n for n, d in far.items() if d == best]
    if len(winners) != 1 or best > (1 if len(word) < 4 else 2):
        return None
    return m.group(1) + winners[0]


# "wait ten seconds first so that you do not get in Shogun's way": the reason for an order is no order (and
# the robot it names is not the one ordered).
_REASON = re.compile(r"\s*,?\s*\b(?:so\s+that|so\s+as\s+to|in\s+order\s+to)\b[^.,;:!?]*", re.I)
# "wait 2 seconds so Samurai can get out of your way", after a wait or a drive: the robot named in the reason
# gets no order.
_REASON_SO = re.compile(rf"(?P<prev>\b(?:seconds?|secs?|s|first|start|there|aside|back|way|home|wait|waits))\s*,?\s+so\s+"
                        rf"(?=(?:{ROBOT}|you|u|he|she|it|they|the\s+other(?:\s+one)?)\s+(?:can|could|will|has\s+time|"
                        r"doesn'?t|don'?t|dont|won'?t|isn'?t)\b)[^.,;:!?]*", re.I)


# "brown, yellow, pink bottom to top", "pink/yellow/brown (top down)": a list of layers with the way it is read;
# each colour gets its place in the cake, as recipes.py reads them. (It runs after the aliases, "sponge" is
# brown by then, and after the arrows, "->" is "to".)
_LAYER = "(?:" + "|".join(COLORS) + ")"
_LAYERS_DIRECTED = re.compile(
    rf"\b(?P<run>{_LAYER}(?:\s*(?:,|/|\band\b|\bthen\b|\bto\b)?\s*{_LAYER}){{1,2}})\s*,?\s*\(?\s*(?:(?P<from>from)\s+)?(?:the\s+)?"
    r"(?P<first>bottom|top)(?P<tail>\s*(?:to|-+|up\s+to|down\s+to)\s*(?:the\s+)?(?:top|bottom)|[\s-]+(?:up|down)(?:wards?)?)?\b"
    r"(?!\s+(?:of|layer))", re.I)


def _layers_placed(m: re.Match[str]) -> str | None:
    if not (m.group("from") or m.group("tail")):
        return None  # "brown, yellow, pink top": the last one's place, not the list's direction
    colours = re.findall(_LAYER, m.group("run"), re.I)
    if m.group("first").lower() == "top":
        colours.reverse()
    middle = "".join(f", then {c}" for c in colours[1:-1])
    return f"{colours[0]} at the bottom{middle}, {colours[-1]} on top"


# Terminal shorthand: "steal frm their plate 4 -> plate 3", "bottom->top", "plates 3/5", "brown/yellow/pink".
_ARROW = re.compile(r"\s*(?:->|=>|>>|\u2192)\s*")
# "os wait 3s -> go to their plate 5 -> steal the cake", "brown 1 -> yellow 1 -> legendary on plate 1 -> cherry",
# "shogun >> 4 cherries south >> basket":
# an arrow between orders is a "then"; one before a plate or the basket ("their plate 1 -> our plate 4",
# "8 cherries -> basket") is a "to"; one after a robot's name ("os -> 10 cherries") addresses it.
_TO_A_PLACE = re.compile(r"(?:(?:our|their|r|the)\s+)?(?:plate\s*\d|(?:our|their|r)\s+\d|basket\b|(?:our\s+|the\s+)?home\s+plate|"
                         r"top\b|bottom\b)", re.I)  # ("brown/yellow/pink bottom->top")
_NAME_BEFORE = re.compile(rf"(?:^|[.;:!?,]\s*)(?:ok\s+|so\s+|um\s+)*{ROBOT}\s*:?\s*$", re.I)


_A_PLACE_AFTER = re.compile(r"(?:the\s+)?(?:stack_|support_|wp\s*\d|waypoint|cent(?:er|re)\b|basket\b|plate)", re.I)


def _arrow(m: re.Match[str]) -> str:
    if _NAME_BEFORE.search(m.string[:m.start()]):
        return ", go to " if _A_PLACE_AFTER.match(m.string, m.end()) else ", "  # ("os -> support_blue collect 6")
    return " to " if _TO_A_PLACE.match(m.string, m.end()) else ", then "
# "shogun go to wp1 wait 5s then center": a wait after a place is an order of its own.
_WAIT_AFTER = re.compile(rf"\b(wp\s*\d|waypoint\s+(?:\d|{_NUMBER})|center|centre|home|basket|there)\s+"
                         rf"(?=wait\s+(?:\d|(?:{_NUMBER})\b))", re.I)
# "shogun go wp1, wp2, wp3, wp4 then center", "go to wp 1, wp 2 and the center": one drive a place, in turn.
_PLACE = rf"(?:wp\s*(?:\d|{_NUMBER})\b|waypoint\s+(?:\d|{_NUMBER})\b|(?:the\s+)?(?:center|centre)\b)"
_PLACE_LIST = re.compile(rf"\b(?P<go>go|goes|drive|drives|head|heads)\s+(?:to\s+)?(?P<first>{_PLACE})"
                         rf"(?P<rest>(?:\s*,\s*(?:then\s+)?{_PLACE})+(?:\s*,?\s+(?:and|then|n)\s+(?:then\s+)?{_PLACE})?)", re.I)


def _place_list(m: re.Match[str]) -> str:
    places = [m.group("first")] + [p.strip() for p in re.split(r"\s*,\s*(?:then\s+)?|\s*,?\s+(?:and|then|n)\s+(?:then\s+)?",
                                                             m.group("rest")) if p.strip()]
    return f"{m.group('go')} to " + ", then ".join(places)


_SLASHED_NUMBERS = re.compile(rf"(?<![\w/])(?:\d|{_NUMBER})(?:\s*/\s*(?:\d|{_NUMBER}))+(?![\w/])", re.I)
_SLASHED_COLOURS = re.compile(rf"\b{_LAYER}(?:\s*/\s*{_LAYER})+\b", re.I)


# "plate too", "plates one and for", "waypoint won", "no wait one and for": a plate's or a waypoint's number as
# speech-to-text writes it (after a number, only "and" with a number's sound). "to" and "for" are numbers there only where no place or person follows ("their plate to plate 3",
# "a plate for me" keep them).
_HOMOPHONES = {"too": "two", "to": "two", "won": "one", "for": "four", "fore": "four"}
_SOUNDS_LIKE = re.compile(rf"\b((?:plates?|waypoints?|wp|stacks?)\s+(?:(?:\d|{_NUMBER}){_LIST_SEP})*|"
                          rf"(?:\d|{_NUMBER})\s+and\s+(?=(?:too|won|fore?)\b))"
                          r"(too|to|won|fore?)\b(?!\s*(?:\d|the|our|r|their|there|a|an|me|us|you|u|him|her|them|it|"
                          rf"plates?|home|basket|center|waypoint|wp|stack|support|{_NUMBER})\b)", re.I)  # "for eight seconds"


def _sounded_number(m: re.Match[str]) -> str:
    return m.group(1) + _HOMOPHONES[m.group(2).lower()]


# "build too cakes": "two" before what it counts.
_TOO_MANY = re.compile(r"\btoo\b(?=\s+(?:cakes|cherries|layers|seconds|secs|points|pts|plates)\b)", re.I)
# "take for cherries", "wait for seconds": "four" with its u dropped, after a verb that takes a count.
_FOR_MANY = re.compile(r"\b((?:take|takes|grab|grabs|get|gets|collect|collects|put|puts|drop|drops|wait|waits)\s+)"
                       r"(?:for|fore)\b(?=\s+(?:cherries|cherry|layers|seconds|secs|sec)\b)", re.I)
# "forty too points", "thirty for seconds": the units of a number as speech-to-text writes them.
_TENS_SOUNDED = re.compile(rf"\b({'|'.join(TENS)})[ -](too|to|won|fore?)\b(?=\s+(?:points?|pts|seconds?|secs?|"
                           r"cherries)\b)", re.I)


# "got waypoint one", "got the middle of the field": "goto" with a slip, before a place (nothing is got there).
_GOT_TO = re.compile(r"\bgot\s+(?=(?:the\s+|our\s+)?(?:waypoint|wp|home|center|centre|middle|basket)\b)", re.I)
# "samurai wit 5 sec": "wait" short of its "a", before a time.
_WIT = re.compile(rf"\bwit(?=\s+(?:\d|{_NUMBER}\b|for\b|like\b|about\b|there\b|here\b|until\b|til\b))", re.I)
# "wait there seconds": "three" with its letters swapped, before a unit of time.
_THERE_SECONDS = re.compile(r"\bthere(?=\s+(?:seconds?|secs?|sec)\b)", re.I)
# "samurai go plate 3", "drive wp 2": a drive that drops its "to" (read as a take from stack 3).
_GO_NO_TO = re.compile(r"\b(go|goes|drive|drives|head|heads|move|moves)\s+(?=(?:our\s+|their\s+)?(?:plate|waypoint|wp)\s*_?\d|"
                       r"(?:stack|support)_[a-z]+(?:_\d)?\b)", re.I)
# "do the fuy action", "the fun thing": the funny action, its first word short and slipped.
_FUNNY_SLIP = re.compile(r"\b(f[a-z]{1,4})(?=\s+(?:action|thing|bit|show|dance)\b)", re.I)


# "do the wiggle dance", "then ur little wiggle to finish", "then dance": the funny action, in the words the
# model was trained on; a bare "dance" is the verb.
_DANCE = re.compile(r"\b(?:(?P<det>the|a|your|ur|his|her|its|their|some)\s+)?(?P<adj>(?:(?:little|lil|funny|happy|"
                    r"victory|wiggle|silly|fun|short|cute|robot|celebration)\s+)*)(?P<noun>wiggle|dance|jig|boogie|"
                    r"shimmy|(?<=dance |ittle |funny |ctory )routine)s?\b(?!\s+(?:floor|move))", re.I)


def _dance(m: re.Match[str]) -> str:
    if m.group("det"):
        return f"{m.group('det')} funny action"
    verb = re.search(r"\b(?:do|does|doing|perform|performs|show|shows|finish with|end with|with)\s*$",
                     m.string[:m.start()], re.I)
    return "the funny action" if verb else "do the funny action"


def _funny_slip(m: re.Match[str]) -> str | None:
    word = m.group(1).lower()
    if word == "funny" or (word != "fun" and (zipf_frequency(word) >= 3.0 or OSA.distance(word, "funny") > 2)):
        return None
    return "funny"


# "get at last eight cherries": "at least", one letter off, before a count ("at last we are done" stays).
_AT_LAST = re.compile(rf"\bat\s+last\s+(?=(?:\d+|{_NUMBER})\b)", re.I)
# "build a cake on home", "put it on our home plate": the home plate is our plate 5.
_ON_HOME = re.compile(r"\b((?:cakes?|it|one|them|that|legendary)\s+(?:on|onto))\s+(?:our\s+)?home\b(?!\s+(?:zone|base|area))", re.I)
# "a cake of plate 2", "bs legendary plate 2": the cake on that plate (the model reads "legendary plate 2, os cake
# on plate 4" as the other way round).
_CAKE_OF = re.compile(r"\b(cakes?|legendary)\s+(?:of\s+)?(?=(?:our\s+)?plate\s*(?:\d|one|two|three|four|five)\b)", re.I)


# "wait ten seconds, after go to the middle": "after" for "afterwards" (a bare verb after it: no "after you X").
_AFTER_THEN = re.compile(r"((?:[,;]|\band\b))\s*after\s+(?=(?:go|goes|goto|make|makes|do|"
                         r"does|put|puts|take|takes|build|builds|collect|collects|bring|brings|come|comes|drive|"
                         r"drives|steal|steals|fill|fills|wait|waits|announce|announces|grab|grabs)\b)", re.I)


# "sit there ten sec", "hold still for 5 s": a wait, said with its time ("sit there" alone is a stay).
_SIT = re.compile(rf"\b(?:(?:sit|stay|hold|stand)\s+(?:there|tight|still|put)|(?:hang|chill|rest|idle)(?:\s+(?:there|here|"
                  rf"around|out|on|tight))?)\s+(?:for\s+)?(?:like\s+|about\s+|around\s+)?((?:\d+|{_NUMBER})\s*"
                  r"(?:seconds?|secs?|s)\b)", re.I)


# "plates one and tree", "tree cherries": "three" as it is said and typed (no tree grows on the table).
_TREE = re.compile(rf"(\bplates?\s+(?:\d|{_NUMBER})(?:{_LIST_SEP}(?:\d|{_NUMBER}))*{_LIST_SEP})?\btree\b"
                   r"(?(1)|(?=\s+(?:cherr\w*|layers?|floors?|seconds?|secs?|points?|pts|cakes?|times)\b))", re.I)
# A numbered or bulleted list of orders ("1) samurai: legendary cake on pl 5 2) shogun ...", "- shogun: goto
# the middle - shogun: wait there"): each item is a sentence of its own. A number is an item's only where
# the numbers count up from 1 ("plates 1 and 3. Samurai, ..." ends a sentence).
_TAKES_A_NUMBER = frozenset(_NAMED_BY + _BEFORE_NUMBER + _SCORE_VERBS + ("pl", "plt", "our", "their", "there", "on", "to"))
# "1 bs: go wp2  2 bs: wait 6s": an item's number before the robot it is for.
_LIST_ITEM = re.compile(rf"(?:^|(?<=\s))(?:\((?P<p>\d)\)|(?P<n>\d)[).]|(?P<r>\d)(?=\s+(?:{ROBOT_ALTERNATION})\s*:)|-+|\u2022|\*)"
                        r"\s+(?=[^\W\d_])", re.I)


_LINE_END = re.compile(r"(?<=[^\s.;:!?,])[ \t]*\n\s*(?=\S)")
# What an item of a list of orders starts with: a robot, or an order's word.
_ORDER_AFTER = re.compile(rf"(?:{ROBOT_ALTERNATION}|both|each|then|first|finally|take|grab|get|go|goto|drive|head|build|"
                          r"make|bake|put|drop|steal|collect|fill|wait|announce|say|do|return|come|bring|pick|park|"
                          r"legendary|cake|cherr\w*)\b", re.I)


def _list_items(text: str) -> tuple[str, list[tuple[str, str]]]:
    changes: list[tuple[str, str]] = []
    bullets, numbered = [], []
    for m in _LIST_ITEM.finditer(text):
        number = m.group("p") or m.group("n") or m.group("r")
        if number is None:
            if m.start() == 0 or "\n" in text[max(0, m.start() - 2):m.start()] or _ORDER_AFTER.match(text, m.end()):
                bullets.append(m)  # ("plate 3 - no wait plate 1 - yellow bottom": dashes around a correction)
        elif int(number) == len(numbered) + 1:
            word = re.search(r"([^\W\d_]+)\W*$", text[:m.start()])  # "on our 1.": a plate's number
            if not (word and word.group(1).lower() in _TAKES_A_NUMBER):
                numbered.append(m)
    items = sorted(bullets + (numbered if len(numbered) > 1 else []), key=lambda m: m.start())
    for m in reversed(items):
        before = text[:m.start()].rstrip()
        new = "" if not before or before[-1] in ".;:!?," else ". "
        changes.append((m.group(0), new))
        text = before + new + (" " if new == "" and before else "") + text[m.end():]
    changes.reverse()
    # a line of its own ends its sentence ("... cake on plate 3\nBlack Samurai: ...")
    return _LINE_END.sub(recorded(lambda m: ". ", changes), text), changes


def _rewrite(step: Callable[[str], tuple[str, list[tuple[str, str]]]], text: str, kind: str,
             edits: list[Edit]) -> str:
    out, changes = step(text)
    edits.extend(Edit(kind, before, after) for before, after in changes)
    return out
