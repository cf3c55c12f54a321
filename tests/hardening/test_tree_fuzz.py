"""Generated trees through the parser, the validator and the executor: a valid run or a typed error.

Documents are built from the library's own node and port names (so most reach the executor), with
random values, nesting, SubTrees, scripts and pre/post conditions, then sometimes broken: cut short,
spliced with random characters, replaced by random text. Each one is parsed, validated against the
robots' library, built with a scripted fake robot (tests/bt/helpers.FakeRobot) on a manual clock and
ticked at most MAX_TICKS times. Allowed outcomes: a run (any final status) or one of TYPED_ERRORS:

- llm_mars.bt.TreeError and its subclasses (parse and validation: XMLSyntaxError, UnsafeXMLError,
  DocumentError, UnknownNodeError, ChildCountError, PortError..., SubTreeError, ModelMismatchError),
- llm_mars.bt.BTRuntimeError and BlackboardError (a node failing at tick time),
- llm_mars.bt.BTError (their base; e.g. the factory's "which tree?").

Anything else (KeyError, TypeError, RecursionError, a plain ValueError...) fails the test, and so
does a tick that does not return within HANG_S of wall time (a SIGALRM timer, since an endless
loop inside one tick never reaches hypothesis's deadline check).

Default: 500 examples; ``--runslow``: 10,000.
"""
from __future__ import annotations

import signal
from contextlib import contextmanager
from typing import Iterator

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from llm_mars.bt import BTError, BTRuntimeError, ManualClock, TreeError, parse_document, validate_document
from llm_mars.bt.actions import robot_factory
from llm_mars.bt.builtins import POST_CONDITIONS, PRE_CONDITIONS, builtin_node_specs
from llm_mars.bt.library import robot_library, robot_node_specs
from llm_mars.bt.nodes import RUNNING
from llm_mars.bt.spec import NodeSpec, PortSpec
from tests.bt.helpers import FakeRobot

TYPED_ERRORS: tuple[type[Exception], ...] = (TreeError, BTRuntimeError, BTError)
MAX_TICKS = 60
TICK_MS = 100
HANG_S = 5.0

SPECS: dict[str, NodeSpec] = {s.name: s for s in (*builtin_node_specs(), *robot_node_specs())}
LIBRARY = robot_library()
CONTROLS = sorted(n for n, s in SPECS.items() if s.kind == "Control")
DECORATORS = sorted(n for n, s in SPECS.items() if s.kind == "Decorator")
LEAVES = sorted(n for n, s in SPECS.items() if s.kind in ("Action", "Condition"))
UNKNOWN = ["TakeCak", "Foo", "GoTO", "sequence", "Switch2", "TryCatch", "LoopDouble", "x-y", "Ünïcode"]
TREE_IDS = ["main", "T", "black_samurai", "orange_shogun", "sub_1", "sub_2"]


class Hang(Exception):
    pass


@contextmanager
def wall_limit(seconds: float) -> Iterator[None]:
    def on_alarm(signum: int, frame: object) -> None:
        raise Hang(f"no result within {seconds} s of wall time")

    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


# -- values ---------------------------------------------------------------------------------------
SCRIPT_ATOMS = st.sampled_from(["x", "y", "@x", "1", "0", "-3", "2.5", "'a'", "true", "false", "1e308", "0x1F",
                                "count", "9999999999999999999"])
SCRIPT_OPS = st.sampled_from([" + ", " - ", " * ", " / ", " == ", " != ", " < ", " >= ", " && ", " || ",
                              " .. ", " & ", " ^ ", " := ", " = ", " += ", "; ", " ? "])


@st.composite
def scripts(draw: st.DrawFn) -> str:
    parts = [draw(SCRIPT_ATOMS)]
    for _ in range(draw(st.integers(0, 5))):
        parts += [draw(SCRIPT_OPS), draw(SCRIPT_ATOMS)]
    code = "".join(parts)
    if draw(st.booleans()):
        code = f"x := 0; {code}"
    if draw(st.integers(0, 9)) == 0:
        code = draw(st.text(max_size=20))
    return code


