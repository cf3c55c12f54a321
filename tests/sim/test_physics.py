from __future__ import annotations

from llm_mars.msgs.world import CollisionDetected

from .simkit import make_sim, teleport


def _run(sim, seconds: float) -> None:
    sim.run_until(sim.now_ns + int(seconds * 1e9))


def test_border_stops_the_robot_and_reports_once():
    sim, sink = make_sim()
    teleport(sim, "orange_shogun", 0.5, 1.125, 0.0)
    sim.set_velocity("orange_shogun", 0.0, 0.0, 0.0)
    teleport(sim, "black_samurai", 0.3, 2.0, 3.14159)  # facing -x, towards the x = 0 border
    sim.set_velocity("black_samurai", 0.5, 0.0, 0.0)
    _run(sim, 2.0)
    x, y, _ = sim.truth_pose("black_samurai")
    assert abs(x - 0.15) < 1e-5 and abs(y - 2.0) < 1e-3
    hits = [e for e in sink.events(CollisionDetected) if e.robot == "black_samurai"]
    assert [e.other for e in hits] == ["border"]


def test_support_is_an_obstacle():
    sim, sink = make_sim()
    teleport(sim, "black_samurai", 0.7, 2.8, 0.0)  # support_north spans x 0.985..1.015, y 2.7..3.0
    sim.set_velocity("black_samurai", 0.4, 0.0, 0.0)
    _run(sim, 2.0)
    x, _, _ = sim.truth_pose("black_samurai")
    assert abs(x - (0.985 - 0.15)) < 1e-4
    assert [e.other for e in sink.events(CollisionDetected)] == ["support_north"]


def test_robots_do_not_pass_through_each_other():
    sim, sink = make_sim(opponents="static")
    teleport(sim, "black_samurai", 1.775 - 0.8, 1.125, 0.0)  # opponent_2 stands at plate_green_3 (1.775, 1.125)
    sim.set_velocity("black_samurai", 0.5, 0.0, 0.0)
    _run(sim, 3.0)
    bx, by, _ = sim.truth_pose("black_samurai")
    ox, oy, _ = sim.truth_pose("opponent_2")
    assert ((bx - ox) ** 2 + (by - oy) ** 2) ** 0.5 >= 0.3 - 1e-6
    pair = {(e.robot, e.other) for e in sink.events(CollisionDetected)}
    assert ("black_samurai", "opponent_2") in pair and ("opponent_2", "black_samurai") in pair


def test_speed_and_acceleration_limits():
    sim, _ = make_sim()
    teleport(sim, "black_samurai", 1.0, 1.0, 1.5708)
    sim.set_velocity("black_samurai", 5.0, 0.0, 0.0)
    sim.step()
    r = sim.world.robots["black_samurai"]
    assert abs(r.vy_mps - 1.5 * 0.01) < 1e-9  # max_accel 1.5 m/s^2 over 10 ms
    _run(sim, 1.0)
    assert abs((r.vx_mps**2 + r.vy_mps**2) ** 0.5 - 0.8) < 1e-9


def test_time_is_simulation_time_in_fixed_steps():
    sim, sink = make_sim()
    _run(sim, 0.1)
    assert sim.now_ns == 100_000_000
    assert abs(sim.time_left_s() - 99.9) < 1e-9
    times = [r.log_time_ns for r in sink.records]
    assert times == sorted(times)
    odom = [r.log_time_ns for r in sink.records if r.topic == "/black_samurai/odom"]
    assert odom == [25_000_000, 50_000_000, 75_000_000, 100_000_000]
