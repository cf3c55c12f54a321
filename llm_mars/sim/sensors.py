"""Sensor models: wheel odometry, 2D LiDAR, ground truth, overhead camera.

Each model reads the world's truth at its sample time and returns a typed event.
Noise comes from the generator the simulation passes in (one per sensor stage);
draws happen in a fixed order (robots in name order), so a seed fixes every reading.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..msgs.base import NS_PER_S
from ..msgs.foxglove import CompressedImage, LaserScan, Pose, Timestamp, TruthPose
from ..msgs.sensors import WheelOdometry
from ..perception.render import CameraScene, FrameNoise, SceneCake, SceneRobot, frame_data, frame_noise
from .config import LidarConfig, OdometryConfig
from .field import Field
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

def _support_boxes(f: Field) -> np.ndarray:
    """(B, 4) axis-aligned boxes (x_min, y_min, x_max, y_max): the cherry supports."""
    boxes = []
    for spec in f.supports.values():
        cx, cy = spec["xy"]
        hx, hy = spec["size_m"][0] / 2.0, spec["size_m"][1] / 2.0
        boxes.append((cx - hx, cy - hy, cx + hx, cy + hy))
    return np.array(boxes, dtype=np.float64).reshape(-1, 4)


# The ray helpers take beams as (..., N) arrays (a leading axis per robot) and expect the caller to
# ignore numpy's divide and invalid warnings: a beam parallel to a wall has an infinite inverse.

def _ray_inside_box(ox: np.ndarray, oy: np.ndarray, inv_dx: np.ndarray, inv_dy: np.ndarray,
                    box: tuple[float, float, float, float]) -> np.ndarray:
    """(..., N) distance at which rays starting inside an axis-aligned box leave it (the table's border)."""
    x0, y0, x1, y1 = box
    tx = np.maximum((x0 - ox) * inv_dx, (x1 - ox) * inv_dx)  # the x wall the ray heads for
    ty = np.maximum((y0 - oy) * inv_dy, (y1 - oy) * inv_dy)
    return np.fmin(tx, ty)


def _ray_boxes(ox: np.ndarray, oy: np.ndarray, inv_dx: np.ndarray, inv_dy: np.ndarray,
               boxes: np.ndarray) -> np.ndarray:
    """(..., N) nearest entry distance into (B, 4) axis-aligned boxes from outside (slab method; inf: none)."""
    if len(boxes) == 0:
        return np.full(ox.shape, np.inf)
    # (B, ..., N): the beams run along the fast axis, so each operation is a few long loops.
    walls = boxes.reshape(boxes.shape + (1,) * ox.ndim)
    ax, bx = (walls[:, 0] - ox) * inv_dx, (walls[:, 2] - ox) * inv_dx
    ay, by = (walls[:, 1] - oy) * inv_dy, (walls[:, 3] - oy) * inv_dy
    near = np.maximum(np.minimum(ax, bx), np.minimum(ay, by))
    far = np.minimum(np.maximum(ax, bx), np.maximum(ay, by))
    ok = (near <= far) & (near > 1e-9)
    return np.where(ok, near, np.inf).min(axis=0)


def _ray_circles(ox: np.ndarray, oy: np.ndarray, dx: np.ndarray, dy: np.ndarray, circles: np.ndarray) -> np.ndarray:
    """(..., K, N) hit distance on (..., K, 3) circles (x, y, r) of rays (..., N), entering from outside (inf: none)."""
    ox, oy = ox[..., None, :], oy[..., None, :]
    qx, qy = circles[..., 0:1] - ox, circles[..., 1:2] - oy
    b = qx * dx[..., None, :] + qy * dy[..., None, :]
    disc = b * b - (qx * qx + qy * qy - circles[..., 2:3] ** 2)
    t = b - np.sqrt(disc)
    return np.where((disc >= 0.0) & (t > 1e-9), t, np.inf)


def _uniform_into(rng: np.random.Generator, low: float, high: float, out: np.ndarray) -> None:
    """``out[:] = rng.uniform(low, high, out.shape)``, drawn in place (numpy computes low + (high - low) * u)."""
    rng.random(out=out)
    out *= high - low
    out += low


_SENSOR_AT_ORIGIN = Pose.planar(0.0, 0.0, 0.0)  # the scan's frame is the robot's (a frozen model: shared)


@dataclass
class LidarModel:
    """A spinning 2D LiDAR on each of our robots, beams taken while the robot moves.

    What it sees: the table's border and the cherry supports, the other robots
    (0.15 m cylinders) and our team's three beacons (0.1 m retroreflective
    cylinders: intensity >= 200). The beacon masts stand taller than the 70 mm
    border, so a beam pointing at a beacon returns the beacon unless a robot is in
    front of it (a 2.5D simplification of a scan plane above the border).
    """

    config: LidarConfig
    field: Field
    team: str
    rng: np.random.Generator
    border: tuple[float, float, float, float] = field(init=False)
    supports: np.ndarray = field(init=False)
    beacons: np.ndarray = field(init=False)
    angles: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.border = (0.0, 0.0, self.field.width_m, self.field.length_m)
        self.supports = _support_boxes(self.field)
        r = float(self.field.raw["beacons"]["diameter_m"]) / 2.0
        self.beacons = np.array([(x, y, r) for x, y in self.field.raw["beacons"][self.team]], dtype=np.float64)
        n = self.config.beams
        self.angles = 2.0 * np.pi * np.arange(n) / n
        self._beam_offsets_ns = (n - 1 - np.arange(n)) * (self.config.scan_time_s * 1e9 / n)  # before the scan end
        self._end_angle = float(2.0 * np.pi * (n - 1) / n)

    def scan(self, robot: str, t_end_ns: int, history: tuple[np.ndarray, ...], others: np.ndarray) -> LaserScan:
        """history: (times_ns, x, y, unwrapped yaw) of this robot; others: (K, 3) robot circles."""
        return self.scan_many(t_end_ns, [(robot, history, others)])[0]

    def scan_many(self, t_end_ns: int,
                  scans: list[tuple[str, tuple[np.ndarray, ...], np.ndarray]]) -> list[LaserScan]:
        """Scans of several robots ending at the same time, as ``scan`` gives them one by one.

        The geometry runs on (robots, beams) arrays at once (numpy's per-call cost is most
        of a scan's); the noise is drawn robot by robot in list order, as separate scans
        would draw it. Every robot must see the same number of others.
        """
        cfg = self.config
        n = cfg.beams
        beam_t = t_end_ns - self._beam_offsets_ns
        r_count = len(scans)
        ox, oy, theta = np.empty((r_count, n)), np.empty((r_count, n)), np.empty((r_count, n))  # (R, N)
        k = len(scans[0][2])
        circles = np.empty((r_count, k + len(self.beacons), 3))  # rows [0, K): the other robots, then the beacons
        circles[:, k:] = self.beacons
        for i, (_, (times, hx, hy, hyaw), others) in enumerate(scans):
            ox[i], oy[i], theta[i] = np.interp(beam_t, times, hx), np.interp(beam_t, times, hy), np.interp(beam_t, times, hyaw)
            circles[i, :k] = others
        theta += self.angles
        with np.errstate(divide="ignore", invalid="ignore"):
            dx, dy = np.cos(theta), np.sin(theta)
            inv_dx, inv_dy = 1.0 / dx, 1.0 / dy
            hit_static = np.minimum(_ray_inside_box(ox, oy, inv_dx, inv_dy, self.border),
                                    _ray_boxes(ox, oy, inv_dx, inv_dy, self.supports))
            hit = _ray_circles(ox, oy, dx, dy, circles)  # (R, K + beacons, N)
        hit_robot = hit[:, :k].min(axis=1, initial=np.inf)
        hit_beacon = hit[:, k:].min(axis=1, initial=np.inf)
        on_beacon = hit_beacon < hit_robot
        rng_m = np.where(on_beacon, hit_beacon, np.minimum(hit_static, hit_robot))
        gauss, dropped, bright, dim = (np.empty((r_count, n)) for _ in range(4))
        for i in range(r_count):  # robot by robot, in the order separate scans draw
            # The draws of normal(0, 1, n), random(n), uniform(205, 250, n) and uniform(10, 55, n), made
            # into the rows: numpy's normal(0, 1) is 0 + 1 * standard_normal() and uniform(a, b) is
            # a + (b - a) * random(), the same values from the same stream.
            self.rng.standard_normal(n, out=gauss[i])
            self.rng.random(n, out=dropped[i])
            _uniform_into(self.rng, 205.0, 250.0, bright[i])
            _uniform_into(self.rng, 10.0, 55.0, dim[i])
        finite = np.isfinite(rng_m)
        noisy = rng_m + gauss * (cfg.noise_base_m + cfg.noise_frac * np.where(finite, rng_m, 0.0))
        lost = (dropped < cfg.dropout_prob) | ~finite | (noisy < cfg.range_min_m) | (noisy > cfg.range_max_m)
        ranges = np.where(lost, 0.0, np.round(noisy, 4)).tolist()
        intensity = np.where(lost, 0.0, np.round(np.where(on_beacon, bright, dim), 1)).tolist()
        stamp = Timestamp.from_ns(t_end_ns)
        # Built without validation: every field already has its type (models, str, Python floats from
        # tolist), and checking 720 floats a scan one by one costs more than the rest of the scan's Python.
        return [LaserScan.model_construct(timestamp=stamp, frame_id=f"{robot}/laser", pose=_SENSOR_AT_ORIGIN,
                                          start_angle=0.0, end_angle=self._end_angle, ranges=r, intensities=i)
                for (robot, _, _), r, i in zip(scans, ranges, intensity)]


# ------------------------------------------------------------------ camera

def camera_scene(world: World) -> CameraScene:
    """What the overhead camera sees now: every spawned robot's marker, stacks and cakes on the field."""
    markers = world.field.raw["robots"]
    robots = tuple(SceneRobot(int(markers[r.name]["marker_id"]), r.x_m, r.y_m, r.yaw_rad)
                   for r in sorted(world.robots.values(), key=lambda r: r.name))
    cakes = [SceneCake(float(world.field.stacks[s]["xy"][0]), float(world.field.stacks[s]["xy"][1]),
                       tuple(layer_color(l) for l in layers))
             for s, layers in world.stacks.items() if layers]
    cakes += [SceneCake(k.x_m, k.y_m, tuple(k.colors), k.cherry is not None) for k in world.cakes if k.layers]
    return CameraScene(robots, tuple(cakes))


@dataclass(frozen=True)
class CameraShot:
    """A frame taken but not yet drawn: what the camera saw at ``t_ns`` and the frame's random draws.

    Drawing it needs nothing else, so it can be drawn later or in another process
    (``llm_mars.sim.camera_worker``) and still give the frame ``camera_event`` gives.
    """

    t_ns: int
    scene: CameraScene
    noise: FrameNoise


def camera_shot(t_ns: int, world: World, rng: np.random.Generator) -> CameraShot:
    scene = camera_scene(world)
    return CameraShot(t_ns, scene, frame_noise(scene, rng))


def camera_image(t_ns: int, data: bytes) -> CompressedImage:
    """The logged frame, from ``frame_data``'s base64 bytes."""
    return CompressedImage(timestamp=Timestamp.from_ns(t_ns), frame_id="camera",
                           data=data.decode("ascii"), format="jpeg")


def camera_event(t_ns: int, world: World, rng: np.random.Generator) -> CompressedImage:
    shot = camera_shot(t_ns, world, rng)
    return camera_image(t_ns, frame_data(shot.scene, shot.noise))
