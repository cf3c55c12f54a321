"""Opponents avoid the other robots (truth), as real Eurobot robots must."""
from __future__ import annotations

from llm_mars.msgs.world import CollisionDetected
from llm_mars.sim.opponents import PatrolOpponent

from .simkit import make_sim, teleport


def _collisions(sink, robot: str) -> list[CollisionDetected]:
    return [e for e in sink.events(CollisionDetected) if e.robot == robot]


def test_a_patrol_held_by_a_robot_stops_short_and_turns_to_its_other_waypoint():
    sim, sink = make_sim(opponents="patrol")
    # opponent_2 patrols (1.5, 0.75) <-> (1.15, 1.1) for a green opponent; ours stands in between
    teleport(sim, "black_samurai", 1.3, 0.95, 0.0)
    patrol = next(o for o in sim._opponents if o.robot == "opponent_2")
    assert isinstance(patrol, PatrolOpponent)
    indices = []
    while sim.now_ns < 12_000_000_000:
        sim.step()
        indices.append(patrol.index)
    assert _collisions(sink, "opponent_2") == [] and _collisions(sink, "black_samurai") == []
    track = [r.event.xy_yaw() for r in sink.records if r.topic == "/truth/opponent_2/pose"]
    gaps = [((x - 1.3) ** 2 + (y - 0.95) ** 2) ** 0.5 - 0.3 for x, y, _ in track]
    assert min(gaps) >= 0.03  # stopped short (STOP_GAP_M 0.04, less the braking)
    switches = sum(1 for a, b in zip(indices, indices[1:]) if a != b)
    assert switches >= 3  # held for BLOCKED_S each time, it turns to the other waypoint


def test_an_opponent_squeezed_between_two_robots_touches_neither():
    sim, sink = make_sim(opponents="patrol")
    # opponent_2 starts at its plate 3 (1.775, 1.125) and heads for (1.15, 1.1)... put two of
    # ours either side of that way, so avoiding one turns it toward the other
    teleport(sim, "black_samurai", 1.45, 1.33, 0.0)
    teleport(sim, "orange_shogun", 1.45, 0.87, 0.0)
    sim.run_until(15_000_000_000)
    assert _collisions(sink, "opponent_2") == []


def test_an_opponent_does_not_start_on_a_cake_the_setup_put_on_its_start_plate():
    """The setup's cake on their plate 3 (where opponent_2 starts) is one they built and drove off: opponent_2
    stands on the nearest plate of theirs with no cake, and the cake can be reached."""
    from llm_mars.field import load_field

    f = load_field()
    for team, them in (("blue", "green"), ("green", "blue")):
        sim, _ = make_sim("static", team=team, opponent_cakes={"opponent_plate_3": ("brown", "yellow", "pink")})
        r = sim.world.robots["opponent_2"]
        assert (r.x_m, r.y_m) == tuple(f.plates[f"plate_{them}_1"])
        cake = next(k for k in sim.world.cakes if k.plate == f"plate_{them}_3")
        assert min(((o.x_m - cake.x_m) ** 2 + (o.y_m - cake.y_m) ** 2) ** 0.5
                   for o in (sim.world.robots["opponent_1"], r)) > 0.3
        assert (sim.world.robots["opponent_1"].x_m, sim.world.robots["opponent_1"].y_m) == \
            tuple(f.plates[f"plate_{them}_5"])
    # the control: a cake on a plate no robot starts on moves nobody
    sim, _ = make_sim("static", opponent_cakes={"opponent_plate_1": ("brown",)})
    assert (sim.world.robots["opponent_2"].x_m, sim.world.robots["opponent_2"].y_m) == tuple(f.plates["plate_green_3"])
