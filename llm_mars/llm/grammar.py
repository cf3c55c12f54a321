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

import re
from dataclasses import dataclass

from ..text.words import NUMBER_WORDS, ORDINALS
from .program import (COLORS, MAX_BASKET, MAX_COLLECT, MAX_ITEMS, MAX_TASKS_PER_WRAPPER, N_PLATES, N_STACKS,
                      N_WAYPOINTS, NONE, SUPPORTS, tokenize_words)

_WORD_NUMBERS = {w: n for n, w in NUMBER_WORDS.items()} | {w: n for n, w in ORDINALS.items()} | {
    "once": 1, "twice": 2, "thrice": 3, "a couple": 2, "half": 50, "1st": 1, "2nd": 2, "3rd": 3, "4th": 4,
    "5th": 5, "dozen": 12}
# "one after another", "one by one", "one of you": the word one, not a number.
_ONE_IDIOMS = frozenset({"after", "by", "of", "another", "robot", "at"})
_TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70, "eighty": 80,
         "ninety": 90}


@dataclass(frozen=True)
class ValueSet:
    """Values a program may use; None: the full range of that slot."""

    numbers: frozenset[int] | None = None
    colors: frozenset[str] | None = None
    supports: frozenset[str] | None = None
    typed: tuple[tuple[str, frozenset[int]], ...] = ()  # (kind, numbers of that kind), see typed_numbers
    untyped: frozenset[int] = frozenset()  # numbers said at least once as of no kind
    stacks: tuple[tuple[str, frozenset[int]], ...] = ()  # (colour, the only numbers its stacks may take)
    types: frozenset[str] | None = None  # task types the command gives a word for (task_types)
    wrappers: frozenset[str] | None = None  # wrappers it gives a word for

    def for_slot(self, kind: str) -> frozenset[int] | None:
        """The numbers a slot of this kind may take: those said as of its kind and those said as of no
        kind ("three from the south one"), not those said as of another kind; else all said."""
        if self.numbers is None:
            return None
        typed = dict(self.typed)
        of_a_kind = frozenset().union(*typed.values()) if typed else frozenset()
        return (typed.get(kind, frozenset()) | (self.numbers - of_a_kind)) or self.numbers


FULL = ValueSet()


def _number_spans(words: list[str]) -> list[tuple[int, int, int]]:
    """(value, first word, last word) of every number a command says: digits, words, tens compounds."""
    out: list[tuple[int, int, int]] = []
    start = -1
    digits = ""
    for i, w in enumerate(words + [""]):
        if w.isdigit() and len(w) == 1:
            start = i if not digits else start
            digits += w
            continue
        if digits:
            out.append((int(digits), start, i - 1))
            digits = ""
        if w in _TENS:
            out.append((_TENS[w], i, i))
            nxt = words[i + 1] if i + 1 < len(words) else ""
            j = i + 2 if nxt == "-" else i + 1
            nxt = words[j] if nxt == "-" and j < len(words) else nxt
            if 0 < _WORD_NUMBERS.get(nxt, 0) < 10:
                out.append((_TENS[w] + _WORD_NUMBERS[nxt], i, j))
        elif w in _WORD_NUMBERS and not (w == "one" and i + 1 < len(words) and words[i + 1] in _ONE_IDIOMS):
            out.append((_WORD_NUMBERS[w], i, i))
    # "1st"/"2nd" arrive as digit + suffix words, already read as digits above.
    return out


def command_numbers(command: str) -> set[int]:
    return {v for v, _, _ in _number_spans(tokenize_words(command))}


# What a number is of, from the words around it ("plate 2", "plates 1 and 3", "wait two seconds",
# "at least six cherries", "retry 3 times"): a slot then admits only its own kind of number when the
# command says some. Without this, "pink stack 1, wait two seconds" let the model write "wait 1".
_BEFORE = {"plate": {"plate", "plates"}, "stack": {"stack", "stacks"}, "waypoint": {"waypoint", "waypoints", "wp", "point"},
           "retry": {"retry", "retries"}}
