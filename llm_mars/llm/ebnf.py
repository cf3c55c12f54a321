"""A grammar matcher without torch: the EBNF that grammar.py and qa/query_text.py write, matched by text.

xgrammar (the matcher of the torch decoder) imports torch and transformers,
which cost seconds in a fresh process. This matcher reads the same EBNF
(rules ``name ::= ...`` of literals, character classes, groups,
alternatives, ``?``, ``*``, ``+``, ``{m}``, ``{m,}`` and ``{m,n}``) and
answers what the decoder asks of xgrammar, with its semantics: a token is
allowed when its text (a word token is spelt with a leading space, as
``TreeGenerator._make_compiler`` gives it to xgrammar) is a prefix of a
string the grammar can still produce; the stop token when the grammar can
end here.

A state is a set of stacks of what is left to match (a node, the rest of a
literal, a repetition's remaining count), the stacks expanded until each
starts with a literal or a character class, or is empty (the grammar may end).
The program grammar has no recursion, so the sets stay small.
"""
from __future__ import annotations

import re
from functools import lru_cache
from typing import Optional

# Nodes, by id: ("lit", text) | ("cls", ranges, negated) | ("seq", ids) | ("alt", ids) | ("rep", id, lo, hi)
# | ("ref", rule). Stack items: ("n", id) a whole node, ("l", id, offset) the rest of a literal,
# ("r", id, lo, hi) repetitions still to come (hi None: unbounded). A stack is (item, rest) or None (empty).
Stack = Optional[tuple]

_TOKEN = re.compile(r'\s+|"(?:[^"\\]|\\.)*"|\[(?:[^\]\\]|\\.)*\]|::=|[A-Za-z_][A-Za-z0-9_.-]*|'
                    r'\{\s*\d+\s*(?:,\s*\d*\s*)?\}|[()|?*+]')
_ESCAPES = {"n": "\n", "t": "\t", "r": "\r", "\\": "\\", '"': '"', "]": "]", "[": "[", "-": "-"}


class GrammarError(ValueError):
    """EBNF this matcher does not read."""


def _unescape(body: str) -> str:
    out, i = [], 0
    while i < len(body):
        ch = body[i]
        if ch == "\\" and i + 1 < len(body):
            nxt = body[i + 1]
            if nxt not in _ESCAPES:
                raise GrammarError(f"escape \\{nxt} not supported")
            out.append(_ESCAPES[nxt])
            i += 2
        else:
            out.append(ch)
            i += 1
    return "".join(out)


