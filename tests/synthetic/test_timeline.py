"""The synthetic generators' shared timeline: events come back in log-time order, ties by rank, then as added."""
from __future__ import annotations

from llm_mars.msgs.sensors import WheelOdometry
from llm_mars.synthetic.events import Timeline, wheel_odometry


def _odom(t_ns: int, robot: str) -> WheelOdometry:
    return wheel_odometry(t_ns, robot, 0.01, 0.0, 0.0, 0.025)


def test_timeline_orders_by_time_then_rank_then_order_added():
    line = Timeline()
    line.add(_odom(50, "black_samurai"), rank=1)
    line.add(_odom(50, "orange_shogun"), rank=0)
    line.add(_odom(10, "orange_shogun"), rank=3)
    line.add(_odom(50, "black_samurai"), "black_samurai", rank=0)
    got = [(e.t_ns, e.robot, robot) for e, robot in line.events()]
    assert got == [(10, "orange_shogun", None), (50, "orange_shogun", None), (50, "black_samurai", "black_samurai"),
                   (50, "black_samurai", None)]


def test_timeline_records_carry_the_robots_topic_and_the_event_time():
    line = Timeline()
    line.write(_odom(40, "black_samurai"))
    (rec,) = line.records()
    assert (rec.topic, rec.log_time_ns) == ("/black_samurai/odom", 40)


def test_odometry_velocities_are_the_increment_over_the_period():
    odom = wheel_odometry(0, "black_samurai", 0.01, -0.02, 0.05, 0.025)
    assert (odom.vx_mps, odom.vy_mps, odom.wz_radps) == (0.01 / 0.025, -0.02 / 0.025, 0.05 / 0.025)
