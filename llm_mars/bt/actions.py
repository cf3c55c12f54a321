"""The robots' Actions and Conditions (bt/library.py) as asynchronous tree nodes.

Every action is a StatefulActionNode that runs a short plan of steps: drive to where it
acts (a navigation goal, RUNNING until "arrived"), then start a mechanism action (RUNNING
until the handle says succeeded/failed). It ends SUCCESS, or FAILURE with the reason the
navigator or the mechanism gave ("stack_brown_1 is empty", "blocked"), which becomes the
reason of the NodeTransitioned event. A halt cancels the drive or halts the mechanism and
drops the node's claims. Stacks and supports are claimed on the team's shared claims
before a robot drives to them, so two robots never go for the same one.

The nodes only talk to a ``RobotContext`` (below); llm_mars.match.robot_context binds it to
the simulation and the navigator, tests bind it to a fake.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any, Callable, Protocol

from ..field import Field, Team, UnknownPlaceError
from ..names import OUR_ROBOTS
from ..navigation.home import HOME_SPOT_SPACING_M, home_spots
from .factory import BehaviorTreeFactory
from .library import robot_node_specs
from .errors import BTRuntimeError
from .nodes import FAILURE, RUNNING, SUCCESS, ConditionNode, StatefulActionNode, TreeNode
from .spec import NodeSpec


class ActionHandleLike(Protocol):
    """What a started mechanism action reports (sim.mechanisms.ActionHandle has these)."""

    status: str  # "running" | "succeeded" | "failed" | "halted"
    reason: str | None


class RobotContext(Protocol):
    """Everything the robot nodes need from the robot, its team and the world."""

    robot: str
    team: Team
    field: Field

    def pose(self) -> tuple[float, float, float]:
        """The robot's estimated pose (x_m, y_m, yaw_rad) in frame F."""
        ...

    def navigate_to(self, x_m: float, y_m: float, yaw_rad: float | None) -> tuple[str, str | None]:
        """Drive toward this goal (set if new, kept if the same): ("running"|"arrived"|"failed", reason)."""
        ...

    def stop(self) -> None:
        """Cancel the navigation goal and stop the wheels."""
        ...

    def start_action(self, name: str, params: dict[str, Any]) -> ActionHandleLike:
        """Start a mechanism action (sim.mechanisms.ACTION_NAMES)."""
        ...

    def halt_action(self) -> None: ...

    def held_layers(self) -> list[list[str]]:
        """Layer colours per gripper, bottom -> top."""
        ...

    def held_cherries(self) -> int: ...

    def time_left_s(self) -> float: ...

    def stack_remaining(self, stack: str) -> int: ...

    def support_remaining(self, support: str) -> int: ...

    def available_stacks(self, color: str) -> list[str]:
        """Non-empty stacks of a colour."""
        ...

    def plate_cakes(self, plate: str) -> list[tuple[str, tuple[str, ...], bool]]:
        """(cake_id, colours bottom -> top, has cherry) on a plate (team-relative name)."""
        ...

    def claim(self, element: str) -> bool:
        """Reserve a stack/support for this robot; False when a teammate holds it."""
        ...

    def release(self, element: str | None = None) -> None:
        """Drop this robot's claim on element (None: all its claims)."""
        ...

    def claimed_by(self, element: str) -> str | None: ...

    def cakes_seen(self) -> list[tuple[float, float]] | None:
        """Field positions of the cakes the overhead camera saw in its last frame (None: no frame yet)."""
        ...

    def cakes_placed(self) -> list[str]:
        """The plates our robots put a cake on (the team's memory: a robot standing over its cake hides it
        from the camera)."""
        ...

    def remember_cake(self, plate: str) -> None: ...

    def ledger(self) -> TeamLedger:
        """The team's record of what its robots' actions did (shared by the team's contexts)."""
        ...

    def team_link(self) -> TeamLink:
        """What the robots tell each other over the team's radio (shared by the team's contexts)."""
        ...

    def others(self) -> list[tuple[float, float, float]]:
        """The other robots as this robot perceives them: (x, y, radius)."""
        ...


@dataclass
class TeamLedger:
    """What the team believes it has scored, kept from its own actions' outcomes: the layers a robot
    set down (what its grippers held before and after), the cherries it dropped on a cake or counted
    into the basket, the funny action done. The announced estimate comes from this, never from the
    referee's count: a slipped layer the robot did not notice is a point it believes it has."""

    cakes: dict[str, list[str]] = field(default_factory=dict)  # plate -> colours set down, bottom to top
    cherries_on: set[str] = field(default_factory=set)  # plates whose cake got a cherry
    basket: int = 0  # cherries counted into the basket (what the counter is set to)
    funny: bool = False

    def estimate(self, fld: Field) -> int:
        """The points these earn under the rules, and the end zone's: a team that announces its score
        is about to go home (the referee counts the end zone at the end)."""
        from ..sim.scoring import cake_points

        rules = fld.raw["scoring"]
        total = sum(cake_points(fld, colours, plate in self.cherries_on) for plate, colours in self.cakes.items())
        total += int(rules["basket_present"]) + self.basket * int(rules["per_basket_cherry"])
        total += int(rules["counter_correct"]) if self.basket > 0 else 0  # it set the counter to its count
        return total + (int(rules["funny_action"]) if self.funny else 0) + int(rules["end_zone"])


