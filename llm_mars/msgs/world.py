"""What happened in the world: game elements, actions, collisions."""
from __future__ import annotations

from typing import Any, Literal

from .base import SimEvent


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
