"""What the qa adapter writes: a query over a context's facts, in a few plain words.

The qa adapter does not write the answer sentence. It reads the operator's
question into a query,

    "How many cherries did the shogun pick up at 40 s?"  ->  count cherries collected
    "What did Black Samurai put on plate 1?"              ->  state plate 1
    "Where was opponent 2 last seen?"                     ->  location opponent 2
    "Who has more collisions, samurai or shogun?"         ->  compare collisions

and the answer is that query's truth over the context (grader.truth), the
same sentence the reference answerer says. Every fact of an answer is then a
fact of the context: the model chooses what is asked, the context supplies
what is true. In a spike on this machine a tiny adapter that had to copy or
count facts out of a raw context answered 31% right; as a reader of questions
(a closed set of about 50 queries, decoded under a grammar) it has only the
part a language model is good at.

Who is asked about and when come from the question's names and times
(questions.who_and_when), as for the reference answerer.
"""
from __future__ import annotations

from .facts import COLORS
from .questions import (COMPARE_SUBJECTS, COUNT_SUBJECTS, PLATE_NUMBERS, SCORE_PARTS, Query, QuestionError,
                        who_and_when)

# Every word below is a word of the shipped tokenizer (a test checks it), so a query is
# a handful of whole tokens.
_SUBJECT_WORDS: dict[str, str] = {
    "cherries_held": "cherries held", "layers_held": "layers held", "sorted_cakes": "sorted cakes",
    "unsorted_cakes": "unsorted cakes", "cherries_collected": "cherries collected",
    "cherries_in_basket": "cherries basket", "cakes_stolen": "cakes stolen", "collisions": "collisions",
    "failures": "failures", "cakes_placed": "cakes placed",
}
_STATE_WORDS: dict[str, str] = {"at_base": "base", "funny_action": "funny", "tree_status": "tree",
                                "estimate": "estimate"}
_PART_WORDS: dict[str, str] = {"cake_layers": "layers", "legendary": "legendary", "cake_cherries": "cherries",
                               "basket": "basket", "end_zone": "home", "funny_action": "funny"}
_OPPONENT_WORDS: dict[str, str] = {"opponent_1": "1", "opponent_2": "2"}

Key = tuple[str, str, "str | None"]  # (kind, subject, param)


def _all_queries() -> dict[Key, str]:
    out: dict[Key, str] = {}
    for s in COUNT_SUBJECTS:
        if s == "color_layers":
            out.update({("count", s, c): f"count layers {c}" for c in COLORS})
        else:
            out[("count", s, None)] = f"count {_SUBJECT_WORDS[s]}"
    out.update({("state", s, None): f"state {w}" for s, w in _STATE_WORDS.items()})
    out.update({("state", "plate", n): f"state plate {n}" for n in PLATE_NUMBERS})
    out[("location", "robot", None)] = "location robot"
    out.update({("location", "opponent", o): f"location opponent {w}" for o, w in _OPPONENT_WORDS.items()})
    out[("why_failed", "last_failure", None)] = "why failed"
    out[("doing", "now", None)] = "doing now"
    out[("next", "next_action", None)] = "next action"
    out[("score", "total", None)] = "score team"
    out[("score", "opponent", None)] = "score opponent"
    out.update({("score", "part", p): f"score from {_PART_WORDS[p]}" for p in SCORE_PARTS})
    out.update({("compare", s, None): f"compare {_SUBJECT_WORDS[s]}" for s in COMPARE_SUBJECTS})
    return out


QUERIES: dict[Key, str] = _all_queries()
_WITH_PARAM = frozenset({("count", "color_layers"), ("score", "part"), ("location", "opponent"),
                         ("state", "plate")})
_BY_TEXT: dict[str, Key] = {text: key for key, text in QUERIES.items()}
# Kinds about the team or an opponent, never about the robot the question may name.
_TEAM_KINDS = frozenset({"score", "compare"})


def about_team(kind: str, subject: str) -> bool:
    """A query about the team or an opponent: it names none of our robots, whoever the question names."""
    return kind in _TEAM_KINDS or (kind == "location" and subject == "opponent")


def query_text(kind: str, subject: str, param: str | None = None) -> str:
    """The words of a query ("count layers pink"); raises QuestionError for a query there is none of."""
    key = (kind, subject, param if (kind, subject) in _WITH_PARAM else None)
    if key not in QUERIES:
        raise QuestionError(f"no query for kind {kind!r}, subject {subject!r}, param {param!r}")
    return QUERIES[key]


def query_words() -> list[str]:
    """Every word a query may use, sorted (the grammar's alphabet; a test checks the tokenizer has them)."""
    return sorted({w for text in QUERIES.values() for w in text.split()})


def query_ebnf() -> str:
    """The grammar of queries: exactly the texts of QUERIES, each word a literal with a leading space."""
    alts = [" ".join(f'" {w}"' for w in text.split()) for text in sorted(QUERIES.values())]
    return "root ::= " + " | ".join(f"({a})" for a in alts) + "\n"


def parse_query(words: str | list[str], question: str) -> Query:
    """The Query a query text stands for, about the robot and time the question names."""
    text = " ".join(words.split() if isinstance(words, str) else words)
    if text not in _BY_TEXT:
        raise QuestionError(f"{text!r} is not a query (queries: {', '.join(sorted(_BY_TEXT)[:4])}, ...)")
    kind, subject, param = _BY_TEXT[text]
    robot, at_s = who_and_when(question)
    if about_team(kind, subject):
        robot = None
    return Query(kind, subject, robot, at_s, param)
