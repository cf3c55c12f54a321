from __future__ import annotations

import math

import numpy as np
import pytest

from llm_mars.field import load_field
from llm_mars.navigation.navigator import NavigationError, Navigator, NavigatorConfig
from tests.nav.nav_harness import drive


def nav(seed: int = 0, **overrides: float) -> Navigator:
    return Navigator(NavigatorConfig(**overrides), np.random.default_rng([seed, 5]))


def _dist(pose: tuple[float, float, float], goal: tuple[float, float]) -> float:
    return math.hypot(pose[0] - goal[0], pose[1] - goal[1])


@pytest.mark.parametrize(
    ("start", "goal"),
    [
        ((0.225, 2.775, -1.57), (1.775, 0.225)),  # blue home to the far corner plate
        ((1.775, 1.125, 0.0), (0.2, 1.5)),  # across the table to support_blue's access point
        ((0.5, 0.75, 0.0), (0.8, 0.6)),  # just above support_south
        ((1.5, 2.25, 0.0), (0.225, 2.8)),  # blue basket's access point
    ],
)
def test_reaches_goals_across_the_field(start: tuple[float, float, float], goal: tuple[float, float]) -> None:
    run = drive(nav(), start, (goal[0], goal[1], None))
    assert run.final.status == "arrived" and run.final.reason is None
    assert _dist(run.poses[-1], goal) <= 0.02
    assert run.min_support_gap_m > 0.0
    assert run.t_s < 12.0
    assert run.max_speed_mps <= 0.8 + 1e-9


def test_drives_around_a_support_instead_of_through_it() -> None:
    run = drive(nav(), (0.5, 0.3, 0.0), (1.5, 0.3, None))
    assert run.final.status == "arrived"
    assert run.min_support_gap_m > 0.0
    assert max(p[1] for p in run.poses) > 0.45  # went over the support's inflated end (y 0.46)


def test_goal_touching_the_border_is_approached_without_touching_it() -> None:
    # support_south's access point (0.8, 0.15) puts the robot's edge on the y = 0 border
    run = drive(nav(), (0.5, 0.75, 0.0), (0.8, 0.15, None))
    assert run.final.status == "arrived"
    assert min(p[1] for p in run.poses) >= 0.175  # kept the 3 cm margin (to a cell)
    assert _dist(run.poses[-1], (0.8, 0.15)) <= 0.055  # the margin shift plus the tolerance


def test_arrives_with_the_requested_heading() -> None:
    run = drive(nav(), (1.0, 0.6, 0.0), (1.4, 1.0, 2.5))
    assert run.final.status == "arrived"
    assert abs(run.poses[-1][2] - 2.5) <= 0.05


def test_goes_around_a_parked_robot() -> None:
    parked = [(1.0, 1.5, 0.15)]
    run = drive(nav(), (1.0, 0.6, 0.0), (1.0, 2.4, None), others=lambda t: parked)
    assert run.final.status == "arrived"
    assert run.min_robot_gap_m >= 0.05
    assert max(abs(p[0] - 1.0) for p in run.poses) > 0.3  # it did swerve


def test_replans_when_a_robot_moves_into_the_path() -> None:
    def crossing(t: float) -> list[tuple[float, float, float]]:
        # an opponent slides from the side into the middle of our straight line, then parks
        x = 1.7 - 0.7 * min(max((t - 0.5) / 1.0, 0.0), 1.0)
        return [(x, 1.6, 0.15)]

    navigator = nav()
    run = drive(navigator, (1.0, 0.6, 0.0), (1.0, 2.4, None), others=crossing)
    assert run.final.status == "arrived"
    assert run.plans >= 2  # a straight line first, then a detour once it was blocked
    assert run.min_robot_gap_m >= 0.04


def test_goal_in_a_support_fails_at_once_with_what_occupies_it() -> None:
    run = drive(nav(), (0.5, 0.75, 0.0), (1.0, 0.2, None))
    assert run.final.status == "failed"
    assert run.final.reason == "goal occupied by support_south"
    assert run.t_s == 0.0


