"""The Eurobot 2023 table as data, and the names an operator can say.

The numbers live in ``data/field.json``; this module loads them once and answers
"where is plate_2 for the green team?". Names in commands and trees are relative
to the team for plates, the basket and home (``plate_1`` is our plate 1,
``opponent_plate_1`` theirs); stacks, supports and waypoints have absolute names.

A module with no imports of the package: the simulator, the robot stack, the graders and the
language model read the same table, and none of them needs the simulator for it.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any, Literal

Team = Literal["blue", "green"]
COLORS: tuple[str, ...] = ("brown", "yellow", "pink")
LEGENDARY_RECIPE: tuple[str, ...] = ("brown", "yellow", "pink")  # bottom to top


def other_team(team: Team) -> Team:
    return "green" if team == "blue" else "blue"


class UnknownPlaceError(ValueError):
    """A place name that is not in the field's vocabulary."""


@dataclass(frozen=True)
class Field:
    raw: dict[str, Any]

    @property
    def width_m(self) -> float:
        return float(self.raw["size_m"][0])

    @property
    def length_m(self) -> float:
        return float(self.raw["size_m"][1])

    @property
    def plates(self) -> dict[str, tuple[float, float]]:
        return {k: (float(v[0]), float(v[1])) for k, v in self.raw["plates"].items()}

    @property
    def stacks(self) -> dict[str, dict[str, Any]]:
        return self.raw["stacks"]

    @property
    def supports(self) -> dict[str, dict[str, Any]]:
        return self.raw["supports"]

    @property
    def baskets(self) -> dict[str, dict[str, Any]]:
        return self.raw["baskets"]

    @property
    def waypoints(self) -> dict[str, tuple[float, float]]:
        return {k: (float(v[0]), float(v[1])) for k, v in self.raw["waypoints"].items()}

    @property
    def robot(self) -> dict[str, Any]:
        return self.raw["robot"]

    def plate_name(self, team: Team, number: int) -> str:
        return f"plate_{team}_{number}"

    def home_plate(self, team: Team) -> str:
        return self.plate_name(team, int(self.raw["home_plate"]))

    def start_plate(self, robot: str) -> int:
        """The number of the team's plate the robot starts the match on."""
        return int(self.raw["robots"][robot]["start_plate"])

    def absolute_name(self, name: str, team: Team) -> str:
        """Turn a team-relative name ("plate_2", "opponent_plate_1", "basket", "home") into the absolute one."""
        if name.startswith("opponent_plate_"):
            return self.plate_name(other_team(team), int(name.rsplit("_", 1)[1]))
        if name.startswith("plate_") and name.count("_") == 1:
            return self.plate_name(team, int(name.split("_")[1]))
        if name == "basket":
            return f"basket_{team}"
        if name == "home":
            return self.home_plate(team)
        return name

    def position(self, name: str, team: Team) -> tuple[float, float]:
        """Field coordinates [m] of a named place, from the team's point of view."""
        absolute = self.absolute_name(name, team)
        if absolute in self.raw["plates"]:
            return self.plates[absolute]
        if absolute in self.stacks:
            x, y = self.stacks[absolute]["xy"]
            return float(x), float(y)
        if absolute in self.supports:
            x, y = self.supports[absolute]["access_xy"]
            return float(x), float(y)
        if absolute in self.baskets:
            x, y = self.baskets[absolute]["access_xy"]
            return float(x), float(y)
        if absolute in self.raw["waypoints"]:
            return self.waypoints[absolute]
        raise UnknownPlaceError(f"unknown place {name!r}; known: {', '.join(self.relative_place_names())}")

    def relative_place_names(self) -> list[str]:
        """Every place name a command or tree may use (team-relative form)."""
        n = len(self.raw["plates"]) // 2
        names = [f"plate_{i}" for i in range(1, n + 1)]
        names += [f"opponent_plate_{i}" for i in range(1, n + 1)]
        names += list(self.stacks) + list(self.supports) + ["basket", "home"] + list(self.raw["waypoints"])
        return names


@lru_cache(maxsize=1)
def load_field() -> Field:
    text = resources.files("llm_mars.data").joinpath("field.json").read_text()
    return Field(json.loads(text))
