"""Run lifecycle: what was run, with what, and how it ended."""
from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict

from .base import SimEvent

Team = Literal["blue", "green"]


class ModelRef(BaseModel):
    """A model or adapter by id and content hash (sha256 of its weight files)."""

    model_config = ConfigDict(frozen=True, extra="forbid", defer_build=True)
    id: str
    hash: str


class RunStarted(SimEvent):
    TOPIC = "/run/started"
    SCHEMA = "llm_mars.RunStarted"
    run_id: str
    seed: int
    team: Team
    opponents: str
    config: dict[str, Any]
    package_version: str
    base_model: ModelRef | None = None
    adapters: list[ModelRef] = []


class ScoreChanged(SimEvent):
    """A team's score, recomputed from the world state whenever it changes."""

    TOPIC = "/score"
    SCHEMA = "llm_mars.ScoreChanged"
    team: Team
    total: int
    breakdown: dict[str, int]


class MatchEnded(SimEvent):
    TOPIC = "/run/ended"
    SCHEMA = "llm_mars.MatchEnded"
    reason: str  # "time_up", "all_trees_done", "stopped"
    scores: dict[str, int]  # team -> final score
    breakdown: dict[str, dict[str, int]]  # team -> rule -> points
