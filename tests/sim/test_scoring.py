from __future__ import annotations

from llm_mars.field import load_field
from llm_mars.sim import scoring
from llm_mars.sim.world import Cake

from .simkit import make_sim


def _cake_on(world, plate: str, colors: list[str], cherry: bool = False, dx: float = 0.0) -> None:
    x, y = world.field.plates[plate]
    layers = [f"layer_{c}_t_{i}" for i, c in enumerate(colors)]
    world.cakes.append(Cake(world.new_cake_id(), layers, "cherry_t_0" if cherry else None, x + dx, y, plate))


def test_legendary_three_layer_cake_with_cherry_is_ten():
    assert scoring.cake_points(load_field(), ["brown", "yellow", "pink"], True) == 10


def test_unsorted_three_layer_cake_is_three():
    assert scoring.cake_points(load_field(), ["pink", "yellow", "brown"], False) == 3
    assert scoring.cake_points(load_field(), ["brown", "brown", "brown", "brown"], False) == 3  # at most 3 count


def test_cake_on_opponent_plate_scores_nothing_for_us():
    sim, _ = make_sim()
    _cake_on(sim.world, "plate_green_1", ["brown", "yellow", "pink"], cherry=True)
    assert scoring.breakdown(sim.world, "blue", final=False)["legendary"] == 0
    assert scoring.breakdown(sim.world, "green", final=False)["legendary"] == 4


def test_cake_partly_on_our_plate_counts():
    sim, _ = make_sim()
    _cake_on(sim.world, "plate_blue_3", ["brown"], dx=0.26)  # 0.035 m past the plate edge, disc still overlaps
    assert scoring.breakdown(sim.world, "blue", final=False)["cake_layers"] == 1
    sim.world.cakes[0].x_m += 0.05  # now fully off
    assert scoring.breakdown(sim.world, "blue", final=False)["cake_layers"] == 0


def test_basket_presence_cherries_and_counter_bonus():
    sim, _ = make_sim()
    w = sim.world
    assert scoring.breakdown(w, "blue", False)["basket"] == 5
    w.baskets["blue"] = ["c1", "c2", "c3"]
    w.counters["blue"] = 4  # wrong counter: no bonus
    assert scoring.breakdown(w, "blue", False)["basket"] == 8
    w.counters["blue"] = 3
    assert scoring.breakdown(w, "blue", False)["basket"] == 13
    w.baskets_present = False
    assert scoring.breakdown(w, "blue", False)["basket"] == 0


def test_end_zone_only_at_the_end_and_only_with_all_robots_home():
    sim, _ = make_sim()
    w = sim.world
    hx, hy = w.field.plates["plate_blue_5"]
    w.robots["black_samurai"].x_m, w.robots["black_samurai"].y_m = hx, hy
    w.robots["orange_shogun"].x_m, w.robots["orange_shogun"].y_m = hx + 0.3, hy - 0.3  # inside plate + radius
    assert scoring.breakdown(w, "blue", final=False)["end_zone"] == 0
    assert scoring.breakdown(w, "blue", final=True)["end_zone"] == 15
    w.robots["orange_shogun"].x_m = hx + 0.4  # just outside the expanded square
    assert scoring.breakdown(w, "blue", final=True)["end_zone"] == 0


def test_funny_action_scores_five():
    sim, _ = make_sim()
    sim.world.funny["blue"] = True
    assert scoring.breakdown(sim.world, "blue", False)["funny_action"] == 5
    assert scoring.breakdown(sim.world, "green", False)["funny_action"] == 0


def test_estimate_bonus_from_the_other_points_at_the_end():
    sim, _ = make_sim()
    w = sim.world
    _cake_on(w, "plate_blue_1", ["brown", "yellow", "pink"], cherry=True)  # 10, basket 5 -> 15
    w.announced["blue"] = 22
    final = scoring.breakdown(w, "blue", final=True)
    assert final["estimate"] == 20 - 7
    assert scoring.breakdown(w, "blue", final=False)["estimate"] == 0
    w.announced["blue"] = 100
    assert scoring.breakdown(w, "blue", final=True)["estimate"] == 0


def test_match_end_emits_final_scores_with_breakdown():
    sim, sink = make_sim(match_duration_s=0.05)
    sim.world.funny["blue"] = True
    sim.run_until(10**9)
    ended = sink.events()[-1]
    assert type(ended).__name__ == "MatchEnded"
    assert ended.t_ns == 50_000_000 and ended.reason == "time_up"
    assert ended.scores["blue"] == 10 and ended.breakdown["blue"]["funny_action"] == 5


def test_a_cake_lost_unseen_makes_the_teams_estimate_wrong_and_the_bonus_follows_its_error():
    from llm_mars.bt.actions import TeamLedger

    # The team set down a legendary cake with a cherry, counted 5 into the basket, and is home: its ledger.
    book = TeamLedger(cakes={"plate_1": ["brown", "yellow", "pink"]}, cherries_on={"plate_1"}, basket=5)
    sim, _ = make_sim()
    w = sim.world
    hx, hy = w.field.plates["plate_blue_5"]
    w.robots["black_samurai"].x_m, w.robots["black_samurai"].y_m = hx, hy
    w.robots["orange_shogun"].x_m, w.robots["orange_shogun"].y_m = hx + 0.3, hy - 0.3
    w.baskets["blue"] = [f"cherry_t_{k}" for k in range(5)]
    w.counters["blue"] = 5
    w.announced["blue"] = book.estimate(w.field)
    _cake_on(w, "plate_blue_1", ["brown", "yellow", "pink"], cherry=True)
    exact = scoring.breakdown(w, "blue", final=True)
    w.cakes.clear()  # the cake is knocked off the plate where no camera or mechanism of ours saw it
    lost = scoring.breakdown(w, "blue", final=True)
    truth_exact = sum(v for k, v in exact.items() if k != "estimate")
    truth_lost = sum(v for k, v in lost.items() if k != "estimate")
    assert w.announced["blue"] == truth_exact != truth_lost  # the robots still believe in the cake
    assert exact["estimate"] == 20 and lost["estimate"] == 20 - (truth_exact - truth_lost) < exact["estimate"]
