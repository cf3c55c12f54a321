"""Localization benchmark: the particle filter's update time and its accuracy against ground truth.

- Update time (wall clock of this machine, measured here only) for 500 particles:
  the odometry predict, the LiDAR beacon update (beam selection, deskew, clustering,
  likelihood, reweight, resample when due), the camera update, and one full
  consumer step on an odometry record (predict + estimate + the two events).
- Accuracy in real matches (``_matches``): the match runner ``llm_mars.match.run_match``
  plays the shipped strategy (``legendary_team.xml``) for both robots against patrol
  opponents over several seeds; the robots drive on the live estimates of
  ``LocalizationConsumer`` (as in every match), so contacts with opponents, wheel
  slip and hidden beacons are the match's own. Figures: position and heading RMSE
  and max of the live /{robot}/pose_estimate against /truth/{robot}/pose per robot
  and seed, the contacts of the match, and, replayed over the same log, the dead-
  reckoning baseline (odometry only) and the filter without its recovery (what the
  filter did before augmented MCL; the robots' path is still the one the live
  filter drove, so this is the same sensor data, not the same match).
- Accuracy over the synthetic sensor generator, llm_mars.synthetic.sensors (noise no kinder
  than the reference note), modes beacons+camera, beacons only, camera only, odometry only.
Goal (issue #5): RMSE <= 2 cm and <= 2 deg for both robots over 100 s matches; update <= 1 ms.
"""
from __future__ import annotations

import time
from dataclasses import asdict
from typing import Any

import numpy as np

from llm_mars.bench import steps
from llm_mars.consumers import fold
from llm_mars.localization.consumer import LocalizationConfig, LocalizationConsumer
from llm_mars.synthetic.sensors import SyntheticConfig, generate
from llm_mars.msgs.foxglove import LaserScan, PoseEstimated, TruthPose
from llm_mars.msgs.perception import CameraDetections
from llm_mars.msgs.run import RunStarted
from llm_mars.msgs.sensors import WheelOdometry
from llm_mars.localization import particle_filter as pf
from llm_mars.localization import recovery as rc
from llm_mars.names import OUR_ROBOTS
from llm_mars.record import Record

GOAL_POS_RMSE_M = 0.02
GOAL_YAW_RMSE_DEG = 2.0
GOAL_UPDATE_MS = 1.0


def _stats_ms(samples_ns: list[int]) -> dict[str, float]:
    a = np.asarray(samples_ns, dtype=np.float64) / 1e6
    return {"median_ms": round(float(np.median(a)), 4), "p90_ms": round(float(np.percentile(a, 90)), 4)}


def _timing(repeats: int) -> dict[str, Any]:
    """Time each update on a filter warmed up over 2 s of a synthetic drive.

    The same scan and camera frame are applied again and again while the particles move
    on, so the set soon stops fitting them and recovery re-seeds on many of the timed
    updates (an extra likelihood pass): the figures include that cost."""
    syn = generate(SyntheticConfig(duration_s=3.0, robots=("black_samurai",)))
    consumer = LocalizationConsumer()
    state = consumer.initial(syn.run)
    warm = [r for r in syn.records[1:] if r.log_time_ns <= 2_000_000_000]
    for rec in warm:
        state, _ = consumer.step(state, rec)
    f = state.filters["black_samurai"]
    later = syn.records[len(warm) + 1 :]
    scan_rec = next(r for r in later if isinstance(r.event, LaserScan))
    odom_rec = next(r for r in later if isinstance(r.event, WheelOdometry))
    cam_rec = next(r for r in later if isinstance(r.event, CameraDetections) and r.event.markers)
    cfg = consumer.config.filter
    odom = odom_rec.event
    assert isinstance(odom, WheelOdometry)
    predict, scan, camera, step, scan_cpu = [], [], [], [], []
    for _ in range(repeats):
        t0 = time.perf_counter_ns()
        f.particles = pf.motion_model(f.particles, odom.dx_m, odom.dy_m, odom.dyaw_rad, cfg, f.rng)
        predict.append(time.perf_counter_ns() - t0)
        t0, c0 = time.perf_counter_ns(), time.thread_time_ns()
        consumer._on_scan(state, f, scan_rec.event, scan_rec.topic)  # type: ignore[arg-type]
        scan.append(time.perf_counter_ns() - t0)
        scan_cpu.append(time.thread_time_ns() - c0)
        t0 = time.perf_counter_ns()
        consumer._on_camera(state, cam_rec.event)  # type: ignore[arg-type]
        camera.append(time.perf_counter_ns() - t0)
    t_ns = odom.t_ns
    for _ in range(repeats):
        t_ns += 25_000_000
        rec = Record(odom_rec.topic, t_ns, odom.model_copy(update={"t_ns": t_ns}))
        t0 = time.perf_counter_ns()
        state, _ = consumer.step(state, rec)
        step.append(time.perf_counter_ns() - t0)
    filter_update = [a + b for a, b in zip(predict, scan)]
    scan_event = scan_rec.event
    assert isinstance(scan_event, LaserScan)
    clusters = consumer._sightings(f, scan_event, np.asarray(scan_event.ranges), np.asarray(scan_event.intensities))
    return {
        "particles": cfg.n_particles,
        "repeats": repeats,
        "filter_update_predict_plus_beacons": _stats_ms(filter_update),
        "predict": _stats_ms(predict),
        "beacon_update": _stats_ms(scan),
        # CPU time of this thread: the wall figures' tail is other processes taking the core.
        "beacon_update_thread_cpu": {**_stats_ms(scan_cpu),
                                     "p99_ms": round(float(np.percentile(scan_cpu, 99)) / 1e6, 4)},
        "camera_update": _stats_ms(camera),
        "consumer_odometry_step_with_events": _stats_ms(step),
        "beacon_clusters_in_timed_scan": int(clusters.shape[1]),
        "goal_update_ms": GOAL_UPDATE_MS,
    }