_AFTER = {"sec": {"seconds", "second", "s", "sec", "secs"}, "count": {"cherries", "cherry"},
          "score": {"points", "point", "pts"},
          "retry": {"times", "tries", "attempts", "retries"}, "plate": {"plate", "plates"},
          "waypoint": {"waypoint"}, "stack": {"stack", "stacks"},
          # "2 layers each", "a 3-layer cake": a size, never a plate ("plates 3 and 1, 2 layers each" had the
          # 2 listed after the plates read as a third plate)
          "layer": {"layer", "layers", "layered", "tier", "tiers", "tiered"}}
_SKIP = {"number", "#", "no", "nr", "the", "our", "their", "opponent", "opponents", "'", "s", "yellow", "brown",
         "pink", "more", "than", "least", "at", "most", "up", "to", "exactly", "only", "extra", "_", "-"}
_COLORS = {"yellow", "brown", "pink"}
_SCORE_BEFORE = {"as", "of", "be", "is", "=", "at"}
_SCORE_WORDS = {"score", "estimate", "estimates", "estimated", "points"}
_LIST = {",", "and", "or", "&", "then"}


def misspelt(word: str, of: set[str] | frozenset[str]) -> bool:
    """"secnods", "cherires": a word of five letters or more with a typo (commands have them) still counts."""
    import difflib

    return len(word) >= 5 and bool(difflib.get_close_matches(word, [w for w in of if len(w) >= 5], n=1, cutoff=0.75))


def typed_numbers(command: str) -> dict[str, frozenset[int]]:
    """Numbers of each kind the command says: plate, stack, waypoint, sec, count, retry, score."""
    out: dict[str, set[int]] = {}
    for value, kinds in _number_kinds(command):
        for kind in kinds:
            out.setdefault(kind, set()).add(value)
    return {kind: frozenset(v) for kind, v in out.items()}


def number_values(command: str) -> list[int]:
    """Every number the command says, in order ("wait 5 s, then five more" -> [5, 5])."""
    return [value for value, _, _ in _number_spans(tokenize_words(command))]


_STACK_NUM = "(" + "|".join(["[1-9]"] + [NUMBER_WORDS[n] for n in range(1, N_STACKS + 1)]) + ")"
_STACK_ORD = "(" + "|".join(ORDINALS[n] for n in range(1, N_STACKS + 1)) + ")"
_COLOR_RE = "(" + "|".join(COLORS) + ")"
_STACK_MENTIONS = (  # (pattern, group of the colour, group of the number); the phrasings of a numbered stack
    (re.compile(rf"\bstack {_COLOR_RE} {_STACK_NUM}\b"), 1, 2),  # "stack brown 1", "stack_brown_1"
    (re.compile(rf"\b{_COLOR_RE} stack (?:number )?{_STACK_NUM}\b"), 1, 2),  # "the pink stack #3"
    (re.compile(rf"\b{_STACK_ORD} {_COLOR_RE} stack\b"), 2, 1),  # "the fourth brown stack"
    (re.compile(rf"\b{_COLOR_RE} {_STACK_NUM}\b"), 1, 2),  # "yellow 4"
)


def stack_numbers(command: str) -> dict[str, frozenset[int]]:
    """Colours whose stacks the command names only by number, with those numbers ("stack_brown_1 ... the
    brown stack 1" -> brown: {1}). A colour it also names by relation ("the yellow stack by home") or in
    the plural ("the brown stacks") is left out: its numbers are not all written out.

    On the 7,500 training commands and three held-out sets every "stack C N" of the programs is among
    the numbers this finds for C (4,257 of 4,525 stacks; the rest name their colour otherwise)."""
    text = " ".join(w for w in tokenize_words(command) if w not in ("_", "#"))
    found: dict[str, set[int]] = {}
    taken: list[tuple[int, int]] = []
    for pattern, color_group, number_group in _STACK_MENTIONS:
        for m in pattern.finditer(text):
            if any(a < m.end() and m.start() < b for a, b in taken):
                continue  # "stack brown 1" is not also "brown 1"
            taken.append(m.span())
            n = m.group(number_group)
            found.setdefault(m.group(color_group), set()).add(
                int(n) if n.isdigit() else _WORD_NUMBERS[n])
    return {c: frozenset(v) for c, v in found.items()
            if not re.search(rf"\b{c} (?:stack|one|layers)\b[^.;]{{0,30}}\bhome\b|\b{c} stacks\b", text)}


