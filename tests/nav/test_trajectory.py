from __future__ import annotations

import numpy as np
import pytest

from llm_mars.navigation.trajectory import (
    MinJerkProfile,
    Polyline,
    TrajectoryConfig,
    TrajectoryError,
    min_jerk_profile,
    rest_to_rest_duration,
)

CFG = TrajectoryConfig(max_speed_mps=0.8, max_accel_mps2=1.5)


def _peaks(p: MinJerkProfile) -> tuple[float, float]:
    ts = np.linspace(0, p.duration_s, 2001)
    return max(abs(p.v(t)) for t in ts), max(abs(p.a(t)) for t in ts)


def test_min_jerk_position_follows_the_quintic() -> None:
    p = MinJerkProfile(length_m=2.0, duration_s=4.0)
    for tau in (0.0, 0.25, 0.5, 0.8, 1.0):
        assert p.s(4.0 * tau) == pytest.approx(2.0 * (10 * tau**3 - 15 * tau**4 + 6 * tau**5))
    assert p.v(0.0) == 0.0 and p.v(4.0) == pytest.approx(0.0)
    assert p.a(0.0) == 0.0 and p.a(4.0) == pytest.approx(0.0, abs=1e-12)
    assert p.v(2.0) == pytest.approx(1.875 * 2.0 / 4.0)  # peak speed at mid-time


def test_long_path_is_speed_bound_short_path_accel_bound() -> None:
    long_p = min_jerk_profile(3.0, CFG)
    v, a = _peaks(long_p)
    assert long_p.duration_s == pytest.approx(1.875 * 3.0 / 0.8)
    assert v == pytest.approx(0.8, rel=1e-3) and a < 1.5
    short = min_jerk_profile(0.1, CFG)
    v, a = _peaks(short)
    assert short.duration_s == pytest.approx(np.sqrt(10 / np.sqrt(3) * 0.1 / 1.5))
    assert a == pytest.approx(1.5, rel=1e-3) and v < 0.8


def test_moving_start_keeps_its_speed_within_limits() -> None:
    p = min_jerk_profile(1.5, CFG, v0_mps=0.6)
    assert p.v0_mps == 0.6 and p.v(0.0) == pytest.approx(0.6)
    assert p.s(p.duration_s) == pytest.approx(1.5)
    v, a = _peaks(p)
    assert v <= 0.8 + 1e-6 and a <= 1.5 + 1e-6
    assert p.duration_s < rest_to_rest_duration(1.5, CFG)  # no braking to rest first
    ts = np.linspace(0, p.duration_s, 500)
    assert min(p.v(t) for t in ts) >= -1e-9  # never backs up


def test_polyline_lookups() -> None:
    line = Polyline([(0.0, 0.0), (1.0, 0.0), (1.0, 2.0)])
    assert line.length_m == pytest.approx(3.0)
    assert line.point_at(1.5).tolist() == pytest.approx([1.0, 0.5])
    assert line.tangent_at(0.5).tolist() == pytest.approx([1.0, 0.0])
    assert line.tangent_at(2.0).tolist() == pytest.approx([0.0, 1.0])
    assert line.project(np.array([1.3, 1.0])) == pytest.approx(2.0)
    assert line.sub_path(0.5, 2.0) == [(0.5, 0.0), (1.0, 0.0), (1.0, 1.0)]
    assert line.point_at(9.0).tolist() == [1.0, 2.0]


def test_bad_paths_are_typed_errors() -> None:
    with pytest.raises(TrajectoryError, match="at least one finite point"):
        Polyline([])
    with pytest.raises(TrajectoryError, match="finite and >= 0"):
        min_jerk_profile(float("nan"), CFG)
