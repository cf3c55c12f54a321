"""The BT.CPP v4 scripting language (Script, ScriptCondition, Precondition, _skipIf...).

Supported: statements separated by ';'; assignments ``a := 1`` (create or overwrite),
``a = 1`` (the entry must exist), ``+= -= *= /=``; arithmetic ``+ - * /``, string
concatenation ``..``, comparisons ``== != < > <= >=`` (chainable, as in BT.CPP),
``&& || !``, bitwise ``& | ^ ~``, ternary ``c ? a : b``, parentheses; literals: integers,
reals, 'single-quoted strings', true/false; ``@key`` reads the root blackboard.

A script is compiled once into nested closures, so ticking a Script node costs no parsing.
Numbers stay Python ints while every operand is an int (BT.CPP computes in double; the
results compare equal), division always gives a float.
"""
from __future__ import annotations

import re
from typing import Any, Callable, Protocol

from .errors import BlackboardError, BTRuntimeError, ScriptSyntaxError


class ScriptEnv(Protocol):
    def get(self, key: str) -> Any: ...
    def set(self, key: str, value: Any) -> None: ...
    def has(self, key: str) -> bool: ...


Compiled = Callable[[ScriptEnv], Any]

_TOKEN = re.compile(r"""
    (?P<ws>\s+)
  | (?P<real>\d+\.\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+)
  | (?P<int>0x[0-9a-fA-F]+|\d+)
  | (?P<str>'[^']*')
  | (?P<name>@?[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>:=|\+=|-=|\*=|/=|==|!=|<=|>=|&&|\|\||\.\.|[-+*/<>=!~&|^?:;()])
""", re.VERBOSE)

_FALSE_STRINGS = ("false", "False", "FALSE", "0")
_TRUE_STRINGS = ("true", "True", "TRUE", "1")


def to_bool(value: Any) -> bool:
    """BT.CPP's cast<bool>: numbers are true when non-zero; strings must spell a boolean."""
    if isinstance(value, str):
        if value in _TRUE_STRINGS:
            return True
        if value in _FALSE_STRINGS:
            return False
        raise BTRuntimeError(f"script: cannot use the string {value!r} as a boolean")
    return bool(value)


def _to_number(value: Any) -> int | float:
    if isinstance(value, (int, float)):
        return value
    if isinstance(value, str):
        try:
            return int(value)
        except ValueError:
            try:
                return float(value)
            except ValueError:
                raise BTRuntimeError(f"script: cannot compare the string {value!r} with a number") from None
    raise BTRuntimeError(f"script: not a number: {value!r}")


def _tokenize(code: str) -> list[tuple[str, str, int]]:
    tokens: list[tuple[str, str, int]] = []
    pos = 0
    while pos < len(code):
        m = _TOKEN.match(code, pos)
        if m is None:
            raise ScriptSyntaxError(f"script {code!r}: unexpected character {code[pos]!r} at column {pos + 1}")
        kind = m.lastgroup or ""
        if kind != "ws":
            tokens.append((kind, m.group(), pos))
        pos = m.end()
    tokens.append(("end", "", len(code)))
    return tokens


def _arith(op: str, a: Any, b: Any) -> Any:
    if op == "+" and isinstance(a, str) and isinstance(b, str):
        return a + b
    a = _to_number(a)
    b = _to_number(b)
    if op == "+":
        return a + b
    if op == "-":
        return a - b
    if op == "*":
        return a * b
    if b == 0:
        raise BTRuntimeError("script: division by zero")
    return a / b


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def _compare(op: str, a: Any, b: Any) -> bool:
    if isinstance(a, str) and isinstance(b, str):
        if op == "==":
            return a == b
        if op == "!=":
            return a != b
    else:
        a = _to_number(a)
        b = _to_number(b)
        if op == "==":
            return a == b if not (isinstance(a, float) or isinstance(b, float)) else abs(a - b) <= 1.2e-7
        if op == "!=":
            return not _compare("==", a, b)
    if op == "<":
        return a < b
    if op == ">":
        return a > b
    if op == "<=":
        return a <= b
    return a >= b


