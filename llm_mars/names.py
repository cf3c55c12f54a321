"""The robots of a match, by the names topics and commands use.

A module with no imports: ``llm_mars.msgs.base`` re-exports them, and code that
needs only the names (reading a question in ``ask``'s model child) gets them
without importing the event models.
"""
from __future__ import annotations

ROBOTS: tuple[str, ...] = ("black_samurai", "orange_shogun", "opponent_1", "opponent_2")
OUR_ROBOTS: tuple[str, ...] = ("black_samurai", "orange_shogun")
