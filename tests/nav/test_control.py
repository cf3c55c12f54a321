from __future__ import annotations

import math

import numpy as np
import pytest

from llm_mars.navigation.control import (
    ControlConfig,
    PathTracker,
    Pid,
    PidGains,
    body_to_world,
    limit_near_robots,
    world_to_body,
    wrap_angle,
)

CFG = ControlConfig()


def test_body_frame_rotation_round_trips() -> None:
    # facing +y (yaw 90 deg), a field velocity along +y is straight forward
    assert world_to_body(0.0, 0.5, math.pi / 2) == pytest.approx((0.5, 0.0))
    assert world_to_body(0.5, 0.0, math.pi / 2) == pytest.approx((0.0, -0.5))  # +x is to the right
    assert body_to_world(*world_to_body(0.3, -0.2, 1.1), 1.1) == pytest.approx((0.3, -0.2))


def test_pid_integral_is_bounded() -> None:
    pid = Pid(PidGains(kp=1.0, ki=1.0, kd=0.0, integral_limit=0.05))
    for _ in range(1000):
        out = pid.step(1.0, 0.01)
    assert pid.integral == pytest.approx(0.05)
    assert out == pytest.approx(1.05)


def test_cross_track_error_pulls_back_to_the_path() -> None:
    tracker = PathTracker(CFG)
    tangent = np.array([1.0, 0.0])
    v = tracker.velocity(np.array([0.5, 0.9]), np.array([0.5, 1.0]), 0.4 * tangent, tangent, 0.01)
    assert v[0] == pytest.approx(0.4) and v[1] > 0.3  # feed-forward kept, correction toward y = 1


def test_heading_loop_turns_the_short_way_and_is_rate_limited() -> None:
    tracker = PathTracker(CFG)
    assert tracker.yaw_rate(3.0, -3.0, 0.01) > 0  # through +pi, not the long way round
    assert abs(tracker.yaw_rate(0.0, 3.0, 0.01)) == pytest.approx(CFG.max_yaw_rate_radps)
    assert wrap_angle(3 * math.pi) == pytest.approx(-math.pi)


def test_speed_toward_a_robot_drops_with_clearance_and_stops_at_3_5cm() -> None:
    v = np.array([0.8, 0.0])
    other = (1.0, 0.0, 0.15)

    def gap(g: float) -> np.ndarray:  # our position for a given clearance
        return np.array([1.0 - 0.3 - g, 0.0])

    assert limit_near_robots(v, gap(0.6), [other], CFG).tolist() == pytest.approx([0.8, 0.0])
    half = limit_near_robots(v, gap(0.2675), [other], CFG)  # half way from 0.5 to 0.035
    assert half[0] == pytest.approx(0.4)
    assert limit_near_robots(v, gap(0.03), [other], CFG).tolist() == pytest.approx([0.0, 0.0])


def test_moving_away_or_sideways_from_a_close_robot_is_allowed() -> None:
    other = (1.0, 0.0, 0.15)
    pos = np.array([0.67, 0.0])  # 3 cm of clearance (under the stop clearance)
    assert limit_near_robots(np.array([-0.5, 0.0]), pos, [other], CFG).tolist() == pytest.approx([-0.5, 0.0])
    assert limit_near_robots(np.array([0.0, 0.5]), pos, [other], CFG).tolist() == pytest.approx([0.0, 0.5])
    diag = limit_near_robots(np.array([0.4, 0.4]), pos, [other], CFG)
    assert diag.tolist() == pytest.approx([0.0, 0.4])  # only the component toward it is cut


def test_sliding_past_a_robot_adds_no_motion_toward_a_wall() -> None:
    # The robot drives +y along a wall at x = 0 (toward -x); a robot ahead and to the right: the cut
    # toward it alone would leave a slide toward the wall, with the wall limit it may not.
    pos = np.array([0.2, 1.2])
    other = (0.5, 1.45, 0.15)
    v = np.array([0.0, 0.4])
    free = limit_near_robots(v, pos, [other], CFG)
    assert free[0] < -0.05  # the projection alone turns the robot into the wall
    def wall():
        return np.array([-1.0, 0.0]), 0.0
    held = limit_near_robots(v, pos, [other], CFG, wall)
    assert held[0] >= -1e-9
    toward = np.array([other[0] - pos[0], other[1] - pos[1]])
    assert float(held @ toward) <= float(free @ toward) + 1e-9  # still no faster toward the robot
    # Without a robot to slow for, the wall limit changes nothing (the path's own motion stands).
    assert limit_near_robots(np.array([-0.3, 0.4]), pos, [], CFG, wall).tolist() == pytest.approx([-0.3, 0.4])
