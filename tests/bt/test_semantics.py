"""BT.CPP v4 semantics, node type by node type (expected values follow BT.CPP 4.x's sources)."""
from __future__ import annotations

import pytest

from llm_mars.bt.errors import BTRuntimeError
from llm_mars.bt.runtime import ManualClock

from .helpers import CALLS, make_tree


def calls(name: str, event: str) -> int:
    return sum(1 for c in CALLS if c == (name, event))


# --- Sequence / AsyncSequence ------------------------------------------------------------------------

def test_sequence_succeeds_when_every_child_succeeds():
    tree, _ = make_tree('<Sequence><Count/><Count/></Sequence>')
    assert tree.tick_exactly_once() == "SUCCESS"  # a plain Sequence never yields
    assert tree.blackboard["count"] == 2


def test_sequence_stops_at_first_failure_and_restarts_from_the_first_child():
    tree, _ = make_tree('<Sequence><Count/><Count result="FAILURE"/><Count key="c2"/></Sequence>')
    assert tree.tick_once() == "FAILURE"
    assert tree.blackboard["count"] == 2 and "c2" not in tree.blackboard
    assert tree.tick_once() == "FAILURE"
    assert tree.blackboard["count"] == 4


def test_sequence_resumes_at_the_running_child():
    tree, _ = make_tree('<Sequence><Count/><Busy name="b" ticks="2"/></Sequence>')
    assert [tree.tick_once() for _ in range(3)] == ["RUNNING", "RUNNING", "SUCCESS"]
    assert tree.blackboard["count"] == 1
    assert calls("b", "start") == 1 and calls("b", "running") == 2


def test_async_sequence_yields_after_each_child_completed_at_its_first_tick():
    tree, _ = make_tree('<AsyncSequence><Count/><Count/><Count/></AsyncSequence>')
    assert [tree.tick_exactly_once() for _ in range(3)] == ["RUNNING", "RUNNING", "SUCCESS"]
    tree2, _ = make_tree('<AsyncSequence><Count/><Count/><Count/></AsyncSequence>')
    assert tree2.tick_once() == "SUCCESS"  # tickOnce re-ticks at once on the wake-up


# --- SequenceWithMemory ------------------------------------------------------------------------------

def test_sequence_with_memory_wake_up_yield_tick_once_vs_tick_exactly_once():
    tree, rec = make_tree('<SequenceWithMemory><Count/><Count/><Count/></SequenceWithMemory>')
    assert tree.tick_exactly_once() == "RUNNING"
    assert tree.blackboard["count"] == 1
    assert tree.tick_exactly_once() == "RUNNING"
    assert tree.tick_exactly_once() == "SUCCESS"
    assert tree.blackboard["count"] == 3

    tree, rec = make_tree('<SequenceWithMemory><Count/><Count/><Count/></SequenceWithMemory>')
    assert tree.tick_once() == "SUCCESS"
    assert tree.blackboard["count"] == 3 and tree.tick_count == 1


def test_sequence_with_memory_keeps_its_position_after_a_failure():
    tree, _ = make_tree('<SequenceWithMemory><Count/><Flag key="ok"/></SequenceWithMemory>', {"ok": False})
    assert tree.tick_once() == "FAILURE"
    tree.blackboard["ok"] = True
    assert tree.tick_once() == "SUCCESS"
    assert tree.blackboard["count"] == 1  # resumed at the failed child
    plain, _ = make_tree('<Sequence><Count/><Flag key="ok"/></Sequence>', {"ok": False})
    plain.tick_once()
    plain.blackboard["ok"] = True
    plain.tick_once()
    assert plain.blackboard["count"] == 2


def test_retry_over_sequence_with_memory_resumes_at_the_failed_child():
    tree, _ = make_tree('<RetryUntilSuccessful num_attempts="3"><SequenceWithMemory>'
                        '<Count/><Flag name="f" key="ok"/></SequenceWithMemory></RetryUntilSuccessful>', {"ok": False})
    assert tree.tick_once() == "FAILURE"
    assert tree.blackboard["count"] == 1
    assert calls("f", "tick") == 3


