"""The filter's step functions: beacon extraction, likelihood, resampling, motion."""
from __future__ import annotations

import math

import numpy as np
import pytest
from filterpy.monte_carlo import systematic_resample as filterpy_systematic_resample

from llm_mars.localization import particle_filter as pf
from llm_mars.localization.odom_history import OdometryHistory, compose

CFG = pf.ParticleFilterConfig()


def _scan_of_beacons(pose, beacons, n=360, radius=0.05):
    """Exact (noise-free) ranges and intensities of a static scan from ``pose``."""
    x, y, yaw = pose
    angles = yaw + 2 * math.pi * np.arange(n) / n
    ranges = np.zeros(n)
    inten = np.full(n, 20.0)
    for bx, by in beacons:
        wx, wy = bx - x, by - y
        tca = wx * np.cos(angles) + wy * np.sin(angles)
        d2 = wx * wx + wy * wy - tca * tca
        hit = (d2 <= radius * radius) & (tca > 0)
        t = tca - np.sqrt(np.maximum(radius * radius - d2, 0.0))
        closer = hit & ((ranges == 0) | (t < ranges))
        ranges[closer] = t[closer]
        inten[closer] = 230.0
    return ranges, inten


def _observe(pose, beacons, n=360):
    ranges, inten = _scan_of_beacons(pose, beacons, n)
    idx = pf.select_beacon_beams(ranges, inten, CFG)
    step = 2 * math.pi / n
    return pf.cluster_beacon_beams(idx, ranges[idx], idx * step, n, step, CFG)


def test_beacon_clusters_give_centre_range_and_bearing():
    beacons = [(-0.094, 0.05), (-0.094, 2.95), (2.094, 1.5)]
    pose = (0.7, 1.1, 0.4)
    obs = _observe(pose, beacons)
    assert obs.range_m.size == 3
    for bx, by in beacons:
        r = math.hypot(bx - pose[0], by - pose[1])
        b = pf.wrap_angle(math.atan2(by - pose[1], bx - pose[0]) - pose[2])
        k = int(np.argmin(np.abs(obs.range_m - r)))
        assert abs(obs.range_m[k] - r) < 0.004  # surface return + radius correction
        assert abs(pf.wrap_angle(obs.bearing_rad[k] - b)) < math.radians(0.6)  # within ~half a beam


def test_beacon_straddling_beam_zero_is_one_observation():
    # A beacon dead ahead (bearing 0) hits beams 359, 0, 1: one cluster, not two.
    obs = _observe((0.5, 1.5, math.pi), [(-0.094, 1.5)])
    assert obs.range_m.size == 1
    assert abs(obs.range_m[0] - 0.594) < 0.004
    assert abs(obs.bearing_rad[0]) < math.radians(0.6)


def test_a_lost_beam_inside_a_beacon_does_not_split_it():
    ranges, inten = _scan_of_beacons((0.3, 0.6, 0.0), [(-0.094, 0.05)])
    bright = np.flatnonzero(inten > 200)
    assert bright.size >= 3
    ranges[bright[1]] = 0.0  # dropout
    idx = pf.select_beacon_beams(ranges, inten, CFG)
    step = 2 * math.pi / 360
    obs = pf.cluster_beacon_beams(idx, ranges[idx], idx * step, 360, step, CFG)
    assert obs.range_m.size == 1


def test_wide_reflective_surface_is_not_a_beacon():
    n = 360
    ranges = np.zeros(n)
    inten = np.zeros(n)
    ranges[100:130] = 1.0  # 30 bright beams at 1 m: a 0.1 m beacon spans ~6
    inten[100:130] = 240.0
    idx = pf.select_beacon_beams(ranges, inten, CFG)
    step = 2 * math.pi / n
    assert pf.cluster_beacon_beams(idx, ranges[idx], idx * step, n, step, CFG).range_m.size == 0


def test_scan_with_mismatched_intensities_is_rejected():
    with pytest.raises(ValueError, match="intensities"):
        pf.select_beacon_beams(np.ones(360), np.ones(359), CFG)


def test_beacon_likelihood_peaks_at_the_true_pose():
    beacons = np.array([(-0.094, 0.05), (-0.094, 2.95), (2.094, 1.5)])
    truth = (1.2, 0.9, -0.7)
    obs = _observe(truth, beacons.tolist())
    offsets = np.array([(0, 0, 0), (0.03, 0, 0), (0, -0.03, 0), (0, 0, 0.03), (0.1, 0.1, 0.0)])
    particles = np.asarray(truth) + offsets
    ll = pf.beacon_log_likelihood(particles, obs.range_m, obs.bearing_rad, beacons, CFG)
    assert int(np.argmax(ll)) == 0
    assert np.all(ll[1:] < ll[0] - 0.5)


