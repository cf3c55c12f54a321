"""Decorator nodes, translated from BehaviorTree.CPP 4.x (src/decorators/*, include/.../decorators/*).

Timeout, Delay (and the Sleep action) measure simulation time from the tree's injected
clock, never the wall clock: a timer "fires" when a tick sees the clock past its deadline.
"""
from __future__ import annotations

from .errors import BTRuntimeError
from .nodes import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, TreeNode
from .script import Compiled, to_bool


class DecoratorNode(TreeNode):
    __slots__ = ("child",)
    KIND = "Decorator"

    def __init__(self) -> None:
        super().__init__()
        self.child: TreeNode = None  # type: ignore[assignment]

    def execute_tick(self) -> str:
        status = self.tick()
        if status != self.status and status != SKIPPED:
            self.set_status(status)
        child = self.child
        cs = child.status
        if cs == SUCCESS or cs == FAILURE:  # BT.CPP DecoratorNode::executeTick resets a completed child
            child.reset_status()
        return status

    def halt(self) -> None:
        self.reset_child()
        self.reset_status()

    def reset_child(self) -> None:
        child = self.child
        if child.status == RUNNING:
            child.halt_node()
        child.reset_status()


class InverterNode(DecoratorNode):
    __slots__ = ()

    def tick(self) -> str:
        if self.status != RUNNING:
            self.set_status(RUNNING)
        s = self.child.execute_tick()
        if s == SUCCESS:
            self.reset_child()
            return FAILURE
        if s == FAILURE:
            self.reset_child()
            return SUCCESS
        if s == IDLE:
            raise BTRuntimeError("Inverter: a child must not return IDLE", self.path)
        return s


class ForceSuccessNode(DecoratorNode):
    __slots__ = ()

    def tick(self) -> str:
        if self.status != RUNNING:
            self.set_status(RUNNING)
        s = self.child.execute_tick()
        if s == SUCCESS or s == FAILURE:
            self.reset_child()
            return SUCCESS
        return s


class ForceFailureNode(DecoratorNode):
    __slots__ = ()

    def tick(self) -> str:
        if self.status != RUNNING:
            self.set_status(RUNNING)
        s = self.child.execute_tick()
        if s == SUCCESS or s == FAILURE:
            self.reset_child()
            return FAILURE
        return s


class KeepRunningUntilFailureNode(DecoratorNode):
    __slots__ = ()

    def tick(self) -> str:
        if self.status != RUNNING:
            self.set_status(RUNNING)
        s = self.child.execute_tick()
        if s == FAILURE:
            self.reset_child()
            return FAILURE
        if s == SUCCESS:
            self.reset_child()
            return RUNNING
        if s == RUNNING:
            return RUNNING
        return self.status


class RetryNode(DecoratorNode):
    """RetryUntilSuccessful: yields (wake-up) after a failure at the child's first tick."""

    __slots__ = ("_tries",)

    def __init__(self) -> None:
        super().__init__()
        self._tries = 0

    def halt(self) -> None:
        self._tries = 0
        DecoratorNode.halt(self)

    def tick(self) -> str:
        max_attempts = int(self.get_input("num_attempts"))
        do_loop = self._tries < max_attempts or max_attempts == -1
        if self.status != RUNNING:
            self.set_status(RUNNING)
        child = self.child
        while do_loop:
            prev = child.status
            s = child.execute_tick()
            if s == SUCCESS:
                self._tries = 0
                self.reset_child()
                return SUCCESS
            if s == FAILURE:
                self._tries += 1
                max_attempts = int(self.get_input("num_attempts"))
                do_loop = self._tries < max_attempts or max_attempts == -1
                self.reset_child()
                if prev == IDLE and do_loop:
                    self.tree._wake_up = True
                    return RUNNING
            elif s == RUNNING:
                return RUNNING
            elif s == SKIPPED:
                self.reset_child()
                return SKIPPED
            else:
                raise BTRuntimeError("RetryUntilSuccessful: a child must not return IDLE", self.path)
        self._tries = 0
        return FAILURE