def test_sequence_with_memory_keeps_its_position_after_a_halt():
    tree, _ = make_tree('<ReactiveSequence><Flag key="go"/><SequenceWithMemory name="m"><Count/>'
                        '<Busy name="b" ticks="5"/></SequenceWithMemory></ReactiveSequence>', {"go": True})
    assert tree.tick_once() == "RUNNING"
    assert calls("b", "start") == 1
    tree.blackboard["go"] = False
    assert tree.tick_once() == "FAILURE"
    assert calls("b", "halted") == 1 and tree.node("0/1").status == "IDLE"
    tree.blackboard["go"] = True
    assert tree.tick_once() == "RUNNING"
    assert tree.blackboard["count"] == 1 and calls("b", "start") == 2


# --- Fallback ---------------------------------------------------------------------------------------

def test_fallback_stops_at_first_success():
    tree, _ = make_tree('<Fallback><Count result="FAILURE"/><Count key="b"/><Count key="c"/></Fallback>')
    assert tree.tick_once() == "SUCCESS"
    assert tree.blackboard["count"] == 1 and tree.blackboard["b"] == 1 and "c" not in tree.blackboard


def test_fallback_fails_when_every_child_fails():
    tree, _ = make_tree('<Fallback><Count result="FAILURE"/><Count result="FAILURE"/></Fallback>')
    assert tree.tick_exactly_once() == "FAILURE"
    assert tree.blackboard["count"] == 2


def test_fallback_resumes_at_running_child():
    tree, _ = make_tree('<Fallback><Count result="FAILURE"/><Busy ticks="1"/></Fallback>')
    assert [tree.tick_once(), tree.tick_once()] == ["RUNNING", "SUCCESS"]
    assert tree.blackboard["count"] == 1


# --- Reactive ---------------------------------------------------------------------------------------

def test_reactive_sequence_reticks_the_condition_and_halts_the_running_child():
    tree, rec = make_tree('<ReactiveSequence><Flag name="f" key="ok"/><Busy name="b" ticks="5"/></ReactiveSequence>',
                          {"ok": True})
    assert tree.tick_once() == "RUNNING"
    assert tree.tick_once() == "RUNNING"
    assert calls("f", "tick") == 2
    tree.blackboard["ok"] = False
    assert tree.tick_once() == "FAILURE"
    assert calls("b", "halted") == 1
    halted = [t for t in rec.transitions if t.path == "0/1" and t.status == "IDLE"]
    assert halted[-1].previous == "RUNNING" and halted[-1].reason == "halted"


def test_reactive_sequence_refuses_a_second_child_returning_running():
    # Two async children: once the first is done the second runs, and BT.CPP 4.10 throws
    # "only a single child can return RUNNING" at that tick.
    tree, _ = make_tree('<ReactiveSequence><Busy name="a" ticks="1"/><Busy name="b" ticks="3"/></ReactiveSequence>')
    assert tree.tick_once() == "RUNNING"  # a runs
    with pytest.raises(BTRuntimeError, match="only a single child can return RUNNING"):
        tree.tick_once()  # a done, b starts RUNNING
    # The control: one async child after conditions runs to its end, and a fresh start may pick another.
    ok, _ = make_tree('<ReactiveSequence><Flag key="go"/><Busy name="b" ticks="2"/></ReactiveSequence>', {"go": True})
    assert [ok.tick_once() for _ in range(3)] == ["RUNNING", "RUNNING", "SUCCESS"]


def test_reactive_fallback_halts_running_child_when_an_earlier_child_succeeds():
    tree, _ = make_tree('<ReactiveFallback><Flag key="stop"/><Busy name="b" ticks="5"/></ReactiveFallback>',
                        {"stop": False})
    assert tree.tick_once() == "RUNNING"
    tree.blackboard["stop"] = True
    assert tree.tick_once() == "SUCCESS"
    assert calls("b", "halted") == 1


