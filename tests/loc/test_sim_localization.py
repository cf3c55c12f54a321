"""The filter on the simulator's own sensors (a short demo match, patrol opponents)."""
from __future__ import annotations

import dataclasses

import pytest

sim_demo = pytest.importorskip("llm_mars.sim.demo")

from llm_mars.bench.loc import accuracy, errors  # noqa: E402
from llm_mars.localization.consumer import LocalizationConfig  # noqa: E402
from llm_mars.record import ListSink  # noqa: E402
from llm_mars.sim.config import SimConfig  # noqa: E402


def test_filter_tracks_both_robots_in_a_simulated_match():
    cfg = SimConfig(seed=4, opponents="patrol", match_duration_s=8.0,
                    camera=dataclasses.replace(SimConfig().camera, enabled=False))
    sink = ListSink()
    sim_demo.run_demo_match(4, "patrol", sink, cfg)
    run, records = sink.records[0].event, sink.records[1:]
    tracked = accuracy(run, records, LocalizationConfig(use_camera=False))
    dead = accuracy(run, records, LocalizationConfig(use_camera=False, use_beacons=False))
    for robot in ("black_samurai", "orange_shogun"):
        assert tracked[robot]["estimates"] == 320
        assert tracked[robot]["pos_rmse_m"] < 0.01, tracked
        assert tracked[robot]["pos_max_m"] < 0.02, tracked
        assert tracked[robot]["yaw_rmse_deg"] < 1.0, tracked
    # Over 8 s dead reckoning already drifts; the filter must not.
    assert max(t["pos_max_m"] for t in tracked.values()) < max(d["pos_max_m"] for d in dead.values())


def test_robot_moved_by_hand_in_the_simulator_is_found_again():
    """The real simulator and perception: orange_shogun and black_samurai push against each other
    (contact slip), then orange_shogun is lifted 0.4 m aside (``place_robot``: its wheels do not
    notice). The camera frames go through the perception consumer, 100 ms late, as in a match."""
    from llm_mars.consumers import fold
    from llm_mars.localization import particle_filter as pf
    from llm_mars.localization import recovery as rc
    from llm_mars.localization.consumer import LocalizationConsumer
    from llm_mars.msgs.foxglove import PoseEstimated
    from llm_mars.msgs.run import RunStarted
    from llm_mars.msgs.world import CollisionDetected
    from llm_mars.perception.detect import PerceptionConsumer
    from llm_mars.record import make_record
    from llm_mars.sim.simulation import Simulation

    sink = ListSink()
    sim = Simulation(SimConfig(seed=7, opponents="none", match_duration_s=6.0), sink)
    sim.set_velocity("orange_shogun", 0.0, 0.4, 0.0)  # sideways toward black_samurai
    sim.set_velocity("black_samurai", 0.5, 0.0, 0.0)  # forward (-y) toward orange_shogun
    sim.run_until(3_500_000_000)
    x, y, yaw = sim.truth_pose("orange_shogun")
    sim.place_robot("orange_shogun", x + 0.4, y, yaw)
    sim.set_velocity("black_samurai", 0.0, 0.0, 0.0)
    sim.set_velocity("orange_shogun", 0.0, -0.3, 0.0)
    sim.run_until(6_000_000_000)
    records = sink.records
    assert any(isinstance(r.event, CollisionDetected) and r.event.other == "black_samurai" for r in records)
    run = RunStarted(t_ns=0, run_id="kidnap-7", seed=7, team="blue", opponents="none", config={},
                     package_version="test")
    detections = [make_record(e) for e, _ in fold(PerceptionConsumer(), run, records)]
    merged = sorted(records + detections, key=lambda r: r.log_time_ns)  # stable: ties keep sim order

    def worst_after(config, t_from_s):
        out = [(e, r) for e, r in fold(LocalizationConsumer(config), run, merged) if isinstance(e, PoseEstimated)]
        late = [(e, r) for e, r in out if e.stamp_ns() >= t_from_s * 1e9]
        return {robot: errs["pos_max_m"] for robot, errs in errors(merged, late).items()}

    fixed = worst_after(None, 4.7)
    assert fixed["orange_shogun"] < 0.02, fixed
    assert fixed["black_samurai"] < 0.02, fixed
    lost = worst_after(LocalizationConfig(filter=pf.ParticleFilterConfig(odom_slip_fraction=0.0),
                                          recovery=rc.RecoveryConfig(enabled=False)), 4.7)
    assert lost["orange_shogun"] > 0.3, lost
