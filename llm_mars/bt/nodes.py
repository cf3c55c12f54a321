"""Node classes with BehaviorTree.CPP v4 semantics: the base lifecycle and the leaf kinds.

The lifecycle mirrors BT.CPP's TreeNode: ``execute_tick()`` runs ``tick()`` and stores the
status (a SKIPPED result leaves the node IDLE, as in BT.CPP), ``halt_node()`` halts, and
every status change is reported to the tree's observers. Statuses are the strings
IDLE/RUNNING/SUCCESS/FAILURE/SKIPPED (module constants: compare with ``==``).

Controls and decorators live in controls.py and decorators.py; the tree that owns the nodes
(clock, wake-up signal, observers) in runtime.py.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable

from .blackboard import Blackboard
from .errors import BTRuntimeError
from .script import Compiled, to_bool

if TYPE_CHECKING:
    from .runtime import Tree

IDLE = "IDLE"
RUNNING = "RUNNING"
SUCCESS = "SUCCESS"
FAILURE = "FAILURE"
SKIPPED = "SKIPPED"


class NodeStatus:
    """Namespace of the status strings, for callers who like ``NodeStatus.SUCCESS``."""

    IDLE = IDLE
    RUNNING = RUNNING
    SUCCESS = SUCCESS
    FAILURE = FAILURE
    SKIPPED = SKIPPED


STATUS_CODE: dict[str, int] = {IDLE: 0, RUNNING: 1, SUCCESS: 2, FAILURE: 3, SKIPPED: 4}  # BT.CPP's enum values
_COMPLETED = (SUCCESS, FAILURE)

# One prepared input: (is_pointer, literal value or blackboard key, converter for string entries)
PortInput = tuple[bool, Any, "Callable[[str], Any] | None"]


class TreeNode:
    """Base of all nodes. Subclasses implement ``tick()`` and, when they hold state, ``halt()``."""

    __slots__ = ("name", "type_name", "kind", "path", "uid", "status", "reason", "bb", "tree",
                 "_obs", "_inputs", "_outputs", "__dict__")
    KIND = "Action"

    def __init__(self) -> None:
        # Filled in by the factory at build time (see runtime._Builder); a node is not built alone.
        self.name = ""
        self.type_name = ""
        self.kind = self.KIND
        self.path = ""
        self.uid = 0
        self.status = IDLE
        self.reason: str | None = None  # why the next transition happens (an action's failure cause)
        self.bb: Blackboard = Blackboard()
        self.tree: Tree = None  # type: ignore[assignment]
        self._obs: list[Any] = []
        self._inputs: dict[str, PortInput] = {}
        self._outputs: dict[str, str] = {}

    # --- lifecycle ------------------------------------------------------------------------
    def execute_tick(self) -> str:
        status = self.tick()
        if status != self.status and status != SKIPPED:
            self.set_status(status)
        return status

    def tick(self) -> str:
        raise NotImplementedError

    def halt(self) -> None:
        self.reset_status()

    def halt_node(self) -> None:
        """Halt a RUNNING node (its parent only calls this when it is RUNNING)."""
        self.reason = "halted"
        self.halt()

    def set_status(self, new: str) -> None:
        prev = self.status
        if prev != new:
            self.status = new
            if self._obs:
                self.tree._notify(self, prev, new)
            self.reason = None

    def reset_status(self) -> None:
        if self.status != IDLE:
            prev = self.status
            self.status = IDLE
            if self._obs:
                self.tree._notify(self, prev, IDLE)
        self.reason = None

    def emit_wake_up(self) -> None:
        self.tree._wake_up = True

    # --- ports --------------------------------------------------------------------------
    @property
    def blackboard(self) -> Blackboard:
        return self.bb

    def now_ns(self) -> int:
        """Simulation time of the tree's clock [ns]."""
        return self.tree.clock()

    def has_input(self, name: str) -> bool:
        return name in self._inputs

    def get_input(self, name: str) -> Any:
        """The port's value: the literal (converted to the port type), the default, or the blackboard entry."""
        try:
            is_pointer, value, conv = self._inputs[name]
        except KeyError:
            raise BTRuntimeError(f"'{self.type_name}': input port '{name}' is not set and has no default",
                                 self.path) from None
        if not is_pointer:
            return value
        v = self.bb.get(value)
        if conv is not None and isinstance(v, str):
            try:
                return conv(v)
            except ValueError:
                raise BTRuntimeError(f"'{self.type_name}': port '{name}' read {v!r} from '{{{value}}}', "
                                     f"which does not convert", self.path) from None
        return v

    def set_output(self, name: str, value: Any) -> None:
        try:
            key = self._outputs[name]
        except KeyError:
            raise BTRuntimeError(f"'{self.type_name}': output port '{name}' is not remapped", self.path) from None
        self.bb.set(key, value)

    def fail(self, reason: str) -> str:
        """Return FAILURE from tick()/on_start()/on_running() with a reason for the transition event."""
        self.reason = reason
        return FAILURE

    def succeed(self, reason: str | None = None) -> str:
        self.reason = reason
        return SUCCESS

    def __repr__(self) -> str:
        return f"<{self.type_name} {self.path} {self.status}>"