def test_goal_off_the_table_fails() -> None:
    run = drive(nav(), (0.5, 0.75, 0.0), (2.5, 0.75, None))
    assert (run.final.status, run.final.reason) == ("failed", "goal occupied by the outside of the field")


def test_goal_occupied_by_a_robot_fails_after_waiting() -> None:
    run = drive(nav(), (0.5, 0.75, 0.0), (1.0, 1.5, None), others=lambda t: [(1.0, 1.55, 0.15)])
    assert (run.final.status, run.final.reason) == ("failed", "goal occupied by robot at (1.00, 1.55)")
    assert 5.0 < run.t_s < 5.2  # the goal patience, then give up
    assert run.poses[-1][:2] == pytest.approx((0.5, 0.75))  # it waited in place


def test_a_robot_leaving_the_goal_within_the_patience_lets_the_robot_in() -> None:
    # an opponent pauses on the goal for 3 s, then drives off
    def pausing(t: float) -> list[tuple[float, float, float]]:
        return [(1.0, 1.55 + max(t - 3.0, 0.0) * 0.5, 0.15)] if t < 5.0 else [(1.0, 2.6, 0.15)]

    run = drive(nav(), (0.5, 0.75, 0.0), (1.0, 1.5, None), others=pausing)
    assert run.final.status == "arrived"
    assert _dist(run.poses[-1], (1.0, 1.5)) <= 0.02


def test_a_goal_beside_a_working_robot_is_reached_inside_the_planning_margin() -> None:
    # a teammate restacking at stack_pink_3 (0.225, 2.425) stands 0.375 m from the basket's access
    # point: closer than the planning inflation (0.38 m), yet there is room for both robots
    parked = [(0.225, 2.425, 0.15)]
    run = drive(nav(), (0.6, 2.75, 0.0), (0.225, 2.8, None), others=lambda t: parked)
    assert run.final.status == "arrived"
    assert _dist(run.poses[-1], (0.225, 2.8)) <= 0.02
    assert run.min_robot_gap_m >= 0.05


def test_enclosed_goal_fails_with_no_path() -> None:
    fence = [(1.0, 1.05, 0.15), (1.0, 1.95, 0.15), (0.55, 1.5, 0.15), (1.45, 1.5, 0.15)]
    navigator = nav()
    run = drive(navigator, (0.4, 0.5, 0.0), (1.0, 1.5, None), others=lambda t: fence)
    assert (run.final.status, run.final.reason) == ("failed", "no path to (1.00, 1.50)")
    assert navigator.path == []


def test_time_bound_fails_with_timeout() -> None:
    run = drive(nav(timeout_s=1.0), (0.225, 2.775, 0.0), (1.775, 0.225, None))
    assert (run.final.status, run.final.reason) == ("failed", "timeout after 1.0 s")
    assert run.t_s == pytest.approx(1.01)


def test_default_time_bound_is_12_s() -> None:
    assert NavigatorConfig().timeout_s == 12.0


def test_same_seed_same_commands() -> None:
    parked = [(1.0, 1.5, 0.15)]
    a = drive(nav(3), (1.0, 0.6, 0.0), (1.0, 2.4, 1.0), others=lambda t: parked)
    b = drive(nav(3), (1.0, 0.6, 0.0), (1.0, 2.4, 1.0), others=lambda t: parked)
    assert a.poses == b.poses and a.final == b.final


def test_commands_are_in_the_body_frame() -> None:
    navigator = nav()
    navigator.set_goal(1.0, 2.0, None, 0)
    # facing +y toward a goal straight ahead: all of the motion is forward (vx), none sideways
    cmd = [navigator.step((1.0, 1.0, math.pi / 2), [], k * 10_000_000) for k in range(30)][-1]
    assert cmd.status == "running" and cmd.vx_mps > 0.05 and abs(cmd.vy_mps) < 1e-6
    assert navigator.path == [(1.0, 1.0), (1.0, 2.0)]


