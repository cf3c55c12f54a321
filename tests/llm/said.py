"""A command as the language layer reads it: its normalised text, and the program the shipped model writes for it."""
from __future__ import annotations

from llm_mars.batch.eval_jobs import ModelTrees
from llm_mars.llm.normalize import normalize_command


def norm(text: str, team: str = "blue") -> str:
    return normalize_command(text, team).text


def program(said: str, team: str = "blue") -> str:
    trees = ModelTrees()
    trees(said, team)
    return trees.last_program(said, team)