@dataclass
class TeamLink:
    """What each robot tells its teammate over the team's radio: that its tree is done, or that it waits
    for the teammate (WaitForTeammate), so that nothing of its work is left but what comes at the end."""

    done: dict[str, bool] = field(default_factory=dict)
    waiting: set[str] = field(default_factory=set)
    making_way: set[str] = field(default_factory=set)  # moved off a spot the teammate drives to
    # Waiting in place for something (a cake to put a cherry on, a support the teammate holds): standing
    # idle, such a robot makes way like one whose tree is done (match/make_way.py).
    standing_by: set[str] = field(default_factory=set)
    cakes_planned: dict[str, frozenset[str]] = field(default_factory=dict)  # plates each tree puts a cake on
    steals_named: dict[str, frozenset[str]] = field(default_factory=dict)  # opponent plates each tree steals from

    def only_the_end_left(self, robot: str) -> bool:
        return self.done.get(robot, False) or robot in self.waiting

    def stands_idle(self, robot: str) -> bool:
        """Nothing drives the robot now (its tree is done, or it waits): it can make way (match/make_way.py)."""
        return self.only_the_end_left(robot) or robot in self.standing_by


class TeamClaims:
    """The team blackboard for claims, shared by the team's robot contexts (when no sim provides one)."""

    def __init__(self) -> None:
        self._owner: dict[str, str] = {}

    def claim(self, robot: str, element: str) -> bool:
        return self._owner.setdefault(element, robot) == robot

    def release(self, robot: str, element: str | None = None) -> None:
        for e in [e for e, r in self._owner.items() if r == robot and (element is None or e == element)]:
            del self._owner[e]

    def claimed_by(self, element: str) -> str | None:
        return self._owner.get(element)


@dataclass(frozen=True)
class Drive:
    x_m: float
    y_m: float
    yaw_rad: float | None = None


@dataclass(frozen=True)
class StepAside(Drive):
    """A drive out of the way of what the action waits for; once there, the action plans again."""


@dataclass(frozen=True)
class Act:
    name: str
    params: tuple[tuple[str, Any], ...] = ()


Step = Drive | Act


class Busy(str):
    """A plan's reason not to start *yet*: a teammate holds what the action needs (its claim on a
    support). The node stays RUNNING and plans again each tick, for up to ``RobotAction.BUSY_PATIENCE_S``."""


