"""Control nodes, translated from BehaviorTree.CPP 4.x (src/controls/*.cpp) rule for rule.

Where BT.CPP calls emitWakeUpSignal() (AsyncSequence/AsyncFallback/SequenceWithMemory after a
child completed on its first tick) we set the tree's wake-up flag: Tree.tick_once() then
ticks the root again at once, Tree.tick_exactly_once() does not.
"""
from __future__ import annotations

from .errors import BTRuntimeError
from .nodes import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, TreeNode


class ControlNode(TreeNode):
    __slots__ = ("children",)
    KIND = "Control"

    def __init__(self) -> None:
        super().__init__()
        self.children: list[TreeNode] = []

    def halt(self) -> None:
        self.reset_children()
        self.reset_status()

    def reset_children(self) -> None:
        for child in self.children:
            if child.status == RUNNING:
                child.halt_node()
            child.reset_status()

    def halt_child(self, i: int) -> None:
        child = self.children[i]
        if child.status == RUNNING:
            child.halt_node()
        child.reset_status()

    def _idle_error(self) -> BTRuntimeError:
        return BTRuntimeError(f"'{self.type_name}': a child must not return IDLE", self.path)


class SequenceNode(ControlNode):
    """Sequence (asynch=False) and AsyncSequence (asynch=True)."""

    __slots__ = ("_idx", "_skipped", "asynch")

    def __init__(self, asynch: bool = False) -> None:
        super().__init__()
        self._idx = 0
        self._skipped = 0
        self.asynch = asynch

    def halt(self) -> None:
        self._idx = 0
        self._skipped = 0
        ControlNode.halt(self)

    def tick(self) -> str:
        children = self.children
        n = len(children)
        if self.status != RUNNING:
            self._skipped = 0
            self.set_status(RUNNING)
        while self._idx < n:
            child = children[self._idx]
            prev = child.status
            s = child.execute_tick()
            if s == SUCCESS:
                self._idx += 1
                if self.asynch and prev == IDLE and self._idx < n:
                    self.tree._wake_up = True
                    return RUNNING
            elif s == RUNNING:
                return RUNNING
            elif s == FAILURE:
                self.reset_children()
                self._idx = 0
                return FAILURE
            elif s == SKIPPED:
                self._idx += 1
                self._skipped += 1
            else:
                raise self._idle_error()
        all_skipped = self._skipped == n
        self.reset_children()
        self._idx = 0
        self._skipped = 0
        return SKIPPED if all_skipped else SUCCESS


class SequenceWithMemoryNode(ControlNode):
    """Keeps its position after a child fails and after a halt (resumes at the failed child)."""

    __slots__ = ("_idx", "_skipped")

    def __init__(self) -> None:
        super().__init__()
        self._idx = 0
        self._skipped = 0

    def tick(self) -> str:
        children = self.children
        n = len(children)
        if self.status != RUNNING:
            self._skipped = 0
            self.set_status(RUNNING)
        while self._idx < n:
            child = children[self._idx]
            prev = child.status
            s = child.execute_tick()
            if s == SUCCESS:
                self._idx += 1
                if prev == IDLE and self._idx < n:
                    self.tree._wake_up = True
                    return RUNNING
            elif s == RUNNING:
                return RUNNING
            elif s == FAILURE:
                for i in range(self._idx, n):  # don't reset the position
                    self.halt_child(i)
                return FAILURE
            elif s == SKIPPED:
                self._idx += 1
                self._skipped += 1
            else:
                raise self._idle_error()
        all_skipped = self._skipped == n
        self.reset_children()
        self._idx = 0
        self._skipped = 0
        return SKIPPED if all_skipped else SUCCESS