class SyncActionNode(TreeNode):
    """An action that completes within its tick (BT.CPP SyncActionNode): never RUNNING."""

    __slots__ = ()

    def execute_tick(self) -> str:
        status = self.tick()
        if status == RUNNING:
            raise BTRuntimeError(f"'{self.type_name}': a synchronous action must not return RUNNING", self.path)
        if status != self.status and status != SKIPPED:
            self.set_status(status)
        return status


class ConditionNode(TreeNode):
    """A condition: evaluated at every tick it gets, never RUNNING."""

    __slots__ = ()
    KIND = "Condition"

    def execute_tick(self) -> str:
        status = self.tick()
        if status == RUNNING:
            raise BTRuntimeError(f"'{self.type_name}': a condition must not return RUNNING", self.path)
        if status != self.status and status != SKIPPED:
            self.set_status(status)
        return status


class StatefulActionNode(TreeNode):
    """An asynchronous action (BT.CPP StatefulActionNode): on_start, then on_running while RUNNING.

    A node that already completed returns its old status without running again (what makes
    an action used as WhileDoElse's condition keep its result while a branch runs).
    """

    __slots__ = ()

    def tick(self) -> str:
        status = self.status
        if status == IDLE:
            new = self.on_start()
        elif status == RUNNING:
            new = self.on_running()
        else:
            return status
        if new == IDLE:
            raise BTRuntimeError(f"'{self.type_name}': on_start/on_running must not return IDLE", self.path)
        return new

    def halt(self) -> None:
        if self.status == RUNNING:
            self.on_halted()
        self.reset_status()

    def on_start(self) -> str:
        raise NotImplementedError

    def on_running(self) -> str:
        raise NotImplementedError

    def on_halted(self) -> None:
        pass


class FunctionAction(SyncActionNode):
    """An action registered as a plain function ``fn(node) -> status``."""

    __slots__ = ("fn",)

    def __init__(self, fn: Callable[[TreeNode], str]) -> None:
        super().__init__()
        self.fn = fn

    def tick(self) -> str:
        return self.fn(self)


class FunctionCondition(ConditionNode):
    """A condition registered as ``fn(node) -> bool | status``."""

    __slots__ = ("fn",)

    def __init__(self, fn: Callable[[TreeNode], Any]) -> None:
        super().__init__()
        self.fn = fn

    def tick(self) -> str:
        r = self.fn(self)
        if r is True:
            return SUCCESS
        if r is False:
            return FAILURE
        return r


# --- built-in leaves ----------------------------------------------------------------------

class AlwaysSuccess(SyncActionNode):
    __slots__ = ()

    def tick(self) -> str:
        return SUCCESS


class AlwaysFailure(SyncActionNode):
    __slots__ = ()

    def tick(self) -> str:
        return FAILURE


class ScriptNode(SyncActionNode):
    __slots__ = ("code",)

    def __init__(self, code: Compiled) -> None:
        super().__init__()
        self.code = code

    def tick(self) -> str:
        self.code(self.bb)
        return SUCCESS


class ScriptConditionNode(ConditionNode):
    __slots__ = ("code",)

    def __init__(self, code: Compiled) -> None:
        super().__init__()
        self.code = code

    def tick(self) -> str:
        return SUCCESS if to_bool(self.code(self.bb)) else FAILURE


class SetBlackboardNode(SyncActionNode):
    __slots__ = ()

    def tick(self) -> str:
        raw_key = self._inputs["output_key"]
        key = raw_key[1]  # a literal key name, or the key of '{key}' (we don't dereference it)
        self.bb.set(key, self.get_input("value"))
        return SUCCESS


class UnsetBlackboardNode(SyncActionNode):
    __slots__ = ()

    def tick(self) -> str:
        self.bb.unset(str(self._inputs["key"][1]))
        return SUCCESS


class SleepNode(StatefulActionNode):
    """RUNNING until msec of simulation time passed since on_start."""

    __slots__ = ("_deadline_ns",)

    def __init__(self) -> None:
        super().__init__()
        self._deadline_ns = 0

    def on_start(self) -> str:
        msec = int(self.get_input("msec"))
        if msec <= 0:
            return SUCCESS
        self._deadline_ns = self.tree.clock() + msec * 1_000_000
        return RUNNING

    def on_running(self) -> str:
        return SUCCESS if self.tree.clock() >= self._deadline_ns else RUNNING


def is_completed(status: str) -> bool:
    return status in _COMPLETED
