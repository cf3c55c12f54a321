"""Observers of a tree: where NodeTransitioned / TreeTicked events and .btlog transitions come from.

- ``EventEmitter``: writes NodeTransitioned (every status change) and TreeTicked (every tick)
  for one robot into an EventSink (the MCAP writer, a ListSink in tests).
- ``TransitionRecorder``: keeps (t_ns, uid, path, previous, status, reason) in memory.
- ``StatusCounter``: per-node transition/success/failure/skip counts (BT.CPP's TreeObserver).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from ..msgs.bt import NodeTransitioned, TreeTicked
from ..record import EventSink
from .nodes import FAILURE, SKIPPED, SUCCESS, TreeNode
from .runtime import Tree, TreeObserver


class EventEmitter(TreeObserver):
    """Turns a tree's transitions and ticks into events for ``robot``; optionally ticks only (no transitions)."""

    def __init__(self, sink: EventSink, robot: str, transitions: bool = True, ticks: bool = True) -> None:
        self.sink = sink
        self.robot = robot
        self.transitions = transitions
        self.ticks = ticks

    def on_transition(self, tree: Tree, node: TreeNode, t_ns: int, previous: str, status: str,
                      reason: str | None) -> None:
        if self.transitions:
            self.sink.write(NodeTransitioned(t_ns=t_ns, robot=self.robot, node_id=node.path, node_name=node.name,
                                             node_type=node.type_name, previous=previous,  # type: ignore[arg-type]
                                             status=status, reason=reason))  # type: ignore[arg-type]

    def on_tick(self, tree: Tree, t_ns: int, tick: int, status: str) -> None:
        if self.ticks:
            self.sink.write(TreeTicked(t_ns=t_ns, robot=self.robot, tick=tick, status=status))  # type: ignore[arg-type]


def events_from_tree(tree: Tree, sink: EventSink, robot: str) -> EventEmitter:
    """Attach an EventEmitter to ``tree``: from now on its transitions and ticks go to ``sink``."""
    return tree.add_observer(EventEmitter(sink, robot))


class Transition(NamedTuple):
    t_ns: int
    uid: int
    path: str
    previous: str
    status: str
    reason: str | None


class TransitionRecorder(TreeObserver):
    def __init__(self) -> None:
        self.transitions: list[Transition] = []
        self.ticks: list[tuple[int, int, str]] = []

    def on_transition(self, tree: Tree, node: TreeNode, t_ns: int, previous: str, status: str,
                      reason: str | None) -> None:
        self.transitions.append(Transition(t_ns, node.uid, node.path, previous, status, reason))

    def on_tick(self, tree: Tree, t_ns: int, tick: int, status: str) -> None:
        self.ticks.append((t_ns, tick, status))


@dataclass
class NodeStatistics:
    transitions: int = 0
    success: int = 0
    failure: int = 0
    skip: int = 0
    last_status: str = "IDLE"
    last_t_ns: int = 0


class StatusCounter(TreeObserver):
    """Counts per node path, like BT.CPP's TreeObserver (a SKIPPED node stays IDLE, so skips are rare)."""

    def __init__(self) -> None:
        self.stats: dict[str, NodeStatistics] = {}

    def on_transition(self, tree: Tree, node: TreeNode, t_ns: int, previous: str, status: str,
                      reason: str | None) -> None:
        s = self.stats.get(node.path)
        if s is None:
            s = self.stats[node.path] = NodeStatistics()
        s.transitions += 1
        s.last_status = status
        s.last_t_ns = t_ns
        if status == SUCCESS:
            s.success += 1
        elif status == FAILURE:
            s.failure += 1
        elif status == SKIPPED:
            s.skip += 1