class FallbackNode(ControlNode):
    """Fallback (asynch=False) and AsyncFallback (asynch=True)."""

    __slots__ = ("_idx", "_skipped", "asynch")

    def __init__(self, asynch: bool = False) -> None:
        super().__init__()
        self._idx = 0
        self._skipped = 0
        self.asynch = asynch

    def halt(self) -> None:
        self._idx = 0
        self._skipped = 0
        ControlNode.halt(self)

    def tick(self) -> str:
        children = self.children
        n = len(children)
        if self.status != RUNNING:
            self._skipped = 0
            self.set_status(RUNNING)
        while self._idx < n:
            child = children[self._idx]
            prev = child.status
            s = child.execute_tick()
            if s == FAILURE:
                self._idx += 1
                if self.asynch and prev == IDLE and self._idx < n:
                    self.tree._wake_up = True
                    return RUNNING
            elif s == RUNNING:
                return RUNNING
            elif s == SUCCESS:
                self.reset_children()
                self._idx = 0
                return SUCCESS
            elif s == SKIPPED:
                self._idx += 1
                self._skipped += 1
            else:
                raise self._idle_error()
        all_skipped = self._skipped == n
        self.reset_children()
        self._idx = 0
        self._skipped = 0
        return SKIPPED if all_skipped else FAILURE


class ReactiveSequenceNode(ControlNode):
    """Re-ticks every child from the first; a RUNNING child halts all the others.

    As in BT.CPP 4.10, only one child may ever return RUNNING while the node runs: a second
    asynchronous child that starts RUNNING (the first finished, is ticked again each tick) is an
    error, raised at that tick ("only a single child can return RUNNING")."""

    __slots__ = ("_running_child",)

    def __init__(self) -> None:
        super().__init__()
        self._running_child = -1

    def halt(self) -> None:
        self._running_child = -1
        ControlNode.halt(self)

    def tick(self) -> str:
        all_skipped = True
        if self.status == IDLE:
            self._running_child = -1
        if self.status != RUNNING:
            self.set_status(RUNNING)
        children = self.children
        for index, child in enumerate(children):
            s = child.execute_tick()
            if s != SKIPPED:
                all_skipped = False
            if s == RUNNING:
                for i in range(len(children)):
                    if i != index:
                        self.halt_child(i)
                if self._running_child == -1:
                    self._running_child = index
                elif self._running_child != index:
                    raise BTRuntimeError("ReactiveSequence: only a single child can return RUNNING "
                                         f"(child {self._running_child + 1} did, now child {index + 1})", self.path)
                return RUNNING
            if s == FAILURE:
                self.reset_children()
                return FAILURE
            if s == SKIPPED:
                self.halt_child(index)
            elif s != SUCCESS:
                raise self._idle_error()
        self.reset_children()
        return SKIPPED if all_skipped else SUCCESS


class ReactiveFallbackNode(ControlNode):
    """Re-ticks every child from the first; an earlier child that starts RUNNING halts a later one."""

    __slots__ = ()

    def tick(self) -> str:
        all_skipped = True
        if self.status != RUNNING:
            self.set_status(RUNNING)
        children = self.children
        for index, child in enumerate(children):
            s = child.execute_tick()
            if s != SKIPPED:
                all_skipped = False
            if s == RUNNING:
                for i in range(len(children)):
                    if i != index:
                        self.halt_child(i)
                return RUNNING
            if s == SUCCESS:
                self.reset_children()
                return SUCCESS
            if s == SKIPPED:
                self.halt_child(index)
            elif s != FAILURE:
                raise self._idle_error()
        self.reset_children()
        return SKIPPED if all_skipped else FAILURE


def _threshold(value: int, n: int) -> int:
    return max(n + value + 1, 0) if value < 0 else value