def test_reactive_fallback_halts_a_later_child_when_an_earlier_one_starts_running():
    tree, _ = make_tree('<ReactiveFallback><Sequence><Flag key="go"/><Busy name="a" ticks="3"/></Sequence>'
                        '<Busy name="b" ticks="5"/></ReactiveFallback>', {"go": False})
    assert tree.tick_once() == "RUNNING"
    assert calls("b", "start") == 1
    tree.blackboard["go"] = True
    assert tree.tick_once() == "RUNNING"
    assert calls("a", "start") == 1 and calls("b", "halted") == 1
    assert tree.node("0/1").status == "IDLE" and tree.node("0/0/1").status == "RUNNING"


# --- Parallel ---------------------------------------------------------------------------------------

def test_parallel_succeeds_at_success_count_and_halts_the_rest():
    tree, _ = make_tree('<Parallel success_count="2" failure_count="1"><Busy name="a" ticks="1"/>'
                        '<Busy name="b" ticks="4"/><Busy name="c" ticks="1"/></Parallel>')
    assert tree.tick_once() == "RUNNING"
    assert tree.tick_once() == "SUCCESS"
    assert calls("b", "halted") == 1


def test_parallel_returns_before_ticking_later_children_once_a_threshold_is_met():
    tree, _ = make_tree('<Parallel success_count="1"><Count/><Count key="b"/></Parallel>')
    assert tree.tick_once() == "SUCCESS"
    assert tree.blackboard["count"] == 1 and "b" not in tree.blackboard


def test_parallel_fails_at_failure_count():
    tree, _ = make_tree('<Parallel success_count="-1" failure_count="1"><Busy name="a" ticks="3"/>'
                        '<Busy name="b" ticks="1" result="FAILURE"/></Parallel>')
    assert tree.tick_once() == "RUNNING"
    assert tree.tick_once() == "FAILURE"
    assert calls("a", "halted") == 1


def test_parallel_threshold_above_children_is_an_error_at_the_first_tick():
    tree, _ = make_tree('<Parallel success_count="3"><Count/><Count/></Parallel>')  # loads fine
    with pytest.raises(BTRuntimeError, match="success_count 3 is more than its 2 children") as e:
        tree.tick_once()
    assert e.value.path == "0"


def test_parallel_all_waits_for_every_child_and_counts_failures():
    tree, _ = make_tree('<ParallelAll max_failures="1"><Count result="FAILURE"/><Busy ticks="2"/></ParallelAll>')
    assert [tree.tick_once() for _ in range(3)] == ["RUNNING", "RUNNING", "FAILURE"]
    assert tree.blackboard["count"] == 1


# --- IfThenElse / WhileDoElse -------------------------------------------------------------------------

@pytest.mark.parametrize("ok,expect_key", [(True, "then"), (False, "else")])
def test_if_then_else_picks_the_branch(ok, expect_key):
    tree, _ = make_tree('<IfThenElse><Flag key="ok"/><Count key="then"/><Count key="else"/></IfThenElse>', {"ok": ok})
    assert tree.tick_once() == "SUCCESS"
    assert tree.blackboard[expect_key] == 1 and ({"then", "else"} - {expect_key}).pop() not in tree.blackboard


def test_if_then_without_else_fails_when_the_condition_fails():
    tree, _ = make_tree('<IfThenElse><Flag key="ok"/><Count/></IfThenElse>', {"ok": False})
    assert tree.tick_once() == "FAILURE"


def test_if_then_else_with_a_skipped_condition_raises():
    tree, _ = make_tree('<Sequence><RunOnce><AlwaysSuccess/></RunOnce>'
                        '<IfThenElse><RunOnce><AlwaysSuccess/></RunOnce><Count/></IfThenElse></Sequence>')
    tree.tick_once()
    with pytest.raises(BTRuntimeError, match="IfThenElse: its condition returned SKIPPED"):
        tree.tick_once()