def accuracy(
    run: RunStarted, records: list[Record], config: LocalizationConfig | None = None
) -> dict[str, Any]:
    """RMSE of the estimates against the truth pose logged at the same time (or the nearest before)."""
    inputs = [r for r in records if not isinstance(r.event, PoseEstimated)]  # re-derived, not read
    out = fold(LocalizationConsumer(config), run, inputs)
    return errors(records, [(e, r) for e, r in out if isinstance(e, PoseEstimated)])


def errors(records: list[Record], estimates: list[tuple[Any, str | None]]) -> dict[str, Any]:
    """Per robot: position and heading error of ``estimates`` (PoseEstimated, robot) against the truth in
    ``records`` at the same stamp (or the nearest before)."""
    truth: dict[str, list[tuple[int, float, float, float]]] = {}
    for rec in records:
        if isinstance(rec.event, TruthPose) and rec.robot is not None:
            truth.setdefault(rec.robot, []).append((rec.event.stamp_ns(), *rec.event.xy_yaw()))
    result: dict[str, Any] = {}
    for robot in sorted(truth):
        est = np.asarray([(e.stamp_ns(), *e.xy_yaw()) for e, r in estimates if r == robot])
        if est.size == 0:
            continue
        tr = np.asarray(truth[robot])
        k = np.clip(np.searchsorted(tr[:, 0], est[:, 0], side="right") - 1, 0, len(tr) - 1)
        pos = np.hypot(est[:, 1] - tr[k, 1], est[:, 2] - tr[k, 2])
        yaw = np.degrees(np.abs(pf.wrap_angle(est[:, 3] - tr[k, 3])))
        result[robot] = {
            "estimates": int(len(est)),
            "pos_rmse_m": round(float(np.sqrt(np.mean(pos**2))), 5),
            "pos_p95_m": round(float(np.percentile(pos, 95)), 5),
            "pos_max_m": round(float(pos.max()), 5),
            "yaw_rmse_deg": round(float(np.sqrt(np.mean(yaw**2))), 4),
            "yaw_max_deg": round(float(yaw.max()), 4),
        }
    return result


MODES: dict[str, LocalizationConfig] = {
    "beacons+camera": LocalizationConfig(),
    "beacons_only": LocalizationConfig(use_camera=False),
    "camera_only": LocalizationConfig(use_beacons=False),
    "odometry_only": LocalizationConfig(use_camera=False, use_beacons=False),
}


def _synthetic(duration_s: float) -> dict[str, Any]:
    cfg = SyntheticConfig(duration_s=duration_s, robots=OUR_ROBOTS, seed=2023)
    syn = generate(cfg)
    return {
        "source": "llm_mars.synthetic.sensors (camera marker poses drawn directly, not rendered)",
        "duration_s": duration_s,
        "generator_config": asdict(cfg),
        "results": {name: accuracy(syn.run, syn.records[1:], c) for name, c in MODES.items()},
    }


class _Enough(Exception):
    """Raised by the bench's sink to end a match early (quick mode)."""


