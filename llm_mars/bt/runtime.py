"""A built tree: tick_once / tick_exactly_once / halt, node statuses, observers, clock.

``Tree.tick_once()`` is BT.CPP's Tree::tickOnce(): it ticks the root and, while the root is
RUNNING and a node requested a wake-up (SequenceWithMemory, Repeat, RetryUntilSuccessful
after a child that completed at its first tick), ticks it again at once.
``tick_exactly_once()`` ticks the root one time. A completed root is reset to IDLE.

Observers (``TreeObserver``) see every status transition of every node (with the node's
stable path id, its uid in BT.CPP's depth-first order, previous and new status, reason and
simulation time) and every tick; they watch and never change the tree.
"""
from __future__ import annotations

from typing import Any, Callable, Iterator

from .blackboard import Blackboard
from .nodes import FAILURE, RUNNING, SUCCESS, TreeNode

Clock = Callable[[], int]


class ManualClock:
    """A simulation clock you advance by hand (tests, offline ticking): ``clock()`` -> t_ns."""

    __slots__ = ("t_ns",)

    def __init__(self, t_ns: int = 0) -> None:
        self.t_ns = int(t_ns)

    def __call__(self) -> int:
        return self.t_ns

    def advance(self, dt_ns: int) -> int:
        self.t_ns += int(dt_ns)
        return self.t_ns

    def advance_ms(self, dt_ms: float) -> int:
        return self.advance(round(dt_ms * 1_000_000))


class TreeObserver:
    """Base observer: override what you need. Never change the tree from a callback."""

    def on_transition(self, tree: Tree, node: TreeNode, t_ns: int, previous: str, status: str,
                      reason: str | None) -> None:
        pass

    def on_tick(self, tree: Tree, t_ns: int, tick: int, status: str) -> None:
        pass


MAX_WAKE_UPS = 1000  # immediate re-ticks within one tick_once (see Tree.tick_once)


class Tree:
    def __init__(self, tree_id: str, root: TreeNode, nodes: list[TreeNode], blackboard: Blackboard,
                 clock: Clock, observers: list[Any]) -> None:
        self.tree_id = tree_id
        self.root = root
        self.nodes = nodes  # depth-first pre-order, subtrees inlined: nodes[i].uid == i + 1
        self.blackboard = blackboard
        self.clock = clock
        self._observers = observers  # the same list object every node holds as _obs
        self._wake_up = False
        self.tick_count = 0
        self._by_path = {n.path: n for n in nodes}
        self.document_xml: str | None = None  # the document it was built from, when known

    # --- ticking ----------------------------------------------------------------------------
    def tick_once(self) -> str:
        """Tick the root, and again at once while a node asked for a wake-up (BT.CPP tickOnce).

        The re-ticks are bounded: ``RetryUntilSuccessful num_attempts="-1"`` over a child that fails
        synchronously asks for a wake-up forever, and BT.CPP would spin there; this returns RUNNING
        after MAX_WAKE_UPS re-ticks and goes on at the next tick, so the match clock keeps moving.
        """
        root = self.root
        status = root.execute_tick()
        wake_ups = 0
        while status == RUNNING and self._wake_up and wake_ups < MAX_WAKE_UPS:
            self._wake_up = False
            wake_ups += 1
            status = root.execute_tick()
        # A wake-up asked in a tick that ended the root stays pending, as BT.CPP's signal does (it is read
        # only while the root runs): the next tick_once re-ticks at once if the root is RUNNING again.
        return self._after_tick(status)

    def tick_exactly_once(self) -> str:
        return self._after_tick(self.root.execute_tick())

    def _after_tick(self, status: str) -> str:
        if status == SUCCESS or status == FAILURE:
            self.root.reset_status()
        tick = self.tick_count
        self.tick_count = tick + 1
        obs = self._observers
        if obs:
            t = self.clock()
            for o in obs:
                o.on_tick(self, t, tick, status)
        return status

    def tick_while_running(self, max_ticks: int, dt_ns: int = 0) -> str:
        """tick_once() until the root is not RUNNING or max_ticks were done; advances a ManualClock by dt_ns."""
        status = RUNNING
        for _ in range(max_ticks):
            status = self.tick_once()
            if status != RUNNING:
                break
            if dt_ns and isinstance(self.clock, ManualClock):
                self.clock.advance(dt_ns)
        return status

    def halt(self) -> None:
        """Halt every RUNNING node (their on_halted runs) and reset the tree to IDLE (BT.CPP haltTree)."""
        root = self.root
        if root.status == RUNNING:
            root.halt_node()
        for n in self.nodes:
            n.halt()
        root.reset_status()

    # --- inspection -------------------------------------------------------------------------
    def node(self, path: str) -> TreeNode:
        return self._by_path[path]

    def statuses(self) -> dict[str, str]:
        """Every node's status, by path id."""
        return {n.path: n.status for n in self.nodes}

    def __iter__(self) -> Iterator[TreeNode]:
        return iter(self.nodes)

    def __len__(self) -> int:
        return len(self.nodes)

    # --- observers --------------------------------------------------------------------------
    def add_observer(self, observer: Any) -> Any:
        self._observers.append(observer)
        return observer

    def remove_observer(self, observer: Any) -> None:
        self._observers.remove(observer)

    def _notify(self, node: TreeNode, previous: str, status: str) -> None:
        t = self.clock()
        reason = node.reason
        for o in self._observers:
            o.on_transition(self, node, t, previous, status, reason)
