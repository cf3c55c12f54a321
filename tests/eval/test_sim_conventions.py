"""The execution grader reads the real simulator's events (llm_mars/sim): a drift in its
ElementChanged/ActionOutcome conventions shows here. Robots are put at each place directly
(no navigation) so the test stays fast."""
from __future__ import annotations

import pytest

from llm_mars.eval.bench_format import parse_item
from llm_mars.eval.execution import grade_execution
from llm_mars.record import ListSink
from llm_mars.sim.config import CameraConfig, MechanismConfig, SimConfig
from llm_mars.sim.simulation import Simulation

B, O = "black_samurai", "orange_shogun"


def test_grader_passes_what_the_real_simulator_did_and_fails_what_it_did_not():
    sink = ListSink()
    cfg = SimConfig(opponents="none", camera=CameraConfig(enabled=False),
                    mechanisms=MechanismConfig(p_layer_slip=0, p_restack_jam=0, p_cherry_miss=0),
                    opponent_cakes={"opponent_plate_2": ("brown", "yellow", "pink")})
    sim = Simulation(cfg, sink)

    def put(robot: str, place: str) -> None:
        r = sim.world.robots[robot]
        r.x_m, r.y_m = sim.field.position(place, "blue")

    def do(robot: str, name: str, **params: object) -> None:
        h = sim.start_action(robot, name, **params)
        while not h.done:
            sim.step()
        assert h.status == "succeeded", (name, h.reason)

    for stack in ("stack_brown_3", "stack_yellow_3", "stack_pink_3"):
        put(B, stack)
        do(B, "take_stack", stack=stack)
    do(B, "restack")
    put(B, "plate_4")
    do(B, "place_cake", plate="plate_4")
    put(B, "support_north")
    do(B, "collect_cherries", support="support_north", count=5)
    put(B, "plate_4")
    do(B, "drop_cherry", plate="plate_4")
    put(B, "basket")
    do(B, "fill_basket")
    put(O, "opponent_plate_2")
    do(O, "steal_cake", from_plate="opponent_plate_2")
    put(O, "plate_1")
    do(O, "place_cake", plate="plate_1")
    do(O, "wait", seconds=1.0)
    do(O, "funny_action")
    do(O, "announce_score")
    put(O, "center")
    for _ in range(120):  # stands there over a second: it went there
        sim.step()
    sim.end()
    item = parse_item({"id": "x", "command": "c", "tasks": [
        {"type": "take_layers", "robot": B, "stack": "stack_pink_3"},
        {"type": "build_cake", "robot": B, "plate": "plate_4", "recipe": "legendary"},
        {"type": "cherry_on_cake", "plate": "plate_4"},
        {"type": "collect_cherries", "robot": B, "support": "support_north", "count": 5},
        {"type": "fill_basket", "robot": B, "count": 4},
        {"type": "steal_cake", "robot": O, "from_plate": "opponent_plate_2", "to_plate": "plate_1"},
        {"type": "wait", "robot": O, "seconds": 1},
        {"type": "funny_action", "robot": O},
        {"type": "estimate_score", "robot": O},
        {"type": "go_to", "robot": O, "place": "center"},
        {"type": "return_home", "robot": B},
        # what did not happen
        {"type": "return_home", "robot": O},
        {"type": "take_layers", "robot": O},
        {"type": "fill_basket", "count": 5},
        {"type": "build_cake", "plate": "plate_1", "layers": 4},
    ]})
    grades = grade_execution(item, sink.records)
    assert [g.passed for g in grades] == [True] * 11 + [False] * 4, [g.detail for g in grades]


def test_cakes_standing_at_the_start_have_the_ids_and_places_the_grader_expects():
    from llm_mars.eval.execution import setup_cakes
    from llm_mars.field import load_field
    from llm_mars.sim.config import SimConfigError
    from llm_mars.sim.world import build_world

    setup = {"opponent_cakes": {"opponent_plate_2": ["brown", "yellow"]}, "own_cakes": {"plate_2": ["pink"]}}
    for team in ("blue", "green"):
        it = parse_item({"id": "x", "command": "c", "team": team, "tasks": [{"type": "funny_action"}],
                         "setup": setup})
        cfg = SimConfig(team=team, opponent_cakes={"opponent_plate_2": ("brown", "yellow")},
                        own_cakes={"plate_2": ("pink",)})
        world = build_world(cfg, load_field(), False)
        assert sorted((c.plate, tuple(c.layers)) for c in world.cakes) == \
            sorted((plate, tuple(ids)) for plate, ids, _ in setup_cakes(it))
    with pytest.raises(SimConfigError, match="own_cakes: 'plate_9' is not plate_1..5"):
        SimConfig(own_cakes={"plate_9": ("pink",)})
    with pytest.raises(SimConfigError, match="opponent_cakes"):
        SimConfig(opponent_cakes={"opponent_plate_1": ("red",)})
