"""RobotContext bound to the simulation and a Navigator.

``SimRobotContext`` is what the robot nodes (bt/actions.py) see of one of our robots: the
navigator drives it (``drive()`` every 10 ms world step), mechanisms and queries go to the
Simulation, claims to the simulation's team claims. Its pose and the obstacles it avoids come
from callables: ``llm_mars.match.run_match`` passes the live localization's estimate and the
robots the camera saw, never ground truth.

What is left in a stack or a support is what the team knows (``ElementMemory``), not the world's
count: the rules' starting contents, less what its own mechanisms took or found empty, and a stack
the camera once showed and no longer shows (with no robot there to hide it) is gone, an opponent
took it. A stack the camera never resolved stays as remembered until a mechanism finds it empty.
"""
from __future__ import annotations

import math
import re
from typing import Any, Callable

from ..bt.actions import ActionHandleLike, TeamLedger, TeamLink
from ..field import Field
from ..navigation.navigator import Navigator
from ..sim.simulation import Simulation

Pose = tuple[float, float, float]
NAV_STAGE_ID = 501  # our robots' navigators: default_rng([seed, NAV_STAGE_ID, robot index]) (match.run_match)
TICK_PERIOD_NS = 100_000_000  # trees tick at 10 Hz
# A cake the camera shows this near a stack's centre is the stack (the detector's error is ~1 cm).
STACK_SEEN_M = 0.05
# A robot this near a stack may hide it from the overhead camera (bt.actions.OCCLUDES_M for plates).
STACK_OCCLUDED_M = 0.3
_COLLECTED = re.compile(r"(\d+) of (\d+) collected")


class ElementMemory:
    """The team's knowledge of the stacks and the supports, shared by its robot contexts.

    Kept from the team's own mechanism outcomes (every started action is watched until it ends) and
    from the camera's frames; the world's counts are never read."""

    def __init__(self, field: Field) -> None:
        self.field = field
        self.layers = {s: int(field.raw["layer"]["per_stack"]) for s in field.stacks}
        self.cherries = {s: int(field.raw["cherry"]["per_support"]) for s in field.supports}
        self.seen: set[str] = set()  # stacks the camera has shown at their place
        self._open: list[tuple[str, dict[str, Any], ActionHandleLike, int]] = []

    def watch(self, name: str, params: dict[str, Any], handle: ActionHandleLike, held_cherries: int) -> None:
        if name in ("take_stack", "collect_cherries"):
            self._open.append((name, dict(params), handle, held_cherries))

    def settle(self) -> None:
        """Learn from every watched action that has ended."""
        still = []
        for name, params, handle, held in self._open:
            if handle.status == "running":
                still.append((name, params, handle, held))
                continue
            reason = handle.reason or ""
            if name == "take_stack":
                stack = str(params["stack"])
                if reason == f"{stack} is empty":
                    self.layers[stack] = 0
                elif handle.status == "succeeded":  # a gripper takes up to its load off the top
                    per = int(self.field.robot["layers_per_gripper"])
                    self.layers[stack] = max(0, self.layers.get(stack, 0) - per)
            else:
                support = str(params["support"])
                m = _COLLECTED.fullmatch(reason)
                if m is not None:  # "3 of 4 collected": four left the support, one missed the collector
                    self.cherries[support] = max(0, self.cherries.get(support, 0) - int(m.group(2)))
                elif reason == f"{support} is empty":
                    self.cherries[support] = 0
                elif reason == "every cherry missed the collector":
                    want = min(int(params.get("count", 10)), int(self.field.robot["cherry_capacity"]) - held)
                    self.cherries[support] = max(0, self.cherries.get(support, 0) - max(want, 0))
        self._open = still

    def look(self, cakes: list[tuple[float, float]] | None, robots: list[tuple[float, float]]) -> None:
        """A camera frame's cakes: a stack shown is known to stand; one shown before and missing now,
        with no robot near enough to hide it, was taken."""
        if cakes is None:
            return
        for stack, spec in self.field.stacks.items():
            if self.layers[stack] <= 0:
                continue
            sx, sy = (float(v) for v in spec["xy"])
            if any(math.hypot(cx - sx, cy - sy) <= STACK_SEEN_M for cx, cy in cakes):
                self.seen.add(stack)
            elif stack in self.seen and not any(math.hypot(rx - sx, ry - sy) <= STACK_OCCLUDED_M
                                                 for rx, ry in robots):
                self.layers[stack] = 0


