"""What the QA context assumes about the simulator's and the tree runtime's events, in one place.

The simulator (llm_mars/sim/mechanisms.py) reports game elements with
ElementChanged (change "taken" / "placed" / "dropped" / "in_basket" / "on_cake",
``holder`` = who holds the element afterwards, ``robot`` = who caused it) and
mechanism actions with ActionOutcome (snake_case action names, phases
started/succeeded/failed/halted, the announced value in the reason
"announced 42"). Aligning with a change there is an edit of this module only.
"""
from __future__ import annotations

import re

from ..msgs.world import DROPPED, IN_BASKET, ON_CAKE, PLACED, TAKEN, layer_color

__all__ = [
    "DROPPED", "IN_BASKET", "ON_CAKE", "PLACED", "TAKEN", "layer_color", "ACTION_FUNNY", "ACTION_ANNOUNCE",
    "ACTION_STEAL", "announced_value", "KEY_PORT", "IMPLICIT_TARGET", "is_action_node", "SAME_CAKE_RADIUS_M",
]

# ActionOutcome.action names the context reads.
ACTION_FUNNY = "funny_action"
ACTION_ANNOUNCE = "announce_score"
ACTION_STEAL = "steal_cake"
ANNOUNCE_PARAM = "estimate"  # params key, when the sim puts the value there
_ANNOUNCED_RE = re.compile(r"announced\s+(-?\d+)")

# ActionOutcome.action -> the tree node that runs it (what "doing now" says when a log has no tree).
ACTION_NODE: dict[str, str] = {
    "take_stack": "TakeStack", "restack": "Restack", "place_cake": "PlaceCake", "collect_cherries": "CollectCherries",
    "drop_cherry": "DropCherry", "fill_basket": "FillBasket", "steal_cake": "StealCake",
    "funny_action": "FunnyAction", "announce_score": "AnnounceScore", "wait": "Wait",
}
PARAM_TARGET_KEYS: tuple[str, ...] = ("stack", "plate", "support", "from_plate", "place")

# Layers of one cake stand at one point of a plate (the sim puts a cake in a slot
# 0.14 m from the next one): placed layers closer than this are one cake.
SAME_CAKE_RADIUS_M = 0.05

# The one port that says what an action acts on, per node type of bt/library.py.
KEY_PORT: dict[str, str] = {
    "GoTo": "place", "TakeStack": "stack", "TakeLayers": "color", "PlaceCake": "plate",
    "CollectCherries": "support", "DropCherry": "plate", "StealCake": "from_plate", "Wait": "seconds",
    "AnnounceScore": "estimate", "ElementAvailable": "element", "PlateFree": "plate", "TimeLeft": "seconds",
    "HoldingLayers": "min", "HoldingCherries": "min",
}
# Actions without a place port that still go somewhere.
IMPLICIT_TARGET: dict[str, str] = {"FillBasket": "basket", "ReturnHome": "home"}

ACTION_TYPES: frozenset[str] = frozenset({
    "GoTo", "GoToPoint", "TakeStack", "TakeLayers", "Restack", "PlaceCake", "CollectCherries", "DropCherry",
    "FillBasket", "StealCake", "ReturnHome", "FunnyAction", "AnnounceScore", "Wait",
})


def is_action_node(type_name: str, node_kind: str | None = None) -> bool:
    """A robot action leaf (what "doing now" and "next" talk about), by node type or logged kind."""
    return type_name in ACTION_TYPES or node_kind == "Action"


def announced_value(reason: str | None, params: dict[str, object]) -> int | None:
    """The score an AnnounceScore reported: the sim's reason text ("announced 42"), else a given estimate."""
    m = _ANNOUNCED_RE.search(reason or "")
    if m:
        return int(m.group(1))
    v = params.get(ANNOUNCE_PARAM)
    return int(v) if isinstance(v, (int, float)) and v >= 0 else None