def values_for(spec_port: PortSpec | None) -> st.SearchStrategy[str]:
    """Mostly a value the port accepts (so trees reach the executor), else anything at all."""
    odd = st.one_of(
        st.sampled_from(["", "0", "1", "-1", "-2", "3", "10", "1000000", "2147483648", "1e309", "nan", "inf",
                         "-inf", "0.5", "true", "false", "{key}", "{count}", "{=}", "{}", "{", "plate_1",
                         "stack_brown_1", "home", "SUCCESS", "FAILURE", "RUNNING"]),
        st.integers(-10**12, 10**12).map(str),
        st.floats(allow_nan=True, allow_infinity=True).map(repr),
        st.text(st.characters(blacklist_categories=("Cs", "Cc")), max_size=12))
    if spec_port is None:
        return odd
    if spec_port.choices:
        good: st.SearchStrategy[str] = st.sampled_from(spec_port.choices)
    elif spec_port.type in ("int", "unsigned"):
        good = st.integers(-1 if spec_port.type == "int" else 0, 30).map(str)
    elif spec_port.type == "double":
        good = st.floats(0, 3, allow_nan=False).map(lambda v: f"{v:.3f}")
    elif spec_port.type == "bool":
        good = st.sampled_from(["true", "false"])
    else:
        good = st.sampled_from(["SUCCESS", "FAILURE", "{key}", "1", "abc"])
    return st.integers(0, 29).flatmap(lambda roll: good if roll > 0 else odd)


def _attr(name: str, value: str) -> str:
    esc = value.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")
    return f' {name}="{esc}"'


@st.composite
def attributes(draw: st.DrawFn, node: str) -> str:
    spec = SPECS.get(node)
    out = []
    for port in (spec.ports if spec else ()):
        if draw(st.integers(0, 19)) > 0:  # usually given, sometimes missing
            if port.name in ("code", "if"):
                value = draw(scripts())
            else:
                value = draw(values_for(port))
            out.append(_attr(port.name, value))
    if draw(st.integers(0, 29)) == 0:
        out.append(_attr(draw(st.sampled_from(["name", "bogus", "_uid", "ID", "x", "_autoremap"])),
                         draw(values_for(None))))
    if draw(st.integers(0, 9)) == 0:
        out.append(_attr(draw(st.sampled_from(PRE_CONDITIONS + POST_CONDITIONS)), draw(scripts())))
    return "".join(out)


# -- trees ----------------------------------------------------------------------------------------
def _leaf(draw: st.DrawFn) -> str:
    roll = draw(st.integers(0, 59))
    if roll == 0:
        return f"<{draw(st.sampled_from(UNKNOWN))}/>"
    if roll == 1:
        return f'<SubTree ID="{draw(st.sampled_from(TREE_IDS))}"{draw(attributes("SubTree"))}/>'
    name = draw(st.sampled_from(LEAVES))
    return f"<{name}{draw(attributes(name))}/>"


@st.composite
def nodes(draw: st.DrawFn, depth: int = 0) -> str:
    if depth >= 5 or draw(st.integers(0, 2)) == 0:
        return _leaf(draw)
    if draw(st.booleans()):
        name = draw(st.sampled_from(CONTROLS))
        n = draw(st.sampled_from([1, 1, 2, 2, 3, 4, 0]))  # 0: an invalid control without children
    else:
        name = draw(st.sampled_from(DECORATORS))
        n = draw(st.sampled_from([1] * 8 + [0, 2]))
    children = "".join(draw(nodes(depth + 1)) for _ in range(n))
    return f"<{name}{draw(attributes(name))}>{children}</{name}>"


@st.composite
def documents(draw: st.DrawFn) -> str:
    n_trees = draw(st.integers(1, 3))
    unique = draw(st.integers(0, 9)) > 0  # now and then two trees with one ID
    ids = draw(st.lists(st.sampled_from(TREE_IDS), min_size=n_trees, max_size=n_trees, unique=unique))
    trees = "".join(f'<BehaviorTree ID="{tid}">{draw(nodes())}</BehaviorTree>' for tid in ids)
    fmt = draw(st.sampled_from(['BTCPP_format="4"'] * 20 + ['BTCPP_format="3"', "", 'BTCPP_format="x"']))
    main = draw(st.sampled_from([""] * 10 + [f' main_tree_to_execute="{ids[0]}"'] * 10 + [' main_tree_to_execute="no"']))
    text = f"<root {fmt}{main}>{trees}</root>"
    roll = draw(st.integers(0, 24))
    if roll == 0:  # cut short
        text = text[: draw(st.integers(0, len(text)))]
    elif roll == 1:  # spliced with random characters
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.text(min_size=1, max_size=8)) + text[at:]
    elif roll == 2:  # random text, or random bytes read as latin-1
        text = draw(st.one_of(st.text(max_size=200), st.binary(max_size=200).map(lambda b: b.decode("latin-1"))))
    return text


