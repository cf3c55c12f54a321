"""Coverage-guided decoding: the program must do what the command plainly says.

The grammar (grammar.py) keeps every value to one the command mentions, but a
small model still (a) stops early, leaving out the last task or two of a long
command ("... and then announce the score"), and (b) copies a value twice where
the command gave two ("plates 1 and 2" -> plate 2, plate 2). Those were most of
the default model's failures on long commands. ``CoverageGuide`` steers greedy
decoding against both, from cues read off the command:

- the task types a command certainly asks for, from unambiguous words ("funny",
  "disguise" -> funny_action; "basket" -> fill_basket; "announce", "estimate"
  -> estimate_score; "wait", "pause" -> wait; "steal", "their plate" ->
  steal_cake; "home", "base", "end zone" (not "the stack by home") ->
  return_home; "a cherry on" -> cherry_on_cake);
- the plate and waypoint numbers it mentions, with how often.

While a cue is not yet covered, the program may not end: the guide masks
``<eos>``, the grammar continues with ``;`` and a new entry, and the new
entry's task is one of the missing types. At a plate or waypoint number, a
number already used as often as the command mentions it gives way to one not
used yet, when there is one. The model still chooses everything else: who does
it, the order, the other values. This acts on the word-level tokenizer (our
model); a generic tokenizer decodes under the grammar alone.
"""
from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass, field
from typing import Any

from .grammar import COLORS, misspelt, number_values, typed_numbers
from .program import NONE, TASK_TYPES, WRAPPERS

# Next-token logits: a torch tensor (the torch decoder) or a numpy array (onnx_bt.py); both index, compare and
# argmax alike (the first maximum on ties).
Logits = Any

_CUES: dict[str, re.Pattern[str]] = {
    "funny_action": re.compile(r"\bfunny\b|\bdisguise\b|\bcostume\b"),
    "fill_basket": re.compile(r"\bbasket\b"),
    "estimate_score": re.compile(r"\bannounc\w*|\bestimat\w*|\bpredict\w*|\bdeclare\w*|\bsay the score\b"),
    "wait": re.compile(r"\bwait\w*|\bpause\w*|\bhold (?:on|still) for\b|\bdo nothing\b|\bidle\b|\bstop for\b"),
    "steal_cake": re.compile(r"\bsteal\w*|\bstole\w*|\bsnatch\w*|"
                             r"\b(?:their|opponents?'?s?|enemy|other team'?s?) (?:cakes?|plates?)\b"),
    "cherry_on_cake": re.compile(r"\bcherr(?:y|ies) (?:on|to the cake)\b|\bwith a cherry\b|\bput one on\b|"
                                 r"\bcrown\w*"),
}
_HOME = re.compile(r"\b(?:home|base|end zone|start zone|home zone|home area)\b")
_NOT_A_DESTINATION = frozenset({"by", "near", "beside", "nearest", "closest", "next", "from"})
_NUMBER = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "first": 1, "second": 2, "third": 3,
           "fourth": 4, "fifth": 5}
_NUM = r"(?:\d|one|two|three|four|five|first|second|third|fourth|fifth)"
_LISTED = {"plate": re.compile(rf"\bplates?\s+({_NUM}(?:\s*(?:,|and|&|or|then)\s*{_NUM})*)"),
           "waypoint": re.compile(rf"\bwaypoints?\s+({_NUM}(?:\s*(?:,|and|&|or|then)\s*{_NUM})*)")}
_MAX_FORCED = 4  # continuations the guide may force in one program


@dataclass(frozen=True)
class Cues:
    """What a command plainly asks for: task types, and mentioned numbers (with counts) per slot."""

    task_types: frozenset[str] = frozenset()
    numbers: dict[str, Counter[int]] = field(default_factory=dict)  # "plate" | "waypoint" -> mentions
    scores: frozenset[int] = frozenset()  # score estimates it gives ("announce a score of 21")
    # "build cakes on plates 2 and 4 and put a cherry on both": a cherry for each of those plates
    cherry_plates: frozenset[int] = frozenset()
    # "steal the ones on their plates 2 and 4 onto our plate 3": a steal from each of their plates named,
    # in order, each to the plate of ours said after it (None where none is)
    steal_from: tuple[int, ...] = ()
    steal_to: tuple[int | None, ...] = ()  # per plate of steal_from
    text: str = ""  # the command, normalized (what a repeated entry is checked against)