def test_while_do_else_switches_branch_and_halts_the_other():
    tree, _ = make_tree('<WhileDoElse><Flag name="f" key="ok"/><Busy name="do" ticks="5"/>'
                        '<Busy name="else" ticks="5"/></WhileDoElse>', {"ok": True})
    assert tree.tick_once() == "RUNNING"
    assert tree.tick_once() == "RUNNING"
    assert calls("f", "tick") == 2  # a condition node is re-evaluated every tick
    tree.blackboard["ok"] = False
    assert tree.tick_once() == "RUNNING"
    assert calls("do", "halted") == 1 and calls("else", "start") == 1


def test_while_do_else_does_not_re_execute_an_action_used_as_condition():
    tree, _ = make_tree('<WhileDoElse><Once name="cond"/><Busy name="do" ticks="3"/></WhileDoElse>')
    assert [tree.tick_once() for _ in range(4)] == ["RUNNING", "RUNNING", "RUNNING", "SUCCESS"]
    assert calls("cond", "start") == 1  # it keeps returning its old SUCCESS while the branch runs


def test_while_do_else_halts_its_running_branch_before_refusing_a_skipped_condition():
    # BT.CPP resets its children (halting the running branch), then throws on the IDLE it would return.
    tree, _ = make_tree('<WhileDoElse><RunOnce><AlwaysSuccess/></RunOnce><Busy name="do" ticks="5"/>'
                        '<Busy name="else" ticks="5"/></WhileDoElse>')
    assert tree.tick_once() == "RUNNING"
    with pytest.raises(BTRuntimeError, match="WhileDoElse: its condition returned SKIPPED"):
        tree.tick_once()
    assert calls("do", "halted") == 1
    assert tree.root.children[1].status == "IDLE"


# --- the wake-up signal ------------------------------------------------------------------------------

def test_a_wake_up_asked_in_a_tick_that_ended_the_root_is_kept_for_the_next_tick_once():
    # BT.CPP reads the signal only while the root is RUNNING, and reading it clears it: one asked in a tick
    # where the root finished re-ticks the root at once in the next tickOnce that finds it RUNNING.
    body = ('<Fallback><Sequence><Flag key="first"/><WakeOnce/></Sequence>'
            '<Busy name="b" ticks="3"/></Fallback>')
    tree, _ = make_tree(body, {"first": True})
    assert tree.tick_once() == "SUCCESS"
    tree.blackboard["first"] = False
    assert tree.tick_once() == "RUNNING"
    assert calls("b", "start") == 1 and calls("b", "running") == 1  # ticked twice: the kept wake-up
    assert tree.tick_once() == "RUNNING"
    assert calls("b", "running") == 2  # consumed: once per tick again


def test_tick_exactly_once_leaves_a_wake_up_for_the_next_tick_once():
    tree, _ = make_tree('<Fallback><Sequence><Flag key="first"/><WakeOnce/></Sequence>'
                        '<Busy name="b" ticks="3"/></Fallback>', {"first": True})
    assert tree.tick_exactly_once() == "SUCCESS"
    tree.blackboard["first"] = False
    assert tree.tick_exactly_once() == "RUNNING"  # never reads the signal
    assert calls("b", "running") == 0
    assert tree.tick_once() == "RUNNING"
    assert calls("b", "running") == 2  # this tick, and once more on the signal still pending


# --- decorators --------------------------------------------------------------------------------------

@pytest.mark.parametrize("deco,child,expected", [
    ("Inverter", "SUCCESS", "FAILURE"), ("Inverter", "FAILURE", "SUCCESS"),
    ("ForceSuccess", "FAILURE", "SUCCESS"), ("ForceSuccess", "SUCCESS", "SUCCESS"),
    ("ForceFailure", "SUCCESS", "FAILURE"), ("ForceFailure", "FAILURE", "FAILURE"),
])
def test_simple_decorators_table(deco, child, expected):
    tree, _ = make_tree(f'<{deco}><Count result="{child}"/></{deco}>')
    assert tree.tick_once() == expected


