"""What happened in the world: game elements, actions, collisions."""
from __future__ import annotations

import re
from typing import Any, Literal

from .base import SimEvent

# ElementChanged.change values, as the readers of a log (graders, the QA context) test them.
TAKEN: frozenset[str] = frozenset({"taken"})  # a robot picked the element up (layer from a stack/plate, cherry)
PLACED: frozenset[str] = frozenset({"placed"})  # a layer put down (on a plate: part of a cake there)
DROPPED: frozenset[str] = frozenset({"dropped"})  # lost on the field: no longer held, counts nowhere
IN_BASKET: frozenset[str] = frozenset({"in_basket"})  # a cherry put into a basket
ON_CAKE: frozenset[str] = frozenset({"on_cake"})  # a cherry put on top of a cake

_LAYER_COLOR_RE = re.compile(r"^layer_(brown|yellow|pink)(?:_|$)")


def layer_color(element_id: str) -> str | None:
    """A layer's colour from its id (``layer_brown_1_2`` -> brown), None when the id does not say."""
    m = _LAYER_COLOR_RE.match(element_id)
    return m.group(1) if m else None


class ElementChanged(SimEvent):
    """A game element moved between places or holders (a layer, a cherry, a cake)."""

    TOPIC = "/world/elements"
    SCHEMA = "llm_mars.ElementChanged"
    element_id: str  # e.g. "layer_brown_1_2", "cherry_left_7"
    kind: Literal["layer", "cherry"]
    change: str  # "taken", "placed", "dropped", "in_basket", "on_cake"
    place: str | None = None  # a field name ("plate_blue_1", "stack_brown_1", "basket_blue") or None
    holder: str | None = None  # robot holding it, or None
    x_m: float
    y_m: float
    robot: str | None = None  # who caused the change


class ActionOutcome(SimEvent):
    """A robot mechanism's action started, succeeded or failed, and why."""

    TOPIC = "/{robot}/action"
    SCHEMA = "llm_mars.ActionOutcome"
    robot: str
    action: str  # "take_stack", "restack", "place_cake", "collect_cherries", ...
    phase: Literal["started", "succeeded", "failed", "halted"]
    reason: str | None = None
    params: dict[str, Any] = {}


class CollisionDetected(SimEvent):
    TOPIC = "/{robot}/collision"
    SCHEMA = "llm_mars.CollisionDetected"
    robot: str
    other: str  # another robot's name, "border" or a support's name
    x_m: float
    y_m: float