def test_cancel_and_idle_stop_with_a_reason() -> None:
    navigator = nav()
    assert navigator.step((1.0, 1.0, 0.0), [], 0).reason == "no goal set"
    navigator.set_goal(1.5, 1.0, None, 0)
    assert navigator.step((1.0, 1.0, 0.0), [], 10_000_000).status == "running"
    navigator.cancel()
    cmd = navigator.step((1.0, 1.0, 0.0), [], 20_000_000)
    assert (cmd.vx_mps, cmd.vy_mps, cmd.wz_radps) == (0.0, 0.0, 0.0)
    assert (cmd.status, cmd.reason) == ("failed", "cancelled")
    assert navigator.path == []


def test_bad_inputs_are_typed_errors() -> None:
    navigator = nav()
    with pytest.raises(NavigationError, match="goal must be finite"):
        navigator.set_goal(float("nan"), 1.0, None, 0)
    navigator.set_goal(1.5, 1.0, None, 100)
    with pytest.raises(NavigationError, match="t_ns went backwards"):
        navigator.step((1.0, 1.0, 0.0), [], 50)
    with pytest.raises(NavigationError, match="est_pose must be finite"):
        navigator.step((1.0, float("inf"), 0.0), [], 200)
    with pytest.raises(NavigationError, match="seeded generator"):
        Navigator(NavigatorConfig(), None)


def test_home_is_reachable_from_every_start_plate() -> None:
    field = load_field()
    home = field.position("home", "blue")
    for name in ("plate_1", "plate_2", "plate_3"):
        x, y = field.position(name, "blue")
        run = drive(nav(), (x, y, 0.0), (home[0], home[1], None))
        assert run.final.status == "arrived", name


def test_sharp_corners_are_taken_slowly_enough_to_stay_on_the_path() -> None:
    navigator = nav()
    navigator.set_goal(1.0, 1.0, None, 0)
    from llm_mars.navigation.trajectory import Polyline

    navigator._polyline = Polyline([(0.2, 0.2), (1.0, 0.2), (1.0, 1.0)])  # a right angle at (1.0, 0.2)
    at_corner = navigator._corner_speed_limit(0.8)
    assert at_corner == pytest.approx(math.sqrt(0.01 * 1.0) / math.sin(math.pi / 4))  # ~0.14 m/s
    assert navigator._corner_speed_limit(0.8 - 0.2) == pytest.approx(math.sqrt(at_corner ** 2 + 2 * 0.8 * 0.2))
    assert navigator._corner_speed_limit(0.0) == math.inf  # 0.8 m away: beyond the braking distance
    navigator._polyline = Polyline([(0.2, 0.2), (1.0, 0.2), (1.8, 0.25)])  # a 3.6 deg bend
    assert navigator._corner_speed_limit(0.8) == pytest.approx(0.8)  # no slowing worth the name


def test_around_a_support_the_robot_keeps_most_of_the_static_margin() -> None:
    run = drive(nav(), (0.5, 0.3, 0.0), (1.5, 0.3, None))
    assert run.final.status == "arrived"
    assert run.min_support_gap_m >= 0.015  # of the 3 cm margin, corners taken slowly


def test_arrives_slowed_down_without_running_past_the_goal() -> None:
    # home to support_north's access point (0.8, 2.83): a robot that "arrived" at speed coasted on
    # into the support beside it
    navigator = nav()
    run = drive(navigator, (0.225, 2.775, -1.57), (0.8, 2.83, None))
    assert run.final.status == "arrived"
    target_x = float(navigator._target[0])
    assert max(p[0] for p in run.poses) <= target_x + 0.005
    last = run.poses[-2:]
    assert math.hypot(last[1][0] - last[0][0], last[1][1] - last[0][1]) / 0.01 <= 0.05 + 1e-9