def untyped_numbers(command: str) -> frozenset[int]:
    """Numbers the command says at least once as of no kind ("three from the south one")."""
    return frozenset(value for value, kinds in _number_kinds(command) if not kinds)


def _number_kinds(command: str) -> list[tuple[int, set[str]]]:
    """Each number the command says, in order, with the kinds its neighbouring words give it."""
    words = tokenize_words(command)
    spans = _number_spans(words)
    kinds: list[set[str]] = []
    for value, a, b in spans:
        k: set[str] = set()
        i = a - 1
        while i >= 0 and words[i] in _SKIP - {"the"}:
            i -= 1
        prev = words[i] if i >= 0 else ""
        k |= {kind for kind, ws in _BEFORE.items() if prev in ws}
        if a > 0 and words[a - 1] in _COLORS:
            k.add("stack")  # "pink 2", "brown one": a stack by its colour
        if not k and {"least", "most"} & set(words[i + 1:a]):
            k.add("count")  # "at least six (cherries) into the basket"
        nxt = words[b + 1] if b + 1 < len(words) else ""
        if nxt in ("more", "extra", "of", "-") or nxt in _COLORS:  # "the third brown stack", "six more cherries"
            nxt = words[b + 2] if b + 2 < len(words) else ""
        elif nxt == "or" and b + 3 < len(words) and words[b + 2] == "more":  # "3 or more cherries"
            nxt = words[b + 3]
        # (a layer count only as typed: "times" and "tries" are a slip away from "tiers")
        k |= {kind for kind, ws in _AFTER.items() if nxt in ws or (kind != "layer" and misspelt(nxt, ws))}
        if prev in _SCORE_BEFORE and _SCORE_WORDS & set(words[max(0, i - 4):i]):
            k.add("score")  # "announce a score of 21", "estimate the score as 84"
        if not k and prev in _LIST and kinds:
            # "plates 1 and 3", "stacks 2, 3": a listed number is of the kind of the one before it
            j = len(kinds) - 1
            if spans[j][2] >= i - 1:
                k = set(kinds[j])
        kinds.append(k)
    return [(value, k) for (value, _, _), k in zip(spans, kinds)]


# Verbs of stealing: they admit a steal, and tell "bring it to plate 3" after one from a delivery to build.
_STEAL_VERBS = r"\bsteal\w*|\bstole\w*|\bsnatch\w*|\bnick\w*|\bswipe\w*|\bnab\w*"

