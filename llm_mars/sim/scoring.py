"""Eurobot 2023 points as a pure function of the world state.

The end-zone points and the estimate bonus exist only at the end of the match
(``final=True``); during the match the breakdown shows what is already earned.
Rules and values: reference/eurobot2023.md, numbers from field.json "scoring".
"""
from __future__ import annotations

from ..field import LEGENDARY_RECIPE, Field
from .world import LAYER_RADIUS_M, Cake, World

BREAKDOWN_KEYS: tuple[str, ...] = (
    "cake_layers", "legendary", "cake_cherries", "basket", "end_zone", "funny_action", "estimate",
)


def _disc_touches_square(x: float, y: float, r: float, cx: float, cy: float, half: float) -> bool:
    qx = min(max(x, cx - half), cx + half)
    qy = min(max(y, cy - half), cy + half)
    return (x - qx) ** 2 + (y - qy) ** 2 < r * r


def cake_on_team_plate(field: Field, cake: Cake, team: str) -> bool:
    """At least partly on one of the team's plates (the layer disc overlaps the plate square)."""
    half = float(field.raw["plate_size_m"]) / 2.0
    prefix = f"plate_{team}_"
    return any(
        _disc_touches_square(cake.x_m, cake.y_m, LAYER_RADIUS_M, float(px), float(py), half)
        for name, (px, py) in field.raw["plates"].items()
        if name.startswith(prefix)
    )


def cake_parts(field: Field, colors: list[str], has_cherry: bool) -> tuple[int, int, int]:
    """(layers, legendary, cherry) points of one cake wherever it stands; together at most 10."""
    rules = field.raw["scoring"]
    layers = min(len(colors), int(rules["max_layers_counted"])) * int(rules["per_layer"])
    legendary = int(rules["legendary_bonus"]) if tuple(colors) == LEGENDARY_RECIPE else 0
    cherry = int(rules["cherry_on_top"]) if has_cherry and colors else 0
    over = max(0, layers + legendary + cherry - 10)  # the cap trims the cherry first, then the bonus
    cherry_cut = min(cherry, over)
    return layers, legendary - (over - cherry_cut), cherry - cherry_cut


def cake_points(field: Field, colors: list[str], has_cherry: bool) -> int:
    return sum(cake_parts(field, colors, has_cherry))


def in_home_zone(field: Field, team: str, x_m: float, y_m: float) -> bool:
    """Centre inside the home plate square expanded by the robot radius."""
    cx, cy = field.plates[field.home_plate(team)]  # type: ignore[arg-type]
    half = float(field.raw["plate_size_m"]) / 2.0 + float(field.robot["radius_m"])
    return abs(x_m - cx) <= half and abs(y_m - cy) <= half


def breakdown(world: World, team: str, final: bool) -> dict[str, int]:
    """Points per rule for one team. ``final`` adds the end zone and the estimate bonus."""
    field = world.field
    rules = field.raw["scoring"]
    parts = [cake_parts(field, c.colors, c.cherry is not None)
             for c in world.cakes if cake_on_team_plate(field, c, team)]
    basket = 0
    if world.baskets_present:
        n = len(world.baskets[team])
        basket = int(rules["basket_present"]) + n * int(rules["per_basket_cherry"])
        if n > 0 and world.counters[team] == n:
            basket += int(rules["counter_correct"])
    robots = world.team_robots(team)
    end_zone = 0
    if final and robots and all(in_home_zone(field, team, r.x_m, r.y_m) for r in robots):
        end_zone = int(rules["end_zone"])
    funny = int(rules["funny_action"]) if world.funny[team] else 0
    out = {"cake_layers": sum(p[0] for p in parts), "legendary": sum(p[1] for p in parts),
           "cake_cherries": sum(p[2] for p in parts), "basket": basket, "end_zone": end_zone, "funny_action": funny, "estimate": 0}
    announced = world.announced[team]
    if final and announced is not None:
        actual = sum(out.values())
        out["estimate"] = max(0, int(rules["estimate_max"]) - abs(actual - announced))
    return out


def total(points: dict[str, int]) -> int:
    return sum(points.values())
