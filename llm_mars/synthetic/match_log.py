"""Small synthetic match logs with the event kinds a real match writes.

For tests of the replay, the SQL catalog and the viewer. Unlike a real match
(``match.play_to_log``), every value is known in closed form: the truth is a
smooth loop, scans range to the bare table border from it, orange_shogun's
last node fails, an operator question is asked and answered; so a test can
say what a view or the viewer must show. Everything is drawn from
``default_rng([seed, STAGE_ID])``: the same config gives the same file
contents. The pose estimates in the log are dead reckoning, folded live over
the odometry, so ``replay_consumers(..., ["dead_reckoning"], verify=True)``
passes on these logs.
"""
from __future__ import annotations

import base64
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..localization.dead_reckoning import DeadReckoningConsumer, Pose2, start_pose
from ..log.writer import LogWriter
from ..msgs.base import NS_PER_S, OUR_ROBOTS, ROBOTS, Event
from ..msgs.bt import NodeTransitioned, TreeGenerated, TreeTicked
from ..msgs.foxglove import CompressedImage, LogLine, Timestamp
from ..msgs.operator import AnswerGiven, CommandReceived, QuestionAsked
from ..msgs.run import MatchEnded, ScoreChanged, Team
from ..msgs.world import ActionOutcome, CollisionDetected, ElementChanged
from ..record import make_record
from .events import Timeline, laser_scan, run_started, truth_pose, wheel_odometry

STAGE_ID = 90  # synthetic logs' stream in default_rng([seed, STAGE_ID])


@dataclass(frozen=True)
class SyntheticMatchConfig:
    seed: int = 7
    team: Team = "blue"
    duration_s: float = 100.0
    odom_hz: float = 40.0  # our robots' wheel odometry
    truth_hz: float = 40.0  # every robot's true pose
    tick_hz: float = 10.0
    scan_hz: float = 0.0  # 0: no LiDAR scans
    scan_beams: int = 360
    camera_hz: float = 0.0  # 0: no camera frames
    odom_noise_m: float = 0.0005  # std of the encoders' error per reading [m]
    run_id: str | None = None  # default "synthetic-<seed>"


_TREE_XML = (
    '<root BTCPP_format="4"><BehaviorTree ID="main"><Sequence>'
    '<GoTo place="stack_brown_1"/><TakeStack stack="stack_brown_1"/><PlaceCake plate="plate_1"/>'
    "</Sequence></BehaviorTree></root>"
)
_NODES = (("0/0", "GoTo"), ("0/1", "TakeStack"), ("0/2", "PlaceCake"))


def _stamps(hz: float, end_ns: int, first_ns: int | None = None) -> range:
    """Times of a stream at ``hz`` up to ``end_ns``: from ``first_ns``, by default one period in."""
    period_ns = int(round(NS_PER_S / hz))
    return range(period_ns if first_ns is None else first_ns, end_ns + 1, period_ns)


def _truth(robot_index: int, start: Pose2, t_s: float) -> Pose2:
    """A smooth loop that starts at the start pose and stays on the table."""
    x0, y0, yaw0 = start
    w = 2.0 * math.pi / (25.0 + 5.0 * robot_index)
    ax = (0.5 if x0 < 1.0 else -0.5) * (1.0 if robot_index % 2 == 0 else 0.6)
    ay = 0.6 if y0 < 1.5 else -0.6
    x = x0 + ax * math.sin(w * t_s)
    y = y0 + ay * (1.0 - math.cos(w * t_s))
    yaw = yaw0 + 0.6 * math.sin(0.5 * w * t_s)
    return min(max(x, 0.16), 1.84), min(max(y, 0.16), 2.84), math.atan2(math.sin(yaw), math.cos(yaw))


def _body_delta(a: Pose2, b: Pose2) -> tuple[float, float, float]:
    """Displacement from a to b in a's mid-heading frame (what dead_reckoning.integrate inverts)."""
    dyaw = math.atan2(math.sin(b[2] - a[2]), math.cos(b[2] - a[2]))
    mid = a[2] + 0.5 * dyaw
    c, s = math.cos(mid), math.sin(mid)
    dx, dy = b[0] - a[0], b[1] - a[1]
    return c * dx + s * dy, -s * dx + c * dy, dyaw


def _scan_ranges(pose: Pose2, n: int) -> list[float]:
    """Ranges to the table's border from the robot's centre (no obstacles)."""
    x, y, yaw = pose
    ang = yaw + 2.0 * math.pi * np.arange(n) / n
    c, s = np.cos(ang), np.sin(ang)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 1e-9, (2.0 - x) / c, np.where(c < -1e-9, -x / c, np.inf))
        ty = np.where(s > 1e-9, (3.0 - y) / s, np.where(s < -1e-9, -y / s, np.inf))
    return [round(float(r), 4) for r in np.minimum(tx, ty)]


def _jpeg(rng: np.random.Generator, width: int = 64, height: int = 48) -> str:
    import cv2  # only when camera frames are asked for

    img = np.full((height, width, 3), 40, np.uint8)
    img[:, :, 1] = rng.integers(60, 120, (height, width), dtype=np.uint8)
    ok, buf = cv2.imencode(".jpg", img)
    if not ok:
        raise RuntimeError("cv2.imencode failed on a synthetic frame")
    return base64.b64encode(buf.tobytes()).decode()