class ParallelNode(ControlNode):
    """Returns as soon as success_count successes, or failure_count failures (or success impossible)."""

    __slots__ = ("_completed", "_successes", "_failures")

    def __init__(self) -> None:
        super().__init__()
        self._completed: set[int] = set()
        self._successes = 0
        self._failures = 0

    def _clear(self) -> None:
        self._completed.clear()
        self._successes = 0
        self._failures = 0

    def halt(self) -> None:
        self._clear()
        ControlNode.halt(self)

    def tick(self) -> str:
        success_raw = int(self.get_input("success_count"))
        failure_raw = int(self.get_input("failure_count"))
        children = self.children
        n = len(children)
        need_success = _threshold(success_raw, n)
        need_failure = _threshold(failure_raw, n)
        if n < need_success:
            raise BTRuntimeError(f"Parallel: success_count {success_raw} is more than its {n} children "
                                 f"(can never succeed)", self.path)
        if n < need_failure:
            raise BTRuntimeError(f"Parallel: failure_count {failure_raw} is more than its {n} children "
                                 f"(can never fail)", self.path)
        if self.status != RUNNING:
            self.set_status(RUNNING)
        skipped = 0
        completed = self._completed
        for i in range(n):
            if i not in completed:
                s = children[i].execute_tick()
                if s == SUCCESS:
                    completed.add(i)
                    self._successes += 1
                elif s == FAILURE:
                    completed.add(i)
                    self._failures += 1
                elif s == SKIPPED:
                    skipped += 1
                elif s != RUNNING:
                    raise self._idle_error()
            if self._successes >= need_success or (success_raw < 0 and self._successes + skipped >= need_success):
                self._clear()
                self.reset_children()
                return SUCCESS
            if n - self._failures < need_success or self._failures == need_failure:
                self._clear()
                self.reset_children()
                return FAILURE
        return SKIPPED if skipped == n else RUNNING


class ParallelAllNode(ControlNode):
    """Ticks every child until all completed; FAILURE if at least max_failures failed."""

    __slots__ = ("_completed", "_failures")

    def __init__(self) -> None:
        super().__init__()
        self._completed: set[int] = set()
        self._failures = 0

    def halt(self) -> None:
        self._completed.clear()
        self._failures = 0
        ControlNode.halt(self)

    def tick(self) -> str:
        raw = int(self.get_input("max_failures"))
        children = self.children
        n = len(children)
        threshold = _threshold(raw, n)
        if n < threshold:
            raise BTRuntimeError(f"ParallelAll: max_failures {raw} is more than its {n} children", self.path)
        if self.status != RUNNING:
            self.set_status(RUNNING)
        skipped = 0
        for i in range(n):
            if i in self._completed:
                continue
            s = children[i].execute_tick()
            if s == SUCCESS:
                self._completed.add(i)
            elif s == FAILURE:
                self._completed.add(i)
                self._failures += 1
            elif s == SKIPPED:
                skipped += 1
            elif s != RUNNING:
                raise self._idle_error()
        if skipped == n:
            return SKIPPED
        if skipped + len(self._completed) >= n:
            for i in range(n):
                self.halt_child(i)
            self._completed.clear()
            status = FAILURE if self._failures >= threshold else SUCCESS
            self._failures = 0
            return status
        return RUNNING


class IfThenElseNode(ControlNode):
    __slots__ = ("_branch",)

    def __init__(self) -> None:
        super().__init__()
        self._branch = 0

    def halt(self) -> None:
        self._branch = 0
        ControlNode.halt(self)

    def tick(self) -> str:
        children = self.children
        if self.status != RUNNING:
            self.set_status(RUNNING)
        if self._branch == 0:
            cond = children[0].execute_tick()
            if cond == RUNNING:
                return RUNNING
            if cond == SUCCESS:
                self._branch = 1
            elif cond == FAILURE:
                if len(children) == 3:
                    self._branch = 2
                else:
                    return FAILURE
            else:
                raise BTRuntimeError(f"IfThenElse: its condition returned {cond}", self.path)
        s = children[self._branch].execute_tick()
        if s == RUNNING:
            return RUNNING
        self.reset_children()
        self._branch = 0
        return s


class WhileDoElseNode(ControlNode):
    """Re-evaluates the condition at every tick; switching branch halts the other one."""

    __slots__ = ()

    def tick(self) -> str:
        children = self.children
        if self.status != RUNNING:
            self.set_status(RUNNING)
        cond = children[0].execute_tick()
        if cond == RUNNING:
            return RUNNING
        if cond == SUCCESS:
            if len(children) == 3:
                self.halt_child(2)
            s = children[1].execute_tick()
        elif cond == FAILURE:
            if len(children) == 3:
                self.halt_child(1)
                s = children[2].execute_tick()
            else:
                s = FAILURE
        else:
            # BT.CPP resets (halts) the children first, then refuses the IDLE it would return.
            self.reset_children()
            raise BTRuntimeError(f"WhileDoElse: its condition returned {cond}", self.path)
        if s == RUNNING:
            return RUNNING
        self.reset_children()
        return s