def _home_is_a_destination(low: str) -> bool:
    for m in _HOME.finditer(low):
        before = low[:m.start()].split()[-2:]
        if not _NOT_A_DESTINATION & set(before):
            return True
    return False


def _normal(command: str) -> str:
    low = command.lower().replace("_", " ").replace("#", " ")
    low = re.sub(r"\bwp\b", "waypoint", low)
    low = re.sub(r"\b(plates?|waypoints?) numbers?\b", r"\1", low)
    return " ".join(low.split())


# "navigate to our basket", "move to their plate one": the basket or their plate as a place to drive to
# is a go_to, not a cue for filling the basket or stealing.
_MOTION = frozenset({"go", "goes", "drive", "drives", "navigate", "navigates", "travel", "travels", "move",
                     "moves", "head", "heads", "get", "gets", "pass", "passes", "visit", "visits", "roll", "rolls",
                     "come", "comes", "over", "park", "parks", "stand", "stands", "reach", "reaches"})
_DESTINATION_CUES = frozenset({"fill_basket", "steal_cake"})
_ACTING = frozenset({"fill", "fills", "put", "puts", "drop", "drops", "dump", "dumps", "empty", "empties", "deliver",
                     "delivers", "load", "loads", "bring", "brings", "unload", "place", "places", "leave", "take",
                     "takes", "grab", "grabs", "snatch", "steal", "steals", "them", "cherries", "cake", "cakes",
                     "from"})  # "move the cake from their plate 2": a place taken from, not driven to


_PLACES = re.compile(r"\b(?:basket|plates?)\b")  # a cue that may name a place ("steal", "their cake" never do)


def _only_a_destination(low: str, cue: re.Pattern[str]) -> bool:
    """Every match of the cue names a place (the basket, their plate, not "steal" or "their cake") that is
    driven to (``_a_destination``: "go fill the basket" fills it)."""
    matches = list(cue.finditer(low))
    return bool(matches) and all(_PLACES.search(m.group(0)) and _a_destination(low, m.start())
                                 for m in matches)


def _value(word: str) -> int:
    """A number said as a digit or a word ("3", "three", "third")."""
    return int(word) if word.isdigit() else _NUMBER[word]


def _said(m: re.Match[str]) -> list[int]:
    """The numbers a slot pattern's match lists ("plates 2 and 4" -> [2, 4])."""
    return [_value(w) for w in re.findall(_NUM, m.group(1))]


def _listed(slot: str, text: str) -> list[int]:
    """The numbers ``text`` lists after the slot's word ("plates 1 and 3" -> [1, 3]), in order."""
    return [n for m in _LISTED[slot].finditer(text) for n in _said(m)]


def command_cues(command: str) -> Cues:
    low = _normal(command)
    types = {t for t, cue in _CUES.items() if cue.search(low)
             and not (t in _DESTINATION_CUES and _only_a_destination(low, cue))}
    if _home_is_a_destination(low):
        types.add("return_home")
    numbers: dict[str, Counter[int]] = {}
    for slot in _LISTED:
        found: Counter[int] = Counter(_listed(slot, low))
        for m in re.finditer(rf"\b(first|second|third|fourth|fifth) {slot}\b", low):  # "our fourth plate"
            found[_NUMBER[m.group(1)]] += 1
        numbers[slot] = found
    steal_from, steal_to = _steal_plates(low) if "steal_cake" in types else ((), ())
    # Their plates are stolen from or driven to, never built on: the plate numbers to cover are ours.
    numbers["plate"] -= Counter(n for m in _THEIR_PLATES.finditer(low) for n in _said(m))
    return Cues(frozenset(types), numbers, typed_numbers(command).get("score", frozenset()), _cherry_plates(low),
                steal_from, steal_to, low)


_THEIRS = ("their", "opponent", "enemy", "other team")
_THEIR_PLATES = re.compile(rf"\b(?:their|opponents?'?s?|enemy|other team'?s?)\s+plates?\s+({_NUM}(?:\s*(?:,|and|&|or|then)"
                           rf"\s*{_NUM})*)")


