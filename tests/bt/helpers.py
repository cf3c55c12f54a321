"""Test nodes and a scripted fake robot context for the BT tests."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from llm_mars.bt.actions import TeamClaims, TeamLedger, TeamLink, robot_factory
from llm_mars.bt.factory import BehaviorTreeFactory
from llm_mars.bt.nodes import FAILURE, RUNNING, SUCCESS, ConditionNode, StatefulActionNode, SyncActionNode
from llm_mars.bt.observe import TransitionRecorder
from llm_mars.bt.runtime import ManualClock, Tree
from llm_mars.bt.spec import PortSpec
from llm_mars.field import load_field

CALLS: list[tuple[str, str]] = []  # (node name, event) across a test; reset by make_tree


class Busy(StatefulActionNode):
    """RUNNING for `ticks` ticks of on_running, then `result`."""

    PORTS = (PortSpec("ticks", "int", required=False, default="1"),
             PortSpec("result", required=False, default="SUCCESS", choices=("SUCCESS", "FAILURE")))

    def on_start(self) -> str:
        CALLS.append((self.name, "start"))
        self.left = int(self.get_input("ticks"))
        if self.left <= 0:
            return str(self.get_input("result"))
        return RUNNING

    def on_running(self) -> str:
        CALLS.append((self.name, "running"))
        self.left -= 1
        return RUNNING if self.left > 0 else str(self.get_input("result"))

    def on_halted(self) -> None:
        CALLS.append((self.name, "halted"))


class Count(SyncActionNode):
    """Counts its ticks in the blackboard entry `key`; returns `result`."""

    PORTS = (PortSpec("key", required=False, default="count"),
             PortSpec("result", required=False, default="SUCCESS", choices=("SUCCESS", "FAILURE")))

    def tick(self) -> str:
        key = str(self.get_input("key"))
        self.bb.set(key, int(self.bb.get(key, 0)) + 1)
        CALLS.append((self.name, "tick"))
        return str(self.get_input("result"))


class Flag(ConditionNode):
    """SUCCESS while the blackboard entry `key` is true."""

    PORTS = (PortSpec("key"),)

    def tick(self) -> str:
        CALLS.append((self.name, "tick"))
        return SUCCESS if self.bb.get(str(self.get_input("key")), False) else FAILURE


class Once(StatefulActionNode):
    """An async action that succeeds at its first tick (used as a WhileDoElse condition)."""

    def on_start(self) -> str:
        CALLS.append((self.name, "start"))
        return SUCCESS

    def on_running(self) -> str:
        return SUCCESS


class WakeOnce(SyncActionNode):
    """Asks for a wake-up at its first tick only (as SequenceWithMemory does after a child done at once)."""

    def tick(self) -> str:
        if not self.bb.get("woke", False):
            self.bb.set("woke", True)
            self.emit_wake_up()
        return SUCCESS


def test_factory() -> BehaviorTreeFactory:
    f = BehaviorTreeFactory()
    f.register_action("Busy", Busy)
    f.register_action("Count", Count)
    f.register_action("WakeOnce", WakeOnce)
    f.register_condition("Flag", Flag)
    f.register_action("Once", Once)
    return f


test_factory.__test__ = False  # type: ignore[attr-defined]  # not a test


def doc(body: str, fmt: str = "4") -> str:
    return f'<root BTCPP_format="{fmt}"><BehaviorTree ID="T">{body}</BehaviorTree></root>'


def make_tree(body_or_doc: str, bb: dict[str, Any] | None = None, clock: ManualClock | None = None,
              tree_id: str | None = None) -> tuple[Tree, TransitionRecorder]:
    CALLS.clear()
    text = body_or_doc if body_or_doc.lstrip().startswith("<root") else doc(body_or_doc)
    f = test_factory()
    tree = f.create_tree_from_text(text, tree_id=tree_id, clock=clock or ManualClock())
    for k, v in (bb or {}).items():
        tree.blackboard.set(k, v)
    rec = tree.add_observer(TransitionRecorder())
    return tree, rec


# --- a fake robot context ----------------------------------------------------------------------------

@dataclass
class FakeHandle:
    name: str
    params: dict[str, Any]
    polls_left: int
    outcome: str = "succeeded"
    reason: str | None = None
    status: str = "running"


@dataclass
class FakeRobot:
    """A robot context whose drives take `drive_ticks` polls and actions `act_ticks` polls.

    Mechanism effects are modelled just enough for the strategies: take_stack fills a gripper,
    collect_cherries fills the collector, place_cake/drop/fill empty them.
    """

    robot: str = "black_samurai"
    team: str = "blue"
    drive_ticks: int = 2
    act_ticks: int = 2
    claims: TeamClaims = field(default_factory=TeamClaims)
    stacks: dict[str, int] = field(default_factory=lambda: {s: 3 for s in load_field().stacks})
    supports: dict[str, int] = field(default_factory=lambda: {s: 10 for s in load_field().supports})
    fail_actions: dict[str, str] = field(default_factory=dict)  # action name -> reason
    fail_drive: str | None = None
    unreachable: set[tuple[float, float]] = field(default_factory=set)  # goals a robot stands on
    time_left: float = 100.0
    log: list[tuple[str, Any]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.field = load_field()
        self.xy = (0.2, 2.7)
        self.grippers: list[list[str]] = [[], [], []]
        self.cherries = 0
        self.cakes: dict[str, int] = {}
        self.seen: list[tuple[float, float]] | None = None  # cakes_seen(): what the camera shows
        self.basket = 0  # cherries in our basket
        self.placed: list[str] = []  # remember_cake()
        self.book = TeamLedger()  # ledger()
        self.link = TeamLink()  # team_link()
        self.other_robots: list[tuple[float, float, float]] = []  # others(): (x, y, radius) as perceived
        self.params_of: dict[str, dict[str, Any]] = {}  # the last parameters each mechanism was started with
        self.basket_misses = 0  # cherries that will miss the basket, first come
        self.throw_misses: list[int] = []  # or, per throw in turn, how many of it miss
        self._goal: tuple[float, float, float | None] | None = None
        self._drive_left = 0
        self._handle: FakeHandle | None = None

    def pose(self) -> tuple[float, float, float]:
        return self.xy[0], self.xy[1], 0.0

    def navigate_to(self, x_m: float, y_m: float, yaw_rad: float | None) -> tuple[str, str | None]:
        if self._goal != (x_m, y_m, yaw_rad):
            self._goal = (x_m, y_m, yaw_rad)
            self._drive_left = self.drive_ticks
            self.log.append(("goal", (round(x_m, 3), round(y_m, 3))))
        if self.fail_drive is not None:
            return "failed", self.fail_drive
        if (round(x_m, 3), round(y_m, 3)) in self.unreachable:
            return "failed", f"goal occupied by robot at ({x_m:.2f}, {y_m:.2f})"
        if self._drive_left > 0:
            self._drive_left -= 1
            return "running", None
        self.xy = (x_m, y_m)
        return "arrived", None

    def stop(self) -> None:
        self._goal = None
        self.log.append(("stop", None))

    def start_action(self, name: str, params: dict[str, Any]) -> FakeHandle:
        self.log.append(("start", name))
        self.params_of[name] = dict(params)
        h = FakeHandle(name, params, self.act_ticks)
        if name in self.fail_actions:
            h.outcome, h.reason = "failed", self.fail_actions[name]
        self._handle = h
        return h

    def halt_action(self) -> None:
        self.log.append(("halt", None))
        if self._handle is not None and self._handle.status == "running":
            self._handle.status, self._handle.reason = "halted", "halted"

    def step(self) -> None:
        """Advance the running mechanism action by one poll (the sim's time passing)."""
        h = self._handle
        if h is None or h.status != "running":
            return
        h.polls_left -= 1
        if h.polls_left <= 0:
            h.status = h.outcome
            if h.outcome == "succeeded":
                self._apply(h)

    def _apply(self, h: FakeHandle) -> None:
        p = h.params
        if h.name == "take_stack":
            color = self.field.stacks[p["stack"]]["color"]
            g = next(g for g in self.grippers if not g)
            g.extend([color] * self.stacks[p["stack"]])
            self.stacks[p["stack"]] = 0
        elif h.name == "steal_cake":
            next(g for g in self.grippers if not g).extend(["brown", "yellow", "pink"])
        elif h.name == "restack":
            self.grippers = [["brown", "yellow", "pink"] for _ in range(3)]
        elif h.name == "place_cake":
            g = next(g for g in self.grippers if g)
            g.clear()
            self.cakes[p["plate"]] = self.cakes.get(p["plate"], 0) + 1
        elif h.name == "collect_cherries":
            n = min(int(p["count"]), self.supports[p["support"]])
            self.cherries += n
            self.supports[p["support"]] -= n
        elif h.name == "drop_cherry":
            self.cherries -= 1
        elif h.name == "fill_basket":
            n = self.cherries if not int(p.get("count", 0)) else min(self.cherries, int(p["count"]))
            if self.throw_misses:
                missed = min(n, self.throw_misses.pop(0))
            else:
                missed = min(n, self.basket_misses)  # the first deliveries' misses, as the mechanism reports them
                self.basket_misses -= missed
            self.basket += n - missed
            h.reason = f"{n - missed} of {n} in the basket"
            self.cherries -= n
            if n and missed == n:  # as the mechanism fails it
                h.status, h.reason = "failed", "every cherry missed the basket"

    def held_layers(self) -> list[list[str]]:
        return [list(g) for g in self.grippers]

    def held_cherries(self) -> int:
        return self.cherries

    def time_left_s(self) -> float:
        return self.time_left

    def stack_remaining(self, stack: str) -> int:
        return self.stacks[stack]

    def support_remaining(self, support: str) -> int:
        return self.supports[support]

    def available_stacks(self, color: str) -> list[str]:
        return [s for s, n in self.stacks.items() if n > 0 and self.field.stacks[s]["color"] == color]

    def plate_cakes(self, plate: str) -> list[tuple[str, tuple[str, ...], bool]]:
        return [(f"cake_{i}", ("brown",), False) for i in range(self.cakes.get(plate, 0))]

    def claim(self, element: str) -> bool:
        return self.claims.claim(self.robot, element)

    def release(self, element: str | None = None) -> None:
        self.claims.release(self.robot, element)

    def claimed_by(self, element: str) -> str | None:
        return self.claims.claimed_by(element)

    def cakes_seen(self) -> list[tuple[float, float]] | None:
        return self.seen

    def cakes_placed(self) -> list[str]:
        return list(self.placed)

    def remember_cake(self, plate: str) -> None:
        self.placed.append(plate)

    def ledger(self) -> TeamLedger:
        return self.book

    def team_link(self) -> TeamLink:
        return self.link

    def others(self) -> list[tuple[float, float, float]]:
        return list(self.other_robots)

    def last_params(self, name: str) -> dict[str, Any]:
        return self.params_of[name]


def robot_tree(ctx: FakeRobot, text: str, tree_id: str | None = None) -> tuple[Tree, TransitionRecorder]:
    f = robot_factory(ctx)  # type: ignore[arg-type]
    tree = f.create_tree_from_text(text, tree_id=tree_id)
    return tree, tree.add_observer(TransitionRecorder())


def run_robot(ctx: FakeRobot, tree: Tree, max_ticks: int = 2000) -> tuple[str, int]:
    """tick, then let the fake world advance, until the tree completes; (status, ticks)."""
    status = RUNNING
    for i in range(max_ticks):
        status = tree.tick_once()
        if status != RUNNING:
            return status, i + 1
        ctx.step()
    return status, max_ticks