def test_inverter_passes_running_through():
    tree, _ = make_tree('<Inverter><Busy ticks="1"/></Inverter>')
    assert [tree.tick_once(), tree.tick_once()] == ["RUNNING", "FAILURE"]


def test_retry_until_successful_tries_num_attempts_times():
    tree, _ = make_tree('<RetryUntilSuccessful num_attempts="3"><Count result="FAILURE"/></RetryUntilSuccessful>')
    assert tree.tick_once() == "FAILURE"
    assert tree.blackboard["count"] == 3


def test_retry_yields_after_a_failure_at_the_first_tick():
    tree, _ = make_tree('<RetryUntilSuccessful num_attempts="3"><Count result="FAILURE"/></RetryUntilSuccessful>')
    assert [tree.tick_exactly_once() for _ in range(3)] == ["RUNNING", "RUNNING", "FAILURE"]


def test_retry_stops_at_success():
    tree, _ = make_tree('<RetryUntilSuccessful num_attempts="5"><Sequence><Count/>'
                        '<ScriptCondition code="count &gt;= 2"/></Sequence></RetryUntilSuccessful>')
    assert tree.tick_once() == "SUCCESS"
    assert tree.blackboard["count"] == 2


def test_repeat_runs_num_cycles_and_yields_between_cycles():
    tree, _ = make_tree('<Repeat num_cycles="3"><Count/></Repeat>')
    assert [tree.tick_exactly_once() for _ in range(3)] == ["RUNNING", "RUNNING", "SUCCESS"]
    tree, _ = make_tree('<Repeat num_cycles="3"><Count/></Repeat>')
    assert tree.tick_once() == "SUCCESS" and tree.blackboard["count"] == 3


def test_repeat_forever_spins_inside_one_tick_once():
    tree, _ = make_tree('<Repeat num_cycles="-1"><Sequence><Count/><ScriptCondition code="count &lt; 5"/>'
                        '</Sequence></Repeat>')
    assert tree.tick_once() == "FAILURE"
    assert tree.blackboard["count"] == 5 and tree.tick_count == 1
    tree, _ = make_tree('<Repeat num_cycles="-1"><Count/></Repeat>')
    assert tree.tick_exactly_once() == "RUNNING" and tree.blackboard["count"] == 1


def test_repeat_stops_at_a_failure():
    tree, _ = make_tree('<Repeat num_cycles="5"><Count result="FAILURE"/></Repeat>')
    assert tree.tick_once() == "FAILURE" and tree.blackboard["count"] == 1


def test_timeout_halts_the_child_after_msec_of_simulation_time():
    clock = ManualClock()
    tree, rec = make_tree('<Timeout msec="100"><Busy name="b" ticks="50"/></Timeout>', clock=clock)
    assert tree.tick_once() == "RUNNING"
    clock.advance_ms(99)
    assert tree.tick_once() == "RUNNING"
    clock.advance_ms(1)
    assert tree.tick_once() == "FAILURE"
    assert calls("b", "halted") == 1
    fail = [t for t in rec.transitions if t.path == "0" and t.status == "FAILURE"]
    assert fail[0].reason == "timeout" and fail[0].t_ns == 100_000_000


def test_timeout_passes_the_child_result_when_in_time():
    clock = ManualClock()
    tree, _ = make_tree('<Timeout msec="100"><Busy ticks="1" result="FAILURE"/></Timeout>', clock=clock)
    tree.tick_once()
    clock.advance_ms(10)
    assert tree.tick_once() == "FAILURE"
    assert not any(e == "halted" for _, e in CALLS)


def test_delay_ticks_the_child_after_delay_msec():
    clock = ManualClock()
    tree, _ = make_tree('<Delay delay_msec="100"><Count/></Delay>', clock=clock)
    assert tree.tick_once() == "RUNNING" and "count" not in tree.blackboard
    clock.advance_ms(100)
    assert tree.tick_once() == "SUCCESS" and tree.blackboard["count"] == 1


