"""What the grader assumes about the simulator's events, in one place.

The simulator (llm_mars/sim/) decides how it reports game elements and actions;
the execution grader reads those reports. Every name or rule the grader relies
on is here, so aligning with the simulator is an edit of this module only.
"""
from __future__ import annotations

import re

# ElementChanged.change values and the colour in a layer's id: defined with the event (msgs/world.py),
# where the QA context's conventions take them too.
from ..msgs.world import DROPPED, IN_BASKET, ON_CAKE, PLACED, TAKEN, layer_color  # noqa: F401

# ActionOutcome.action for the task types graded from action outcomes.
ACTION_FUNNY = "funny_action"
ACTION_ANNOUNCE = "announce_score"
ACTION_WAIT = "wait"
WAIT_PARAM_SECONDS = "seconds"  # params key holding the requested wait, if the sim reports it

# Layers of one cake stand at (nearly) the same point of a plate: two placed layers
# closer than this belong to the same cake. A layer is 0.12 m across.
SAME_CAKE_RADIUS_M = 0.06
# A cherry on a cake lies on the cake's axis; this much slack.
CHERRY_ON_CAKE_RADIUS_M = 0.08

# Layers of a cake are reported bottom first: placement events of one cake are in
# record order bottom -> top (events of equal t_ns keep their write order in the log).

_LAYER_STACK_RE = re.compile(r"^layer_(brown|yellow|pink)_(\d+)(?:_|$)")
_CHERRY_SUPPORT_RE = re.compile(r"^cherry_(blue|green|south|north)(?:_|$)")


def home_of(element_id: str) -> str | None:
    """Where an element starts, from its id, for a take whose event names no source.

    ``layer_brown_1_2`` -> stack_brown_1; ``cherry_north_3`` -> support_north.
    """
    m = _LAYER_STACK_RE.match(element_id)
    if m:
        return f"stack_{m.group(1)}_{m.group(2)}"
    m = _CHERRY_SUPPORT_RE.match(element_id)
    return f"support_{m.group(1)}" if m else None


def is_plate(place: str | None) -> bool:
    return place is not None and place.startswith("plate_")


def is_stack(place: str | None) -> bool:
    return place is not None and place.startswith("stack_")


def is_support(place: str | None) -> bool:
    return place is not None and place.startswith("support_")


# Opponent behaviours a benchmark item may ask for: the simulator's opponent modes.
from ..sim.config import OPPONENT_MODES  # noqa: E402,F401

# When the sim reports no ActionOutcome "wait", Wait nodes' transitions (RUNNING -> SUCCESS)
# give the waits: a NodeTransitioned whose node_name or node_type is one of these.
WAIT_NODE_NAMES: frozenset[str] = frozenset({"Wait"})

# ActionOutcome.action of the mechanisms that work on game elements: a robot standing still while one
# of them runs is at work there, not visiting the place.
MECHANISM_ACTIONS: frozenset[str] = frozenset({
    "take_stack", "restack", "place_cake", "collect_cherries", "drop_cherry", "fill_basket", "steal_cake",
})
# Nodes whose success means "the robot got where it was sent".
GOTO_NODE_TYPES: frozenset[str] = frozenset({"GoTo", "GoToPoint", "ReturnHome"})

_ANNOUNCED_RE = re.compile(r"announced (-?\d+)")


def announced_value(params: dict, reason: str | None) -> int | None:
    """The value a succeeded announce_score announced: its reason says it ("announced 42"), else its params."""
    m = _ANNOUNCED_RE.search(reason or "")
    if m:
        return int(m.group(1))
    v = params.get("estimate")
    return int(v) if isinstance(v, (int, float)) and v >= 0 else None


def setup_layer_ids(plate: str, colors: tuple[str, ...] | list[str], ours: bool) -> list[str]:
    """The ids the simulator gives the layers of a cake standing on ``plate`` (absolute) at the start."""
    team, number = plate.split("_")[1], plate.rsplit("_", 1)[1]
    tag = f"pre_{team}_{number}" if ours else f"pre_{number}"
    return [f"layer_{c}_{tag}_{k}" for k, c in enumerate(colors)]
