"""The robots' mechanisms: grippers, sorter, cherry collector, dispenser, basket, disguise.

An action is checked when it starts (a clear reason when it cannot work: "not at
stack_brown_1", "grippers full") and takes effect when its time is up, checked
again then (an opponent may have taken the stack meanwhile). Seeded failures are
drawn at completion, in completion order, from the mechanisms' generator.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from ..field import LEGENDARY_RECIPE, UnknownPlaceError, other_team
from .config import MechanismConfig
from .scoring import cake_points
from .world import Cake, GripperLoad, RobotState, World, layer_color

ActionStatus = Literal["running", "succeeded", "failed", "halted"]
ACTION_NAMES: tuple[str, ...] = (
    "take_stack", "restack", "place_cake", "collect_cherries", "drop_cherry", "fill_basket",
    "steal_cake", "funny_action", "announce_score", "wait",
)
# Where cakes go on a plate, around its centre [m]: a plate holds at most this many.
PLATE_SLOTS_M: tuple[tuple[float, float], ...] = ((0.0, 0.0), (-0.1, -0.1), (0.1, 0.1), (-0.1, 0.1), (0.1, -0.1))

# emit(element_id, kind, change, place, holder, x_m, y_m, robot_who_caused_it)
ElementEmitter = Callable[[str, str, str, str | None, str | None, float, float, str], None]


class UnknownActionError(ValueError):
    pass


@dataclass
class ActionHandle:
    """A running mechanism action; the simulation updates status and reason."""

    robot: str
    name: str
    params: dict[str, Any]
    started_ns: int
    ends_ns: int
    status: ActionStatus = "running"
    reason: str | None = None
    apply: Callable[[], tuple[bool, str | None]] | None = field(default=None, repr=False)

    @property
    def done(self) -> bool:
        return self.status != "running"


@dataclass
class Mechanisms:
    world: World
    config: MechanismConfig
    rng: np.random.Generator
    emit: ElementEmitter
    estimate_fn: Callable[[str], int]  # team -> the robot's own score estimate

    # ------------------------------------------------------------ helpers
    def _resolve(self, robot: RobotState, place: str) -> str:
        return self.world.field.absolute_name(place, robot.team)

    def _at(self, robot: RobotState, absolute: str) -> str | None:
        try:
            x, y = self.world.field.position(absolute, robot.team)
        except UnknownPlaceError as e:
            return str(e)
        if math.hypot(robot.x_m - x, robot.y_m - y) > self.config.reach_m:
            return f"not at {absolute}"
        return None

    def _slips(self, p: float) -> bool:
        return bool(self.rng.random() < p)

    def _free_gripper(self, robot: RobotState) -> GripperLoad | None:
        return next((g for g in robot.grippers if not g.layers), None)

    # ------------------------------------------------------------ planning
    def plan(self, robot: RobotState, name: str, params: dict[str, Any]) -> tuple[float, Callable[[], tuple[bool, str | None]]] | str:
        """(duration_s, apply) or the reason the action cannot start."""
        planner = getattr(self, f"_plan_{name}", None)
        if name not in ACTION_NAMES or planner is None:
            raise UnknownActionError(f"unknown action {name!r}; known: {', '.join(ACTION_NAMES)}")
        try:
            return planner(robot, **params)
        except TypeError as e:
            raise UnknownActionError(f"bad parameters for {name}: {params!r} ({e})") from e

    def _plan_take_stack(self, robot: RobotState, stack: str):
        c = self.config

        def check() -> str | None:
            if stack not in self.world.stacks:
                return f"unknown stack {stack!r}"
            return self._at(robot, stack) or (
                f"{stack} is empty" if not self.world.stacks[stack]
                else "grippers full" if self._free_gripper(robot) is None else None)

        def apply() -> tuple[bool, str | None]:
            if (why := check()) is not None:
                return False, why
            if self._slips(c.p_layer_slip):
                return False, "a layer slipped"
            g = self._free_gripper(robot)
            assert g is not None
            layers = self.world.stacks[stack]
            g.layers = layers[: int(self.world.field.robot["layers_per_gripper"])]
            self.world.stacks[stack] = layers[len(g.layers):]
            for lid in g.layers:
                self.emit(lid, "layer", "taken", stack, robot.name, robot.x_m, robot.y_m, robot.name)
            return True, None

        return check() or (c.take_stack_s, apply)

    def _plan_restack(self, robot: RobotState, recipe: str = ""):
        """Sort the held layers into cakes of ``recipe`` (colours bottom to top, ";"-separated; the
        legendary recipe when empty): as many such cakes as the held layers allow, the rest packed after."""
        c = self.config
        colours = tuple(recipe.split(";")) if recipe else LEGENDARY_RECIPE
        legendary = colours == LEGENDARY_RECIPE

        def check() -> str | None:
            if any(col not in LEGENDARY_RECIPE for col in colours) or not 1 <= len(colours) <= 3:
                return f"unknown recipe {recipe!r}"
            held = [layer_color(layer) for g in robot.grippers for layer in g.layers]
            if not held:
                return "no layers held"
            missing = [col for col in dict.fromkeys(colours) if held.count(col) < colours.count(col)]
            what = "legendary cake" if legendary else f"{'/'.join(colours)} cake"
            return f"no {what} possible: missing {', '.join(missing)}" if missing else None

        def apply() -> tuple[bool, str | None]:
            if (why := check()) is not None:
                return False, why
            if self._slips(c.p_restack_jam):
                return False, "the sorter jammed"
            order = tuple(dict.fromkeys(colours + LEGENDARY_RECIPE))
            by_color = {col: [layer for g in robot.grippers for layer in g.layers if layer_color(layer) == col]
                        for col in order}
            cherries = [g.cherry for g in robot.grippers if g.cherry is not None]
            n = min(len(by_color[col]) // colours.count(col) for col in set(colours))
            loads = []
            for _ in range(n):
                loads.append([by_color[col].pop(0) for col in colours])
            rest = [layer for col in order for layer in by_color[col]]
            per = int(self.world.field.robot["layers_per_gripper"])
            loads += [rest[i:i + per] for i in range(0, len(rest), per)]
            for i, g in enumerate(robot.grippers):
                g.layers = loads[i] if i < len(loads) else []
                g.cherry = cherries.pop(0) if cherries and g.layers else None
            return True, f"{n} legendary" if legendary else f"{n} {'/'.join(colours)}"

        n_layers = robot.held_layer_count()
        return check() or (c.restack_base_s + c.restack_per_layer_s * n_layers, apply)

    def _plan_place_cake(self, robot: RobotState, plate: str, recipe: str = ""):
        """Put down the best held cake, or with ``recipe`` (colours from the bottom, ";"-separated) the best
        held cake whose lowest layers are those."""
        c = self.config
        absolute = self._resolve(robot, plate)
        want = tuple(recipe.split(";")) if recipe else ()

        def fits(g: GripperLoad) -> bool:
            return bool(g.layers) and tuple(layer_color(layer) for layer in g.layers[:len(want)]) == want

        def check() -> str | None:
            if absolute not in self.world.field.plates:
                return f"{plate} is not a plate"
            if not absolute.startswith(f"plate_{robot.team}_"):
                return f"{plate} is not our plate"
            if (why := self._at(robot, absolute)) is not None:
                return why
            if not any(g.layers for g in robot.grippers):
                return "no cake held"
            if want and not any(fits(g) for g in robot.grippers):
                return f"no {'/'.join(want)} cake held"
            if len(self._plate_cakes(absolute)) >= len(PLATE_SLOTS_M):
                return f"{absolute} is full"
            return None

        def apply() -> tuple[bool, str | None]:
            if (why := check()) is not None:
                return False, why
            if self._slips(c.p_layer_slip):
                return False, "the cake slipped in the gripper"
            f = self.world.field
            g = max((g for g in robot.grippers if g.layers and (not want or fits(g))),
                    key=lambda g: cake_points(f, [layer_color(layer) for layer in g.layers], g.cherry is not None))
            x, y = self._free_slot(absolute)
            cake = Cake(self.world.new_cake_id(), g.layers, g.cherry, x, y, absolute)
            self.world.cakes.append(cake)
            for lid in cake.layers:
                self.emit(lid, "layer", "placed", absolute, None, x, y, robot.name)
            if cake.cherry:
                self.emit(cake.cherry, "cherry", "on_cake", absolute, None, x, y, robot.name)
            g.layers, g.cherry = [], None
            return True, cake.cake_id

        return check() or (c.place_cake_s, apply)

    def _plate_cakes(self, plate: str) -> list[Cake]:
        return [k for k in self.world.cakes if k.plate == plate]

    def _free_slot(self, plate: str) -> tuple[float, float]:
        px, py = self.world.field.plates[plate]
        taken = self._plate_cakes(plate)
        for dx, dy in PLATE_SLOTS_M:
            if all(math.hypot(k.x_m - px - dx, k.y_m - py - dy) > 0.05 for k in taken):
                return px + dx, py + dy
        return px, py

    def _plan_collect_cherries(self, robot: RobotState, support: str, count: int = 10):
        c = self.config
        cap = int(self.world.field.robot["cherry_capacity"])

        def check() -> str | None:
            if support not in self.world.supports:
                return f"unknown support {support!r}"
            return self._at(robot, support) or (
                f"{support} is empty" if not self.world.supports[support]
                else "cherry collector full" if len(robot.cherries) >= cap
                else f"bad count {count}" if count < 1 else None)

        def apply() -> tuple[bool, str | None]:
            if (why := check()) is not None:
                return False, why
            want = min(count, cap - len(robot.cherries), len(self.world.supports[support]))
            got = 0
            for _ in range(want):
                cherry = self.world.supports[support].pop(0)
                if self._slips(c.p_cherry_miss):
                    self._drop(cherry, "cherry", robot)
                    continue
                robot.cherries.append(cherry)
                got += 1
                self.emit(cherry, "cherry", "taken", support, robot.name, robot.x_m, robot.y_m, robot.name)
            if got == 0:
                return False, "every cherry missed the collector"
            return True, f"{got} of {want} collected"

        n = min(max(count, 0), cap - len(robot.cherries))
        return check() or (c.collect_base_s + c.collect_per_cherry_s * n, apply)

    def _drop(self, element: str, kind: str, robot: RobotState) -> None:
        """An element falls to the field next to the robot (lost for scoring)."""
        x = robot.x_m + float(self.rng.uniform(-0.1, 0.1))
        y = robot.y_m + float(self.rng.uniform(-0.1, 0.1))
        self.world.dropped.append((element, x, y))
        self.emit(element, kind, "dropped", None, None, x, y, robot.name)

    def _plan_drop_cherry(self, robot: RobotState, plate: str):
        c = self.config
        absolute = self._resolve(robot, plate)

        def target() -> Cake | None:
            return next((k for k in self._plate_cakes(absolute) if k.cherry is None), None)

        def check() -> str | None:
            if absolute not in self.world.field.plates:
                return f"{plate} is not a plate"
            if (why := self._at(robot, absolute)) is not None:
                return why
            if not robot.cherries:
                return "no cherries held"
            if not self._plate_cakes(absolute):
                return f"no cake on {absolute}"
            return None if target() is not None else f"every cake on {absolute} has a cherry"

        def apply() -> tuple[bool, str | None]:
            if (why := check()) is not None:
                return False, why
            cherry = robot.cherries.pop(0)
            if self._slips(c.p_cherry_miss):
                self._drop(cherry, "cherry", robot)
                return False, "the cherry missed the cake"
            cake = target()
            assert cake is not None
            cake.cherry = cherry
            self.emit(cherry, "cherry", "on_cake", absolute, None, cake.x_m, cake.y_m, robot.name)
            return True, cake.cake_id

        return check() or (c.drop_cherry_s, apply)

    def _plan_fill_basket(self, robot: RobotState, count: int = 0):
        c = self.config
        basket = f"basket_{robot.team}"

        def check() -> str | None:
            if not self.world.baskets_present:
                return "no basket on the field"
            return self._at(robot, basket) or ("no cherries held" if not robot.cherries else None)

        def apply() -> tuple[bool, str | None]:
            if (why := check()) is not None:
                return False, why
            n = len(robot.cherries) if count <= 0 else min(count, len(robot.cherries))
            bx, by = self.world.field.baskets[basket]["xy"]
            put = 0
            for _ in range(n):
                cherry = robot.cherries.pop(0)
                if self._slips(c.p_cherry_miss):
                    self._drop(cherry, "cherry", robot)
                    continue
                self.world.baskets[robot.team].append(cherry)
                self.emit(cherry, "cherry", "in_basket", basket, None, bx, by, robot.name)
                put += 1
            # The robot sets the counter to what it believes it put in: a miss makes it wrong.
            self.world.counters[robot.team] += n
            if put == 0:
                return False, "every cherry missed the basket"
            return True, f"{put} of {n} in the basket"

        n = len(robot.cherries) if count <= 0 else min(count, len(robot.cherries))
        return check() or (c.fill_basket_base_s + c.fill_basket_per_cherry_s * n, apply)

    def _plan_steal_cake(self, robot: RobotState, from_plate: str):
        c = self.config
        absolute = self._resolve(robot, from_plate)

        def check() -> str | None:
            if absolute not in self.world.field.plates:
                return f"{from_plate} is not a plate"
            if not absolute.startswith(f"plate_{other_team(robot.team)}_"):
                return f"{from_plate} is not an opponent plate"
            if (why := self._at(robot, absolute)) is not None:
                return why
            if not self._plate_cakes(absolute):
                return f"nothing to steal on {absolute}"
            return "grippers full" if self._free_gripper(robot) is None else None

        def apply() -> tuple[bool, str | None]:
            if (why := check()) is not None:
                return False, why
            if self._slips(c.p_layer_slip):
                return False, "the cake slipped"
            f = self.world.field
            cake = max(self._plate_cakes(absolute), key=lambda k: cake_points(f, k.colors, k.cherry is not None))
            g = self._free_gripper(robot)
            assert g is not None
            per = int(f.robot["layers_per_gripper"])
            g.layers, g.cherry = cake.layers[:per], cake.cherry
            cake.layers = cake.layers[per:]
            cake.cherry = None
            if not cake.layers:
                self.world.cakes.remove(cake)
            for lid in g.layers:
                self.emit(lid, "layer", "taken", absolute, robot.name, robot.x_m, robot.y_m, robot.name)
            if g.cherry:
                self.emit(g.cherry, "cherry", "taken", absolute, robot.name, robot.x_m, robot.y_m, robot.name)
            return True, cake.cake_id

        return check() or (c.steal_cake_s, apply)

    def _plan_funny_action(self, robot: RobotState):
        def apply() -> tuple[bool, str | None]:
            if self._slips(self.config.p_funny_fail):
                return False, "the disguise got stuck"
            self.world.funny[robot.team] = True
            return True, None

        return self.config.funny_action_s, apply

    def _plan_announce_score(self, robot: RobotState, estimate: int | None = None):
        def apply() -> tuple[bool, str | None]:
            value = self.estimate_fn(robot.team) if estimate is None or estimate < 0 else int(estimate)
            self.world.announced[robot.team] = value
            return True, f"announced {value}"

        return self.config.announce_s, apply

    def _plan_wait(self, robot: RobotState, seconds: float):
        if seconds < 0:
            return f"bad wait {seconds} s"
        return float(seconds), lambda: (True, None)
