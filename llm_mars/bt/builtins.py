"""Specs of the BT.CPP v4 built-in nodes this runtime executes (names and ports as in bt_factory.cpp).

Built-ins the runtime does not implement (TryCatch, Switch*, Loop*, ...) are left out on
purpose: a tree using them fails validation instead of failing at run time.
"""
from __future__ import annotations

from .spec import Library, NodeSpec, PortSpec

STATUS_NAMES: tuple[str, ...] = ("IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED")

# Attributes any node may carry besides its ports (BT.CPP's reserved attribute names).
PRE_CONDITIONS: tuple[str, ...] = ("_failureIf", "_successIf", "_skipIf", "_while")
POST_CONDITIONS: tuple[str, ...] = ("_onSuccess", "_onFailure", "_post", "_onHalted")
RESERVED_ATTRIBUTES: frozenset[str] = frozenset(
    ("ID", "name", "_description", "_uid", "_fullpath", "_autoremap") + PRE_CONDITIONS + POST_CONDITIONS)

# v3 names and the v4 names they became (convert_v3_to_v4.py plus the v3.8 misspelling).
V3_NODE_RENAMES: dict[str, str] = {
    "SequenceStar": "SequenceWithMemory",
    "SubTreePlus": "SubTree",
    "RetryUntilSuccesful": "RetryUntilSuccessful",
}
V3_PORT_RENAMES: dict[str, dict[str, str]] = {
    "Parallel": {"success_threshold": "success_count", "failure_threshold": "failure_count"},
}


def _control(name: str, description: str, ports: tuple[PortSpec, ...] = (), min_children: int = 1,
             max_children: int | None = None) -> NodeSpec:
    return NodeSpec(name, "Control", ports, description, min_children, max_children)


def _decorator(name: str, description: str, ports: tuple[PortSpec, ...] = ()) -> NodeSpec:
    return NodeSpec(name, "Decorator", ports, description, 1, 1)


def builtin_node_specs() -> tuple[NodeSpec, ...]:
    return (
        _control("Sequence", "Tick children in order; resume at the RUNNING child; fail at the first failure."),
        _control("SequenceWithMemory", "Like Sequence but keeps its position after a failure or a halt."),
        _control("Fallback", "Tick children in order until one succeeds."),
        _control("ReactiveSequence", "Re-tick every child from the first one at each tick."),
        _control("ReactiveFallback", "Re-tick every child from the first one at each tick, until one succeeds."),
        _control("AsyncSequence", "Sequence that yields after each child that completed at its first tick."),
        _control("AsyncFallback", "Fallback that yields after each child that failed at its first tick."),
        _control("Parallel", "Tick all children; succeed/fail when the counts reach the thresholds.",
                 (PortSpec("success_count", "int", required=False, default="-1",
                           description="children that must succeed (-1: all)"),
                  PortSpec("failure_count", "int", required=False, default="1",
                           description="children that must fail (-1: all)"))),
        _control("ParallelAll", "Tick all children until all completed; fail if max_failures were reached.",
                 (PortSpec("max_failures", "int", required=False, default="1",
                           description="failures that make it fail (-1: all)"),)),
        _control("IfThenElse", "If the first child succeeds tick the second, else the third.", (), 2, 3),
        _control("WhileDoElse", "While the first child succeeds tick the second, else the third (reactive).",
                 (), 2, 3),
        _decorator("Inverter", "Swap SUCCESS and FAILURE of the child."),
        _decorator("ForceSuccess", "SUCCESS when the child completes."),
        _decorator("ForceFailure", "FAILURE when the child completes."),
        _decorator("KeepRunningUntilFailure", "RUNNING while the child succeeds; FAILURE when it fails."),
        _decorator("RetryUntilSuccessful", "Tick the child again after a failure, up to num_attempts times.",
                   (PortSpec("num_attempts", "int", description="attempts (-1: forever)"),)),
        _decorator("Repeat", "Tick the child again after a success, num_cycles times.",
                   (PortSpec("num_cycles", "int", description="repetitions (-1: forever)"),)),
        _decorator("Timeout", "Halt the child and fail after msec milliseconds.",
                   (PortSpec("msec", "unsigned", description="[ms] of simulation time"),)),
        _decorator("Delay", "Tick the child after delay_msec milliseconds.",
                   (PortSpec("delay_msec", "unsigned", description="[ms] of simulation time"),)),
        _decorator("RunOnce", "Tick the child until it completes once; then skip (or repeat its result).",
                   (PortSpec("then_skip", "bool", required=False, default="true"),)),
        _decorator("Precondition", "Tick the child only if the script is true; else return 'else'.",
                   (PortSpec("if", description="script"),
                    PortSpec("else", "std::string", required=False, default="FAILURE",
                             choices=("SUCCESS", "FAILURE", "SKIPPED", "RUNNING")))),
        NodeSpec("AlwaysSuccess", "Action", (), "Return SUCCESS."),
        NodeSpec("AlwaysFailure", "Action", (), "Return FAILURE."),
        NodeSpec("Sleep", "Action", (PortSpec("msec", "unsigned", description="[ms] of simulation time"),),
                 "RUNNING for msec milliseconds, then SUCCESS."),
        NodeSpec("SetBlackboard", "Action",
                 (PortSpec("value", description="value, or {key} to copy an entry"),
                  PortSpec("output_key", direction="inout", description="entry to write")),
                 "Write a value into a blackboard entry."),
        NodeSpec("UnsetBlackboard", "Action", (PortSpec("key"),), "Remove a blackboard entry."),
        NodeSpec("Script", "Action", (PortSpec("code", description="script"),), "Run a script; SUCCESS."),
        NodeSpec("ScriptCondition", "Condition", (PortSpec("code", description="script returning a boolean"),),
                 "SUCCESS when the script is true."),
        NodeSpec("SubTree", "SubTree", (), "Instantiate another BehaviorTree of the document."),
    )


BUILTIN_NAMES: frozenset[str] = frozenset(s.name for s in builtin_node_specs())


def builtin_library() -> Library:
    return Library({s.name: s for s in builtin_node_specs()})
