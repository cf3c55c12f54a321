"""A cake of another recipe after a legendary one is sorted out of the legendary cakes the robot still holds
(llm/expand.py): the grippers have no room for more stacks, and the tree does not ask for them."""
from __future__ import annotations

from llm_mars.llm.expand import expand_program
from llm_mars.llm.program import parse_program
from llm_mars.match import MatchSpec, run_match
from llm_mars.msgs import ActionOutcome
from llm_mars.record import ListSink


def test_a_legendary_cake_then_a_yellow_pink_one_are_both_put_down():
    trees = expand_program(parse_program("black_samurai build_cake plate 2 legendary ; "
                                         "black_samurai build_cake plate 1 layers yellow pink")).trees
    sink = ListSink()
    result = run_match(MatchSpec(seed=5, opponents="none", duration_s=60.0), trees, sink)
    assert result.tree_status["black_samurai"] == "SUCCESS"
    placed = [(e.params["plate"], e.params.get("recipe")) for e in sink.events(ActionOutcome)
              if e.robot == "black_samurai" and e.action == "place_cake" and e.phase == "succeeded"]
    assert placed == [("plate_2", None), ("plate_1", "yellow;pink")]
    taken = [e for e in sink.events(ActionOutcome) if e.action == "take_stack" and e.phase == "succeeded"]
    assert len(taken) == 3  # the legendary cake's three stacks, no more
