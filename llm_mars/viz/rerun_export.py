"""A match log as a native Rerun recording (.rrd), on a simulation-time timeline.

Rerun shows JSON MCAP channels as raw bytes only, so the log is re-logged with
rerun-sdk archetypes: the table and its elements (static), each robot's true
and estimated pose, LiDAR points placed with the estimated pose, planned paths
where the log has them, camera frames, behaviour-tree transitions and the
operator dialogue as text logs, the score as scalars. This module is the only
one that imports rerun.

Entity layout (field coordinates, metres; Rerun's 2D view draws y downward)::

    /field/{border,plates,stacks,supports,baskets,beacons,waypoints}   static
    /field/elements/<element_id>                                       ElementChanged
    /field/robots/<robot>/{truth,estimate,scan,path}
    /field/collisions
    /camera/image                                                      EncodedImage (JPEG)
    /bt/<robot>                                                        NodeTransitioned as TextLog
    /score/<team>                                                      Scalars
    /operator, /rosout                                                 TextLog

The recording id is the run id, so re-exporting a log replaces it in the viewer.
Rerun's wall-clock ``log_time`` and ``log_tick`` timelines are turned off.
"""
from __future__ import annotations

import base64
import math
import os
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ..field import Field, load_field
from ..log.reader import LogReader
from ..msgs.bt import NodeTransitioned
from ..msgs.foxglove import CompressedImage, LaserScan, LogLine, PoseEstimated, TruthPose
from ..msgs.operator import AnswerGiven, CommandReceived, QuestionAsked
from ..msgs.run import MatchEnded, RunStarted, ScoreChanged
from ..msgs.world import CollisionDetected, ElementChanged

APP_ID = "llm_mars"
TIMELINE = "sim_time"

TEAM_RGB = {"blue": (40, 90, 220), "green": (40, 170, 70)}
LAYER_RGB = {"brown": (120, 70, 30), "yellow": (240, 200, 40), "pink": (240, 120, 180)}
CHERRY_RGB = (200, 20, 40)
ROBOT_RGB = {"black_samurai": (30, 30, 30), "orange_shogun": (245, 140, 20), "opponent_1": (150, 60, 160),
             "opponent_2": (110, 110, 200)}
LEVELS = {1: "DEBUG", 2: "INFO", 3: "WARN", 4: "ERROR", 5: "CRITICAL"}


class ExportError(ValueError):
    """A log that cannot be exported as it stands."""


def _blueprint() -> rrb.Blueprint:
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial2DView(origin="/field", name="field"),
            rrb.Vertical(
                rrb.Spatial2DView(origin="/camera", name="camera"),
                rrb.TimeSeriesView(origin="/score", name="score"),
                rrb.TextLogView(origin="/", name="log"),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=False,
    )


def _color_of(element_id: str) -> tuple[int, int, int]:
    for color, rgb in LAYER_RGB.items():
        if f"_{color}_" in element_id or element_id.endswith(f"_{color}"):
            return rgb
    return CHERRY_RGB if element_id.startswith("cherry") else (128, 128, 128)


def _log_field(rec: rr.RecordingStream, f: Field) -> None:
    w, h = f.width_m, f.length_m
    rec.log("field/border", rr.LineStrips2D([[[0, 0], [w, 0], [w, h], [0, h], [0, 0]]], colors=[(90, 90, 90)],
                                            radii=0.005), static=True)
    plate = f.raw["plate_size_m"] / 2.0
    names = sorted(f.plates)
    rec.log("field/plates", rr.Boxes2D(centers=[f.plates[n] for n in names], half_sizes=[[plate, plate]] * len(names),
                                       colors=[TEAM_RGB["blue" if "_blue_" in n else "green"] for n in names],
                                       labels=names, draw_order=0.0), static=True)
    stacks = sorted(f.stacks)
    rec.log("field/stacks", rr.Points2D([f.stacks[n]["xy"] for n in stacks],
                                        radii=f.raw["layer"]["diameter_m"] / 2.0,
                                        colors=[LAYER_RGB[f.stacks[n]["color"]] for n in stacks], labels=stacks),
            static=True)
    supports = sorted(f.supports)
    rec.log("field/supports", rr.Boxes2D(centers=[f.supports[n]["xy"] for n in supports],
                                         sizes=[f.supports[n]["size_m"] for n in supports], colors=[(160, 110, 60)],
                                         labels=supports), static=True)
    baskets = sorted(f.baskets)
    rec.log("field/baskets", rr.Boxes2D(centers=[f.baskets[n]["xy"] for n in baskets],
                                        sizes=[[f.baskets[n]["width_m"], 0.1] for n in baskets],
                                        colors=[TEAM_RGB["blue" if n.endswith("blue") else "green"] for n in baskets],
                                        labels=baskets), static=True)
    beacons = f.raw["beacons"]
    rec.log("field/beacons", rr.Points2D([p for team in ("blue", "green") for p in beacons[team]],
                                         radii=beacons["diameter_m"] / 2.0,
                                         colors=[TEAM_RGB[t] for t in ("blue", "green") for _ in beacons[t]]),
            static=True)
    wps = sorted(f.waypoints)
    rec.log("field/waypoints", rr.Points2D([f.waypoints[n] for n in wps], radii=0.01, colors=[(120, 120, 120)],
                                           labels=wps), static=True)