class _UntilSink:
    """A ListSink that stops the match once simulation time passes ``end_ns``."""

    def __init__(self, end_ns: int | None) -> None:
        from llm_mars.record import ListSink

        self.inner = ListSink()
        self.end_ns = end_ns

    def write(self, event: Any, robot: str | None = None) -> None:
        t_ns = getattr(event, "t_ns", None)
        if self.end_ns is not None and isinstance(t_ns, int) and t_ns > self.end_ns:
            raise _Enough
        self.inner.write(event, robot)


def _match(seed: int, duration_s: float) -> dict[str, Any]:
    """One match of the shipped strategy against patrol opponents, the robots driving on the live filter."""
    from llm_mars.match import DEFAULT_STRATEGY, MatchSpec, run_match, shipped_strategy
    from llm_mars.msgs.world import CollisionDetected

    trees = {r: shipped_strategy() for r in OUR_ROBOTS}
    sink = _UntilSink(None if duration_s >= 100.0 else int(duration_s * 1e9))
    t0 = time.perf_counter()
    try:
        result = run_match(MatchSpec(seed=seed, opponents="patrol"), trees, sink)
        end = {"end_reason": result.end_reason, "scores": result.scores}
    except _Enough:
        end = {"end_reason": f"stopped by the bench at {duration_s} s", "scores": None}
    match_s = time.perf_counter() - t0
    records = sink.inner.records
    run_event = records[0].event
    assert isinstance(run_event, RunStarted)
    live = [(r.event, r.robot) for r in records if isinstance(r.event, PoseEstimated)]
    contacts: dict[str, dict[str, int]] = {}
    for r in records:
        if isinstance(r.event, CollisionDetected) and r.event.robot in OUR_ROBOTS:
            per = contacts.setdefault(r.event.robot, {})
            per[r.event.other] = per.get(r.event.other, 0) + 1
    t0 = time.perf_counter()
    replayed = {
        "odometry_only": accuracy(run_event, records[1:], MODES["odometry_only"]),
        "without_recovery": accuracy(run_event, records[1:], WITHOUT_RECOVERY),
    }
    return {
        "seed": seed,
        "strategy": DEFAULT_STRATEGY,
        "opponents": "patrol",
        "sim_s": round(max(r.log_time_ns for r in records) / 1e9, 2),
        **end,
        "contacts": contacts,
        "live": errors(records, live),
        "replayed_same_sensor_data": replayed,
        "wall_s": {"match": round(match_s, 1), "replays": round(time.perf_counter() - t0, 1)},
    }


WITHOUT_RECOVERY = LocalizationConfig(
    filter=pf.ParticleFilterConfig(odom_slip_fraction=0.0), recovery=rc.RecoveryConfig(enabled=False)
)


def _matches(seeds: tuple[int, ...], duration_s: float) -> dict[str, Any]:
    per_seed = [_match(seed, duration_s) for seed in steps(seeds, "localization: matches")]
    worst: dict[str, dict[str, float]] = {}
    for m in per_seed:
        for robot, e in m["live"].items():
            w = worst.setdefault(robot, {"pos_rmse_m": 0.0, "pos_max_m": 0.0, "yaw_rmse_deg": 0.0,
                                         "yaw_max_deg": 0.0})
            for k in w:
                w[k] = max(w[k], e[k])
    meets = all(w["pos_rmse_m"] <= GOAL_POS_RMSE_M and w["yaw_rmse_deg"] <= GOAL_YAW_RMSE_DEG
                for w in worst.values()) and len(worst) == 2
    return {
        "source": "llm_mars.match.run_match (shipped strategy for both robots, patrol opponents; the robots "
                  "steer on the live LocalizationConsumer estimates)",
        "duration_s": duration_s,
        "seeds": list(seeds),
        "worst_over_seeds": worst,
        "meets_goal": meets,
        "per_seed": per_seed,
    }


def run(quick: bool = False) -> dict[str, Any]:
    timing = _timing(repeats=200 if quick else 2000)
    out: dict[str, Any] = {"timing": timing}
    out["matches"] = _matches(seeds=(1,) if quick else (1, 2, 3), duration_s=20.0 if quick else 100.0)
    out["synthetic"] = _synthetic(20.0 if quick else 100.0)
    out["goal"] = {
        "pos_rmse_m": GOAL_POS_RMSE_M, "yaw_rmse_deg": GOAL_YAW_RMSE_DEG, "update_ms": GOAL_UPDATE_MS
    }
    out["filter_config"] = asdict(LocalizationConfig())
    return out