# -- the pipeline ---------------------------------------------------------------------------------
def run_document(text: str) -> str:
    """Parse, validate, build, tick; returns how it ended: an error class name or the final status."""
    try:
        doc = parse_document(text)
    except TYPED_ERRORS as e:
        assert str(e), "a typed error must say what is wrong"
        return "parse:" + type(e).__name__
    errors = validate_document(doc, LIBRARY)
    assert all(isinstance(e, TreeError) for e in errors), errors
    if errors:
        assert all(str(e) for e in errors)
        return "invalid:" + type(errors[0]).__name__
    ctx = FakeRobot(drive_ticks=1, act_ticks=1)
    clock = ManualClock()
    try:
        factory = robot_factory(ctx)  # type: ignore[arg-type]
        tree = factory.create_tree_from_text(text, clock=clock)
    except TYPED_ERRORS as e:
        return "build:" + type(e).__name__
    status = RUNNING
    try:
        for _ in range(MAX_TICKS):
            status = tree.tick_once()
            if status != RUNNING:
                break
            ctx.step()
            clock.advance_ms(TICK_MS)
        tree.halt()
    except TYPED_ERRORS as e:
        return "tick:" + type(e).__name__
    return "ran:" + status


def check(text: str) -> str:
    with wall_limit(HANG_S):
        try:
            return run_document(text)
        except Hang:
            pytest.fail(f"hang on {text!r}")
        except AssertionError:
            raise
        except Exception as e:  # the failure this test exists to find
            pytest.fail(f"untyped {type(e).__name__}: {e} on {text!r}")
    raise AssertionError("unreachable")


COMMON = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
              database=None, derandomize=True)


@settings(max_examples=500, **COMMON)
@given(documents())
def test_generated_trees_run_or_fail_with_a_typed_error(text: str) -> None:
    check(text)


@pytest.mark.slow
@settings(max_examples=10_000, **COMMON)
@given(documents())
def test_ten_thousand_generated_trees_run_or_fail_with_a_typed_error(text: str) -> None:
    check(text)


def test_the_generator_reaches_every_stage() -> None:
    """The strategy is not all noise: examples end in parse errors, validation errors and real runs."""
    outcomes: dict[str, int] = {}

    @settings(max_examples=200, **COMMON)
    @given(documents())
    def collect(text: str) -> None:
        kind = check(text).split(":")[0]
        outcomes[kind] = outcomes.get(kind, 0) + 1

    collect()
    print(outcomes)
    assert outcomes.get("ran", 0) >= 12, outcomes
    assert outcomes.get("invalid", 0) >= 30, outcomes
    assert outcomes.get("parse", 0) >= 20, outcomes


@pytest.mark.parametrize("text, outcome", [
    # A child that fails at once under an endless retry must not spin inside one tick_once forever.
    ('<root BTCPP_format="4"><BehaviorTree ID="T"><RetryUntilSuccessful num_attempts="-1"><AlwaysFailure/>'
     '</RetryUntilSuccessful></BehaviorTree></root>', "ran:RUNNING"),
    ('<root BTCPP_format="4"><BehaviorTree ID="T"><Repeat num_cycles="-1"><AlwaysSuccess/></Repeat>'
     '</BehaviorTree></root>', "ran:RUNNING"),
    ('<root BTCPP_format="4"><BehaviorTree ID="T"><Repeat num_cycles="3"><AlwaysSuccess/></Repeat>'
     '</BehaviorTree></root>', "ran:SUCCESS"),
    ('<root BTCPP_format="4"><BehaviorTree ID="T"><SubTree ID="T"/></BehaviorTree></root>',
     "invalid:SubTreeError"),
    ('<root BTCPP_format="4"><BehaviorTree ID="T"><GoTo place="kitchen"/></BehaviorTree></root>',
     "invalid:PortValueError"),
    ("<root", "parse:XMLSyntaxError"),
])
def test_known_hard_cases(text: str, outcome: str) -> None:
    assert check(text) == outcome