class RobotAction(StatefulActionNode):
    """Base of the robot actions: ``plan()`` gives the steps (or a failure reason), then they run in order."""

    def __init__(self, ctx: RobotContext) -> None:
        super().__init__()
        self.ctx = ctx
        self._steps: list[Step] = []
        self._i = 0
        self._handle: ActionHandleLike | None = None
        self._claimed: list[str] = []
        # Elements claimed for a drive that failed (a robot parked at one): a later plan, a retry of the
        # action, chooses another where it can.
        self._unreached: set[str] = set()
        self._before: tuple[list[list[str]], int] = ([], 0)  # what it held when its mechanism started

    # --- what a subclass says ------------------------------------------------------------------
    def plan(self) -> list[Step] | str:
        raise NotImplementedError

    def follow_up(self) -> list[Step]:
        """Steps to add once the planned ones succeeded (a top-up, say); none by default."""
        return []

    def follow_up_failed(self, step: Act, reason: str | None) -> list[Step]:
        """Steps to try instead of a follow-up that failed (another trip, say); none by default: the task's
        planned steps succeeded, and the action ends so."""
        return []

    def success_reason(self, last: str | None) -> str | None:
        """The reason a success reports (by default the last mechanism's)."""
        return last

    def step_done(self, step: Act) -> None:
        """Called when one of its mechanisms succeeded (what the robot now holds may change the next plan)."""

    def wait_after(self, step: Act, reason: str | None) -> bool:
        """Whether a mechanism's failure is one to wait out (plan again each tick, within the action's
        patience) rather than the action's end; none is by default."""
        return False

    # --- helpers -------------------------------------------------------------------------------
    def place(self, name: str) -> Drive | str:
        try:
            x, y = self.ctx.field.position(name, self.ctx.team)
        except UnknownPlaceError as e:
            return str(e)
        return Drive(x, y)

    def claim(self, element: str) -> str | None:
        if not self.ctx.claim(element):
            return f"{element} is claimed by {self.ctx.claimed_by(element)}"
        self._claimed.append(element)
        return None

    def _release(self) -> None:
        for e in self._claimed:
            self.ctx.release(e)
        self._claimed.clear()

    def _end(self, status: str, reason: str | None) -> str:
        self._release()
        self.ctx.team_link().standing_by.discard(self.ctx.robot)
        self.reason = reason
        return status

    # --- lifecycle -----------------------------------------------------------------------------
    BUSY_PATIENCE_S = 20.0
    # A drive that fails (the goal occupied by a robot, no path past one) is planned again after a pause in
    # match time, doubled each time: robots move, and a blocked spot is often free a second later.
    NAV_RETRIES = 0
    NAV_BACKOFF_S = 1.0

    def on_start(self) -> str:
        self._busy_since_left: float | None = None
        self._nav_failures = 0
        self._retry_at_left: float | None = None
        return self._start()

    def _start(self) -> str:
        link = self.ctx.team_link()
        # Moved off the teammate's way while it waited: it waits on until it is back where it stood.
        plan = Busy("making way") if self.ctx.robot in link.making_way else self.plan()
        if isinstance(plan, Busy):
            link.standing_by.add(self.ctx.robot)
            left = self.ctx.time_left_s()
            if self._busy_since_left is None:
                self._busy_since_left = left
            if self._busy_since_left - left < self.BUSY_PATIENCE_S:
                self._steps = []
                return RUNNING
            return self._end(FAILURE, f"{plan} for {self.BUSY_PATIENCE_S:g} s")
        link.standing_by.discard(self.ctx.robot)
        if isinstance(plan, str):
            return self._end(FAILURE, plan)
        self._steps = plan
        self._planned = len(plan)  # steps from here on are follow-ups
        self._done_reason: str | None = None
        self._i = 0
        self._handle = None
        return self._advance()

    def on_running(self) -> str:
        if self._retry_at_left is not None:  # a drive failed: plan again once the pause is over
            if self.ctx.time_left_s() > self._retry_at_left:
                return RUNNING
            self._retry_at_left = None
            return self._start()
        if self._busy_since_left is not None and not self._steps:  # still waiting for a teammate
            return self._start()
        return self._advance()

    def on_halted(self) -> None:
        step = self._steps[self._i] if self._i < len(self._steps) else None
        if isinstance(step, Drive):
            self.ctx.stop()
        elif isinstance(step, Act) and self._handle is not None and self._handle.status == "running":
            self.ctx.halt_action()
        self._handle = None
        self._release()
        self.ctx.team_link().standing_by.discard(self.ctx.robot)

    def _wait_again(self) -> str:
        self._release()
        self.ctx.team_link().standing_by.add(self.ctx.robot)
        self._steps, self._i, self._handle = [], 0, None
        if self._busy_since_left is None:
            self._busy_since_left = self.ctx.time_left_s()
        return RUNNING

    def _advance(self) -> str:
        """Run steps until one is still running; finished steps lead straight to the next one."""
        while self._i < len(self._steps):
            step = self._steps[self._i]
            if isinstance(step, Drive):
                status, why = self.ctx.navigate_to(step.x_m, step.y_m, step.yaw_rad)
                if status == "running":
                    return RUNNING
                if status == "arrived" and isinstance(step, StepAside):
                    return self._wait_again()
                if status != "arrived":
                    self.ctx.stop()
                    self._unreached.update(self._claimed)
                    pause = self.NAV_BACKOFF_S * 2 ** self._nav_failures
                    if self._nav_failures < self.NAV_RETRIES and self.ctx.time_left_s() > pause:
                        self._nav_failures += 1
                        self._retry_at_left = self.ctx.time_left_s() - pause
                        self._release()  # a re-plan may choose another spot or element
                        self._steps, self._i = [], 0
                        # Stopped until the pause is over: where it stands may be what the teammate waits
                        # for (each one's goal the spot the other holds), so it makes way meanwhile.
                        self.ctx.team_link().standing_by.add(self.ctx.robot)
                        return RUNNING
                    tries = f" ({self._nav_failures + 1} tries)" if self._nav_failures else ""
                    return self._end(FAILURE, (why or "navigation failed") + tries)
            else:
                if self._handle is None:
                    self._before = (self.ctx.held_layers(), self.ctx.held_cherries())
                    self._handle = self.ctx.start_action(step.name, dict(step.params))
                h = self._handle
                if h.status == "running":
                    return RUNNING
                self._handle = None
                if h.status != "succeeded":
                    if self._i >= self._planned:  # a follow-up that did not work: the task itself did
                        more = self.follow_up_failed(step, h.reason)
                        if more:
                            self._steps = self._steps[:self._i + 1] + more
                            self._i += 1
                            continue
                        return self._end(SUCCESS, self.success_reason(self._done_reason))
                    if self.wait_after(step, h.reason):
                        return self._wait_again()
                    return self._end(FAILURE, h.reason or f"{step.name} {h.status}")
                last_reason = h.reason
                if step.name == "place_cake":
                    self.ctx.remember_cake(str(dict(step.params)["plate"]))
                self._record(step)
                self.step_done(step)
                if self._i < self._planned:
                    self._done_reason = last_reason
                if self._i == len(self._steps) - 1:
                    self._last_reason = last_reason
                    self._steps += self.follow_up()
                if self._i == len(self._steps) - 1:
                    self._i += 1
                    return self._end(SUCCESS, self.success_reason(last_reason))
            self._i += 1
        return self._end(SUCCESS, None)


    def _record(self, step: Act) -> None:
        """Keep in the team's ledger what a mechanism that succeeded did, by what this robot holds."""
        book = self.ctx.ledger()
        layers, cherries = self._before
        params = dict(step.params)
        if step.name == "place_cake":
            after = self.ctx.held_layers()
            set_down = [c for i, g in enumerate(layers) for c in g if i >= len(after) or not after[i]]
            book.cakes.setdefault(str(params["plate"]), []).extend(set_down)
        elif step.name == "drop_cherry":
            book.cherries_on.add(str(params["plate"]))
        elif step.name == "fill_basket":
            book.basket += max(0, cherries - self.ctx.held_cherries())
        elif step.name == "funny_action":
            book.funny = True


