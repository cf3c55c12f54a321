from __future__ import annotations

import numpy as np
import pytest

from llm_mars.field import load_field
from llm_mars.navigation.grid import OccupancyGrid
from llm_mars.navigation.rrt_star import RRTStarConfig, path_length, plan, shortcut


@pytest.fixture()
def grid() -> OccupancyGrid:
    return OccupancyGrid(load_field())


def test_free_straight_line_is_used_without_sampling(grid: OccupancyGrid) -> None:
    result = plan(grid, (0.5, 0.6), (1.5, 2.4), np.random.default_rng(0))
    assert result.straight and result.iterations == 0
    assert result.path == [(0.5, 0.6), (1.5, 2.4)]


def test_path_around_a_support_is_collision_free_and_near_shortest(grid: OccupancyGrid) -> None:
    start, goal = (0.5, 0.3), (1.5, 0.3)  # support_south stands between them, against the border
    result = plan(grid, start, goal, np.random.default_rng(1))
    assert result.found and not result.straight
    assert grid.path_free(result.path)
    # around the inflated support (top at y = 0.46): the shortest way is about 1.07 m
    assert 1.0 < result.cost_m < 1.25
    assert result.cost_m <= path_length(result.raw_path) + 1e-9


def test_path_goes_around_a_parked_robot(grid: OccupancyGrid) -> None:
    grid.set_robots([(1.0, 1.5, 0.15)])
    result = plan(grid, (1.0, 0.6), (1.0, 2.4), np.random.default_rng(2))
    assert result.found
    pts = np.asarray(result.path)
    dense = np.concatenate([np.linspace(a, b, 100) for a, b in zip(pts[:-1], pts[1:])])
    assert np.min(np.hypot(dense[:, 0] - 1.0, dense[:, 1] - 1.5)) >= 0.38 - 1e-6  # 0.15 + 0.15 + 0.08
    assert result.cost_m < 2.3  # straight would be 1.8; a tight detour is about 2.0


def test_same_seed_same_path_other_seed_other_tree(grid: OccupancyGrid) -> None:
    grid.set_robots([(1.0, 1.5, 0.15)])
    a = plan(grid, (1.0, 0.6), (1.0, 2.4), np.random.default_rng([7, 5]))
    b = plan(grid, (1.0, 0.6), (1.0, 2.4), np.random.default_rng([7, 5]))
    c = plan(grid, (1.0, 0.6), (1.0, 2.4), np.random.default_rng([8, 5]))
    assert a.path == b.path and a.iterations == b.iterations
    assert a.raw_path != c.raw_path


def test_goal_inside_a_robot_fails_at_once(grid: OccupancyGrid) -> None:
    grid.set_robots([(1.0, 1.6, 0.15)])
    result = plan(grid, (0.4, 0.5), (1.0, 1.5), np.random.default_rng(3))
    assert not result.found and result.iterations == 0


def test_enclosed_goal_fails_within_the_iteration_bound(grid: OccupancyGrid) -> None:
    # the goal is free (0.45 m from each robot) but the gaps between the robots are narrower than our disc
    grid.set_robots([(1.0, 1.05, 0.15), (1.0, 1.95, 0.15), (0.55, 1.5, 0.15), (1.45, 1.5, 0.15)])
    assert grid.point_free(1.0, 1.5)
    result = plan(grid, (0.4, 0.5), (1.0, 1.5), np.random.default_rng(3), RRTStarConfig(max_iterations=300))
    assert not result.found and result.path == [] and result.iterations == 300


def test_start_inside_inflation_may_leave(grid: OccupancyGrid) -> None:
    grid.set_robots([(1.0, 1.5, 0.15)])
    start = (1.0, 1.5 - 0.34)  # pushed 4 cm into the other robot's inflated circle
    result = plan(grid, start, (1.0, 2.4), np.random.default_rng(4))
    assert result.found and result.path[0] == start


def test_shortcut_removes_zigzag_without_cutting_obstacles(grid: OccupancyGrid) -> None:
    zigzag = [(0.4, 0.6), (0.6, 0.9), (0.5, 1.1), (0.7, 1.3), (0.6, 1.6)]
    assert shortcut(grid, zigzag) == [(0.4, 0.6), (0.6, 1.6)]
    around = [(0.6, 0.2), (0.8, 0.5), (1.2, 0.5), (1.4, 0.2)]
    assert shortcut(grid, around) == around  # every skip would cut through support_south
