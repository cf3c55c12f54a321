"""The names and units every layer shares: the robots of a match, by the names topics and commands use,
and the log's time unit.

A module with no imports: ``llm_mars.msgs.base`` re-exports them, and code that
needs only the names (reading a question in ``ask``'s model child) gets them
without importing the event models.
"""
from __future__ import annotations

OUR_ROBOTS: tuple[str, ...] = ("black_samurai", "orange_shogun")
OPPONENTS: tuple[str, ...] = ("opponent_1", "opponent_2")
ROBOTS: tuple[str, ...] = OUR_ROBOTS + OPPONENTS

# How an operator names our robots (or any one of them, or both) in a command.
ROBOT_NAMES: dict[str, tuple[str, ...]] = {
    "black_samurai": ("black samurai", "the black samurai", "samurai", "the samurai", "bs", "black",
                      "the black robot", "black_samurai", "Black Samurai", "BS"),
    "orange_shogun": ("orange shogun", "the orange shogun", "shogun", "the shogun", "os", "orange",
                      "the orange robot", "orange_shogun", "Orange Shogun", "OS"),
    "any": ("someone", "one of the robots", "either robot", "any robot", "whichever robot is free",
            "somebody", "one robot", "a robot"),
    "both": ("both robots", "both", "the two robots", "everyone", "all robots", "each robot",
             "both of you", "the team"),
}

NS_PER_S = 1_000_000_000  # log time is integer nanoseconds of simulation time