def test_unknown_reflector_costs_every_particle_the_same():
    beacons = np.array([(-0.094, 0.05), (-0.094, 2.95), (2.094, 1.5)])
    particles = np.array([(1.0, 1.0, 0.0), (1.02, 1.0, 0.01)])
    # An observation 5 m away in no beacon's direction: at the outlier floor for both.
    ll = pf.beacon_log_likelihood(particles, np.array([5.0]), np.array([2.0]), beacons, CFG)
    assert ll[0] == ll[1] == pytest.approx(-0.5 * CFG.beacon_outlier_sigmas**2)


def test_gate_drops_only_sightings_far_from_known_beacons():
    beacons = np.array([(-0.094, 0.05), (2.094, 1.5)])
    obs = _observe((1.0, 1.0, 0.3), [(-0.094, 0.05), (2.094, 1.5), (2.094, 0.05)])
    assert obs.range_m.size == 3
    kept = pf.gate_observations(np.array([1.0, 1.0, 0.3]), obs, beacons, CFG)
    assert kept.range_m.size == 2


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_systematic_resample_matches_filterpy(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    w = rng.random(500) ** 4
    w /= w.sum()
    offset = float(np.random.default_rng([seed, 1]).random())
    ours = pf.systematic_resample(w, np.random.default_rng([seed, 1]))
    # filterpy draws its one offset from numpy's global RNG: hand it the same offset.
    import filterpy.monte_carlo.resampling as resampling

    monkeypatch.setattr(resampling, "random", lambda: offset)
    theirs = filterpy_systematic_resample(w)
    np.testing.assert_array_equal(ours, theirs)


def test_motion_model_moves_particles_in_their_own_heading():
    particles = np.array([(0.0, 0.0, 0.0), (0.0, 0.0, math.pi / 2)])
    cfg = pf.ParticleFilterConfig(
        odom_trans_sigma_per_m=0, odom_yaw_sigma_per_m=0, odom_yaw_sigma_per_rad=0, odom_floor_sigma_m=0,
        odom_floor_sigma_rad=0,
    )
    moved = pf.motion_model(particles, 0.1, 0.0, 0.0, cfg, np.random.default_rng(0))
    np.testing.assert_allclose(moved, [(0.1, 0.0, 0.0), (0.0, 0.1, math.pi / 2)], atol=1e-12)


def test_motion_noise_grows_with_distance():
    particles = np.zeros((2000, 3))
    rng = np.random.default_rng(0)
    cfg = pf.ParticleFilterConfig(odom_slip_fraction=0.0)
    still = pf.motion_model(particles, 0.0, 0.0, 0.0, cfg, rng)
    moving = pf.motion_model(particles, 0.02, 0.0, 0.0, cfg, rng)
    assert moving[:, 0].std() > 2 * still[:, 0].std()
    assert abs(moving[:, 0].mean() - 0.02) < 1e-4


def test_slip_mixture_keeps_a_few_particles_behind_the_reported_motion():
    """A slip fraction f of the particles moves a uniform part of the increment; the rest all of it."""
    particles = np.zeros((20000, 3))
    cfg = pf.ParticleFilterConfig(odom_slip_fraction=0.05)
    moved = pf.motion_model(particles, 0.02, 0.0, 0.01, cfg, np.random.default_rng(1))
    behind = moved[:, 0] < 0.02 - 5 * (cfg.odom_trans_sigma_per_m * 0.02 + cfg.odom_floor_sigma_m)
    assert 0.035 < behind.mean() < 0.055  # ~f, less the slips of nearly the whole increment
    # Those behind spread over the whole way back to no motion at all.
    assert moved[behind, 0].min() < 0.002 and moved[behind, 0].max() > 0.013
    assert abs(moved[~behind, 0].mean() - 0.02) < 2e-4
    # At rest there is nothing to slip, and the draw is not made.
    a = pf.motion_model(particles, 0.0, 0.0, 0.0, cfg, np.random.default_rng(2))
    b = pf.motion_model(particles, 0.0, 0.0, 0.0, pf.ParticleFilterConfig(odom_slip_fraction=0.0),
                        np.random.default_rng(2))
    np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match="odom_slip_fraction"):
        pf.ParticleFilterConfig(odom_slip_fraction=1.0)


def test_estimate_averages_yaw_across_the_seam():
    particles = np.array([(0.0, 0.0, math.pi - 0.01), (0.0, 0.0, -math.pi + 0.01)])
    mean, cov = pf.estimate(particles, np.array([0.5, 0.5]))
    assert abs(abs(mean[2]) - math.pi) < 1e-9
    assert cov[2, 2] == pytest.approx(1e-4, rel=1e-6)


def test_odometry_history_walks_back_and_extrapolates():
    h = OdometryHistory(horizon_ns=500_000_000)
    # Four 25 ms increments of 1 cm forward while turning 0.01 rad each.
    t = 0
    for _ in range(4):
        h.append(t, t + 25_000_000, (0.01, 0.0, 0.01))
        t += 25_000_000
    now = h.pose_at(t)
    assert now == (0.0, 0.0, 0.0)
    then = h.pose_at(t - 50_000_000)  # two increments back
    # Going forward from ``then`` by two increments must land at the present origin.
    back = compose(compose(then, (0.01, 0.0, 0.01)), (0.01, 0.0, 0.01))
    np.testing.assert_allclose(back, (0.0, 0.0, 0.0), atol=1e-12)
    many = h.poses_at(np.array([t - 50_000_000, t + 12_500_000, -1_000_000_000], dtype=np.int64))
    np.testing.assert_allclose(many[0], then, atol=1e-12)
    np.testing.assert_allclose(many[1], (0.005, 0.0, 0.005), atol=1e-12)
    assert np.isnan(many[2]).all()  # older than the memory