def test_sleep_uses_the_injected_clock():
    clock = ManualClock(5_000)
    tree, _ = make_tree('<Sleep msec="20"/>', clock=clock)
    assert tree.tick_once() == "RUNNING"
    clock.advance_ms(19.999)
    assert tree.tick_once() == "RUNNING"
    clock.advance_ms(0.001)
    assert tree.tick_once() == "SUCCESS"


def test_keep_running_until_failure():
    tree, _ = make_tree('<KeepRunningUntilFailure><Count/></KeepRunningUntilFailure>')
    assert [tree.tick_once() for _ in range(3)] == ["RUNNING"] * 3
    assert tree.blackboard["count"] == 3
    tree, _ = make_tree('<KeepRunningUntilFailure><Flag key="x"/></KeepRunningUntilFailure>', {"x": False})
    assert tree.tick_once() == "FAILURE"


def test_run_once_then_skips():
    tree, _ = make_tree('<RunOnce><Count/></RunOnce>')
    assert tree.tick_once() == "SUCCESS"
    assert tree.tick_once() == "SKIPPED"
    assert tree.blackboard["count"] == 1 and tree.root.status == "IDLE"  # a SKIPPED node stays IDLE


def test_run_once_without_skip_repeats_the_result():
    tree, _ = make_tree('<RunOnce then_skip="false"><Count result="FAILURE"/></RunOnce>')
    assert [tree.tick_once() for _ in range(3)] == ["FAILURE"] * 3
    assert tree.blackboard["count"] == 1


def test_run_once_under_repeat_makes_the_root_skip_forever():
    tree, _ = make_tree('<Repeat num_cycles="3"><RunOnce><Count/></RunOnce></Repeat>')
    assert tree.tick_once() == "SKIPPED"
    assert tree.tick_once() == "SKIPPED"
    assert tree.blackboard["count"] == 1


def test_precondition_ticks_the_child_only_when_true():
    tree, _ = make_tree('<Precondition if="n &gt; 2" else="SUCCESS"><Count/></Precondition>', {"n": 1})
    assert tree.tick_once() == "SUCCESS" and "count" not in tree.blackboard
    tree.blackboard["n"] = 3
    assert tree.tick_once() == "SUCCESS" and tree.blackboard["count"] == 1


def test_precondition_keeps_ticking_a_running_child_without_re_evaluating():
    tree, _ = make_tree('<Precondition if="go"><Busy ticks="2"/></Precondition>', {"go": True})
    assert tree.tick_once() == "RUNNING"
    tree.blackboard["go"] = False
    assert [tree.tick_once(), tree.tick_once()] == ["RUNNING", "SUCCESS"]
    assert tree.tick_once() == "FAILURE"


# --- leaves, blackboard, scripts ----------------------------------------------------------------------

def test_always_success_and_failure():
    assert make_tree('<AlwaysSuccess/>')[0].tick_once() == "SUCCESS"
    assert make_tree('<AlwaysFailure/>')[0].tick_once() == "FAILURE"


def test_set_blackboard_writes_and_copies():
    tree, _ = make_tree('<Sequence><SetBlackboard value="42" output_key="answer"/>'
                        '<SetBlackboard value="{answer}" output_key="copy"/></Sequence>')
    assert tree.tick_once() == "SUCCESS"
    assert tree.blackboard["answer"] == "42" and tree.blackboard["copy"] == "42"


def test_script_assignments_arithmetic_and_strings():
    tree, _ = make_tree('<Sequence><Script code="a := 1; b = 0; b = a + 2; b += 1; s := \'hi\'; t := s .. \'!\'"/>'
                        '<ScriptCondition code="b == 4 &amp;&amp; t == \'hi!\' &amp;&amp; (a &lt; b || false)"/>'
                        '</Sequence>', {"b": 7})
    assert tree.tick_once() == "SUCCESS"
    assert tree.blackboard.as_dict() == {"a": 1, "b": 4, "s": "hi", "t": "hi!"}