# Where a stolen cake goes: the first plate of ours said after their plate, in the same clause, with no
# other task's verb between ("from their plate 1 to plate #1", "over to our second plate", "onto our plate 3").
_TO_OURS = re.compile(rf"\b(?:to|onto|on|into)\s+(?:the\s+)?(?:our\s+|own\s+)?(?:plates?\s+({_NUM})\b|"
                      rf"({_NUM})\s+plate\b)")
_OTHER_TASK = re.compile(r"\b(?:build\w*|make|makes|assembl\w*|create\w*|legendary|cherr\w*|crown\w*|top|tops|"
                         r"wait\w*|pause\w*|drive\w*|travel\w*|visit\w*)\b")


def _steal_target(low: str, m: re.Match[str], next_start: int) -> int | None:
    clause = re.split(r"[.;]|\bwhile\b|\bmeanwhile\b", low[m.end():next_start])[0]
    to = _TO_OURS.search(clause)
    if to is None or _OTHER_TASK.search(clause[:to.start()]):
        return None
    return _value(to.group(1) or to.group(2))


def _steal_plates(low: str) -> tuple[tuple[int, ...], tuple[int | None, ...]]:
    """Their plates a command steals from, in the order said (not their plates it only drives to: "pass by
    their plate 2"), and for each the plate of ours its cake goes to (None: not said there)."""
    theirs = list(_THEIR_PLATES.finditer(low))
    stolen: list[int] = []
    to: list[int | None] = []
    for i, m in enumerate(theirs):
        if _a_destination(low, m.start()):
            continue
        target = _steal_target(low, m, theirs[i + 1].start() if i + 1 < len(theirs) else len(low))
        for n in _said(m):
            stolen.append(n)
            to.append(target)
    return tuple(stolen), tuple(to)


def _a_destination(low: str, at: int) -> bool:
    """The words before ``at`` make it a place driven to: a motion verb within four words, with no word of
    acting on cherries or cakes after it, or anywhere before in its sentence with only a route of places
    after it ("travel to the fourth brown stack, to center and then their plate 5"), or, for their plates,
    right after "to"."""
    before = re.findall(r"[a-z']+", re.split(r"[.;!?]", low[:at])[-1])
    if low.startswith(_THEIRS, at) and [w for w in before[-2:] if w != "the"][-1:] == ["to"]:
        return True  # "bs, to the enemy plate five": nothing is brought to their plates, so it is driven to
    near = before[-4:]
    moved = [i for i, w in enumerate(near) if _moving(w)]
    if moved and not _ACTING & set(near[moved[-1] + 1:]):
        return True
    moved = [i for i, w in enumerate(before) if _moving(w)]
    return bool(moved) and all(w in _ROUTE for w in before[moved[-1] + 1:])


def _moving(word: str) -> bool:
    return word in _MOTION or misspelt(word, _MOTION)  # "naviagte to the opponent's plate one"


# The words of a route: places and the words that join them ("to center and after that the pink stack 2").
_ROUTE = frozenset("""to at the then and after that next afterwards later finally over via a an our their opponent
opponents opponent's other team's field center centre middle of stack plate waypoint wp basket home support rack side
north south blue green brown yellow pink number one two three four five first second third fourth fifth""".split())


_ON_EACH = re.compile(r"\bcherr(?:y|ies)\b[^.;]*?\b(?:on|onto|to|for|top)\s+(?:both|each|every|all)\b|"
                      r"\b(?:top|crown|finish)\s+(?:both|each|every|all)\b[^.;]*?\bcherr")


def _cherry_plates(low: str) -> frozenset[int]:
    """The plates a "cherry on both / each of them" is for: those its sentence names."""
    for sentence in re.split(r"[.;!?]", low):
        if _ON_EACH.search(sentence):
            found = set(_listed("plate", sentence))
            if len(found) >= 2:
                return frozenset(found)
    return frozenset()


