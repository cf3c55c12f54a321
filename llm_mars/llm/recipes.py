"""A cake's recipe said by its layers, read out of a sentence before the model reads it.

"build a cake on plate 4 with brown at the bottom and pink on top", "2 layers, yellow bottom pink
top, on plate 2", "cream at the bottom, then sponge, then icing on top": the program language has
no words for such a recipe that the model was taught, and a small model turns the colours into
takes of stacks. So the recipe is cut out of the sentence (the model reads "build a cake on plate
4") and given to that sentence's cakes afterwards (``apply_recipes``): the cakes on the plates said
next to it, or every cake of the sentence when it names no plate.

The legendary order (brown, yellow, pink from the bottom) is left to ``references``, which names it
``legendary``. Colours of stacks to take ("grab the brown and yellow layers") are no recipe.
Pure and deterministic.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from ..field import LEGENDARY_RECIPE
from .program import MAX_RECIPE_LAYERS, Program, Task, Wrapper

_COLOR = r"(?:brown|yellow|pink)"
# Where a colour sits in the cake, said after it ("brown at the bottom", "pink on top", "yellow bottom").
_WHERE = (r"(?:\s+(?:layers?\s+)?(?:(?:goes|go|is|sits|comes)\s+)?(?:(?:right|just|up|all\s+the\s+way)\s+)?(?:(?:at|on|in|as)\s+)?(?:the\s+(?:very\s+)?)?"
          r"(?P<w{i}>bottom|botom|bottem|base|top|middle|center|centre|filling|first|last)(?:\s+of\s+(?:it|the\s+cake))?)?")
_JOIN = (r"(?:\s*(?:,|\band\b|\bn\b|&|\bthen\b|\bthan\b|\bwith\b|\bover\b|\babove\b|\bof\b|\bunder\b|\bbelow\b|"
         r"\bbeneath\b|\bunderneath\b|\bon\b|-+|/|>|\+)\s*|\s+)+(?:(?:a|an|the|that|this|some|one)\s+)?"
         r"(?:(?:nice|lovely|gorgeous|beautiful|delicious|sweet|fresh|tasty|yummy|fluffy|creamy|soft|thick)\s+)?")
# "pink over brown", "pink on top of brown", "a pink-on-brown cake": said from the top down.
_TOP_DOWN = re.compile(r"^[^\s-]+(?:\s+layers?)?(?:\s+|-)(?:over|above|atop|on top of|on)(?:\s|-)", re.I)
RECIPE_PATTERN = (
    r"(?:\b(?:each\s+)?with\s+(?:a\s+|an\s+)?)?\b(?P<c0>{c})\b(?:\s+layers?)?{w0}".format(c=_COLOR, w0=_WHERE.format(i=0, color=_COLOR))
    + "".join(r"(?:{j}\b(?P<c{i}>{c})\b(?:\s+(?:layers?|ones?))?{w})?".format(j=_JOIN, c=_COLOR, i=i,
                                                                  w=_WHERE.format(i=i, color=_COLOR))
              for i in range(1, MAX_RECIPE_LAYERS)))
_RECIPE = re.compile(RECIPE_PATTERN, re.I)
_CAKE_WORDS = re.compile(r"\b(?:cakes?|build\w*|bild|make|bake\w*|layers?|plates?)\b", re.I)
# Colours of stacks to pick up: "grab brown n yellow layers", "the pink stack", "yellow layers from stack 2".
_TAKE_BEFORE = re.compile(r"\b(?:grab\w*|take\w*|pick\w*|get|gets|fetch\w*|collect\w*|load\w*|bring\w*)\s+(?:up\s+)?"
                          r"(?:the\s+|some\s+|all\s+)?(?:\w+\s+)?$", re.I)
_STACK_AFTER = re.compile(r"\s*(?:stacks?|ones?|pile|layers?\s+(?:from|off|at|of|by|next|near|beside))\b", re.I)
_PLATES = re.compile(r"\bplates?\s*(\d(?:\s*(?:,|and|&|n)\s*\d)*)|(?<=\bon )(?:our\s+)?(home)\b|"
                     r"(?<=\bat )(?:our\s+)?(home)\b", re.I)
_LAYERS_AFTER_PLATE = re.compile(r"(\bplates?\s+\d)\s*,?\s*\d\s*-?\s*layers?\b(?!\s+(?:from|of|off)\b)", re.I)
_RANK = {"bottom": 0, "botom": 0, "bottem": 0, "base": 0, "first": 0, "middle": 1, "center": 1, "centre": 1, "filling": 1, "top": 2,
         "last": 2}


@dataclass(frozen=True)
class Recipe:
    colours: tuple[str, ...]  # bottom to top
    plates: tuple[str, ...]  # the plates of ours it is said for ("plate_2"); () = every cake of the sentence


def _ordered(m: re.Match[str]) -> tuple[str, ...]:
    said = [(m.group(f"c{i}").lower(), (m.group(f"w{i}") or "").lower()) for i in range(MAX_RECIPE_LAYERS)
            if m.group(f"c{i}")]
    if _TOP_DOWN.match(m.group(0)[m.start("c0") - m.start():]):
        said.reverse()
    # "the pink and brown layers, pink on the bottom": a colour named, then placed, is one layer
    # ("brown at the bottom, then brown, yellow on top" is two brown layers)
    said = [(c, w) for k, (c, w) in enumerate(said) if w or not any(c == c2 and w2 for c2, w2 in said[k + 1:])]
    ranked = sorted(range(len(said)), key=lambda k: (_RANK.get(said[k][1], 1), k))
    return tuple(said[k][0] for k in ranked)


_LEGENDARY_AFTER = re.compile(r"[^.;!?]*?\b(?:actually|no|wait|instead|make\s+it|scratch\s+that)\b[^.;!?]*\blegendary\b|"
                              r"\s*,\s*legendary\s*(?:[.;!?]|$)", re.I)
_NEXT_ORDER = re.compile(r"\bthen\b|;", re.I)


_CAKE_ON = re.compile(r"^\s*(?:layers?\s+)?cakes?\s+(?:on|at|onto|for)\s+(?:our\s+)?$", re.I)


def _plates_near(sentence: str, start: int, end: int) -> tuple[str, ...]:
    """The plates said nearest the recipe in its sentence, before or after it."""
    before = [p for p in _PLATES.finditer(sentence, 0, start)]
    after = [p for p in _PLATES.finditer(sentence, end)]
    near = ([(start - before[-1].end(), before[-1].end(), start, before[-1])] if before else []) + \
        ([(after[0].start() - end, end, after[0].start(), after[0])] if after else [])
    if not near:
        return ()
    # a plate across a "then" is the next order's ("builds on plate 2 a cake with two layers, brown and pink,
    # and then the same on plate 4")
    if after and _CAKE_ON.match(sentence[end:after[0].start()]):
        # "a legendary cake on plate 2 and a 1 layer brown cake on plate 4": the plate of the cake it describes
        near = near[-1:]
    m = min(near, key=lambda d: (bool(_NEXT_ORDER.search(sentence, d[1], d[2])), d[0]))[3]
    if m.group(1) is None:
        return ("plate_5",)  # the home plate
    return tuple(f"plate_{d}" for d in re.findall(r"\d", m.group(1)))


# A cake of one colour: "a cake of two brown layers", "just 2 layers of pink", "an all-brown cake, 3 layers".
_COUNT = r"(?P<n>[123]|one|two|three|single)"
_ONE_COLOUR = re.compile(
    rf"\b(?P<n3>[123]|one|two|three|single)[- ]?(?:layer|tier)(?:ed)?\s+(?P<c4>{_COLOR})(?=\s+cake\b)|"  # "a one-layer pink cake"
    rf"\s*,?\s*\b(?:of\s+|with\s+)?(?:just\s+|only\s+)?{_COUNT}\s+(?P<c>{_COLOR})\s+layers?\b|"
    rf"\s*,?\s*\b(?:of\s+|with\s+)?(?:just\s+|only\s+)?(?P<n2>[123]|one|two|three)\s+layers?\s+of\s+(?P<c2>{_COLOR})\b|"
    rf"\b(?P<all>all[- ](?P<c3>{_COLOR}|sponge|cream|icing))\b|"
    # "2 cakes, plates 1 and 2, both 1 layer pink": every cake of the sentence
    rf"\s*,?\s*\b(?P<every>both|each|all)\s+(?P<n4>[123]|one|two|three|single)[- ]?layers?\s+(?:of\s+)?(?P<c5>{_COLOR})\b", re.I)
_NICKNAME = {"sponge": "brown", "cream": "yellow", "icing": "pink"}  # (the aliases leave "all-sponge" as typed)
_COUNTS = {"1": 1, "2": 2, "3": 3, "one": 1, "two": 2, "three": 3, "single": 1}
_LAYERS_SAID = re.compile(r"\b(?P<n>[123]|one|two|three)[- ]?layers?\b", re.I)


def _one_colour(sentence: str) -> tuple[str, list[Recipe]]:
    out, recipes = sentence, []
    for m in reversed(list(_ONE_COLOUR.finditer(sentence))):
        first = next(m.start(g) for g in ("n", "n2", "n3", "all", "every") if m.group(g))
        if _TAKE_BEFORE.search(sentence[:first]) or _STACK_AFTER.match(sentence, m.end()):
            continue  # "take the two brown layers from stack 1": layers to take
        colour = (m.group("c") or m.group("c2") or m.group("c3") or m.group("c4") or m.group("c5")).lower()
        colour = _NICKNAME.get(colour, colour)
        if m.group("all"):
            said = _LAYERS_SAID.search(sentence)
            n = _COUNTS[said.group("n").lower()] if said else 3
            before = re.sub(r"\ban\s+$", "a ", out[:m.start()])  # "an all-brown cake" -> "a cake"
            new = before + out[m.end():].lstrip("- ")
        else:
            # (one layer is a cake of that colour: a gripper puts down a stack's whole load)
            n = _COUNTS[(m.group("n") or m.group("n2") or m.group("n3") or m.group("n4")).lower()]
            # ("put a single pink layer on plate 2": the layer is the cake said)
            cake = "" if re.search(r"\bcakes?\b", sentence, re.I) else " a cake"
            new = re.sub(r"\b(?:an?|the)\s*$", "", out[:m.start()]) + cake + out[m.end():]
        recipes.append(Recipe((colour,) * n, () if m.group("every") else _plates_near(sentence, m.start(), m.end())))
        out = re.sub(r"\s{2,}", " ", new)
    return out, recipes[::-1]


def _to_count(sentence: str, colours: tuple[str, ...], m: re.Match[str]) -> tuple[str, ...]:
    """The colours said, up to the layer count the sentence says ("a three-layer cake with brown at the bottom and
    yellow in the middle": any top will do; the legendary one where the colours said begin it, else the top
    colour again). The count is the one said last before the colours in their clause, and the colours said do
    not reach the top."""
    counts = [c for c in _LAYERS_SAID.finditer(sentence, 0, m.start())
              if not re.search(r"\bthen\b|\band\b|[;.,]", sentence[c.end():m.start()], re.I)
              or re.fullmatch(r"(?:\s*cake\s+(?:on\s+)?(?:our\s+)?plate\s+\d)?\s*[,:]?\s*(?:with\s+)?", sentence[c.end():m.start()],
                              re.I)]
    if not counts or any((m.group(f"w{i}") or "").lower() in ("top", "last") for i in range(MAX_RECIPE_LAYERS)):
        return colours
    n = _COUNTS[counts[-1].group("n").lower()]
    if len(colours) >= n:
        return colours
    if colours == LEGENDARY_RECIPE[:len(colours)]:
        return LEGENDARY_RECIPE[:n]
    return colours + (colours[-1],) * (n - len(colours))


# A colour said twice ("brown brown"), and a colour said right before or after such a pair.
_PAIR = re.compile(rf"\b({_COLOR})\s+\1\b", re.I)
_COLOR_BEFORE = re.compile(rf"\b{_COLOR}\s*,?\s*(?:(?:and|n|then)\s+)?$", re.I)
_COLOR_AFTER = re.compile(rf"\s*,?\s*(?:(?:and|n|then)\s+)?{_COLOR}\b", re.I)


# Two colours said together as one cake's layers ("brown and pink", "pink-on-brown"), beside a cake of one colour.
_RECIPE_OF_SEVERAL = re.compile(rf"\b{_COLOR}\b(?:\s*(?:,|and|&|-|/|then|on|over)\s*){_COLOR}\b", re.I)


def cut_recipes(sentence: str) -> tuple[str, list[Recipe]]:
    """The sentence without the recipes said by layers in it, and those recipes."""
    if not _CAKE_WORDS.search(sentence):
        return sentence, []
    sentence, single = _one_colour(sentence)
    if single and not _RECIPE_OF_SEVERAL.search(sentence):
        return sentence, single
    # "a brown sponge layer" reads "brown brown layer" once sponge is named by its colour: one layer.
    # ("brwn brwn pink" is a list of three layers: a colour beside the pair is no sponge said by its colour)
    # ("brown sponge, yellow cream and pink icing": every colour said twice, each pair one layer)
    every = len(_PAIR.findall(sentence)) > 1

    def one_layer(m: re.Match[str]) -> str:
        listed = _COLOR_BEFORE.search(m.string, 0, m.start()) or _COLOR_AFTER.match(m.string, m.end())
        return m.group(1) if every or not listed else m.group(0)

    sentence = _PAIR.sub(one_layer, sentence)
    out, recipes = sentence, []
    for m in reversed(list(_RECIPE.finditer(sentence))):
        colours = _ordered(m)
        positioned = any(m.group(f"w{i}") for i in range(MAX_RECIPE_LAYERS))
        if len(colours) < 2 and not positioned:
            continue  # "a brown cake", "the pink one": a colour, not a recipe said by its layers
        if _TAKE_BEFORE.search(sentence[:m.start()]) or _STACK_AFTER.match(sentence, m.end()):
            continue
        # "brown n pink... actually make it three layers, legendary": the cake said again, legendary, has no recipe
        legendary = _LEGENDARY_AFTER.match(sentence, m.end()) is not None
        if not legendary:
            recipes.append(Recipe(_to_count(sentence, colours, m), _plates_near(sentence, m.start(), m.end())))
        rest = out[m.end():].lstrip(" ,")
        out = (out[:m.start()].rstrip(" ,." if legendary else " ,") + ("" if not rest or not rest[0].isalnum() else " ")
               + rest).strip()
    # "cake on plate 1, 2 layers": a count of layers said right after the plate reads as another plate.
    out = _LAYERS_AFTER_PLATE.sub(r"\1", out)
    return out, single + recipes[::-1]


def _with_recipe(t: Task, recipes: list[Recipe]) -> Task:
    if t.type != "build_cake":
        return t
    for r in recipes:
        if not r.plates or t.params.get("plate") in r.plates:
            if r.colours == LEGENDARY_RECIPE:
                return Task(t.robot, t.type, {**t.params, "recipe": "legendary"})
            return Task(t.robot, t.type, {**t.params, "recipe": "any", "colors": " ".join(r.colours)})
    return t


def apply_recipes(prog: Program, recipes: list[Recipe]) -> Program:
    """The sentence's program with its cakes built to the recipes said beside them."""
    if not recipes:
        return prog
    return Program(tuple((who, _with_recipe(it, recipes) if isinstance(it, Task) else
                          Wrapper(it.kind, it.value, tuple(_with_recipe(t, recipes) for t in it.tasks)))
                         for who, it in prog.items))
