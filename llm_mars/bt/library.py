"""The robots' node library: the Actions and Conditions a tree can use.

Each action drives where it needs to go by itself (TakeStack goes to the stack,
then grips), so one task of a command is one node of the tree: short trees are
what a small model writes reliably. Names of places follow llm_mars.field.
"""
from __future__ import annotations

from ..field import COLORS, load_field
from .spec import Library, NodeSpec, PortSpec


def _choices() -> dict[str, tuple[str, ...]]:
    f = load_field()
    n = len(f.raw["plates"]) // 2
    return {
        "place": tuple(f.relative_place_names()),
        "own_plate": tuple(f"plate_{i}" for i in range(1, n + 1)),
        "opponent_plate": tuple(f"opponent_plate_{i}" for i in range(1, n + 1)),
        "stack": tuple(f.stacks),
        "support": tuple(f.supports),
        "color": COLORS,
    }


def robot_node_specs() -> tuple[NodeSpec, ...]:
    c = _choices()
    plate = PortSpec("plate", choices=c["own_plate"] + c["opponent_plate"], description="a plate, e.g. plate_2")
    return (
        NodeSpec("GoTo", "Action", (PortSpec("place", choices=c["place"], description="a named place"),),
                 "Drive to a named place of the field."),
        NodeSpec("GoToPoint", "Action", (PortSpec("x", "double", description="[m] across the 2 m side"),
                                         PortSpec("y", "double", description="[m] along the 3 m side"),
                                         PortSpec("yaw", "double", required=False, default="0.0",
                                                  description="[rad]")),
                 "Drive to field coordinates."),
        NodeSpec("TakeStack", "Action", (PortSpec("stack", choices=c["stack"], description="e.g. stack_brown_1"),),
                 "Drive to a cake stack and grip its layers with a free gripper."),
        NodeSpec("TakeLayers", "Action", (PortSpec("color", choices=c["color"]),),
                 "Take the nearest available stack of a colour."),
        NodeSpec("Restack", "Action", (PortSpec("recipe", required=False, default="",
                                                description="colours from the bottom, e.g. brown;pink "
                                                            "(empty: legendary, brown;yellow;pink)"),),
                 "Re-stack the held layers into cakes of a recipe (legendary unless told)."),
        NodeSpec("PlaceCake", "Action", (plate, PortSpec("recipe", required=False, default="",
                                                         description="the held cake to put down: its colours "
                                                                     "from the bottom, e.g. brown;pink")),
                 "Drive to a plate and put down the best held cake (or the one of a recipe)."),
        NodeSpec("CollectCherries", "Action", (PortSpec("support", choices=c["support"]),
                                               PortSpec("count", "int", required=False, default="10")),
                 "Drive to a cherry support and suck up cherries into the collector."),
        NodeSpec("DropCherry", "Action", (plate,), "Drive to a plate and drop one cherry on the cake there."),
        NodeSpec("FillBasket", "Action", (PortSpec("count", "int", required=False, default="0",
                                                   description="0: all held cherries"),),
                 "Drive to our basket and put cherries in it."),
        NodeSpec("StealCake", "Action", (PortSpec("from_plate", choices=c["opponent_plate"] + ("any",),
                                                  description="any: the nearest of their plates where the "
                                                              "camera sees a cake"),
                                         PortSpec("to_plate", choices=c["own_plate"])),
                 "Take a cake from an opponent's plate and put it on one of ours."),
        NodeSpec("ReturnHome", "Action", (), "Drive into our home zone."),
        NodeSpec("FunnyAction", "Action", (), "Put on the disguise (end-of-match funny action)."),
        NodeSpec("AnnounceScore", "Action", (PortSpec("estimate", "int", required=False, default="-1",
                                                      description="-1: the robot's own estimate"),),
                 "Announce a score estimate."),
        NodeSpec("Wait", "Action", (PortSpec("seconds", "double"),), "Wait in place."),
        NodeSpec("WaitForTeammate", "Action", (PortSpec("until_left_s", "double", required=False, default="5",
                                                        description="[s] of the match left: wait no longer"),),
                 "Wait until the teammate's tree is done (or it waits too), or the match is nearly over."),
        NodeSpec("HoldingLayers", "Condition", (PortSpec("min", "int", required=False, default="1"),),
                 "SUCCESS when the grippers hold at least min layers."),
        NodeSpec("HoldingCherries", "Condition", (PortSpec("min", "int", required=False, default="1"),),
                 "SUCCESS when the collector holds at least min cherries."),
        NodeSpec("TimeLeft", "Condition", (PortSpec("seconds", "double"),),
                 "SUCCESS while at least that much match time is left."),
        NodeSpec("ElementAvailable", "Condition", (PortSpec("element", choices=c["stack"] + c["support"]),),
                 "SUCCESS when the stack or support still has elements and no teammate claimed it."),
        NodeSpec("PlateFree", "Condition", (plate,), "SUCCESS when no cake stands on the plate."),
    )


def robot_library() -> Library:
    return Library({s.name: s for s in robot_node_specs()})
