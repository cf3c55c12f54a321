"""What the team knows is left in the stacks and supports: its own outcomes and the camera, never the world."""
from __future__ import annotations

from dataclasses import dataclass

from llm_mars.field import load_field
from llm_mars.match.robot_context import ElementMemory

FIELD = load_field()


@dataclass
class Handle:
    status: str = "running"
    reason: str | None = None


def xy(stack: str) -> tuple[float, float]:
    x, y = FIELD.stacks[stack]["xy"]
    return float(x), float(y)


def test_a_take_that_succeeds_empties_the_stack_and_one_that_finds_it_empty_too():
    mem = ElementMemory(FIELD)
    took, found_empty = Handle(), Handle()
    mem.watch("take_stack", {"stack": "stack_brown_1"}, took, 0)
    mem.watch("take_stack", {"stack": "stack_pink_1"}, found_empty, 0)
    mem.settle()
    assert mem.layers["stack_brown_1"] == mem.layers["stack_pink_1"] == 3  # still running: nothing learnt
    took.status = "succeeded"
    found_empty.status, found_empty.reason = "failed", "stack_pink_1 is empty"
    mem.settle()
    assert mem.layers["stack_brown_1"] == 0 and mem.layers["stack_pink_1"] == 0
    slipped = Handle("failed", "a layer slipped")
    mem.watch("take_stack", {"stack": "stack_yellow_1"}, slipped, 0)
    mem.settle()
    assert mem.layers["stack_yellow_1"] == 3  # a slip leaves the stack where it was


def test_cherries_left_count_every_cherry_that_left_the_support():
    mem = ElementMemory(FIELD)
    mem.watch("collect_cherries", {"support": "support_north", "count": 4}, Handle("succeeded", "3 of 4 collected"), 0)
    mem.watch("collect_cherries", {"support": "support_south", "count": 5},
              Handle("failed", "every cherry missed the collector"), 8)  # room for 2
    mem.watch("collect_cherries", {"support": "support_blue", "count": 5}, Handle("failed", "support_blue is empty"), 0)
    mem.settle()
    assert mem.cherries == {**mem.cherries, "support_north": 6, "support_south": 8, "support_blue": 0}
    assert mem.cherries["support_green"] == 10


def test_a_stack_seen_then_missing_with_no_robot_near_is_gone_and_one_never_seen_is_kept():
    mem = ElementMemory(FIELD)
    brown, pink = xy("stack_brown_2"), xy("stack_pink_1")
    mem.look([brown], robots=[])
    assert "stack_brown_2" in mem.seen
    mem.look([], robots=[(brown[0] + 0.1, brown[1])])  # a robot at the stack may hide it: not concluded
    assert mem.layers["stack_brown_2"] == 3
    mem.look([], robots=[])  # shown before, missing now, nobody there: an opponent took it
    assert mem.layers["stack_brown_2"] == 0
    assert "stack_pink_1" not in mem.seen and mem.layers["stack_pink_1"] == 3  # never resolved: as remembered
    mem.look(None, robots=[])  # no frame: nothing learnt
    assert mem.layers["stack_pink_1"] == 3 and pink != brown
