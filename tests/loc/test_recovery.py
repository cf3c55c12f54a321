"""Recovery from divergence: a kidnapped robot, a burst of wheel slip, a stray camera pose."""
from __future__ import annotations

import math

import numpy as np
import pytest

from llm_mars.consumers import fold
from llm_mars.localization import particle_filter as pf
from llm_mars.localization import recovery as rc
from llm_mars.localization.consumer import LocalizationConfig, LocalizationConsumer
from llm_mars.synthetic.sensors import SyntheticConfig, generate
from llm_mars.msgs.foxglove import PoseEstimated
from llm_mars.msgs.perception import CameraDetections
from llm_mars.record import Record

ROBOTS = ("black_samurai", "orange_shogun")
# What the filter was before recovery: no slip hypotheses, no re-seeding.
NO_RECOVERY = LocalizationConfig(
    filter=pf.ParticleFilterConfig(odom_slip_fraction=0.0), recovery=rc.RecoveryConfig(enabled=False)
)


def _errors(syn, out, robot):
    est = np.asarray([(e.stamp_ns(), *e.xy_yaw()) for e, r in out if r == robot and isinstance(e, PoseEstimated)])
    tr = syn.truth[robot]
    k = np.searchsorted(tr[:, 0], est[:, 0])
    pos = np.hypot(est[:, 1] - tr[k, 1], est[:, 2] - tr[k, 2])
    yaw = np.degrees(np.abs(pf.wrap_angle(est[:, 3] - tr[k, 3])))
    return est[:, 0] / 1e9, pos, yaw


@pytest.fixture(scope="module")
def kidnapped():
    """At 3 s both robots are moved 0.5 m across the table (and turned 0.3 rad) without their wheels noticing."""
    return generate(SyntheticConfig(duration_s=7.0, seed=3, robots=ROBOTS, kidnap_at_s=3.0,
                                    kidnap_offset=(0.5, 0.0, 0.3)))


def test_kidnapped_robot_is_found_again_within_a_second(kidnapped):
    out = fold(LocalizationConsumer(), kidnapped.run, kidnapped.records)
    for robot in ROBOTS:
        t, pos, yaw = _errors(kidnapped, out, robot)
        assert pos[(t > 3.0) & (t < 3.1)].min() > 0.45, robot  # it really was lost
        assert pos[t < 3.0].max() < 0.02, robot
        after = t >= 4.0
        assert pos[after].max() < 0.02, robot
        assert yaw[after].max() < 2.0, robot
        assert math.sqrt(np.mean(pos[after] ** 2)) < 0.01, robot


def test_without_recovery_the_kidnapped_robot_stays_lost(kidnapped):
    out = fold(LocalizationConsumer(NO_RECOVERY), kidnapped.run, kidnapped.records)
    for robot in ROBOTS:
        t, pos, _ = _errors(kidnapped, out, robot)
        assert pos[t >= 6.0].min() > 0.3, robot


def test_recovery_is_bit_identical_on_replay(kidnapped):
    a = fold(LocalizationConsumer(), kidnapped.run, kidnapped.records)
    b = fold(LocalizationConsumer(), kidnapped.run, kidnapped.records)
    assert [(e.model_dump_json(), r) for e, r in a] == [(e.model_dump_json(), r) for e, r in b]


def test_burst_of_slipping_odometry_is_recovered():
    """For 1.5 s every reading reports twice the motion (wheels spinning against an opponent)."""
    syn = generate(SyntheticConfig(duration_s=6.5, seed=3, robots=ROBOTS, slip_burst_s=(2.5, 4.0),
                                   slip_burst_gain=1.0))
    fixed = fold(LocalizationConsumer(), syn.run, syn.records)
    lost = fold(LocalizationConsumer(NO_RECOVERY), syn.run, syn.records)
    for robot in ROBOTS:
        t, pos, yaw = _errors(syn, fixed, robot)
        after = t >= 5.0
        assert pos[after].max() < 0.02, robot
        assert yaw[after].max() < 2.0, robot
        t, pos_lost, _ = _errors(syn, lost, robot)
        assert np.median(pos_lost[t >= 5.0]) > 0.1, robot  # the same data breaks the filter without recovery