def test_script_assigning_a_missing_entry_with_equals_is_an_error():
    tree, _ = make_tree('<Script code="missing = 1"/>')
    with pytest.raises(BTRuntimeError, match="cannot assign 'missing'"):
        tree.tick_once()


def test_halt_reaches_on_halted_only_of_running_actions():
    tree, _ = make_tree('<Parallel success_count="-1"><Busy name="done" ticks="0"/><Busy name="run" ticks="9"/>'
                        '</Parallel>')
    assert tree.tick_once() == "RUNNING"
    tree.halt()
    assert calls("run", "halted") == 1 and calls("done", "halted") == 0
    assert set(tree.statuses().values()) == {"IDLE"}


def test_node_statuses_after_a_tick():
    tree, _ = make_tree('<Sequence><Count/><Busy ticks="3"/><Count key="never"/></Sequence>')
    tree.tick_once()
    assert tree.statuses() == {"0": "RUNNING", "0/0": "SUCCESS", "0/1": "RUNNING", "0/2": "IDLE"}


# --- pre/post conditions ------------------------------------------------------------------------------

def test_skip_if_skips_a_node_and_the_sequence_continues():
    tree, _ = make_tree('<Sequence><Count _skipIf="skip"/><Count key="b"/></Sequence>', {"skip": True})
    assert tree.tick_once() == "SUCCESS"
    assert "count" not in tree.blackboard and tree.blackboard["b"] == 1


def test_success_if_and_failure_if_replace_the_tick():
    tree, _ = make_tree('<Sequence><Count _successIf="true"/><Count key="b" _failureIf="x == 1"/></Sequence>',
                        {"x": 1})
    assert tree.tick_once() == "FAILURE"
    assert "count" not in tree.blackboard and "b" not in tree.blackboard


def test_while_halts_a_running_node_when_it_turns_false():
    tree, _ = make_tree('<Sequence><Busy name="b" ticks="5" _while="go"/><Count/></Sequence>', {"go": True})
    assert tree.tick_once() == "RUNNING"
    tree.blackboard["go"] = False
    assert tree.tick_once() == "SUCCESS"  # the skipped child counts as done
    assert calls("b", "halted") == 1 and tree.blackboard["count"] == 1


def test_on_success_and_on_failure_scripts_run_after_completion():
    tree, _ = make_tree('<Fallback><Count result="FAILURE" _onFailure="failed := true"/>'
                        '<Count key="b" _onSuccess="done := b * 10" _post="post := 1"/></Fallback>')
    assert tree.tick_once() == "SUCCESS"
    assert tree.blackboard["failed"] is True and tree.blackboard["done"] == 10 and tree.blackboard["post"] == 1


# --- blackboard entry types --------------------------------------------------------------------------

def test_an_entry_used_by_ports_of_two_types_fails_the_tree_creation():
    # BT.CPP 4.10's XML parser: "the port [n] was initially created with type [int] and, later type
    # [unsigned] was used somewhere else".
    from llm_mars.bt.errors import TreeError

    with pytest.raises(TreeError, match=r"entry '\{?n\}?' was first used as int .* now as unsigned"):
        make_tree('<Sequence><Busy ticks="{n}"/><Sleep msec="{n}"/></Sequence>', {"n": 1})


def test_an_entry_keeps_its_type_across_ports_and_a_string_entry_converts():
    tree, _ = make_tree('<Sequence><Busy ticks="{n}"/><Repeat num_cycles="{n}"><Count/></Repeat></Sequence>',
                        {"n": 2})  # int and int
    assert tree.tick_while_running(10) == "SUCCESS"
    # A string first: BT.CPP converts a string entry to the type a later port reads.
    make_tree('<Sequence><Count key="{n}"/><Sleep msec="{n}"/></Sequence>', {"n": "5"})