# Words without which a command does not ask for a task of a type (or a wrapper): the grammar then leaves
# that type out. A small model reading operator language writes tasks for words of another role ("one
# of their cakes" became a wait 1, "everyone else" a fallback; an unasked funny action); a task
# the command gives no word for is such an invention. Each list holds the coverage cues' words and more.
_TYPE_WORDS: dict[str, re.Pattern[str]] = {
    # Layers are named by their colour or their stack ("grab the brown ones", "stack 2"); a take with neither
    # ("get cherries", "take a cake from them") is another task.
    "take_layers": re.compile(r"\b(?:stacks?|layers?|brown|yellow|pink|restack\w*|piles?|sponges?|cream|icing)\b"),
    # Not "the cake" alone: "steal the cake ... and bring it to plate 3", "a cherry on the cake on plate 2"
    # name a cake that stands somewhere, and the model wrote a build for them.
    "build_cake": re.compile(r"\b(?:build\w*|built|make|makes|making|made|bake\w*|assembl\w*|creat\w*|legendary|"
                             r"deliver\w*|stack\w*|restack\w*|layers?|leave|leaves|recipe|genoise|"
                             r"put (?:it|them|those|these) (?:down )?(?:on|onto)|set (?:it|them) down)\b|"
                             r"\b(?:an?|another|one|two|three|\d) (?:\w+ )?cakes?\b|(?<!their )(?<!of )\bcakes\b"),
    # A cherry said to go somewhere ("a cherry on it", "cherries onto plates 1 and 3"): not a cherry alone,
    # which the model read as a cherry on plate 1 in "fill the basket with ten cherries".
    "cherry_on_cake": re.compile(r"\bcherr\w*(?:\s+(?!(?:from|frm|in|into|out|off)\b)\S+){0,3}?\s+(?:on|onto|atop|to|for)\b|"
                                 r"\bcrown\w*|\bon top\b|\btop (?:it|them|each|both)\b|\bcherr\w*\s+(?:it|them|each|both)\b|"
                                 r"\b(?:put|puts|drop|drops|place|places|add|adds|stick|sticks) one on\b|\bon the cake\b|"
                                 r"\b(?:with|and) (?:a )?cherr\w*\b|\bcherr\w*\s+(?:on\s+)?(?:plates?|cakes?)\b"),
    "collect_cherries": re.compile(r"\bcherr\w*|\bsupports?\b|\brack\b|\bdispens\w*"),
    "fill_basket": re.compile(r"\bbaskets?\b|\bbaset\b"),
    "steal_cake": re.compile(_STEAL_VERBS + r"|\bpinch\w*|"
                             r"\b(?:their|theirs|there|opponents?'?s?|enemy|enemies|other team'?s?|them|they)\b"),
    "go_to": re.compile(r"\b(?:go|goes|going|went|drive\w*|head\w*|move\w*|navigat\w*|travel\w*|park\w*|"
                        r"visit\w*|stay\w*|stand\w*|center|centre|middle|waypoints?|wp|come|comes|roll\w*|reach\w*|"
                        r"get to|over to|position\w*|wait there|stop at|go to)\b"),
    "return_home": re.compile(r"\b(?:home|base|back|return\w*|end zone|start zone|home zone|start)\b"),
    "funny_action": re.compile(r"\b(?:funny|fun|show|dance\w*|disguise\w*|costume\w*|party|celebrat\w*|"
                               r"trick\w*|victory|wave|hat)\b"),
    "estimate_score": re.compile(r"\b(?:estimat\w*|announc\w*|scor\w*|points?|pts|predict\w*|declar\w*|guess\w*|"
                                 r"tell\w*|say|says|report\w*|call out|display\w*)\b"),
    "wait": re.compile(r"\b(?:wait\w*|paus\w*|sleep\w*|idle\w*|hold\w*|stay\w*|still|linger\w*|rest|break|"
                       r"breather|moment|nothing|stops? for|stand by|freeze|hod on|hang on)\b"),
}
# Words that build a cake where no cake is being stolen ("take yellow, then take it to plate 4", "set the cake
# down on plate 2", "bs - cake on plate 2"); in a steal ("steal their cake and bring it to plate 3") they
# move the stolen cake.
_BUILD_UNLESS_STEAL = re.compile(r"\b(?:take|takes|drop|drops|put|puts|bring|brings|place|places|carry|carries|"
                                 r"move|moves|get|gets)\s+(?:it|them|(?:the\s+)?(?:brown|yellow|pink))\b|\bsets?\s+the\s+\w+\s+d\w*n\b|"
                                 r"\bcakes?\s+(?:on|at|onto|to)\s+(?:our\s+)?plate\b|\bthe\s+c\w{1,4}\s+(?:on|at)\b")
_STEALING = re.compile(_STEAL_VERBS + r"|"
                       r"\b(?:their|theirs|there|opponents?'?s?|enemy|other team'?s?)\s+(?:\w+\s+)?(?:cakes?|plates?)\b")
# "put a cherry on the cake on plate 2", "drop one on the cake there": a cake that stands, not one to build.
_CHERRY_ON = re.compile(r"\b(?:cherr\w*|one|it)\s+(?:on|onto|atop)\s+(?:top\s+of\s+)?the\s+(?:\w+\s+)?cakes?"
                        r"(?:\s+(?:on|at)\s+(?:our\s+)?plate(?:\s+\d)?)?\b")