# --- the actions ---------------------------------------------------------------------------------

class GoTo(RobotAction):
    NAV_RETRIES = 3

    def plan(self) -> list[Step] | str:
        d = self.place(str(self.get_input("place")))
        return d if isinstance(d, str) else [d]


class GoToPoint(RobotAction):
    def plan(self) -> list[Step] | str:
        x, y = float(self.get_input("x")), float(self.get_input("y"))
        yaw = float(self.get_input("yaw"))
        f = self.ctx.field
        if not (0.0 <= x <= f.width_m and 0.0 <= y <= f.length_m):
            return f"({x:.2f}, {y:.2f}) is outside the field"
        return [Drive(x, y, yaw)]


def _nearest_free_support(ctx: RobotContext, xy: tuple[float, float]) -> str | None:
    """The support nearest ``xy`` that has cherries and no teammate holds (None: there is none)."""
    supports = [s for s in sorted(ctx.field.supports)
                if ctx.support_remaining(s) > 0 and ctx.claimed_by(s) in (None, ctx.robot)]
    return min(supports, key=lambda s: math.dist(ctx.field.position(s, ctx.team), xy)) if supports else None


def _gripper_free(ctx: RobotContext) -> bool:
    return any(not g for g in ctx.held_layers())


def _layer_count(ctx: RobotContext) -> int:
    return sum(len(g) for g in ctx.held_layers())


class TakeStack(RobotAction):
    def _take(self, stack: str) -> list[Step] | str:
        if stack not in self.ctx.field.stacks:
            return f"unknown stack {stack!r}"
        if self.ctx.stack_remaining(stack) <= 0:
            return f"{stack} is empty"
        if not _gripper_free(self.ctx):
            return "grippers full"
        why = self.claim(stack)
        if why is not None:
            return why
        x, y = self.ctx.field.stacks[stack]["xy"]
        return [Drive(float(x), float(y)), Act("take_stack", (("stack", stack),))]

    def plan(self) -> list[Step] | str:
        return self._take(str(self.get_input("stack")))


class TakeLayers(TakeStack):
    """The nearest non-empty stack of the colour that no teammate claimed."""

    def plan(self) -> list[Step] | str:
        color = str(self.get_input("color"))
        x, y, _ = self.ctx.pose()
        me = self.ctx.robot
        candidates = [s for s in self.ctx.available_stacks(color) if self.ctx.claimed_by(s) in (None, me)]
        if not candidates:
            return f"no {color} stack left"
        stacks = self.ctx.field.stacks
        # A stack the drive could not reach (a robot parked at it) comes after the others of its colour.
        best = min(candidates, key=lambda s: (s in self._unreached,
                                              math.hypot(stacks[s]["xy"][0] - x, stacks[s]["xy"][1] - y), s))
        return self._take(best)


class Restack(RobotAction):
    def plan(self) -> list[Step] | str:
        if _layer_count(self.ctx) == 0:
            return "no layers held"
        recipe = str(self.get_input("recipe") or "")
        return [Act("restack", (("recipe", recipe),))] if recipe else [Act("restack")]


class PlaceCake(RobotAction):
    NAV_RETRIES = 3

    def plan(self) -> list[Step] | str:
        plate = str(self.get_input("plate"))
        if _layer_count(self.ctx) == 0:
            return "no cake held"
        recipe = str(self.get_input("recipe") or "")
        d = self.place(plate)
        params = (("plate", plate),) + ((("recipe", recipe),) if recipe else ())
        return d if isinstance(d, str) else [d, Act("place_cake", params)]


class CollectCherries(RobotAction):
    """Collect ``count`` cherries: a cherry that misses the collector (the mechanism reports "5 of 6
    collected") is made up for by collecting again, at most ``TOP_UPS`` times, while the support has any."""

    TOP_UPS = 2

    def follow_up(self) -> list[Step]:
        short = self._target - self.ctx.held_cherries()
        if short <= 0 or self._top_ups >= self.TOP_UPS or self.ctx.support_remaining(self._support) <= 0:
            return []
        self._top_ups += 1
        return [Act("collect_cherries", (("support", self._support), ("count", short)))]

    def follow_up_failed(self, step: Act, reason: str | None) -> list[Step]:
        # A top-up whose every cherry missed the collector ("1 of 1" missed) is tried again while tries and
        # cherries are left: the support still holds what the order asked for.
        return self.follow_up()

    def success_reason(self, last: str | None) -> str | None:
        if self._top_ups == 0:
            return last
        got = self.ctx.held_cherries() - self._held_before
        return f"{got} of {self._count} collected ({self._top_ups} more {'try' if self._top_ups == 1 else 'tries'})"

    def plan(self) -> list[Step] | str:
        support = str(self.get_input("support"))
        count = int(self.get_input("count"))
        self._support, self._top_ups, self._count = support, 0, count
        self._held_before = self.ctx.held_cherries()
        self._target = min(self.ctx.held_cherries() + count, int(self.ctx.field.robot["cherry_capacity"]))
        if support not in self.ctx.field.supports:
            return f"unknown support {support!r}"
        if self.ctx.support_remaining(support) <= 0:
            return f"{support} is empty"
        why = self.claim(support)
        if why is not None:
            return Busy(why)  # the teammate leaves cherries: wait for its turn to end
        d = self.place(support)
        return d if isinstance(d, str) else [d, Act("collect_cherries", (("support", support), ("count", count)))]