def synthetic_match_events(config: SyntheticMatchConfig = SyntheticMatchConfig()) -> list[tuple[Event, str | None]]:
    """The events of one synthetic match in log-time order, with the robot for each topic."""
    rng = np.random.default_rng([config.seed, STAGE_ID])
    end_ns = int(round(config.duration_s * NS_PER_S))
    out = Timeline()
    run = run_started(config.seed, config.team, "patrol", config.duration_s, config.run_id)
    out.add(run)
    out.add(CommandReceived(t_ns=0, command_id=1,
                            text="Black Samurai, build a cake on plate 1; Orange Shogun, go home"))
    for robot in OUR_ROBOTS:
        out.add(TreeGenerated(t_ns=0, robot=robot, command_id=1, xml=_TREE_XML, model_id="hand", base_hash="",
                              adapter_id="", adapter_hash="", decoding={}))
    out.add(LogLine(timestamp=Timestamp.from_ns(0), level=2, message="match started", name="llm_mars.sim",
                    file="", line=0))

    team_of = {r: config.team if r in OUR_ROBOTS else ("green" if config.team == "blue" else "blue") for r in ROBOTS}
    starts = {r: start_pose(r, team_of[r]) for r in ROBOTS}
    for i, robot in enumerate(ROBOTS):
        for t_ns in _stamps(config.truth_hz, end_ns, first_ns=0):
            out.add(truth_pose(t_ns, _truth(i, starts[robot], t_ns / NS_PER_S)), robot)
    for i, robot in enumerate(OUR_ROBOTS):
        prev = starts[robot]
        odom_ns = _stamps(config.odom_hz, end_ns)
        for t_ns in odom_ns:
            pose = _truth(i, starts[robot], t_ns / NS_PER_S)
            dx, dy, dyaw = _body_delta(prev, pose)
            dx += float(rng.normal(0.0, config.odom_noise_m))
            dy += float(rng.normal(0.0, config.odom_noise_m))
            out.add(wheel_odometry(t_ns, robot, dx, dy, dyaw, odom_ns.step / NS_PER_S))
            prev = pose
        if config.scan_hz > 0:
            for t_ns in _stamps(config.scan_hz, end_ns):
                ranges = _scan_ranges(_truth(i, starts[robot], t_ns / NS_PER_S), config.scan_beams)
                out.add(laser_scan(t_ns, robot, ranges, [30.0] * config.scan_beams), robot)
        tick_ns = _stamps(config.tick_hz, end_ns)
        for k, t_ns in enumerate(tick_ns):
            out.add(TreeTicked(t_ns=t_ns, robot=robot, tick=k + 1, status="RUNNING"))
        # Each node of the sequence runs for a third of the match.
        for j, (node_id, node_name) in enumerate(_NODES):
            t_start = int(j * end_ns / 3) + tick_ns.step
            out.add(NodeTransitioned(t_ns=t_start, robot=robot, node_id=node_id, node_name=node_name,
                                     node_type="Action", previous="IDLE", status="RUNNING"))
            t_done = int((j + 1) * end_ns / 3) - tick_ns.step
            status = "FAILURE" if (robot == "orange_shogun" and j == 2) else "SUCCESS"
            out.add(NodeTransitioned(t_ns=t_done, robot=robot, node_id=node_id, node_name=node_name,
                                     node_type="Action", previous="RUNNING", status=status,
                                     reason="plate occupied" if status == "FAILURE" else None))
            out.add(ActionOutcome(t_ns=t_done, robot=robot, action=node_name.lower(),
                                  phase="failed" if status == "FAILURE" else "succeeded"))
    if config.camera_hz > 0:
        for t_ns in _stamps(config.camera_hz, end_ns, first_ns=0):
            out.add(CompressedImage(timestamp=Timestamp.from_ns(t_ns), frame_id="camera", data=_jpeg(rng),
                                    format="jpeg"))

    # Layers taken and placed, the score rising with them.
    scores = {"blue": 0, "green": 0}
    for k in range(1, 10):
        t_ns = int(k * end_ns / 10)
        x, y = float(rng.uniform(0.3, 1.7)), float(rng.uniform(0.3, 2.7))
        out.add(ElementChanged(t_ns=t_ns, element_id=f"layer_brown_1_{k % 3}", kind="layer",
                               change="taken" if k % 2 else "placed", place="stack_brown_1" if k % 2 else
                               "plate_blue_1", holder="black_samurai" if k % 2 else None, x_m=x, y_m=y,
                               robot="black_samurai"))
        for team in ("blue", "green"):
            gained = int(rng.integers(0, 4))
            if gained:
                scores[team] += gained
                out.add(ScoreChanged(t_ns=t_ns, team=team, total=scores[team],
                                     breakdown={"layers": scores[team]}))
    t_c = int(0.42 * end_ns)
    out.add(CollisionDetected(t_ns=t_c, robot="orange_shogun", other="opponent_2", x_m=1.0, y_m=1.5))
    t_q = int(0.9 * end_ns)
    out.add(QuestionAsked(t_ns=t_q, question_id=1, text="What is Black Samurai doing?", robot="black_samurai",
                          at_ns=t_q))
    out.add(AnswerGiven(t_ns=t_q, question_id=1, text="Placing a cake on plate 1.", adapter="qa",
                        adapter_hash="", context_hash=""))
    out.add(MatchEnded(t_ns=end_ns, reason="time_up", scores=dict(scores),
                       breakdown={t: {"layers": s} for t, s in scores.items()}))

    # The recorded estimates: dead reckoning folded live, in log order, as a match would do.
    consumer = DeadReckoningConsumer()
    state = consumer.initial(run)
    with_estimates: list[tuple[Event, str | None]] = []
    for event, robot in out.events():
        with_estimates.append((event, robot))
        state, emitted = consumer.step(state, make_record(event, robot))
        with_estimates.extend(emitted)
    return with_estimates


def write_synthetic_match(path: str | os.PathLike[str], config: SyntheticMatchConfig = SyntheticMatchConfig()) -> Path:
    """Write one synthetic match log; returns its path."""
    with LogWriter(path) as log:
        for event, robot in synthetic_match_events(config):
            log.write(event, robot)
    return Path(path)