_WRAPPER_WORDS: dict[str, re.Pattern[str]] = {
    "retry": re.compile(r"\b(?:retry\w*|again|tries|try|attempts?|times|until|keep|persist\w*|twice|thrice|"
                        r"insist\w*|repeat\w*)\b"),
    # Not "or" or "else" alone ("everyone else is busy", "one or two").
    "fallback": re.compile(r"\b(?:if|fails?|failing|failed|otherwise|instead|cant|can't|cannot|unable|fallback|"
                           r"falling back|backup|alternativ\w*|or else|if not)\b|,\s*else\b"),
    # Time left in the match, not "the top-left corner".
    "if_time_left": re.compile(r"\b(?:seconds?|secs?|s|more|time)\s+(?:are\s+|is\s+)?(?:left|remain\w*)\b|"
                               r"\bremain\w*|\bof time\b|\benough time\b|\btime left\b|\bspare\b"),
}


# Types a command names in too many ways to list (a place alone is a go_to: "bs - to plate 1"; "harvest
# the north side" collects cherries): always admitted.
_ALWAYS = frozenset({"go_to", "collect_cherries", "return_home"})


def task_types(command: str) -> tuple[frozenset[str], frozenset[str]]:
    """The task types and the wrappers the command gives a word for (``_TYPE_WORDS``), misspelt or not."""
    from .normalize import normalize_command

    low = " ".join(tokenize_words(command.replace("_", " ")) + ["|"] +
                   tokenize_words(normalize_command(command).text.replace("_", " ")))
    rest = _CHERRY_ON.sub(" ", low)  # "a cherry on the cake on plate 2" names a cake that stands
    build = bool(_BUILD_UNLESS_STEAL.search(rest)) and not _STEALING.search(rest)
    return (_ALWAYS | frozenset(t for t, words in _TYPE_WORDS.items() if words.search(low)) |
            (frozenset({"build_cake"}) if build else frozenset()),
            frozenset(w for w, words in _WRAPPER_WORDS.items() if words.search(low)))


def command_values(command: str, team: str | None = None) -> ValueSet:
    """Values the command mentions, including those it names only by relation ("our support", "near home").

    With the team known, "the yellow stack by home" is that team's: stack 3 beside the blue home plate,
    stack 4 beside the green one (either, when the team is not given)."""
    words = set(tokenize_words(command))
    colors = frozenset(c for c in COLORS if c in words)
    supports = {s for s in SUPPORTS if s in words or (s == "south" and "southern" in words)
                or (s == "north" and "northern" in words)}
    if words & {"our", "their", "own", "side", "opponent", "opponents", "enemy"}:
        supports |= {"blue", "green"}  # "the support on our side" is the team's colour
    numbers = command_numbers(command)
    beside_home = frozenset({3, 4}) if team not in ("blue", "green") else frozenset({3 if team == "blue" else 4})
    if words & {"home", "basket"} and words & {"stack", "stacks", "layers", "one"}:
        numbers |= beside_home  # the yellow and pink stacks beside the home plate and the basket
    typed = typed_numbers(command)
    seq = tokenize_words(command)
    if any(w in ("home", "basket") and {"by", "near", "next", "beside", "closest", "nearest"} & set(seq[max(0, i - 3):i])
           for i, w in enumerate(seq)):
        typed = {**typed, "stack": typed.get("stack", frozenset()) | beside_home}  # "the yellow stack by home"
    types, wrappers = task_types(command)
    return ValueSet(frozenset(numbers), colors or None, frozenset(supports) or None,
                    tuple(sorted(typed.items())), untyped_numbers(command),
                    tuple(sorted(stack_numbers(command).items())), types or None, wrappers)


def _alts(literals: list[str]) -> str:
    return "(" + " | ".join(literals) + ")"


def _number_rule(allowed: frozenset[int] | None, lo: int, hi: int) -> str:
    values = sorted(n for n in (allowed or ()) if lo <= n <= hi)
    if not values:
        values = list(range(lo, hi + 1))
    return _alts([" ".join(f'" {d}"' for d in str(n)) for n in values])


def _words(values: frozenset[str] | None, full: tuple[str, ...]) -> str:
    return _alts([f'" {w}"' for w in (sorted(values) if values else full)])