def _log_pose(rec: rr.RecordingStream, path: str, xyyaw: tuple[float, float, float], rgb: tuple[int, int, int],
              radius_m: float) -> None:
    x, y, yaw = xyyaw
    rec.log(path, rr.Points2D([[x, y]], radii=radius_m, colors=[rgb]),
            rr.Arrows2D(origins=[[x, y]], vectors=[[radius_m * math.cos(yaw), radius_m * math.sin(yaw)]],
                        colors=[rgb], radii=0.01))


def _scan_points(scan: LaserScan, pose: tuple[float, float, float]) -> np.ndarray:
    """Beam end points in the field frame: the laser's pose in the robot frame, then the robot's pose."""
    ranges = np.asarray(scan.ranges, dtype=np.float64)
    n = len(ranges)
    if n == 0:
        return np.zeros((0, 2))
    step = (scan.end_angle - scan.start_angle) / (n - 1) if n > 1 else 0.0
    lx, ly, lyaw = scan.pose.position.x, scan.pose.position.y, scan.pose.orientation.yaw()
    x, y, yaw = pose
    ang = yaw + lyaw + scan.start_angle + step * np.arange(n)
    ox = x + math.cos(yaw) * lx - math.sin(yaw) * ly
    oy = y + math.sin(yaw) * lx + math.cos(yaw) * ly
    hit = ranges > 0.0  # 0.0: no return
    return np.stack([ox + ranges[hit] * np.cos(ang[hit]), oy + ranges[hit] * np.sin(ang[hit])], axis=1)


def _path_points(event: Any) -> list[list[float]] | None:
    """(x, y) points of a planned-path event, whatever its layout; None if it is not one."""
    data = event.model_dump()
    for key in ("points", "path", "poses", "waypoints"):
        seq = data.get(key)
        if isinstance(seq, list) and seq:
            out = []
            for p in seq:
                if isinstance(p, (list, tuple)) and len(p) >= 2:
                    out.append([float(p[0]), float(p[1])])
                elif isinstance(p, dict):
                    q = p.get("pose", p).get("position", p.get("pose", p))
                    if "x" in q and "y" in q:
                        out.append([float(q["x"]), float(q["y"])])
            return out or None
    return None