class SimRobotContext:
    def __init__(self, sim: Simulation, robot: str, navigator: Navigator, pose_fn: Callable[[], Pose],
                 others_fn: Callable[[], list[tuple[float, float, float]]],
                 cakes_fn: Callable[[], list[tuple[float, float]] | None] = lambda: None,
                 team_cakes: list[str] | None = None, ledger: TeamLedger | None = None,
                 memory: ElementMemory | None = None, link: TeamLink | None = None) -> None:
        self.sim = sim
        self.robot = robot
        self.team = sim.team
        self.field = sim.field
        self.navigator = navigator
        self._pose_fn = pose_fn
        self._others_fn = others_fn
        self._cakes_fn = cakes_fn
        self._team_cakes = team_cakes if team_cakes is not None else []  # shared by the team's contexts
        self._ledger = ledger if ledger is not None else TeamLedger()  # shared too
        self.memory = memory if memory is not None else ElementMemory(sim.field)  # shared too
        self._link = link if link is not None else TeamLink()  # shared too
        self._goal: tuple[float, float, float | None] | None = None
        self._nav: tuple[str, str | None] = ("running", None)
        self._failed_goal: tuple[float, float, int] | None = None  # (x, y, when the drive there failed)

    # --- motion ---------------------------------------------------------------------------------
    def pose(self) -> Pose:
        return self._pose_fn()

    def navigate_to(self, x_m: float, y_m: float, yaw_rad: float | None) -> tuple[str, str | None]:
        goal = (x_m, y_m, yaw_rad)
        if goal != self._goal:
            self._goal = goal
            self._failed_goal = None
            self.navigator.set_goal(x_m, y_m, yaw_rad, self.sim.now_ns)
            self._nav = ("running", None)
        return self._nav

    def failed_goal(self, within_ns: int) -> tuple[float, float] | None:
        """Where the last drive failed to get to, if it failed less than ``within_ns`` ago and no drive
        went elsewhere since: a drive that found its goal taken pauses, then plans again."""
        if self._failed_goal is None or self.sim.now_ns - self._failed_goal[2] >= within_ns:
            return None
        return self._failed_goal[0], self._failed_goal[1]

    @property
    def active_goal(self) -> tuple[float, float] | None:
        """Where the navigator is driving now (None when it has no goal, has arrived or gave up)."""
        if self._goal is None or self._nav[0] != "running":
            return None
        return self._goal[0], self._goal[1]

    @property
    def nav_state(self) -> tuple[str, str | None]:
        """The navigator's last (status, reason): running, arrived or failed."""
        return self._nav

    def others(self) -> list[tuple[float, float, float]]:
        """The other robots as this robot perceives them: (x, y, radius)."""
        return self._others_fn()

    def drive(self) -> None:
        """One navigator step toward the current goal; call before every sim.step()."""
        if self._goal is None or self._nav[0] != "running":
            return
        cmd = self.navigator.step(self.pose(), self._others_fn(), self.sim.now_ns)
        self.sim.set_velocity(self.robot, cmd.vx_mps, cmd.vy_mps, cmd.wz_radps)
        self._nav = (cmd.status, cmd.reason)
        if cmd.status != "running":
            self.sim.set_velocity(self.robot, 0.0, 0.0, 0.0)
        if cmd.status == "failed":
            self._failed_goal = (self._goal[0], self._goal[1], self.sim.now_ns)

    def stop(self) -> None:
        self.navigator.cancel()
        self._goal = None
        self._nav = ("running", None)
        self.sim.set_velocity(self.robot, 0.0, 0.0, 0.0)

    # --- mechanisms -----------------------------------------------------------------------------
    def start_action(self, name: str, params: dict[str, Any]) -> ActionHandleLike:
        if name == "announce_score" and int(params.get("estimate", -1)) < 0:
            # The team's own estimate (AnnounceScore gives it; a direct caller may leave it to us).
            params = {"estimate": self._ledger.estimate(self.field)}
        held = self.held_cherries()
        handle = self.sim.start_action(self.robot, name, **params)
        self.memory.watch(name, params, handle, held)
        return handle

    def halt_action(self) -> None:
        self.sim.halt_action(self.robot)

    # --- queries --------------------------------------------------------------------------------
    def held_layers(self) -> list[list[str]]:
        return self.sim.held_layers(self.robot)

    def held_cherries(self) -> int:
        return self.sim.held_cherries(self.robot)

    def time_left_s(self) -> float:
        return self.sim.time_left_s()

    def _known(self) -> ElementMemory:
        x, y, _ = self.pose()
        self.memory.settle()
        self.memory.look(self.cakes_seen(), [(x, y)] + [(ox, oy) for ox, oy, _ in self.others()])
        return self.memory

    def stack_remaining(self, stack: str) -> int:
        return self._known().layers.get(stack, 0)

    def support_remaining(self, support: str) -> int:
        return self._known().cherries.get(support, 0)

    def available_stacks(self, color: str) -> list[str]:
        known = self._known()
        return [s for s, spec in self.field.stacks.items() if spec["color"] == color and known.layers[s] > 0]

    def plate_cakes(self, plate: str) -> list[tuple[str, tuple[str, ...], bool]]:
        return self.sim.plate_cakes(plate, self.team)

    def claim(self, element: str) -> bool:
        return self.sim.claim(self.robot, element)

    def release(self, element: str | None = None) -> None:
        self.sim.release(self.robot, element)

    def claimed_by(self, element: str) -> str | None:
        return self.sim.claimed_by(element)

    def cakes_seen(self) -> list[tuple[float, float]] | None:
        return self._cakes_fn()

    def cakes_placed(self) -> list[str]:
        return list(self._team_cakes)

    def remember_cake(self, plate: str) -> None:
        self._team_cakes.append(plate)

    def ledger(self) -> TeamLedger:
        return self._ledger

    def team_link(self) -> TeamLink:
        return self._link