def missing(cues: Cues, words: list[str]) -> tuple[set[str], dict[str, set[int]]]:
    """The cued task types and numbers a (partial) program does not hold yet."""
    types = cues.task_types - set(words)
    used = _numbers_used(words)
    nums = {slot: {n for n in mentioned if used[slot][n] == 0} for slot, mentioned in cues.numbers.items()}
    if cues.cherry_plates:
        topped = _numbers_used(words, "cherry_on_cake")["plate"]
        nums["cherry_plate"] = {n for n in cues.cherry_plates if topped[n] == 0}
    if cues.steal_from:
        taken = Counter(f for f, _ in _steals(words))
        nums["steal_from"] = {n for n in cues.steal_from if taken[n] < cues.steal_from.count(n)}
    return types, {s: v for s, v in nums.items() if v}


def _steals(words: list[str]) -> list[tuple[int, int | None]]:
    """(their plate, our plate or None yet) of each steal_cake a (partial) program holds."""
    out: list[tuple[int, int | None]] = []
    for i, w in enumerate(words):
        if w == "steal_cake" and words[i + 1:i + 3] == ["opponent", "plate"] and i + 3 < len(words) \
                and words[i + 3].isdigit():
            to = words[i + 5] if words[i + 4:i + 5] == ["plate"] and i + 5 < len(words) else None
            out.append((int(words[i + 3]), int(to) if to is not None and to.isdigit() else None))
    return out


def _numbers_used(words: list[str], task: str | None = None) -> dict[str, Counter[int]]:
    """How often each plate (of ours) and waypoint number is used (by tasks of type ``task`` only, if given)."""
    used: dict[str, Counter[int]] = {"plate": Counter(), "waypoint": Counter()}
    current = None
    for before, prev, w in zip(["", ""] + words, [""] + words, words):
        if w in TASK_TYPES:
            current = w
        elif prev in used and w.isdigit() and before != "opponent" and (task is None or current == task):
            used[prev][int(w)] += 1
    return used


def _current_task(words: list[str]) -> str | None:
    return next((w for w in reversed(words) if w in TASK_TYPES), None)


# Task types that take a plate or a waypoint: what a continuation for a missing number may be (not
# go_to for a plate: forced, the model sent robots to stacks and supports instead).
_TAKES = {"plate": ("build_cake", "cherry_on_cake", "steal_cake"), "waypoint": ("go_to",),
          "cherry_plate": ("cherry_on_cake",), "steal_from": ("steal_cake",)}


# A small model sometimes writes an entry twice in a row ("wait 32 ; wait 32", "go_to center ; go_to
# center"): on three fresh held-out sets, 18 of its wrong programs did, against 3 whose command asked
# for it twice. So an entry equal to the one before it is a stutter unless the command says it twice
# (one of its values twice, or a word of repetition): decoding starts over with the stutter's last real
# choice (the last word where the grammar allowed another) banned at that point, so the model takes its
# next-best there (the entry that was to come next).
_REPEAT_WORDS = re.compile(r"\b(?:second|another|again|twice|one more)\b")
_BOUNDARIES = frozenset({";", "(", ")"})
_NOT_VALUES = frozenset(TASK_TYPES) | set(WRAPPERS) | {"plate", "stack", "support", "waypoint", "opponent",
                                                       "black_samurai", "orange_shogun", "any", "both"}
_SPELLED = {"center": r"cent(?:er|re)", "home": r"home|base|end zone|start zone"}
_RECIPE = re.compile(r"\bbrown\W+yellow\W+(?:and\W+)?pink\b")
MAX_RESTARTS = 3


class Stutter(Exception):
    """The program repeats an entry the command said once: ban ``token`` after ``prefix`` and start over."""

    def __init__(self, prefix: tuple[int, ...], token: int) -> None:
        super().__init__(f"stutter: ban token {token} after {len(prefix)} tokens")
        self.prefix = prefix
        self.token = token


def _said_twice(cues: Cues, entry: list[str]) -> bool:
    """The command asks for this entry more than once: a word of repetition, or one of its values said twice."""
    if _REPEAT_WORDS.search(cues.text):
        return True
    amounts = _amounts(entry)
    if amounts:  # "wait 8 ... hold on for twenty seconds" says wait twice, but each amount once
        said = Counter(number_values(cues.text))
        return all(said[v] >= 2 for v in amounts)
    task = next((w for w in entry if w in TASK_TYPES), None)
    text = _RECIPE.sub(" ", cues.text)  # "a brown yellow pink cake" names no stack
    for prev, w in zip([""] + entry, entry):
        if w.isdigit():  # a plate or waypoint said twice (a stack's number is read with its colour)
            if prev in cues.numbers and cues.numbers[prev][int(w)] >= 2:
                return True
        elif w not in _NOT_VALUES and len(re.findall(rf"\b(?:{_SPELLED.get(w, re.escape(w))})", text)) >= 2:
            return True
    if task == "return_home" and len(re.findall(rf"\b(?:{_SPELLED['home']})\b", cues.text)) >= 2:
        return True
    return task in _CUES and len(_CUES[task].findall(cues.text)) >= 2


