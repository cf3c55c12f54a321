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
    slew_limit,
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


def test_speed_toward_a_robot_is_what_half_the_clearance_can_brake_away() -> None:
    v = np.array([0.8, 0.0])
    other = (1.0, 0.0, 0.15)

    def gap(g: float) -> np.ndarray:  # our position for a given clearance
        return np.array([1.0 - 0.3 - g, 0.0])

    assert limit_near_robots(v, gap(0.8), [other], CFG).tolist() == pytest.approx([0.8, 0.0])
    near = limit_near_robots(v, gap(0.2), [other], CFG)
    assert near[0] == pytest.approx(math.sqrt(CFG.approach_decel_mps2 * (0.2 - CFG.stop_clearance_m)))
    # stopping from that speed at the planned deceleration takes half the clearance left
    assert near[0] ** 2 / (2 * CFG.approach_decel_mps2) == pytest.approx((0.2 - CFG.stop_clearance_m) / 2)
    assert limit_near_robots(v, gap(0.03), [other], CFG).tolist() == pytest.approx([0.0, 0.0])
    # continuous where the limit starts
    assert CFG.speed_toward(CFG.slow_clearance_m) == pytest.approx(CFG.max_speed_mps)


def _closest_gap(cfg: ControlConfig) -> float:
    """Two robots driving at each other at full speed, each slowing for the other through the speed
    limit and the command's slew bound, each seeing the other's pose one odometry period late."""
    dt, lag = 0.01, 3
    pos = [np.array([0.0, 0.0]), np.array([2.0, 0.0])]
    want = [np.array([0.8, 0.0]), np.array([-0.8, 0.0])]
    vel = [w.copy() for w in want]
    seen = [[p.copy()] * lag for p in pos]
    closest = 9.0
    for _ in range(600):
        for i in (0, 1):
            other = seen[1 - i][0]
            v = limit_near_robots(want[i], pos[i], [(other[0], other[1], 0.15)], cfg)
            vel[i] = slew_limit(v, vel[i], cfg.max_command_accel_mps2, dt)
        for i in (0, 1):
            pos[i] = pos[i] + vel[i] * dt
            seen[i] = seen[i][1:] + [pos[i].copy()]
        closest = min(closest, float(np.hypot(*(pos[1] - pos[0]))) - 0.3)
    return closest


def test_two_robots_driving_at_each_other_stop_apart() -> None:
    assert _closest_gap(CFG) > 0.01
    # the limit's deceleration is what makes it: planned with more than the slew allows, they touch
    assert _closest_gap(ControlConfig(approach_decel_mps2=4.0)) <= 0.0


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
    other = (0.45, 1.4, 0.15)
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
