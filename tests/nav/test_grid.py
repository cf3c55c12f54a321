from __future__ import annotations

import numpy as np
import pytest

from llm_mars.field import load_field
from llm_mars.navigation.grid import GridConfig, GridError, OccupancyGrid


@pytest.fixture(scope="module")
def grid() -> OccupancyGrid:
    return OccupancyGrid(load_field(), GridConfig())


def test_grid_is_1cm_over_the_2_by_3_m_table(grid: OccupancyGrid) -> None:
    assert (grid.nx, grid.ny) == (200, 300)
    assert grid.static_occupied.shape == (200, 300)


def test_borders_are_inflated_by_radius_plus_margin(grid: OccupancyGrid) -> None:
    # inflation 0.18 m: the cell centred at 0.175 is occupied, the one at 0.185 free
    assert grid.occupant(0.175, 1.0) == "border"
    assert grid.occupant(0.185, 1.0) is None
    assert grid.occupant(0.5, 2.825) == "border"
    assert grid.occupant(0.5, 2.815) is None
    assert grid.occupant(-0.1, 1.0) == "the outside of the field"


def test_supports_are_named_and_inflated(grid: OccupancyGrid) -> None:
    # support_south spans x 0.985..1.015, y 0..0.3; inflated it reaches y 0.48 and x 0.805
    assert grid.occupant(1.0, 0.475) == "support_south"
    assert grid.occupant(1.0, 0.485) is None
    assert grid.occupant(0.81, 0.2) == "support_south"
    assert grid.occupant(1.0, 2.6) == "support_north"
    assert grid.occupant(1.9, 1.5) == "support_green"


def test_every_named_place_is_a_usable_goal(grid: OccupancyGrid) -> None:
    grid.set_robots([])
    field = load_field()
    for team in ("blue", "green"):
        for name in field.relative_place_names():
            assert grid.goal_blocker(*field.position(name, team)) is None, (team, name)


def test_goal_touching_a_border_is_usable_but_not_one_cutting_into_it(grid: OccupancyGrid) -> None:
    grid.set_robots([])
    # support_south's access point (0.8, 0.15) puts the robot's edge on the y = 0 border
    assert grid.occupant(0.8, 0.15) == "border"
    assert grid.goal_blocker(0.8, 0.15) is None
    assert grid.goal_blocker(0.8, 0.12) == "border"
    assert grid.goal_blocker(0.9, 0.2) == "support_south"
    assert grid.segment_free((0.6, 0.6), (0.8, 0.15), escape_end=True)
    assert not grid.segment_free((0.6, 0.6), (0.8, 0.15))


def test_robots_are_inflated_circles_replaced_each_step(grid: OccupancyGrid) -> None:
    grid.set_robots([(1.0, 1.5, 0.15)])
    # inflated radius 0.15 + 0.15 + 0.08 = 0.38
    assert grid.occupant(1.0, 1.5 + 0.37) == "robot at (1.00, 1.50)"
    assert grid.occupant(1.0, 1.5 + 0.39) is None
    occ = grid.occupancy()
    assert occ[100, 150] and occ[100, 150 + 37] and not occ[100, 150 + 39]
    grid.set_robots([])
    assert grid.occupant(1.0, 1.5) is None
    assert not grid.occupancy()[100, 150]


def test_segment_through_a_support_is_blocked_beside_it_free(grid: OccupancyGrid) -> None:
    grid.set_robots([])
    assert not grid.segment_free((0.6, 0.3), (1.4, 0.3))
    assert grid.segment_free((0.6, 0.6), (1.4, 0.6))
    ok = grid.segments_free(np.array([[0.6, 0.3], [0.6, 0.6]]), np.array([[1.4, 0.3], [1.4, 0.6]]))
    assert ok.tolist() == [False, True]


def test_thin_obstacle_is_not_skipped_by_long_segments(grid: OccupancyGrid) -> None:
    # a 3 m segment across the 0.35 m wide inflated support_blue zone, sampled at <= 1 cm
    grid.set_robots([(1.0, 1.5, 0.01)])  # a small robot: inflated radius 0.24 m
    assert not grid.segment_free((0.5, 0.3), (1.5, 2.7))


def test_escape_lets_a_robot_inside_inflation_move_away_but_not_closer(grid: OccupancyGrid) -> None:
    grid.set_robots([(1.0, 1.5, 0.15)])
    inside = (1.0, 1.5 + 0.35)  # 3 cm inside the robot's inflated circle
    assert not grid.segment_free(inside, (1.0, 2.3))
    assert grid.segment_free(inside, (1.0, 2.3), escape=True)
    assert not grid.segment_free(inside, (1.0, 1.5 + 0.32), escape=True)
    grid.set_robots([])
    near_border = (0.12, 1.0)
    assert grid.segment_free(near_border, (0.6, 1.0), escape=True)
    assert not grid.segment_free(near_border, (0.05, 1.0), escape=True)


def test_bad_robot_input_is_a_typed_error(grid: OccupancyGrid) -> None:
    with pytest.raises(GridError, match="radius_m >= 0"):
        grid.set_robots([(1.0, 1.0, -0.1)])


def test_the_compiled_segment_check_answers_as_the_numpy_reference():
    """kernels.segments_free against OccupancyGrid._segments_free_numpy: random moves on and off the
    table, short and long, through robots, with and without escape and the static part."""
    grid = OccupancyGrid(load_field())
    rng = np.random.default_rng(5)
    checked = blocked = 0
    for trial in range(300):
        grid.set_robots([(float(rng.uniform(0, 2)), float(rng.uniform(0, 3)), 0.15)
                         for _ in range(int(rng.integers(0, 4)))])
        k = int(rng.integers(1, 8))
        starts = np.column_stack([rng.uniform(-0.1, 2.1, k), rng.uniform(-0.1, 3.1, k)])
        if trial % 2:
            ends = starts + rng.normal(0.0, 0.3, (k, 2))
        else:
            ends = np.column_stack([rng.uniform(0.0, 2.0, k), rng.uniform(0.0, 3.0, k)])
        for escape in (False, True):
            for static in (False, True):
                got = grid.segments_free(starts, ends, escape=escape, static=static)
                want = grid._segments_free_numpy(starts, ends, escape=escape, static=static)
                assert got.tolist() == want.tolist()
                checked += k
                blocked += int((~want).sum())
    assert 0.2 * checked < blocked < 0.9 * checked  # both answers are well represented


def test_the_compiled_sample_fractions_are_numpys_linspace_over_the_longest_move():
    from llm_mars.navigation import kernels

    grid = OccupancyGrid(load_field())
    rng = np.random.default_rng(9)
    for k in (1, 2, 5):
        for _ in range(200):
            starts = rng.uniform(0.0, 3.0, (k, 2))
            ends = starts + rng.normal(0.0, 0.4, (k, 2)) * rng.choice([0.0, 1.0], (k, 2))  # axis-aligned too
            got = kernels.sample_fractions(starts, ends, grid.config.resolution_m)
            want = grid._sample_fractions(starts, ends)
            assert got.tobytes() == want.tobytes()
    # Moves of whole numbers of cells, where a last bit would change the count.
    for cells in (1, 7, 50, 123):
        a, b = np.array([[0.5, 0.5]]), np.array([[0.5 + cells * 0.01, 0.5]])
        assert kernels.sample_fractions(a, b, 0.01).tobytes() == grid._sample_fractions(a, b).tobytes()
