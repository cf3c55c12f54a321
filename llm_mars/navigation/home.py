"""Where our robots park in their home zone: the spots, in order of preference, for a team.

ReturnHome (bt/actions.py) drives to a free one; making way (match/make_way.py) moves a parked teammate between them.
"""
from __future__ import annotations

from ..field import Field, Team

# Parking spots in the home plate's square (0.45 m), as offsets (toward the nearer x border, toward
# the nearer y border) from the plate's centre, in order of preference. The end zone needs BOTH
# robots in, and two 0.3 m robots do not fit on the centre: A (deep in the corner, 2.5 cm from both
# borders) pairs with B (the opposite corner of the square, 0.354 m away, 2.5 cm inside its edges: the
# navigator stops within 2 cm of a goal), C with D. A comes first
# as it leaves the nearby stack (stack_pink_3 / stack_pink_4) reachable for a teammate still at work.
HOME_SPOTS: tuple[tuple[str, float, float], ...] = (
    ("home_spot_a", 0.05, 0.05), ("home_spot_b", -0.20, -0.20),
    ("home_spot_c", -0.20, 0.05), ("home_spot_d", 0.05, -0.20),
)
HOME_SPOT_SPACING_M = 0.35  # two parked robots' centres at least this far apart (navigator goal margin)


def home_spots(field: Field, team: Team) -> list[tuple[str, float, float]]:
    """The home zone's parking spots (claim name, x_m, y_m) for a team, in order of preference."""
    hx, hy = field.position("home", team)
    sx = -1.0 if hx < field.width_m / 2.0 else 1.0
    sy = -1.0 if hy < field.length_m / 2.0 else 1.0
    return [(name, hx + sx * dx, hy + sy * dy) for name, dx, dy in HOME_SPOTS]