class DropCherry(RobotAction):
    """Drop a cherry on the cake on a plate; with no cake seen there yet (the teammate still building it),
    wait for one, up to ``BUSY_PATIENCE_S``. A robot that went to the plate and found no cake there (it
    stood where it hid the plate from the camera) knows the plate empty: when the teammate's tree puts a cake
    there, it waits off the plate for the cake to be seen or put down, within the same patience (counted
    from the first find, across retries); when no tree of the team does, it fails as the mechanism said."""

    BUSY_PATIENCE_S = 45.0  # a teammate's legendary cake: three stacks, a restack and the drive
    NAV_RETRIES = 3
    ASIDE_M = 0.5  # from the plate's centre: clear of a robot putting a cake there

    def __init__(self, ctx: RobotContext) -> None:
        super().__init__(ctx)
        self._found_empty: dict[str, float] = {}  # plate -> the match time left when it was found empty

    def _coming(self, plate: str) -> bool:
        """The teammate's tree puts a cake on the plate (the team's radio: each robot knows the other's plan)."""
        planned = self.ctx.team_link().cakes_planned
        return any(plate in plates for robot, plates in planned.items() if robot != self.ctx.robot)

    def wait_after(self, step: Act, reason: str | None) -> bool:
        plate = str(dict(step.params).get("plate", ""))
        if step.name != "drop_cherry" or not (reason or "").startswith("no cake on") or not self._coming(plate):
            return False
        self._found_empty.setdefault(plate, self.ctx.time_left_s())
        return True

    def _fetch_cherry(self) -> list[Step] | str:
        """With no cherry held (one that missed the collector left a task short): one from the nearest
        support that has any and no teammate holds."""
        if self.ctx.held_cherries() > 0:
            return []
        x, y, _ = self.ctx.pose()
        near = _nearest_free_support(self.ctx, (x, y))
        if near is None:
            return "no cherries held"
        d = self.place(near)
        if isinstance(d, str) or self.claim(near) is not None:
            return "no cherries held"
        return [d, Act("collect_cherries", (("support", near), ("count", 1)))]

    def plan(self) -> list[Step] | str:
        plate = str(self.get_input("plate"))
        steps = self._plan(plate)
        if isinstance(steps, str):
            return steps
        fetch = self._fetch_cherry()
        return fetch if isinstance(fetch, str) else fetch + steps

    def _plan(self, plate: str) -> list[Step] | str:
        if plate in self._found_empty and not _cake_known_on(self.ctx, plate):
            if self._found_empty[plate] - self.ctx.time_left_s() > self.BUSY_PATIENCE_S:
                return f"no cake on {plate} for {self.BUSY_PATIENCE_S:g} s"  # tried again: as long, no longer
            # off the plate, where the teammate can put the cake and the camera see it
            x, y, _ = self.ctx.pose()
            px, py = self.ctx.field.position(plate, self.ctx.team)
            if math.hypot(x - px, y - py) < self.ASIDE_M - 0.05:
                cx, cy = self.ctx.field.position("center", self.ctx.team)
                d = math.hypot(cx - px, cy - py)
                return [StepAside(px + (cx - px) * self.ASIDE_M / d, py + (cy - py) * self.ASIDE_M / d)]
            return Busy(f"no cake on {plate} yet")
        if not _cake_seen_on(self.ctx, plate):
            return Busy(f"no cake seen on {plate} yet")
        d = self.place(plate)
        return d if isinstance(d, str) else [d, Act("drop_cherry", (("plate", plate),))]


class FillBasket(RobotAction):
    """Put the held cherries in the basket. With a ``count`` to reach, cherries that missed the basket (the
    mechanism reports "8 of 10 in the basket") are made up for: another trip to a support and back, at most
    ``TRIPS`` times, while a support the teammate has not claimed has cherries."""

    NAV_RETRIES = 3
    TRIPS = 2

    def follow_up(self) -> list[Step]:
        m = re.match(r"(\d+) of \d+ in the basket", self._last_reason or "")
        self._in_basket += int(m.group(1)) if m else 0
        short = self._count - self._in_basket
        if self._count <= 0 or short <= 0 or self._trips >= self.TRIPS:
            return []
        if 0 < short <= self._spare:  # the spare collected on a trip (not those held for later tasks)
            self._trips += 1
            self._spare -= short
            return [Act("fill_basket", (("count", short),))]
        near = _nearest_free_support(self.ctx, self.ctx.field.position("basket", self.ctx.team))
        if near is None:
            return []
        to_support, to_basket = self.place(near), self.place("basket")
        if isinstance(to_support, str) or isinstance(to_basket, str):
            return []
        self._trips += 1
        take = min(int(self.ctx.field.robot["cherry_capacity"]), short + 1)  # one more: another may miss
        self._spare = take - short
        # Only the cherries still short go in: the others held are for the tasks after this one (a cherry
        # on a cake), and the one collected spare stays held.
        return [to_support, Act("collect_cherries", (("support", near), ("count", take))), to_basket,
                Act("fill_basket", (("count", short),))]

    def follow_up_failed(self, step: Act, reason: str | None) -> list[Step]:
        if step.name != "fill_basket" or reason != "every cherry missed the basket":
            return []
        self._last_reason = f"0 of {dict(step.params).get('count', 0)} in the basket"
        return self.follow_up()

    def success_reason(self, last: str | None) -> str | None:
        if self._trips == 0:
            return last
        return f"{self._in_basket} of {self._count} in the basket ({self._trips} more " \
               f"{'trip' if self._trips == 1 else 'trips'})"

    def plan(self) -> list[Step] | str:
        count = int(self.get_input("count"))
        self._count, self._in_basket, self._trips, self._spare = count, 0, 0, 0
        if self.ctx.held_cherries() <= 0:
            return "no cherries held"
        d = self.place("basket")
        return d if isinstance(d, str) else [d, Act("fill_basket", (("count", count),))]