class RepeatNode(DecoratorNode):
    """Repeat: yields (wake-up) after a success at the child's first tick."""

    __slots__ = ("_count",)

    def __init__(self) -> None:
        super().__init__()
        self._count = 0

    def halt(self) -> None:
        self._count = 0
        DecoratorNode.halt(self)

    def tick(self) -> str:
        cycles = int(self.get_input("num_cycles"))
        do_loop = self._count < cycles or cycles == -1
        if self.status != RUNNING:
            self.set_status(RUNNING)
        child = self.child
        while do_loop:
            prev = child.status
            s = child.execute_tick()
            if s == SUCCESS:
                self._count += 1
                do_loop = self._count < cycles or cycles == -1
                self.reset_child()
                if prev == IDLE and do_loop:
                    self.tree._wake_up = True
                    return RUNNING
            elif s == FAILURE:
                self._count = 0
                self.reset_child()
                return FAILURE
            elif s == RUNNING:
                return RUNNING
            elif s == SKIPPED:
                self.reset_child()
                return SKIPPED
            else:
                raise BTRuntimeError("Repeat: a child must not return IDLE", self.path)
        self._count = 0
        return SUCCESS


class TimeoutNode(DecoratorNode):
    """Halts a still-RUNNING child and fails once msec of simulation time passed since the first tick."""

    __slots__ = ("_started", "_deadline_ns")

    def __init__(self) -> None:
        super().__init__()
        self._started = False
        self._deadline_ns: int | None = None

    def halt(self) -> None:
        self._started = False
        DecoratorNode.halt(self)

    def tick(self) -> str:
        now = self.tree.clock()
        if not self._started:
            self._started = True
            if self.status != RUNNING:
                self.set_status(RUNNING)
            msec = int(self.get_input("msec"))
            self._deadline_ns = now + msec * 1_000_000 if msec > 0 else None
        elif self._deadline_ns is not None and now >= self._deadline_ns and self.child.status == RUNNING:
            self.reset_child()
            self._started = False
            self.reason = "timeout"
            return FAILURE
        s = self.child.execute_tick()
        if s == SUCCESS or s == FAILURE:
            self._started = False
            self.reset_child()
        return s


class DelayNode(DecoratorNode):
    """RUNNING for delay_msec of simulation time, then ticks the child."""

    __slots__ = ("_started", "_deadline_ns")

    def __init__(self) -> None:
        super().__init__()
        self._started = False
        self._deadline_ns = 0

    def halt(self) -> None:
        self._started = False
        DecoratorNode.halt(self)

    def tick(self) -> str:
        now = self.tree.clock()
        if not self._started:
            self._started = True
            if self.status != RUNNING:
                self.set_status(RUNNING)
            self._deadline_ns = now + int(self.get_input("delay_msec")) * 1_000_000
        if now < self._deadline_ns:
            return RUNNING
        s = self.child.execute_tick()
        if s == SUCCESS or s == FAILURE:
            self._started = False
            self.reset_child()
        return s


class RunOnceNode(DecoratorNode):
    """Ticks the child until it completes once; afterwards SKIPPED (then_skip) or the same result."""

    __slots__ = ("_done", "_result")

    def __init__(self) -> None:
        super().__init__()
        self._done = False
        self._result = IDLE

    def tick(self) -> str:
        if self._done:
            return SKIPPED if to_bool(self.get_input("then_skip")) else self._result
        if self.status != RUNNING:
            self.set_status(RUNNING)
        s = self.child.execute_tick()
        if s == SUCCESS or s == FAILURE:
            self._done = True
            self._result = s
            self.reset_child()
        return s


class PreconditionNode(DecoratorNode):
    """Ticks the child when the 'if' script is true (then until it completes); else returns 'else'."""

    __slots__ = ("code", "_child_running")

    def __init__(self, code: Compiled) -> None:
        super().__init__()
        self.code = code
        self._child_running = False

    def halt(self) -> None:
        self._child_running = False
        DecoratorNode.halt(self)

    def tick(self) -> str:
        else_status = str(self.get_input("else"))
        if not self._child_running:
            self._child_running = to_bool(self.code(self.bb))
            if not self._child_running:
                return else_status
        s = self.child.execute_tick()
        if s == SUCCESS or s == FAILURE:
            self.reset_child()
            self._child_running = False
        return s


class SubTreeNode(DecoratorNode):
    """The root of another BehaviorTree, on its own (remapped) blackboard."""

    __slots__ = ("subtree_id",)
    KIND = "SubTree"

    def __init__(self, subtree_id: str) -> None:
        super().__init__()
        self.subtree_id = subtree_id

    def tick(self) -> str:
        if self.status == IDLE:
            self.set_status(RUNNING)
        s = self.child.execute_tick()
        if s == SUCCESS or s == FAILURE:
            self.reset_child()
        return s