def test_beacon_half_hidden_behind_a_robot_is_dropped():
    # At 0.8 m a 0.1 m beacon spans ~7 beams; only its 2 edge beams are visible here.
    pose = (0.5, 0.7, 0.0)
    beacon = (-0.094, 0.05)
    ranges, inten = _scan_of_beacons(pose, [beacon])
    bright = np.flatnonzero(inten > 200)
    assert bright.size >= 6
    hidden = bright[:-2]
    ranges[hidden], inten[hidden] = 0.5, 30.0  # a dull robot in front
    idx = pf.select_beacon_beams(ranges, inten, CFG)
    step = 2 * math.pi / 360
    assert pf.cluster_beacon_beams(idx, ranges[idx], idx * step, 360, step, CFG).range_m.size == 0


def test_odometry_history_outgrows_its_arrays_without_losing_an_increment():
    """A small first capacity makes the memory move its live increments to the front and grow:
    it must answer exactly as one that never had to."""
    rng = np.random.default_rng(4)
    small, big = OdometryHistory(500_000_000, capacity=4), OdometryHistory(500_000_000, capacity=1024)
    t = 0
    for _ in range(300):
        dt = int(rng.integers(20_000_000, 30_000_000))
        delta = tuple(float(v) for v in rng.normal(0.0, 0.01, 3))
        small.append(t, t + dt, delta)
        big.append(t, t + dt, delta)
        t += dt
    assert len(small) == len(big) <= 21  # 0.5 s of 20-30 ms increments
    asked = t - rng.integers(-20_000_000, 700_000_000, size=50)
    np.testing.assert_array_equal(small.poses_at(asked), big.poses_at(asked))
    assert small.pose_at(t - 600_000_000) is None and small.t_last_ns == t


def test_beacon_likelihood_is_the_association_formula():
    """The compiled likelihood against the formula written out over (observation, beacon, particle)."""
    rng = np.random.default_rng(5)
    beacons = np.array([(-0.094, 0.05), (-0.094, 1.95), (2.094, 1.0)])
    truth = np.array([1.0, 1.2, 0.4])
    particles = np.vstack([truth + rng.normal(0.0, 0.03, (300, 3)),
                           np.column_stack([rng.uniform(0, 2, 200), rng.uniform(0, 3, 200),
                                            rng.uniform(-math.pi, math.pi, 200)])])
    d = beacons[[0, 2]] - truth[:2]
    r = np.hypot(d[:, 0], d[:, 1]) + np.array([0.01, -0.02])
    b = np.arctan2(d[:, 1], d[:, 0]) - truth[2] + np.array([-0.01, 0.005])
    got = pf.beacon_log_likelihood(particles, r, b, beacons, CFG)
    dx = beacons[:, 0:1] - particles[:, 0]  # (B, N)
    dy = beacons[:, 1:2] - particles[:, 1]
    er = (r[:, None, None] - np.hypot(dx, dy)) / (CFG.beacon_range_sigma_m + CFG.beacon_range_sigma_per_m * r)[:, None, None]
    eb = pf.wrap_angle(b[:, None, None] - (np.arctan2(dy, dx) - particles[:, 2])) / CFG.beacon_bearing_sigma_rad
    want = -0.5 * np.minimum((er * er + eb * eb).min(axis=1), CFG.beacon_outlier_sigmas**2).sum(axis=0)
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)
    assert got[:300].mean() > got[300:].mean() + 5  # near the truth is far likelier


def test_motion_over_several_readings_spreads_in_proportion():
    """An increment of n readings: n times the average reading's sigma, times the gain."""
    particles = np.zeros((40000, 3))
    cfg = pf.ParticleFilterConfig(odom_slip_fraction=0.0)
    one = pf.motion_model(particles, 0.02, 0.0, 0.0, cfg, np.random.default_rng(6))
    four = pf.motion_model(particles, 0.08, 0.0, 0.0, cfg, np.random.default_rng(6), readings=4, noise_gain=2.0)
    sigma_one = cfg.odom_trans_sigma_per_m * 0.02 + cfg.odom_floor_sigma_m
    assert one[:, 1].std() == pytest.approx(sigma_one, rel=0.02)
    assert four[:, 1].std() == pytest.approx(8 * sigma_one, rel=0.02)
    assert four[:, 0].mean() == pytest.approx(0.08, abs=1e-4)
    with pytest.raises(ValueError, match="readings must be >= 1"):
        pf.motion_model(particles, 0.0, 0.0, 0.0, cfg, np.random.default_rng(0), readings=0)