class _Parser:
    def __init__(self, code: str) -> None:
        self.code = code
        self.tokens = _tokenize(code)
        self.i = 0

    def error(self, what: str) -> ScriptSyntaxError:
        kind, text, pos = self.tokens[self.i]
        found = "end of script" if kind == "end" else repr(text)
        return ScriptSyntaxError(f"script {self.code!r}: {what}, found {found} at column {pos + 1}")

    def peek(self) -> tuple[str, str, int]:
        return self.tokens[self.i]

    def take(self) -> tuple[str, str, int]:
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def accept(self, *ops: str) -> str | None:
        kind, text, _ = self.tokens[self.i]
        if kind == "op" and text in ops:
            self.i += 1
            return text
        return None

    def program(self) -> Compiled:
        statements: list[Compiled] = []
        while self.peek()[0] != "end":
            if self.accept(";"):
                continue
            statements.append(self.statement())
            if self.peek()[0] != "end" and not self.accept(";"):
                raise self.error("expected ';' between statements")
        if not statements:
            raise ScriptSyntaxError(f"script {self.code!r}: empty script")
        if len(statements) == 1:
            return statements[0]
        stmts = tuple(statements)

        def run(env: ScriptEnv) -> Any:
            value = None
            for s in stmts:
                value = s(env)
            return value
        return run

    def statement(self) -> Compiled:
        kind, text, _ = self.peek()
        nxt = self.tokens[self.i + 1]
        if kind == "name" and nxt[0] == "op" and nxt[1] in (":=", "=", "+=", "-=", "*=", "/="):
            self.i += 2
            value = self.expression()
            return self._assign(text, nxt[1], value)
        return self.expression()

    @staticmethod
    def _assign(key: str, op: str, value: Compiled) -> Compiled:
        if op == ":=":
            def create(env: ScriptEnv) -> Any:
                v = value(env)
                env.set(key, v)
                return v
            return create

        def assign(env: ScriptEnv) -> Any:
            if not env.has(key):
                raise BlackboardError(f"script: cannot assign '{key}' with '{op}': the entry doesn't exist "
                                      f"(use ':=' to create it)")
            v = value(env)
            if op != "=":
                v = _arith(op[0], env.get(key), v)
            env.set(key, v)
            return v
        return assign

    def expression(self) -> Compiled:
        cond = self.logic_or()
        if self.accept("?"):
            then = self.expression()
            if not self.accept(":"):
                raise self.error("expected ':' in a ternary expression")
            other = self.expression()
            return lambda env: then(env) if to_bool(cond(env)) else other(env)
        return cond

    def logic_or(self) -> Compiled:
        left = self.logic_and()
        while self.accept("||"):
            right = self.logic_and()
            left = (lambda a, b: lambda env: to_bool(a(env)) or to_bool(b(env)))(left, right)
        return left

    def logic_and(self) -> Compiled:
        left = self.bit()
        while self.accept("&&"):
            right = self.bit()
            left = (lambda a, b: lambda env: to_bool(a(env)) and to_bool(b(env)))(left, right)
        return left

    def bit(self) -> Compiled:
        left = self.comparison()
        while True:
            op = self.accept("&", "|", "^")
            if op is None:
                return left
            right = self.comparison()
            fn = {"&": int.__and__, "|": int.__or__, "^": int.__xor__}[op]
            left = (lambda a, b, f: lambda env: f(int(_to_number(a(env))), int(_to_number(b(env)))))(left, right, fn)

    def comparison(self) -> Compiled:
        first = self.concat()
        ops: list[str] = []
        operands = [first]
        while True:
            op = self.accept("==", "!=", "<", ">", "<=", ">=")
            if op is None:
                break
            ops.append(op)
            operands.append(self.concat())
        if not ops:
            return first
        pairs = tuple(zip(ops, operands[1:]))

        def chain(env: ScriptEnv) -> bool:
            a = first(env)
            for op, rhs in pairs:
                b = rhs(env)
                if not _compare(op, a, b):
                    return False
                a = b
            return True
        return chain

    def concat(self) -> Compiled:
        left = self.additive()
        while self.accept(".."):
            right = self.additive()
            left = (lambda a, b: lambda env: _fmt(a(env)) + _fmt(b(env)))(left, right)
        return left

    def additive(self) -> Compiled:
        left = self.term()
        while True:
            op = self.accept("+", "-")
            if op is None:
                return left
            right = self.term()
            left = (lambda a, b, o: lambda env: _arith(o, a(env), b(env)))(left, right, op)

    def term(self) -> Compiled:
        left = self.unary()
        while True:
            op = self.accept("*", "/")
            if op is None:
                return left
            right = self.unary()
            left = (lambda a, b, o: lambda env: _arith(o, a(env), b(env)))(left, right, op)

    def unary(self) -> Compiled:
        op = self.accept("-", "!", "~")
        if op is None:
            return self.primary()
        inner = self.unary()
        if op == "-":
            return lambda env: -_to_number(inner(env))
        if op == "!":
            return lambda env: not to_bool(inner(env))
        return lambda env: ~int(_to_number(inner(env)))

    def primary(self) -> Compiled:
        kind, text, _ = self.peek()
        if kind == "int":
            self.i += 1
            iv = int(text, 0)
            return lambda env: iv
        if kind == "real":
            self.i += 1
            fv = float(text)
            return lambda env: fv
        if kind == "str":
            self.i += 1
            sv = text[1:-1]
            return lambda env: sv
        if kind == "name":
            self.i += 1
            if text == "true":
                return lambda env: True
            if text == "false":
                return lambda env: False
            return lambda env: env.get(text)
        if self.accept("("):
            inner = self.expression()
            if not self.accept(")"):
                raise self.error("expected ')'")
            return inner
        raise self.error("expected a value")


def compile_script(code: str) -> Compiled:
    """Compile BT.CPP script code; raises ScriptSyntaxError (without line: the caller adds it)."""
    return _Parser(code).program()
