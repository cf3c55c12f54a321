"""Localization benchmark: the particle filter's update time and its accuracy against ground truth.

- Update time (wall clock of this machine, measured here only) for 500 particles:
  the odometry predict, the LiDAR beacon update (beam selection, deskew, clustering,
  likelihood, reweight, resample when due), the camera update, and one full
  consumer step on an odometry record (predict + estimate + the two events).
- Accuracy: position and heading RMSE of /{robot}/pose_estimate against
  /truth/{robot}/pose over a 100 s run, for our two robots, with the filter's
  default config. The run is a simulated match when the simulator can produce one
  (``_sim``: the demo match, camera frames through the perception consumer), and
  always also over the localization package's synthetic generator (noise no kinder
  than the reference note). Modes: beacons+camera, beacons only, camera only,
  odometry only (the dead-reckoning baseline the filter must beat).
Goal: RMSE <= 2 cm and <= 2 deg; update <= 1 ms.
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict
from typing import Any

import numpy as np

from llm_mars.consumers import fold
from llm_mars.localization.consumer import LocalizationConfig, LocalizationConsumer
from llm_mars.localization.synthetic import SyntheticConfig, generate
from llm_mars.log.record import Record
from llm_mars.msgs.foxglove import CompressedImage, LaserScan, PoseEstimated, TruthPose
from llm_mars.msgs.perception import CameraDetections
from llm_mars.msgs.run import RunStarted
from llm_mars.msgs.sensors import WheelOdometry
from llm_mars.localization import particle_filter as pf

GOAL_POS_RMSE_M = 0.02
GOAL_YAW_RMSE_DEG = 2.0
GOAL_UPDATE_MS = 1.0


def _stats_ms(samples_ns: list[int]) -> dict[str, float]:
    a = np.asarray(samples_ns, dtype=np.float64) / 1e6
    return {"median_ms": round(float(np.median(a)), 4), "p90_ms": round(float(np.percentile(a, 90)), 4)}


def _timing(repeats: int) -> dict[str, Any]:
    """Time each update on a filter warmed up over 2 s of a synthetic drive."""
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
    predict, scan, camera, step = [], [], [], []
    for _ in range(repeats):
        t0 = time.perf_counter_ns()
        f.particles = pf.motion_model(f.particles, odom.dx_m, odom.dy_m, odom.dyaw_rad, cfg, f.rng)
        predict.append(time.perf_counter_ns() - t0)
        t0 = time.perf_counter_ns()
        consumer._on_scan(state, f, scan_rec.event, scan_rec.topic)  # type: ignore[arg-type]
        scan.append(time.perf_counter_ns() - t0)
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
    clusters = pf.cluster_beacon_beams(*_scan_beams(scan_rec.event, cfg), cfg)  # type: ignore[arg-type]
    return {
        "particles": cfg.n_particles,
        "repeats": repeats,
        "filter_update_predict_plus_beacons": _stats_ms(filter_update),
        "predict": _stats_ms(predict),
        "beacon_update": _stats_ms(scan),
        "camera_update": _stats_ms(camera),
        "consumer_odometry_step_with_events": _stats_ms(step),
        "beacon_clusters_in_timed_scan": int(clusters.range_m.size),
        "goal_update_ms": GOAL_UPDATE_MS,
    }


def _scan_beams(scan: LaserScan, cfg: pf.ParticleFilterConfig) -> tuple:
    ranges = np.asarray(scan.ranges)
    idx = pf.select_beacon_beams(ranges, np.asarray(scan.intensities), cfg)
    n = ranges.size
    step = (scan.end_angle - scan.start_angle) / (n - 1)
    return idx, ranges[idx], scan.start_angle + idx * step, n, step


def accuracy(
    run: RunStarted, records: list[Record], config: LocalizationConfig | None = None
) -> dict[str, Any]:
    """RMSE of the estimates against the truth pose logged at the same time (or the nearest before)."""
    out = fold(LocalizationConsumer(config), run, records)
    truth: dict[str, list[tuple[int, float, float, float]]] = {}
    for rec in records:
        if isinstance(rec.event, TruthPose) and rec.robot is not None:
            truth.setdefault(rec.robot, []).append((rec.event.stamp_ns(), *rec.event.xy_yaw()))
    result: dict[str, Any] = {}
    for robot in sorted(truth):
        est = np.asarray(
            [(e.stamp_ns(), *e.xy_yaw()) for e, r in out if r == robot and isinstance(e, PoseEstimated)]
        )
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
    cfg = SyntheticConfig(duration_s=duration_s, robots=("black_samurai", "orange_shogun"), seed=2023)
    syn = generate(cfg)
    return {
        "source": "llm_mars.localization.synthetic (camera marker poses drawn directly, not rendered)",
        "duration_s": duration_s,
        "generator_config": asdict(cfg),
        "results": {name: accuracy(syn.run, syn.records[1:], c) for name, c in MODES.items()},
    }


def _sim(duration_s: float, seed: int) -> dict[str, Any]:
    """A demo match (scripted drivers, patrol opponents) in the simulator; the camera frames go through
    the perception consumer, and its detections reach the filter in log-time order (100 ms late)."""
    from llm_mars.log.record import ListSink, make_record
    from llm_mars.perception.detect import PerceptionConsumer
    from llm_mars.sim.config import SimConfig
    from llm_mars.sim.demo import run_demo_match

    sim_cfg = SimConfig(seed=seed, opponents="patrol", match_duration_s=duration_s)
    sink = ListSink()
    t0 = time.perf_counter()
    run_demo_match(seed, "patrol", sink, sim_cfg)
    sim_s = time.perf_counter() - t0
    run_event = sink.records[0].event
    assert isinstance(run_event, RunStarted)
    records = sink.records[1:]
    t0 = time.perf_counter()
    detections = [make_record(e) for e, _ in fold(PerceptionConsumer(), run_event, records)]
    perception_s = time.perf_counter() - t0
    merged = sorted(records + detections, key=lambda r: r.log_time_ns)  # stable: ties keep sim order
    frames = sum(1 for r in records if isinstance(r.event, CompressedImage))
    markers_seen = {
        robot: sum(1 for d in detections if any(m.robot == robot for m in d.event.markers))  # type: ignore
        for robot in ("black_samurai", "orange_shogun")
    }
    t0 = time.perf_counter()
    results = {name: accuracy(run_event, merged, c) for name, c in MODES.items()}
    loc_s = time.perf_counter() - t0
    return {
        "source": "llm_mars.sim.demo.run_demo_match (demo drivers, patrol opponents); "
        "perception on the rendered frames",
        "duration_s": duration_s,
        "seed": seed,
        "sim_config": sim_cfg.to_dict(),
        "camera_frames": frames,
        "frames_with_marker": markers_seen,
        "wall_s": {"sim": round(sim_s, 2), "perception": round(perception_s, 2),
                   "perception_per_frame_ms": round(1e3 * perception_s / max(frames, 1), 2),
                   f"localization_{len(MODES)}_modes": round(loc_s, 2)},
        "results": results,
    }


def run(quick: bool = False) -> dict[str, Any]:
    timing = _timing(repeats=200 if quick else 2000)
    out: dict[str, Any] = {"timing": timing}
    try:
        import llm_mars.sim.demo  # noqa: F401
    except ImportError as e:  # the simulator is another stage's; bench what exists
        out["sim"] = {"status": f"simulator not available ({e}); synthetic only"}
    else:
        out["sim"] = _sim(duration_s=20.0 if quick else 100.0, seed=2023)
    out["synthetic"] = _synthetic(20.0 if quick else 100.0)
    out["goal"] = {
        "pos_rmse_m": GOAL_POS_RMSE_M, "yaw_rmse_deg": GOAL_YAW_RMSE_DEG, "update_ms": GOAL_UPDATE_MS
    }
    out["filter_config"] = asdict(LocalizationConfig())
    return out