def _seen_on(ctx: RobotContext, plate: str, seen: list[tuple[float, float]]) -> bool:
    """One of the cakes ``seen`` stands on the plate's square."""
    half = float(ctx.field.raw["plate_size_m"]) / 2
    px, py = ctx.field.position(plate, ctx.team)
    return any(abs(cx - px) <= half and abs(cy - py) <= half for cx, cy in seen)


# A robot this near a plate's centre may hide the plate's cake from the overhead camera with its own body.
OCCLUDES_M = 0.3


def _cake_known_on(ctx: RobotContext, plate: str) -> bool:
    """A cake on the plate that the camera shows or one of ours put there (no benefit of the doubt)."""
    seen = ctx.cakes_seen()
    return plate in ctx.cakes_placed() or (seen is not None and _seen_on(ctx, plate, seen))


def _cake_seen_on(ctx: RobotContext, plate: str) -> bool:
    """A cake on the plate, as the robots know it: the camera shows one there, or one of ours put it there.
    A robot standing at the plate may be what hides the cake (a cake that stood there before the match,
    next to the support it collected from): it goes, and the mechanism finds out."""
    if _cake_known_on(ctx, plate) or ctx.cakes_seen() is None:
        return True  # (no camera: the mechanism finds out)
    x, y, _ = ctx.pose()
    px, py = ctx.field.position(plate, ctx.team)
    return math.hypot(x - px, y - py) <= OCCLUDES_M