def _amounts(entry: list[str]) -> list[int]:
    """The amounts an entry holds (seconds, cherries, a score), not the numbers of places."""
    return [n for before, n in _numbers_written(entry) if before not in ("plate", "waypoint") and before not in COLORS]


def _last_run(words: list[str]) -> tuple[int, int]:
    """(where the run of words since the last boundary (; ( )) starts, where that boundary is: -1 if none)."""
    cut = max((i for i, w in enumerate(words) if w in _BOUNDARIES), default=-1)
    return cut + 1, cut


class CoverageGuide:
    """Adjusts next-token logits (already grammar-masked) of one program's greedy decoding."""

    def __init__(self, cues: Cues, id_words: list[str], eos_id: int,
                 bans: dict[tuple[int, ...], set[int]] | None = None, stutters: bool = True) -> None:
        self.cues = cues
        self.words = id_words
        self.eos = eos_id
        self.bans = bans or {}  # token ids banned after a prefix (from stutters found on earlier passes)
        self.stutters = stutters  # raise Stutter at a repeated entry (the last pass does not)
        self._choices: list[bool] = []  # per position: did the grammar allow more than one token there
        self.ids = {w: i for i, w in enumerate(id_words)}
        self.task_ids = {t: self.ids[t] for t in TASK_TYPES if t in self.ids}
        self.wrapper_ids = [self.ids[w] for w in WRAPPERS if w in self.ids]
        self.digit_ids = {d: self.ids[str(d)] for d in range(10) if str(d) in self.ids}
        self.forced = 0
        self.want: set[str] | None = None  # task types the forced entry may take
        self.none_id = self.ids.get(NONE)

    def adjust(self, logits: Logits, so_far: list[int]) -> Logits:
        banned = self.bans.get(tuple(so_far))
        if banned:
            keep = _copy(logits)
            keep[list(banned)] = float("-inf")
            if bool((keep > float("-inf")).any()):
                logits = keep
        out = self._adjust(logits, so_far)
        del self._choices[len(so_far):]
        self._choices.append(int((out > float("-inf")).sum()) > 1)
        if self.stutters:
            self._check_stutter(out, so_far)
        return out

    def _check_stutter(self, logits: Logits, so_far: list[int]) -> None:
        """Raise Stutter when the token chosen ends an entry equal to the one before it."""
        nxt = int(logits.argmax())
        if nxt != self.eos and self.words[nxt] not in _BOUNDARIES:
            return
        words = [self.words[i] for i in so_far]
        start, cut = _last_run(words)
        if cut < 0 or words[cut] != ";" or start >= len(words):
            return
        entry = words[start:]
        p_start, _ = _last_run(words[:cut])
        if words[p_start:cut] != entry or _said_twice(self.cues, entry):
            return
        where = [i for i in range(start, len(so_far)) if self._choices[i]]
        if where:
            raise Stutter(tuple(so_far[:where[-1]]), so_far[where[-1]])

    def _adjust(self, logits: Logits, so_far: list[int]) -> Logits:
        words = [self.words[i] for i in so_far]
        if not words and self.none_id is not None and any(missing(self.cues, [])):
            # A clause with a plain cue ("basket", "funny", a plate number) holds an order: not ``none``.
            logits = _copy(logits)
            logits[self.none_id] = float("-inf")
        allowed = logits > float("-inf")
        if self.want is not None and any(bool(allowed[i]) for i in self.task_ids.values()):
            keep = [self.task_ids[t] for t in self.want if t in self.task_ids and bool(allowed[self.task_ids[t]])]
            if keep:
                logits = _only(logits, keep)
            self.want = None
            return logits
        if self.want is not None and self.wrapper_ids:
            logits = _copy(logits)
            logits[self.wrapper_ids] = float("-inf")  # a forced entry is one plain task
        if words and words[-1] in ("plate", "waypoint"):
            return self._steer_number(logits, words, words[-1])
        if words and words[-1] == "estimate_score" and self._unused_score(words):
            # "announce a score of 21": the estimate the command gives is written, not left out.
            digits = [i for i in self.digit_ids.values() if bool(allowed[i])]
            if digits:
                return _only(logits, digits)
        if int(logits.argmax()) == self.eos and self.forced < _MAX_FORCED:
            types, nums = missing(self.cues, words)
            want = set(types) | {t for slot in nums for t in _TAKES[slot]}
            others = _copy(allowed)
            others[self.eos] = False
            if want and bool(others.any()):
                logits = _copy(logits)
                logits[self.eos] = float("-inf")
                self.forced += 1
                self.want = want
        return logits

    def _unused_score(self, words: list[str]) -> bool:
        said = self.cues.scores
        if not said:
            return False
        written = {n for before, n in _numbers_written(words) if before == "estimate_score"}
        return any(n not in written for n in said)

    def _steer_steal(self, logits: Logits, words: list[str]) -> Logits | None:
        """A steal's plates from the steal cues: each of their plates named once, in order, to the plate of
        ours said after it; None where the cues say nothing of this slot."""
        cues = self.cues
        if words[-2] == "opponent":  # the plate stolen from
            taken = Counter(f for f, _ in _steals(words))
            left = [n for n in dict.fromkeys(cues.steal_from) if taken[n] < cues.steal_from.count(n)]
            keep = left[:1]  # the next one in the order said
        elif words[-4:-2] == ["opponent", "plate"] and words[-2].isdigit() and int(words[-2]) in cues.steal_from:
            target = cues.steal_to[cues.steal_from.index(int(words[-2]))]
            keep = [target] if target is not None else []
        else:
            keep = []
        ids = [self.digit_ids[d] for d in keep if d in self.digit_ids and bool(logits[self.digit_ids[d]] > float("-inf"))]
        return _only(logits, ids) if ids else None

    def _steer_number(self, logits: Logits, words: list[str], slot: str) -> Logits:
        if slot == "plate" and self.cues.steal_from and _current_task(words) == "steal_cake":
            steered = self._steer_steal(logits, words)
            if steered is not None:
                return steered
        mentioned = self.cues.numbers.get(slot, Counter())
        if slot == "plate" and _current_task(words) == "cherry_on_cake" and self.cues.cherry_plates:
            mentioned = Counter(self.cues.cherry_plates)  # one cherry for each of those plates
        if not mentioned:
            return logits
        # Only a repeat within one task type gives way ("plates 1 and 2": build 2, build 2 -> build 2,
        # build 1); "build on plate 2 and top it with a cherry" uses plate 2 twice, by two task types.
        used = _numbers_used(words, _current_task(words))[slot]
        best = int(logits.argmax())
        chosen = next((d for d, i in self.digit_ids.items() if i == best), None)
        if chosen is None or mentioned[chosen] == 0 or used[chosen] < mentioned[chosen]:
            return logits
        spare = [self.digit_ids[d] for d in mentioned if used[d] < mentioned[d] and d in self.digit_ids
                 and bool(logits[self.digit_ids[d]] > float("-inf"))]
        return _only(logits, spare) if spare else logits


def _numbers_written(words: list[str]) -> list[tuple[str, int]]:
    """Each number of a (partial) program (a run of digit words) with the word before it ("" at the start)."""
    out: list[tuple[str, int]] = []
    i = 0
    while i < len(words):
        if not words[i].isdigit():
            i += 1
            continue
        j = i
        while j < len(words) and words[j].isdigit():
            j += 1
        out.append((words[i - 1] if i else "", int("".join(words[i:j]))))
        i = j
    return out


def _copy(x: Logits) -> Logits:
    return x.clone() if hasattr(x, "clone") else x.copy()


def _only(logits: Logits, keep: list[int]) -> Logits:
    out = _copy(logits)
    out[:] = float("-inf")
    out[keep] = logits[keep]
    return out