class Grammar:
    """An EBNF grammar (root rule ``root``) parsed into nodes."""

    def __init__(self, ebnf: str) -> None:
        self.nodes: list[tuple] = []
        self.rules: dict[str, int] = {}
        for line in ebnf.splitlines():
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            name, sep, body = line.partition("::=")
            name = name.strip()
            if not sep or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.-]*", name):
                raise GrammarError(f"not a rule: {line!r}")
            if name in self.rules:
                raise GrammarError(f"rule {name!r} defined twice")
            self.rules[name] = self._parse(body)
        if "root" not in self.rules:
            raise GrammarError("no root rule")
        for node in self.nodes:
            if node[0] == "ref" and node[1] not in self.rules:
                raise GrammarError(f"rule {node[1]!r} is used but not defined")

    def _add(self, node: tuple) -> int:
        self.nodes.append(node)
        return len(self.nodes) - 1

    def _parse(self, body: str) -> int:
        pos = 0
        tokens: list[str] = []
        while pos < len(body):
            m = _TOKEN.match(body, pos)
            if m is None:
                raise GrammarError(f"cannot read {body[pos:pos + 20]!r}")
            if not m.group(0).isspace():
                tokens.append(m.group(0))
            pos = m.end()
        self._tokens, self._at = tokens, 0
        node = self._alternatives()
        if self._at != len(tokens):
            raise GrammarError(f"unexpected {tokens[self._at]!r}")
        return node

    def _peek(self) -> str | None:
        return self._tokens[self._at] if self._at < len(self._tokens) else None

    def _alternatives(self) -> int:
        options = [self._sequence()]
        while self._peek() == "|":
            self._at += 1
            options.append(self._sequence())
        return options[0] if len(options) == 1 else self._add(("alt", tuple(options)))

    def _sequence(self) -> int:
        items = []
        while self._peek() not in (None, "|", ")"):
            items.append(self._postfix())
        if not items:
            return self._add(("lit", ""))
        return items[0] if len(items) == 1 else self._add(("seq", tuple(items)))

    def _postfix(self) -> int:
        node = self._primary()
        while True:
            tok = self._peek()
            if tok in ("?", "*", "+"):
                self._at += 1
                lo, hi = {"?": (0, 1), "*": (0, None), "+": (1, None)}[tok]
            elif tok is not None and tok.startswith("{"):
                self._at += 1
                inner = tok[1:-1].replace(" ", "")
                if "," in inner:
                    a, b = inner.split(",")
                    lo, hi = int(a), (int(b) if b else None)
                else:
                    lo = hi = int(inner)
            else:
                return node
            node = self._add(("rep", node, lo, hi))

    def _primary(self) -> int:
        tok = self._peek()
        if tok is None:
            raise GrammarError("unexpected end of rule")
        self._at += 1
        if tok == "(":
            node = self._alternatives()
            if self._peek() != ")":
                raise GrammarError("unclosed group")
            self._at += 1
            return node
        if tok.startswith('"'):
            return self._add(("lit", _unescape(tok[1:-1])))
        if tok.startswith("["):
            return self._add(_char_class(tok[1:-1]))
        if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.-]*", tok):
            return self._add(("ref", tok))
        raise GrammarError(f"unexpected {tok!r}")

    # ------------------------------------------------------------ matching
    def start(self) -> frozenset[Stack]:
        return self.closure({(("n", self.rules["root"]), None)})

    def closure(self, stacks: set[Stack]) -> frozenset[Stack]:
        """The stacks expanded until each starts with a literal's rest or a character class, or is empty."""
        out: set[Stack] = set()
        seen: set[Stack] = set()
        work = list(stacks)
        nodes, rules = self.nodes, self.rules
        while work:
            st = work.pop()
            if st in seen:
                continue
            seen.add(st)
            if st is None:
                out.add(None)
                continue
            item, rest = st
            kind = item[0]
            if kind == "l":
                out.add(st)
            elif kind == "r":
                _, child, lo, hi = item
                left = None if hi is None else hi - 1
                if lo > 0:
                    work.append((("n", child), (("r", child, lo - 1, left), rest)))
                else:
                    work.append(rest)
                    if hi is None or hi > 0:
                        work.append((("n", child), (("r", child, 0, left), rest)))
            else:
                node = nodes[item[1]]
                t = node[0]
                if t == "lit":
                    work.append((("l", item[1], 0), rest) if node[1] else rest)
                elif t == "cls":
                    out.add(st)
                elif t == "seq":
                    s = rest
                    for child in reversed(node[1]):
                        s = (("n", child), s)
                    work.append(s)
                elif t == "alt":
                    work.extend((("n", child), rest) for child in node[1])
                elif t == "rep":
                    work.append((("r", node[1], node[2], node[3]), rest))
                else:  # ref
                    work.append((("n", rules[node[1]]), rest))
        return frozenset(out)

    def step(self, state: frozenset[Stack], ch: str) -> frozenset[Stack]:
        """The state after one more character."""
        nxt: set[Stack] = set()
        nodes = self.nodes
        for st in state:
            if st is None:
                continue
            item, rest = st
            if item[0] == "l":
                text, off = nodes[item[1]][1], item[2]
                if text[off] == ch:
                    nxt.add((("l", item[1], off + 1), rest) if off + 1 < len(text) else rest)
            elif _in_class(nodes[item[1]], ch):
                nxt.add(rest)
        return self.closure(nxt) if nxt else frozenset()

    def consume(self, state: frozenset[Stack], text: str) -> frozenset[Stack]:
        for ch in text:
            if not state:
                break
            state = self.step(state, ch)
        return state


def _char_class(body: str) -> tuple:
    negated = body.startswith("^")
    if negated:
        body = body[1:]
    chars = _unescape(body) if "\\" in body else body
    ranges, i = [], 0
    while i < len(chars):
        if i + 2 < len(chars) and chars[i + 1] == "-":
            ranges.append((chars[i], chars[i + 2]))
            i += 3
        else:
            ranges.append((chars[i], chars[i]))
            i += 1
    return ("cls", tuple(ranges), negated)


def _in_class(node: tuple, ch: str) -> bool:
    inside = any(a <= ch <= b for a, b in node[1])
    return inside != node[2]


@lru_cache(maxsize=512)
def grammar(ebnf: str) -> Grammar:
    """The parsed grammar of an EBNF text (per-command grammars repeat: parsed once each)."""
    return Grammar(ebnf)


class TokenMatcher:
    """Grammar state over a vocabulary: the tokens allowed next, and accepting one (xgrammar's semantics)."""

    def __init__(self, ebnf: str, token_texts: dict[int, str], stop_id: int) -> None:
        """``token_texts``: the tokens that may ever be allowed, by id, with the text each stands for."""
        self.grammar = grammar(ebnf)
        self.texts = token_texts
        self.stop = stop_id
        self.state = self.grammar.start()
        self.done = False

    def allowed(self) -> list[int]:
        """Ids (of ``token_texts`` and the stop token) the grammar admits next."""
        if self.done:
            return []
        g, state = self.grammar, self.state
        out = [self.stop] if None in state else []
        after: dict[str, frozenset[Stack]] = {}  # first character -> state after it (shared by many tokens)
        for i, text in self.texts.items():
            if not text:
                continue
            first = after.get(text[0])
            if first is None:
                first = after[text[0]] = g.step(state, text[0])
            if first and (len(text) == 1 or g.consume(first, text[1:])):
                out.append(i)
        return out

    def accept(self, token_id: int) -> bool:
        if self.done:
            return False
        if token_id == self.stop:
            if None not in self.state:
                return False
            self.done = True
            return True
        text = self.texts.get(token_id)
        if not text:
            return False
        nxt = self.grammar.consume(self.state, text)
        if not nxt:
            return False
        self.state = nxt
        return True

    def is_terminated(self) -> bool:
        return self.done