def plate_with_a_cake_seen(ctx: RobotContext) -> str | Busy:
    """The nearest opponent plate where the camera's last frame shows a cake, no teammate is stealing from and
    no steal of the team names, or why there is none."""
    seen = ctx.cakes_seen()
    if seen is None:
        return Busy("no camera frame yet")
    x, y, _ = ctx.pose()
    plates = [(math.dist(ctx.field.position(name, ctx.team), (x, y)), name)
              for name in (f"opponent_plate_{k}" for k in range(1, len(ctx.field.plates) // 2 + 1))
              if _seen_on(ctx, name, seen)]
    # A plate a tree of the team steals from by name is that steal's, whichever robot's (the radio says so).
    named = set().union(*ctx.team_link().steals_named.values())
    free = [p for p in plates if ctx.claimed_by(ctx.field.absolute_name(p[1], ctx.team)) in (None, ctx.robot)
            and p[1] not in named]
    if plates and not free:
        whose = "a teammate's to steal" if not named & {n for _, n in plates} else "other steals' of the team"
        return f"the cakes seen on their plates are {whose} ({', '.join(sorted(n for _, n in plates))})"
    return min(free)[1] if free else "no cake seen on their plates"


class StealCake(RobotAction):
    """Take a cake from an opponent plate (``any``: the nearest one where the camera sees a cake) and put it
    on one of ours. A cake taken and not yet put down (the way to our plate was blocked) is only delivered
    when the node runs again: stealing another would leave the first one in the grippers."""

    NAV_RETRIES = 3

    def step_done(self, step: Act) -> None:
        if step.name in ("steal_cake", "place_cake"):
            self._carrying = step.name == "steal_cake"

    def plan(self) -> list[Step] | str:
        src, dst = str(self.get_input("from_plate")), str(self.get_input("to_plate"))
        if getattr(self, "_carrying", False) and _layer_count(self.ctx) > 0:
            b = self.place(dst)
            return b if isinstance(b, str) else [b, Act("place_cake", (("plate", dst),))]
        if not _gripper_free(self.ctx):
            return "grippers full"
        if src == "any":
            src = plate_with_a_cake_seen(self.ctx)
            if isinstance(src, Busy) or not src.startswith("opponent_plate_"):
                return src
            # A teammate told to steal "any" cake too goes for another one (released when this action ends).
            if (why := self.claim(self.ctx.field.absolute_name(src, self.ctx.team))) is not None:
                return why
        a, b = self.place(src), self.place(dst)
        if isinstance(a, str):
            return a
        if isinstance(b, str):
            return b
        return [a, Act("steal_cake", (("from_plate", src),)), b, Act("place_cake", (("plate", dst),))]


PARKED_M = 0.04  # a robot this near a home spot stands on it (the plate's centre, 7 cm off, is no spot)
# Other parking points: a grid over the zone, the robot's centre at most this far from the plate's centre on
# each axis (the referee counts the centre within the plate's half-size plus the radius, 0.375 m).
ZONE_GRID_M = 0.05
ZONE_GRID_STEPS = 6
WALL_CLEARANCE_M = 0.03


class ReturnHome(RobotAction):
    """Drive to a free parking spot in the home zone: one a teammate has not claimed, and far
    enough from the spots teammates claimed that both robots fit (the end zone counts only then).
    The spot stays claimed after arriving: the robot is parked there."""

    NAV_RETRIES = 4

    def plan(self) -> list[Step] | str:
        spots = home_spots(self.ctx.field, self.ctx.team)
        me = self.ctx.robot
        taken = [(x, y) for name, x, y in spots if self.ctx.claimed_by(name) not in (None, me)]
        # A robot standing on a spot holds it, claim or not (a teammate that made way into the corner).
        standing = [(ox, oy) for ox, oy, _ in self.ctx.others()
                    if any(math.hypot(ox - x, oy - y) <= PARKED_M for _, x, y in spots)]
        for name, x, y in spots:
            if self.ctx.claimed_by(name) not in (None, me) or any(math.hypot(x - ox, y - oy) <= PARKED_M
                                                                for ox, oy in standing):
                continue
            if any(math.hypot(x - tx, y - ty) < HOME_SPOT_SPACING_M for tx, ty in taken):
                continue
            # A robot seen near the spot, parked or not (a few cm off the spot it parked on, or where it made
            # way): there is no room beside it. Its estimate may be off by the slack.
            if any(math.hypot(x - ox, y - oy) < HOME_SPOT_SPACING_M - PARKED_M for ox, oy, _ in self.ctx.others()):
                continue
            for other, _, _ in spots:  # one spot per robot: drop an earlier one of mine
                if other != name and self.ctx.claimed_by(other) == me:
                    self.ctx.release(other)
            if self.claim(name) is not None:
                continue
            return [Drive(x, y)]
        return self._elsewhere_in_zone(spots, standing) or "no free spot in the home zone"

    def _elsewhere_in_zone(self, spots: list[tuple[str, float, float]],
                           standing: list[tuple[float, float]]) -> list[Step] | None:
        """A spot off the named ones, when a robot parked a few cm from its spot leaves none of them far
        enough: any point of the zone, deepest first, clear of the robots seen and the spots claimed."""
        f, me = self.ctx.field, self.ctx.robot
        hx, hy = f.position("home", self.ctx.team)
        r = float(f.robot["radius_m"])
        claimed = [(x, y) for name, x, y in spots if self.ctx.claimed_by(name) not in (None, me)]
        robots = [(ox, oy) for ox, oy, _ in self.ctx.others()]
        steps = [i * ZONE_GRID_M for i in range(-ZONE_GRID_STEPS, ZONE_GRID_STEPS + 1)]
        points = sorted(((hx + dx, hy + dy) for dx in steps for dy in steps),
                        key=lambda p: (math.hypot(p[0] - hx, p[1] - hy), p))
        for x, y in points:
            if not (r + WALL_CLEARANCE_M <= x <= f.width_m - r - WALL_CLEARANCE_M
                    and r + WALL_CLEARANCE_M <= y <= f.length_m - r - WALL_CLEARANCE_M):
                continue
            if any(math.hypot(x - ox, y - oy) < HOME_SPOT_SPACING_M for ox, oy in robots + claimed + standing):
                continue
            name = f"home_spot_{round((x - hx) * 100):+d}_{round((y - hy) * 100):+d}"
            if self.claim(name) is not None:
                continue
            return [Drive(x, y)]
        return None

    def _end(self, status: str, reason: str | None) -> str:
        if status == SUCCESS:  # keep the spot: parked
            self._claimed.clear()
        return super()._end(status, reason)


class FunnyAction(RobotAction):
    def plan(self) -> list[Step] | str:
        return [Act("funny_action")]


class AnnounceScore(RobotAction):
    """Announce the estimate given, or (-1) the team's own: the points its ledger holds."""

    def plan(self) -> list[Step] | str:
        given = int(self.get_input("estimate"))
        value = given if given >= 0 else self.ctx.ledger().estimate(self.ctx.field)
        return [Act("announce_score", (("estimate", value),))]


class Wait(RobotAction):
    def plan(self) -> list[Step] | str:
        seconds = float(self.get_input("seconds"))
        if seconds < 0:
            return f"bad wait {seconds} s"
        return [Act("wait", (("seconds", seconds),))]


class WaitForTeammate(StatefulActionNode):
    """Wait until the teammate's tree is done (or the teammate waits too), or only ``until_left_s`` of the
    match are left: what the operator said for the end ("finally, both of you do the funny action"), after
    the work of both robots, and done before the match ends all the same."""

    def __init__(self, ctx: RobotContext) -> None:
        super().__init__()
        self.ctx = ctx

    def _teammate(self) -> str:
        return next(r for r in OUR_ROBOTS if r != self.ctx.robot)

    def _check(self) -> str:
        link, mate = self.ctx.team_link(), self._teammate()
        mate_done = link.only_the_end_left(mate)
        ending = self.ctx.time_left_s() <= float(self.get_input("until_left_s"))
        if (mate_done and self.ctx.robot not in link.making_way) or ending:
            link.waiting.discard(self.ctx.robot)
            self.reason = f"{mate} done" if mate_done else f"the match ends, {mate} still busy"
            return SUCCESS
        link.waiting.add(self.ctx.robot)
        return RUNNING

    def on_start(self) -> str:
        return self._check()

    def on_running(self) -> str:
        return self._check()

    def on_halted(self) -> None:
        self.ctx.team_link().waiting.discard(self.ctx.robot)


# --- the conditions ------------------------------------------------------------------------------

class RobotCondition(ConditionNode):
    def __init__(self, ctx: RobotContext) -> None:
        super().__init__()
        self.ctx = ctx

    def check(self) -> bool | str:
        """True, or False / the reason it does not hold."""
        raise NotImplementedError

    def tick(self) -> str:
        r = self.check()
        if r is True:
            return SUCCESS
        self.reason = r if isinstance(r, str) else None
        return FAILURE


class HoldingLayers(RobotCondition):
    def check(self) -> bool | str:
        n, want = _layer_count(self.ctx), int(self.get_input("min"))
        return True if n >= want else f"holding {n} layers, want {want}"


class HoldingCherries(RobotCondition):
    def check(self) -> bool | str:
        n, want = self.ctx.held_cherries(), int(self.get_input("min"))
        return True if n >= want else f"holding {n} cherries, want {want}"


class TimeLeft(RobotCondition):
    def check(self) -> bool | str:
        left, want = self.ctx.time_left_s(), float(self.get_input("seconds"))
        return True if left >= want else f"{left:.1f} s left"


class ElementAvailable(RobotCondition):
    def check(self) -> bool | str:
        e = str(self.get_input("element"))
        left = self.ctx.stack_remaining(e) if e in self.ctx.field.stacks else self.ctx.support_remaining(e)
        if left <= 0:
            return f"{e} is empty"
        owner = self.ctx.claimed_by(e)
        if owner not in (None, self.ctx.robot):
            return f"{e} is claimed by {owner}"
        return True


class PlateFree(RobotCondition):
    def check(self) -> bool | str:
        plate = str(self.get_input("plate"))
        n = len(self.ctx.plate_cakes(plate))
        return True if n == 0 else f"{n} cakes on {plate}"


ROBOT_NODE_CLASSES: dict[str, type[TreeNode]] = {
    "GoTo": GoTo, "GoToPoint": GoToPoint, "TakeStack": TakeStack, "TakeLayers": TakeLayers, "Restack": Restack,
    "PlaceCake": PlaceCake, "CollectCherries": CollectCherries, "DropCherry": DropCherry, "FillBasket": FillBasket,
    "StealCake": StealCake, "ReturnHome": ReturnHome, "FunnyAction": FunnyAction, "AnnounceScore": AnnounceScore,
    "Wait": Wait, "WaitForTeammate": WaitForTeammate, "HoldingLayers": HoldingLayers, "HoldingCherries": HoldingCherries, "TimeLeft": TimeLeft,
    "ElementAvailable": ElementAvailable, "PlateFree": PlateFree,
}


def _ports_set(tree: Any, ports: tuple[tuple[type, str], ...]) -> frozenset[str]:
    """The values a tree's nodes of these kinds give these ports in its XML (a port read from the blackboard is
    not set yet: not known ahead)."""
    values = set()
    for node in tree.nodes:
        for kind, port in ports:
            if isinstance(node, kind):
                try:
                    values.add(str(node.get_input(port)))
                except BTRuntimeError:
                    pass
    return frozenset(values)


def cakes_planned(tree: Any) -> frozenset[str]:
    """The plates a robot's tree puts a cake on (PlaceCake, StealCake's destination): what it tells its
    teammate of its plan."""
    return _ports_set(tree, ((PlaceCake, "plate"), (StealCake, "to_plate")))


def steals_named(tree: Any) -> frozenset[str]:
    """The opponent plates a robot's tree steals from by name ("opponent_plate_3"; not "any"): an open steal
    of the team leaves their cakes to those steals."""
    return _ports_set(tree, ((StealCake, "from_plate"),)) - {"any"}


def _builder(cls: Callable[[RobotContext], TreeNode], ctx: RobotContext) -> Callable[[], TreeNode]:
    return lambda: cls(ctx)


def register_robot_nodes(factory: BehaviorTreeFactory, ctx: RobotContext,
                         specs: tuple[NodeSpec, ...] | None = None) -> BehaviorTreeFactory:
    """Register every robot node of the library, bound to one robot's context."""
    for spec in specs or robot_node_specs():
        cls = ROBOT_NODE_CLASSES.get(spec.name)
        if cls is None:
            raise KeyError(f"no implementation of robot node '{spec.name}'")
        factory.register_node_type(spec, _builder(cls, ctx))  # type: ignore[arg-type]
    return factory


def robot_factory(ctx: RobotContext) -> BehaviorTreeFactory:
    """A factory with the built-ins and the robot nodes bound to ``ctx`` (one factory per robot)."""
    return register_robot_nodes(BehaviorTreeFactory(), ctx)