def export_rerun(log_path: str | os.PathLike[str], out_rrd: str | os.PathLike[str]) -> dict[str, Any]:
    """Write ``out_rrd`` from a log; returns what was written (recording id, entities, counts per kind)."""
    reader = LogReader(log_path)
    records = reader.records()
    run = next((r.event for r in records if isinstance(r.event, RunStarted)), None)
    recording_id = run.run_id if isinstance(run, RunStarted) else f"log-{Path(log_path).stem}"
    out = Path(out_rrd)
    if out.is_dir():
        raise ExportError(f"{out}: is a directory; give the path of the .rrd file to write")
    out.parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream(APP_ID, recording_id=recording_id, send_properties=False)
    rr.set_log_time_enabled(False, recording=rec)  # wall clock: not in a deterministic export
    rr.set_log_tick_enabled(False, recording=rec)
    rec.save(out, default_blueprint=_blueprint())
    f = load_field()
    robot_radius = float(f.robot["radius_m"])
    _log_field(rec, f)
    counts: Counter[str] = Counter()
    entities: set[str] = {"/field/border", "/field/plates", "/field/stacks", "/field/supports", "/field/baskets",
                          "/field/beacons", "/field/waypoints"}
    last_estimate: dict[str, tuple[float, float, float]] = {}
    last_truth: dict[str, tuple[float, float, float]] = {}

    def log(path: str, *archetypes: Any) -> None:
        rec.log(path, *archetypes)
        entities.add("/" + path)

    for record in records:
        ev = record.event
        rec.set_time(TIMELINE, duration=np.timedelta64(record.log_time_ns, "ns"))
        robot = record.robot
        if isinstance(ev, TruthPose) and robot:
            last_truth[robot] = ev.xy_yaw()
            _log_pose(rec, f"field/robots/{robot}/truth", last_truth[robot], ROBOT_RGB.get(robot, (90, 90, 90)),
                      robot_radius)
            entities.add(f"/field/robots/{robot}/truth")
            counts["truth_poses"] += 1
        elif isinstance(ev, PoseEstimated) and robot:
            last_estimate[robot] = ev.xy_yaw()
            _log_pose(rec, f"field/robots/{robot}/estimate", last_estimate[robot], (0, 200, 220), robot_radius * 0.6)
            entities.add(f"/field/robots/{robot}/estimate")
            counts["estimates"] += 1
        elif isinstance(ev, LaserScan) and robot:
            pose = last_estimate.get(robot) or last_truth.get(robot)
            if pose is None:
                counts["scans_without_pose"] += 1
                continue
            log(f"field/robots/{robot}/scan", rr.Points2D(_scan_points(ev, pose), radii=0.006, colors=[(220, 40, 40)]))
            counts["scans"] += 1
        elif isinstance(ev, CompressedImage):
            log("camera/image", rr.EncodedImage(contents=base64.b64decode(ev.data), media_type=f"image/{ev.format}"))
            counts["camera_frames"] += 1
        elif isinstance(ev, NodeTransitioned):
            level = "ERROR" if ev.status == "FAILURE" else ("INFO" if ev.status == "SUCCESS" else "DEBUG")
            why = f" ({ev.reason})" if ev.reason else ""
            log(f"bt/{ev.robot}", rr.TextLog(f"{ev.node_id} {ev.node_name}: {ev.previous} -> {ev.status}{why}",
                                              level=level))
            counts["transitions"] += 1
        elif isinstance(ev, ScoreChanged):
            log(f"score/{ev.team}", rr.Scalars(float(ev.total)))
            counts["scores"] += 1
        elif isinstance(ev, ElementChanged):
            log(f"field/elements/{ev.element_id}", rr.Points2D([[ev.x_m, ev.y_m]], radii=0.03 if ev.kind == "layer"
                                                                else 0.012, colors=[_color_of(ev.element_id)],
                                                                labels=[ev.change]))
            counts["element_changes"] += 1
        elif isinstance(ev, CollisionDetected):
            log("field/collisions", rr.Points2D([[ev.x_m, ev.y_m]], radii=0.05, colors=[(255, 0, 0)],
                                                labels=[f"{ev.robot} x {ev.other}"]))
            log("operator", rr.TextLog(f"collision: {ev.robot} with {ev.other}", level="WARN"))
            counts["collisions"] += 1
        elif isinstance(ev, CommandReceived):
            log("operator", rr.TextLog(f"command {ev.command_id}: {ev.text}", level="INFO"))
            counts["commands"] += 1
        elif isinstance(ev, QuestionAsked):
            log("operator", rr.TextLog(f"question {ev.question_id}: {ev.text}", level="INFO"))
            counts["questions"] += 1
        elif isinstance(ev, AnswerGiven):
            log("operator", rr.TextLog(f"answer {ev.question_id}: {ev.text}", level="INFO"))
            counts["answers"] += 1
        elif isinstance(ev, LogLine):
            log("rosout", rr.TextLog(f"[{ev.name}] {ev.message}", level=LEVELS.get(ev.level, "INFO")))
            counts["log_lines"] += 1
        elif isinstance(ev, MatchEnded):
            scores = ", ".join(f"{t} {s}" for t, s in sorted(ev.scores.items()))
            log("operator", rr.TextLog(f"match ended ({ev.reason}): {scores}", level="INFO"))
        elif robot and record.topic.endswith("/path"):
            points = _path_points(ev)
            if points:
                log(f"field/robots/{robot}/path", rr.LineStrips2D([points], radii=0.008,
                                                                  colors=[ROBOT_RGB.get(robot, (90, 90, 90))]))
                counts["paths"] += 1
    rec.flush()
    rec.disconnect()
    span = (records[-1].log_time_ns - records[0].log_time_ns) / 1e9 if records else 0.0
    return {"rrd": str(out), "recording_id": recording_id, "application_id": APP_ID, "timeline": TIMELINE,
            "records": len(records), "sim_span_s": span, "counts": dict(sorted(counts.items())),
            "entities": sorted(entities), "bytes": out.stat().st_size}
