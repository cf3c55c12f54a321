"""Ticks per second of llm_mars.bt versus py_trees on the same ~200-node tree, in one run.

The tree is a steady-state match tree: a Parallel over 22 reactive branches, each
re-checking a condition, a fallback and an inverted check before a long-running action,
so every tick walks the whole tree (BT.CPP semantics here, py_trees' own there).
Wall-clock timing is fine here: a benchmark measures the machine, it logs nothing.
"""
from __future__ import annotations

import time
from typing import Any, Callable

from ..bt.factory import BehaviorTreeFactory
from ..bt.nodes import RUNNING, StatefulActionNode
from ..bt.observe import TransitionRecorder

BRANCHES = 22  # 1 + 22 * 9 = 199 nodes


class KeepWorking(StatefulActionNode):
    """Stands for a drive/grip action: RUNNING for as long as the benchmark lasts."""

    def on_start(self) -> str:
        return RUNNING

    def on_running(self) -> str:
        return RUNNING


def bench_xml(branches: int = BRANCHES) -> str:
    branch = ("      <ReactiveSequence>\n"
              "        <AlwaysSuccess/>\n"
              "        <Fallback><AlwaysFailure/><AlwaysFailure/><AlwaysSuccess/></Fallback>\n"
              "        <Inverter><AlwaysFailure/></Inverter>\n"
              "        <KeepWorking/>\n"
              "      </ReactiveSequence>\n")
    return ('<root BTCPP_format="4" main_tree_to_execute="Bench">\n  <BehaviorTree ID="Bench">\n'
            f'    <Parallel success_count="-1" failure_count="1">\n{branch * branches}    </Parallel>\n'
            "  </BehaviorTree>\n</root>\n")


def build_ours(branches: int = BRANCHES) -> Any:
    factory = BehaviorTreeFactory()
    factory.register_action("KeepWorking", KeepWorking)
    return factory.create_tree_from_text(bench_xml(branches))


def build_py_trees(branches: int = BRANCHES) -> Any:
    import py_trees
    from py_trees.behaviours import Failure, Running, Success

    def branch(i: int) -> Any:
        return py_trees.composites.Sequence(f"branch_{i}", memory=False, children=[
            Success("check"),
            py_trees.composites.Selector("fallback", memory=False,
                                         children=[Failure("f1"), Failure("f2"), Success("s")]),
            py_trees.decorators.Inverter("inverter", child=Failure("f3")),
            Running("keep_working"),
        ])
    root = py_trees.composites.Parallel("bench", policy=py_trees.common.ParallelPolicy.SuccessOnAll(
        synchronise=False), children=[branch(i) for i in range(branches)])
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup()
    return tree


def _count_nodes_py_trees(tree: Any) -> int:
    return sum(1 for _ in tree.root.iterate())


def _rates(ticks: int, repeats: int, **loops: Callable[[], Any]) -> dict[str, float]:
    """Best ticks/s of each loop; the loops take turns in every repeat, so a busy machine hits all alike."""
    best = {name: float("inf") for name in loops}
    for _ in range(repeats):
        for name, tick in loops.items():
            t0 = time.perf_counter()
            for _ in range(ticks):
                tick()
            best[name] = min(best[name], time.perf_counter() - t0)
    return {name: ticks / t for name, t in best.items()}


def run(quick: bool = False) -> dict:
    ticks = 200 if quick else 1000
    repeats = 3 if quick else 7
    ours = build_ours()
    ours.tick_once()  # the first tick starts every branch; measure the steady state
    observed = build_ours()
    observed.add_observer(TransitionRecorder())
    observed.tick_once()
    peer = build_py_trees()
    peer.tick()
    rates = _rates(ticks, repeats, ours=ours.tick_once, observed=observed.tick_once, peer=peer.tick)
    ours_rate, observed_rate, peer_rate = rates["ours"], rates["observed"], rates["peer"]
    return {
        "ticks_per_s": round(ours_rate, 1),
        "ticks_per_s_with_recorder": round(observed_rate, 1),
        "peer": "py_trees 2.6",
        "peer_ticks_per_s": round(peer_rate, 1),
        "ratio": round(ours_rate / peer_rate, 3),
        "config": {"quick": quick, "ticks": ticks, "repeats": repeats, "branches": BRANCHES,
                   "nodes": len(ours.nodes), "peer_nodes": _count_nodes_py_trees(peer)},
    }


if __name__ == "__main__":
    import json
    print(json.dumps(run(quick=True), indent=2))
