"""The assignment of occurrences to tasks (eval/grades.py), states that hold over an interval included."""
from __future__ import annotations

from llm_mars.eval.grades import Occurrence, assign


def test_a_state_counts_at_any_moment_it_holds_under_sequence():
    # fill_basket done at 9, then "come home", then announce at 11; the robot was home from 7 to the end.
    basket = [Occurrence("bs", 9, "basket")]
    home = [Occurrence("bs", 7, "home", until=20)]
    announce = [Occurrence("bs", 11, "announce")]
    assert assign([basket, home, announce], sequence=True) == [basket[0], home[0], announce[0]]


def test_an_event_before_the_previous_task_is_still_out_of_order():
    basket = [Occurrence("bs", 9, "basket")]
    visit = [Occurrence("bs", 7, "visit")]  # an event, not a state
    assert assign([basket, visit], sequence=True) == [basket[0], None]


def test_a_state_that_ended_before_the_previous_task_does_not_count():
    basket = [Occurrence("bs", 9, "basket")]
    home = [Occurrence("bs", 3, "home", until=5)]
    assert assign([basket, home], sequence=True) == [basket[0], None]