def _stack_alternatives(values: ValueSet) -> str:
    """A stack's colour and number: numbers paired with their colour where the command pairs them."""
    paired = dict(values.stacks)
    if not paired:
        return "color nstack"
    alts = [f'" {c}" ' + (_number_rule(paired[c], 1, N_STACKS) if c in paired else "nstack")
            for c in (sorted(values.colors) if values.colors else COLORS)]
    return "(" + " | ".join(alts) + ")"


def program_ebnf(values: ValueSet = FULL) -> str:
    n = values.numbers
    # A count is optional ("collect cherries"): where the command says no number a count can be (one said
    # as a count, or one said as of no kind), none is written: 1,907 of the 1,908 counts of the training
    # programs are such numbers; without this the model wrote "9" for "pause there 49 seconds" and
    # "fill_basket 3" for "then brown three next, put all cherries into the basket".
    counts = values.for_slot("count")
    said = dict(values.typed).get("count", frozenset()) | values.untyped
    count = " ncount?" if n is None or any(1 <= v <= MAX_COLLECT for v in said) else ""
    # "fifteen cherries in the basket": past one load, FillBasket's trips make up the rest.
    basket = " nbasket?" if n is None or any(1 <= v <= MAX_BASKET for v in said) else ""
    rules = {
        "root": f'(entry (" ;" entry){{0,{MAX_ITEMS - 1}}}) | " {NONE}"',
        "entry": '(" black_samurai" | " orange_shogun" | " any" | " both") item',
        "item": " | ".join(["task"] + [rule for w, rule in (("retry", "retry"), ("fallback", "fallback"),
                                                             ("if_time_left", "timeleft"))
                                        if values.wrappers is None or w in values.wrappers]),
        "retry": f'" retry" nretry " (" task (" ;" task){{0,{MAX_TASKS_PER_WRAPPER - 1}}} " )"',
        "fallback": f'" fallback" " (" task (" ;" task){{1,{MAX_TASKS_PER_WRAPPER - 1}}} " )"',
        "timeleft": f'" if_time_left" nsec " (" task (" ;" task){{0,{MAX_TASKS_PER_WRAPPER - 1}}} " )"',
        "task": " | ".join(rule for t, rule in (
            ("take_layers", '" take_layers" (color | stack)'),
            ("build_cake", '" build_cake" plate (" legendary" | " any")'),
            ("cherry_on_cake", '" cherry_on_cake" plate'),
            ("collect_cherries", f'" collect_cherries" support?{count}'),
            ("fill_basket", f'" fill_basket"{basket}'),
            ("steal_cake", '" steal_cake" (" opponent" plate | " any") plate'),
            ("go_to", '" go_to" place'),
            ("return_home", '" return_home"'), ("funny_action", '" funny_action"'),
            ("estimate_score", '" estimate_score" nscore?'),
            ("wait", '" wait" nsec'),
        ) if values.types is None or t in values.types),
        "color": _words(values.colors, COLORS),
        "stack": '" stack" ' + _stack_alternatives(values),
        "plate": '" plate" nplate',
        "support": '" support" ' + _words(values.supports, SUPPORTS),
        "place": 'plate | " opponent" plate | stack | support | " basket" | " home" | " center" | " waypoint" nwp',
        "nplate": _number_rule(values.for_slot("plate"), 1, N_PLATES),
        "nstack": _number_rule(values.for_slot("stack"), 1, N_STACKS),
        "nwp": _number_rule(values.for_slot("waypoint"), 1, N_WAYPOINTS),
        "ncount": _number_rule(counts, 1, MAX_COLLECT),
        "nbasket": _number_rule(counts, 1, MAX_BASKET),
        "nretry": _number_rule(values.for_slot("retry"), 2, 10),
        "nsec": _number_rule(values.for_slot("sec"), 1, 100),
        "nscore": _number_rule(values.for_slot("score"), 0, 999) if n and any(0 <= v <= 999 for v in n) else
        '" " [0-9] | " " [1-9] " " [0-9] | " " [1-9] " " [0-9] " " [0-9]',
    }
    return "\n".join(f"{k} ::= {v}" for k, v in rules.items()) + "\n"


def program_model_text(program: str) -> str:
    """The program as the grammar spells it: words and single digits, each after one space."""
    return "".join(" " + w for w in tokenize_words(program))
