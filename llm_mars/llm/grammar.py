"""EBNF of the task program, optionally narrowed to the values a command mentions.

Every word of the program is a literal with a leading space (" take_layers",
" stack", " 1"), numbers are single digits, so the same grammar serves the
word-level tokenizer (each token encoded as " word") and a generic BPE
tokenizer (whose program text is " black_samurai take_layers ..."). Items are
bounded (at most 16, 3 tasks per wrapper): an unbounded repetition let an
undertrained model run to the token limit.

``command_values`` reads the numbers (digits, number words, ordinals), colours
and cherry supports a command mentions; ``program_ebnf(values)`` then admits
only those in each slot, falling back to the full range where the command
mentions none that fit it. A grammar cannot fix a wrong value that is
grammatical; this removes the values the command never said.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..dataset.paraphrase import NUMBER_WORDS, ORDINALS
from .program import (COLORS, MAX_ITEMS, MAX_TASKS_PER_WRAPPER, N_PLATES, N_STACKS, N_WAYPOINTS, SUPPORTS,
                      tokenize_words)

_WORD_NUMBERS = {w: n for n, w in NUMBER_WORDS.items()} | {w: n for n, w in ORDINALS.items()} | {
    "once": 1, "twice": 2, "thrice": 3, "a couple": 2, "half": 50, "1st": 1, "2nd": 2, "3rd": 3, "4th": 4,
    "5th": 5, "dozen": 12}
_TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70, "eighty": 80,
         "ninety": 90}


@dataclass(frozen=True)
class ValueSet:
    """Values a program may use; None: the full range of that slot."""

    numbers: frozenset[int] | None = None
    colors: frozenset[str] | None = None
    supports: frozenset[str] | None = None


FULL = ValueSet()


def command_numbers(command: str) -> set[int]:
    words = tokenize_words(command)
    out: set[int] = set()
    digits = ""
    for i, w in enumerate(words + [""]):
        if w.isdigit() and len(w) == 1:
            digits += w
            continue
        if digits:
            out.add(int(digits))
            digits = ""
        if w in _TENS:
            out.add(_TENS[w])
            nxt = words[i + 1] if i + 1 < len(words) else ""
            nxt = words[i + 2] if nxt == "-" and i + 2 < len(words) else nxt
            if 0 < _WORD_NUMBERS.get(nxt, 0) < 10:
                out.add(_TENS[w] + _WORD_NUMBERS[nxt])
        elif w in _WORD_NUMBERS:
            out.add(_WORD_NUMBERS[w])
    # "1st"/"2nd" arrive as digit + suffix words, already read as digits above.
    return out


def command_values(command: str) -> ValueSet:
    """Values the command mentions, including those it names only by relation ("our support", "near home")."""
    words = set(tokenize_words(command))
    colors = frozenset(c for c in COLORS if c in words)
    supports = {s for s in SUPPORTS if s in words or (s == "south" and "southern" in words)
                or (s == "north" and "northern" in words)}
    if words & {"our", "their", "own", "side", "opponent", "opponents", "enemy"}:
        supports |= {"blue", "green"}  # "the support on our side" is the team's colour
    numbers = command_numbers(command)
    if "home" in words and words & {"stack", "stacks", "layers", "one"}:
        numbers |= {3, 4}  # the yellow and pink stacks beside either team's home are number 3 and 4
    return ValueSet(frozenset(numbers), colors or None, frozenset(supports) or None)


def _alts(literals: list[str]) -> str:
    return "(" + " | ".join(literals) + ")"


def _number_rule(allowed: frozenset[int] | None, lo: int, hi: int) -> str:
    values = sorted(n for n in (allowed or ()) if lo <= n <= hi)
    if not values:
        values = list(range(lo, hi + 1))
    return _alts([" ".join(f'" {d}"' for d in str(n)) for n in values])


def _words(values: frozenset[str] | None, full: tuple[str, ...]) -> str:
    return _alts([f'" {w}"' for w in (sorted(values) if values else full)])


def program_ebnf(values: ValueSet = FULL) -> str:
    n = values.numbers
    rules = {
        "root": f'entry (" ;" entry){{0,{MAX_ITEMS - 1}}}',
        "entry": '(" black_samurai" | " orange_shogun" | " any" | " both") item',
        "item": "task | retry | fallback | timeleft",
        "retry": f'" retry" nretry " (" task (" ;" task){{0,{MAX_TASKS_PER_WRAPPER - 1}}} " )"',
        "fallback": f'" fallback" " (" task (" ;" task){{1,{MAX_TASKS_PER_WRAPPER - 1}}} " )"',
        "timeleft": f'" if_time_left" nsec " (" task (" ;" task){{0,{MAX_TASKS_PER_WRAPPER - 1}}} " )"',
        "task": " | ".join([
            '" take_layers" (color | stack)',
            '" build_cake" plate (" legendary" | " any")',
            '" cherry_on_cake" plate',
            '" collect_cherries" support? ncount?',
            '" fill_basket" ncount?',
            '" steal_cake" " opponent" plate plate',
            '" go_to" place',
            '" return_home"', '" funny_action"',
            '" estimate_score" nscore?',
            '" wait" nsec',
        ]),
        "color": _words(values.colors, COLORS),
        "stack": '" stack" color nstack',
        "plate": '" plate" nplate',
        "support": '" support" ' + _words(values.supports, SUPPORTS),
        "place": 'plate | " opponent" plate | stack | support | " basket" | " home" | " center" | " waypoint" nwp',
        "nplate": _number_rule(n, 1, N_PLATES),
        "nstack": _number_rule(n, 1, N_STACKS),
        "nwp": _number_rule(n, 1, N_WAYPOINTS),
        "ncount": _number_rule(n, 1, 10),
        "nretry": _number_rule(n, 2, 10),
        "nsec": _number_rule(n, 1, 100),
        "nscore": _number_rule(n, 0, 999) if n and any(0 <= v <= 999 for v in n) else
        '" " [0-9] | " " [1-9] " " [0-9] | " " [1-9] " " [0-9] " " [0-9]',
    }
    return "\n".join(f"{k} ::= {v}" for k, v in rules.items()) + "\n"


def program_model_text(program: str) -> str:
    """The program as the grammar spells it: words and single digits, each after one space."""
    return "".join(" " + w for w in tokenize_words(program))
