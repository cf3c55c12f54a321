"""Sensor models: wheel odometry, 2D LiDAR, ground truth, overhead camera.

Each model reads the world's truth at its sample time and returns a typed event.
Noise comes from the generator the simulation passes in (one per sensor stage);
draws happen in a fixed order (robots in name order), so a seed fixes every reading.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..field import Field
from ..msgs.base import NS_PER_S, Event
from ..msgs.foxglove import (CompressedImage, FrameTransform, LaserScan, Pose, Quaternion, Timestamp, TruthPose,
                             Vector3)
from ..msgs.sensors import WheelOdometry
from .camera import CameraScene, FrameNoise, SceneCake, SceneRobot, frame_data, frame_noise
from .config import LidarConfig, OdometryConfig
from .lidar_rays import LidarGeometry, beam_layout
from .world import World, layer_color

PoseT = tuple[float, float, float]  # x [m], y [m], yaw [rad]


def truth_event(t_ns: int, pose: PoseT, stamp: Timestamp | None = None) -> TruthPose:
    """``stamp``: ``Timestamp.from_ns(t_ns)`` when the caller has it (a frozen model: the robots' poses
    at one time share it, and it is not validated again)."""
    # One validation of the nested dict (the same values Timestamp.from_ns and Pose.planar give):
    # 16,000 truth poses per 100 s, and five model constructions each cost a third more.
    x, y, yaw = pose
    return TruthPose.model_validate({
        "timestamp": stamp if stamp is not None else {"sec": t_ns // NS_PER_S, "nsec": t_ns % NS_PER_S},
        "frame_id": "field",
        "pose": {"position": {"x": x, "y": y, "z": 0.0},
                 "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2.0), "w": math.cos(yaw / 2.0)}}})


# ------------------------------------------------------------------ odometry

# Three omni wheels at these angles around the centre, rolling tangentially.
_WHEEL_ANGLES_RAD = (math.radians(60.0), math.radians(180.0), math.radians(300.0))
_WHEEL_BASE_M = 0.12
_J = np.array([[-math.sin(a), math.cos(a), _WHEEL_BASE_M] for a in _WHEEL_ANGLES_RAD])  # body (dx,dy,dyaw) -> wheels
_J_INV = np.linalg.inv(_J)


@dataclass
class WheelOdometryModel:
    """Encoder noise per wheel, a fixed per-robot wheel-scale and heading-drift error, and slips.

    The reading is the displacement in the body frame of the robot at the previous
    reading (dx forward, dy left), and the yaw change.
    """

    robot: str
    config: OdometryConfig
    rng: np.random.Generator
    last_pose: PoseT
    last_t_ns: int
    wheel_bias: np.ndarray = field(init=False)
    drift_radpm: float = field(init=False)

    def __post_init__(self) -> None:
        self.wheel_bias = self.rng.normal(0.0, self.config.wheel_bias_frac, 3)
        self.drift_radpm = float(self.rng.normal(0.0, self.config.heading_drift_radpm))
        self._wheel_scale = 1.0 + self.wheel_bias  # the fixed part of each reading's wheel factor

    def read(self, t_ns: int, pose: PoseT, cmd_body: tuple[float, float, float],
             hard_accel: bool, touching_robot: bool) -> WheelOdometry:
        x0, y0, yaw0 = self.last_pose
        dt_s = (t_ns - self.last_t_ns) / 1e9
        c, s = math.cos(yaw0), math.sin(yaw0)
        wx, wy = pose[0] - x0, pose[1] - y0
        true = np.array([c * wx + s * wy, -s * wx + c * wy, math.atan2(math.sin(pose[2] - yaw0), math.cos(pose[2] - yaw0))])
        cfg = self.config
        slip = self.rng.random()
        # uniform(0, max) is 0 + max * random() in numpy: the same draw and value, without uniform's overhead
        gain = cfg.slip_gain_max * self.rng.random()
        if touching_robot and slip < cfg.slip_prob_contact:
            # Pushing against another robot: the wheels turn although the robot hardly moves.
            true = true + np.array(cmd_body) * dt_s * (1.0 - gain)
        elif hard_accel and slip < cfg.slip_prob_hard_accel:
            true = true * (1.0 + gain)
        wheels = _J @ true
        noisy = wheels * (self._wheel_scale + self.rng.normal(0.0, cfg.wheel_noise_frac, 3))
        dx, dy, dyaw = (_J_INV @ noisy).tolist()
        dyaw += self.drift_radpm * math.hypot(dx, dy)
        self.last_pose, self.last_t_ns = pose, t_ns
        inv = 1.0 / dt_s if dt_s > 0 else 0.0
        return WheelOdometry(t_ns=t_ns, robot=self.robot, dx_m=dx, dy_m=dy, dyaw_rad=dyaw,
                             vx_mps=dx * inv, vy_mps=dy * inv, wz_radps=dyaw * inv)


# ------------------------------------------------------------------ lidar

_SENSOR_AT_ORIGIN = Pose.planar(0.0, 0.0, 0.0)  # the scan's frame is the robot's (a frozen model: shared)
FIELD_FRAME = "field"  # frame F, the one poses and paths are given in


@dataclass(frozen=True, eq=False)
class LidarShot:
    """Scans taken but not yet computed: the rays' poses, what they can hit, and the generator of their draws.

    Like a CameraShot it needs nothing else, so its returns can be computed later or in
    another process (``develop``) and give the scans ``LidarModel.scan_many`` gives, as long as
    the shots of one generator are developed in the order they were taken (the draws are made
    when a shot is developed; the sensor worker gets the generator with its first shot).
    """

    t_ns: int
    geometry: LidarGeometry
    scans: tuple[tuple[str, tuple[np.ndarray, ...], np.ndarray], ...]  # (robot, history, others) each
    rng: np.random.Generator

    def develop(self) -> tuple[list[list[float]], list[list[float]]]:
        ranges, intensities = self.geometry.drawn_returns(self.t_ns, self.scans, self.rng)
        return ranges.tolist(), intensities.tolist()

    def events(self, returns: tuple[list[list[float]], list[list[float]]]) -> list[tuple[Event, str | None]]:
        """The scans (each on its robot's topic), then the transforms that place their frames (on /tf)."""
        robots = tuple(robot for robot, _, _ in self.scans)
        scans: list[tuple[Event, str | None]] = list(zip(laser_scans(self.t_ns, self.geometry.config, robots, returns),
                                                         robots))
        return scans + [(tf, None) for tf in laser_frames(self.t_ns, self.scans)]


def laser_frames(t_end_ns: int, scans: tuple[tuple[str, tuple[np.ndarray, ...], np.ndarray], ...]) -> list[FrameTransform]:
    """field -> <robot>/laser at the end of each scan, from the pose the scan was taken at: what a viewer
    (Foxglove's 3D panel) needs to place a scan. For viewers only, like /truth: no robot reads /tf."""
    stamp = Timestamp.from_ns(t_end_ns)
    out = []
    for robot, history, _ in scans:
        times, xs, ys, yaws = history[:4]
        t = float(t_end_ns)
        x, y, yaw = (float(np.interp(t, times, v)) for v in (xs, ys, yaws))
        out.append(FrameTransform(timestamp=stamp, parent_frame_id=FIELD_FRAME, child_frame_id=f"{robot}/laser",
                                  translation=Vector3(x=x, y=y, z=0.0), rotation=Quaternion.from_yaw(yaw)))
    return out


def laser_scans(t_end_ns: int, config: LidarConfig, robots: tuple[str, ...],
                returns: tuple[list[list[float]], list[list[float]]]) -> list[LaserScan]:
    stamp = Timestamp.from_ns(t_end_ns)
    end_angle = beam_layout(config.beams, config.scan_time_s)[2]
    # Built without validation: every field already has its type (models, str, Python floats from
    # tolist), and checking 720 floats a scan one by one costs more than the rest of the scan's Python.
    return [LaserScan.model_construct(timestamp=stamp, frame_id=f"{robot}/laser", pose=_SENSOR_AT_ORIGIN,
                                      start_angle=0.0, end_angle=end_angle, ranges=r, intensities=i)
            for robot, r, i in zip(robots, *returns)]


class LidarModel:
    """A spinning 2D LiDAR on each of our robots, beams taken while the robot moves.

    What it sees: the table's border and the cherry supports, the other robots
    (0.15 m cylinders) and our team's three beacons (0.1 m retroreflective
    cylinders: intensity >= 200). The beacon masts stand taller than the 70 mm
    border, so a beam pointing at a beacon returns the beacon unless a robot is in
    front of it (a 2.5D simplification of a scan plane above the border).
    """

    def __init__(self, config: LidarConfig, f: Field, team: str, rng: np.random.Generator) -> None:
        self.geometry = LidarGeometry.of(config, f, team)
        self.rng = rng

    def scan(self, robot: str, t_end_ns: int, history: tuple[np.ndarray, ...], others: np.ndarray) -> LaserScan:
        """history: (times_ns, x, y, unwrapped yaw) of this robot; others: (K, 3) robot circles."""
        return self.scan_many(t_end_ns, [(robot, history, others)])[0]

    def scan_many(self, t_end_ns: int,
                  scans: list[tuple[str, tuple[np.ndarray, ...], np.ndarray]]) -> list[LaserScan]:
        """Scans of several robots ending at the same time, as ``scan`` gives them one by one."""
        shot = self.shot(t_end_ns, scans)
        return [event for event, _ in shot.events(shot.develop()) if isinstance(event, LaserScan)]

    def shot(self, t_end_ns: int, scans: list[tuple[str, tuple[np.ndarray, ...], np.ndarray]]) -> LidarShot:
        """The scans' shot: their rays, and this LiDAR's generator for their draws."""
        return LidarShot(t_end_ns, self.geometry, tuple(scans), self.rng)


# ------------------------------------------------------------------ camera

def camera_scene(world: World) -> CameraScene:
    """What the overhead camera sees now: every spawned robot's marker, stacks and cakes on the field."""
    markers = world.field.raw["robots"]
    robots = tuple(SceneRobot(int(markers[r.name]["marker_id"]), r.x_m, r.y_m, r.yaw_rad)
                   for r in sorted(world.robots.values(), key=lambda r: r.name))
    cakes = [SceneCake(float(world.field.stacks[s]["xy"][0]), float(world.field.stacks[s]["xy"][1]),
                       tuple(layer_color(layer) for layer in layers))
             for s, layers in world.stacks.items() if layers]
    cakes += [SceneCake(k.x_m, k.y_m, tuple(k.colors), k.cherry is not None) for k in world.cakes if k.layers]
    return CameraScene(robots, tuple(cakes))


@dataclass(frozen=True)
class CameraShot:
    """A frame taken but not yet drawn: what the camera saw at ``t_ns`` and the frame's random draws.

    Drawing it needs nothing else, so it can be drawn later or in another process
    (``llm_mars.sim.sensor_worker``) and still give the frame ``camera_event`` gives.
    """

    t_ns: int
    scene: CameraScene
    noise: FrameNoise

    def develop(self) -> bytes:
        """The frame's data (base64 of the JPEG)."""
        return frame_data(self.scene, self.noise)

    def events(self, data: bytes) -> list[tuple[CompressedImage, None]]:
        return [(camera_image(self.t_ns, data), None)]


def camera_shot(t_ns: int, world: World, rng: np.random.Generator) -> CameraShot:
    scene = camera_scene(world)
    return CameraShot(t_ns, scene, frame_noise(scene, rng))


def camera_image(t_ns: int, data: bytes) -> CompressedImage:
    """The logged frame, from ``frame_data``'s base64 bytes."""
    return CompressedImage(timestamp=Timestamp.from_ns(t_ns), frame_id="camera",
                           data=data.decode("ascii"), format="jpeg")


def camera_event(t_ns: int, world: World, rng: np.random.Generator) -> CompressedImage:
    shot = camera_shot(t_ns, world, rng)
    return camera_image(t_ns, shot.develop())