def test_one_stray_camera_pose_does_not_move_the_estimate():
    """A single marker pose 0.5 m off (a misread marker) must not re-seed the set around itself."""
    syn = generate(SyntheticConfig(duration_s=4.0, seed=5, robots=("black_samurai",)))
    records: list[Record] = []
    moved = False
    for rec in syn.records:
        ev = rec.event
        if not moved and isinstance(ev, CameraDetections) and ev.frame_t_ns >= 2_000_000_000 and ev.markers:
            bad = [m.model_copy(update={"x_m": m.x_m + 0.5}) for m in ev.markers]
            rec = Record(rec.topic, rec.log_time_ns, ev.model_copy(update={"markers": bad}))
            moved = True
        records.append(rec)
    assert moved
    out = fold(LocalizationConsumer(), syn.run, records)
    t, pos, _ = _errors(syn, out, "black_samurai")
    assert pos[t >= 1.0].max() < 0.02


def test_likelihood_averages_see_a_drop_and_start_without_alarm():
    cfg = rc.RecoveryConfig()
    avg = rc.LikelihoodAverages()
    avg.update(0.6, cfg)
    assert avg.w_slow == avg.w_fast == 0.6 and avg.deficit() == 0.0
    for _ in range(50):
        avg.update(0.6, cfg)
    for _ in range(5):
        avg.update(0.01, cfg)  # the set stops explaining the observations
    assert avg.deficit() > 0.7
    assert rc.injection_fraction([avg], False, cfg) == cfg.max_fraction
    healthy = rc.LikelihoodAverages(w_slow=0.6, w_fast=0.55)  # 8 % worse: noise, not divergence
    assert rc.injection_fraction([healthy], False, cfg) == 0.0
    assert rc.injection_fraction([healthy], True, cfg) == cfg.gate_fraction


def test_average_likelihood_is_per_observation():
    w = np.full(4, 0.25)
    ll = np.array([-2.0, -2.0, -2.0, -2.0])
    assert rc.average_likelihood(w, ll, 1) == pytest.approx(math.exp(-2.0))
    assert rc.average_likelihood(w, 2.0 * ll, 2) == pytest.approx(math.exp(-2.0))  # two sightings, same fit


def test_inject_replaces_the_lowest_weights_around_the_pose():
    cfg = rc.RecoveryConfig()
    particles = np.zeros((10, 3))
    weights = np.arange(1.0, 11.0)
    weights /= weights.sum()
    k = rc.inject(particles, weights, (1.0, 2.0, 0.5), 0.3, cfg, np.random.default_rng(0))
    assert k == 3
    np.testing.assert_array_equal(particles[3:], 0.0)  # the best seven are kept
    assert np.all(np.abs(particles[:3, 0] - 1.0) < 5 * cfg.inject_sigma_xy_m)
    assert np.all(np.abs(particles[:3, 2] - 0.5) < 5 * cfg.inject_sigma_yaw_rad)
    assert weights.sum() == pytest.approx(1.0)
    assert weights[0] == pytest.approx(weights[1]) and weights[0] < weights[9]


def test_camera_gate_distance():
    cfg = pf.ParticleFilterConfig()
    mean = np.array([1.0, 1.0, 0.0])
    cov = np.diag([1e-6, 1e-6, 1e-6])
    near = rc.camera_innovation_chi2(mean, cov, (1.005, 1.0, 0.0), cfg)
    far = rc.camera_innovation_chi2(mean, cov, (1.2, 1.0, 0.0), cfg)
    assert near < 1.0 < rc.RecoveryConfig().gate_chi2 < far
    # Yaw wraps: a heading of pi and -pi are the same.
    wrapped = rc.camera_innovation_chi2(np.array([1.0, 1.0, math.pi - 0.01]), cov, (1.0, 1.0, -math.pi + 0.01), cfg)
    assert wrapped < 1.0


@pytest.mark.parametrize("kwargs, match", [
    ({"alpha_slow": 0.5, "alpha_fast": 0.3}, "alpha_slow"),
    ({"alpha_fast": 0.0}, "alpha_fast"),
    ({"max_fraction": 1.5}, "max_fraction"),
    ({"gate_after": 0}, "gate_after"),
])
def test_recovery_config_rejects_bad_values(kwargs, match):
    with pytest.raises(ValueError, match=match):
        rc.RecoveryConfig(**kwargs)
