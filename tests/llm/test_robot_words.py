"""One table of how an operator names our robots; the language passes' patterns are built from it."""
from __future__ import annotations

import re

from llm_mars.llm import robot_words as rw
from llm_mars.names import OUR_ROBOTS


def test_the_robot_alternation_is_name_with_optional_colour_or_initials():
    assert rw.ROBOT_ALTERNATION == r"(?:black\s+)?samurai|(?:orange\s+)?shogun|bs|os"
    said = re.compile(rf"^{rw.ROBOT}$", re.I)
    assert all(said.match(s) for s in ("black samurai", "Black  Samurai", "samurai", "orange shogun", "shogun", "BS",
                                       "os"))
    assert not any(said.match(s) for s in ("black", "orange", "black_samurai", "the black robot", "samurais"))


def test_the_table_names_our_robots_in_order():
    assert rw.ROBOTS == OUR_ROBOTS
    assert rw.FULL_NAME == {"black_samurai": "Black Samurai", "orange_shogun": "Orange Shogun"}


def test_decompose_also_hears_the_colour_alone_and_the_ids_underscore():
    assert rw.robot_words("black_samurai") == r"black[ _]samurai|samurai|bs|black"
    assert rw.ROBOT_SAID == (r"(?:black[ _]samurai|orange[ _]shogun|samurai|shogun|bs|os|"
                             r"the black robot|the orange robot)")
    assert rw.NAMES_POSSESSIVE == r"samurai'?s|shogun'?s"
