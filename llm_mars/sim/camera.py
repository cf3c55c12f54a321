"""The overhead camera: a pinhole model on the mast, and a fast OpenCV renderer.

Camera (``CAMERA``): centre at the mast (field.json ``camera_mast``: x 1.0, y 3.12,
height 1.0 m), looking at the field point (1.0, 2.6, 0) with no roll; the focal
length is the largest that keeps the whole table and every robot top in the
800 x 600 frame, with the principal point moved up or down to centre that view
vertically (a shifted-lens pinhole: cy != height/2). OpenCV convention: camera x right, y down, z forward;
``X_cam = R @ (X_field - C)``, ``pixel ~ K @ X_cam``; ``rvec_tvec()`` gives the
world->camera pose for cv2.solvePnP / projectPoints. No lens distortion.

Why this pose and 800 x 600: from a 1 m mast the far half of the table is seen at
a grazing angle; a steep optical axis with the far field near the image edge (where
a pinhole magnifies) keeps a far robot-top marker ~15 px tall, which cv2.aruco
finds; a flatter axis or a smaller frame loses the markers beyond y ~ 1 m.

Markers: ArUco ``DICT_4X4_50``, black square of ``MARKER_SIZE_M`` centred on the
robot top (a white disc of the robot's radius at ``ROBOT_TOP_HEIGHT_M``). The
marker's top edge faces the robot's forward axis: ArUco corners (TL, TR, BR, BL)
lie at robot-frame offsets (+h,+h), (+h,-h), (-h,-h), (-h,+h), h = size/2
(see ``marker_corners_field``).

Realism: marker corners jitter by ``CORNER_NOISE_PX`` (std), every pixel gets
uniform noise of +-``PIXEL_NOISE``, and the frame is JPEG-compressed. Robots
are drawn far to near, so a near robot occludes a far one.
"""
from __future__ import annotations

import base64
import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import cv2
import numpy as np

from ..field import load_field

ARUCO_DICT_ID: int = cv2.aruco.DICT_4X4_50
MARKER_SIZE_M: float = 0.18
ROBOT_TOP_HEIGHT_M: float = 0.35
ROBOT_RADIUS_M: float = 0.15
LAYER_THICKNESS_M: float = 0.02
LAYER_RADIUS_M: float = 0.06
JPEG_QUALITY: int = 85
PIXEL_NOISE: int = 3
CORNER_NOISE_PX: float = 0.5
COLORS_BGR: dict[str, tuple[int, int, int]] = {
    "brown": (35, 70, 125),
    "yellow": (60, 215, 245),
    "pink": (185, 130, 250),
}
_MAT_BGR = (150, 170, 160)
_PLATE_BGR = {"blue": (180, 90, 20), "green": (60, 150, 40)}


@dataclass(frozen=True)
class CameraModel:
    width_px: int
    height_px: int
    K: tuple[tuple[float, float, float], ...]  # intrinsics (3x3)
    R: tuple[tuple[float, float, float], ...]  # field -> camera rotation (3x3)
    position_m: tuple[float, float, float]  # camera centre in the field frame

    def k_matrix(self) -> np.ndarray:
        return np.array(self.K, dtype=np.float64)

    def r_matrix(self) -> np.ndarray:
        return np.array(self.R, dtype=np.float64)

    def rvec_tvec(self) -> tuple[np.ndarray, np.ndarray]:
        """World->camera pose for OpenCV (``X_cam = R X + t``)."""
        r = self.r_matrix()
        rvec, _ = cv2.Rodrigues(r)
        return rvec.ravel(), -r @ np.array(self.position_m)

    @cached_property
    def _arrays(self) -> tuple[np.ndarray, np.ndarray, tuple[float, float, float, float]]:
        """(position, R transposed, (fx, cx, fy, cy)), built once: every frame projects (read-only)."""
        position, r_t = np.array(self.position_m), self.r_matrix().T
        position.flags.writeable = r_t.flags.writeable = False
        return position, r_t, (self.K[0][0], self.K[0][2], self.K[1][1], self.K[1][2])

    def to_camera(self, points_m: np.ndarray) -> np.ndarray:
        """(N, 3) field points -> (N, 3) camera-frame points."""
        position, r_t, _ = self._arrays
        return (np.asarray(points_m, dtype=np.float64) - position) @ r_t

    def project(self, points_m: np.ndarray) -> np.ndarray:
        """(N, 3) field points -> (N, 2) pixel coordinates (points must be in front of the camera)."""
        c = self.to_camera(points_m)
        fx, cx, fy, cy = self._arrays[2]
        return np.stack([fx * c[:, 0] / c[:, 2] + cx, fy * c[:, 1] / c[:, 2] + cy], axis=1)


def _mast_camera(width_px: int = 800, height_px: int = 600, target_y_m: float = 2.8) -> CameraModel:
    f = load_field()
    mx, my = f.raw["camera_mast"]["xy"]
    centre = np.array([float(mx), float(my), float(f.raw["camera_mast"]["height_m"])])
    z = np.array([float(mx), target_y_m, 0.0]) - centre
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    r = np.stack([x, y, z])
    w, ln = f.width_m, f.length_m
    inset = ROBOT_RADIUS_M / 2.0
    pts = [(0, 0, 0), (w, 0, 0), (0, ln, 0), (w, ln, 0)] + [
        (px, py, ROBOT_TOP_HEIGHT_M) for px in (inset, w - inset) for py in (inset, ln - inset)
    ]
    cam = (np.array(pts, dtype=np.float64) - centre) @ r.T
    nx, ny = cam[:, 0] / cam[:, 2], cam[:, 1] / cam[:, 2]
    margin = 2.0
    focal = min((width_px / 2 - margin) / np.abs(nx).max(), (height_px - 2 * margin) / (ny.max() - ny.min()))
    focal = math.floor(focal * 10) / 10  # round numbers the log and the detector can share exactly
    cy = math.floor((margin - focal * ny.min()) * 10) / 10  # off-centre: the view is asymmetric vertically
    k = ((focal, 0.0, width_px / 2.0), (0.0, focal, cy), (0.0, 0.0, 1.0))
    return CameraModel(width_px, height_px, k, tuple(tuple(float(v) for v in row) for row in r),  # type: ignore[arg-type]
                       (float(centre[0]), float(centre[1]), float(centre[2])))


CAMERA: CameraModel = _mast_camera()


@dataclass(frozen=True)
class SceneRobot:
    marker_id: int
    x_m: float
    y_m: float
    yaw_rad: float


@dataclass(frozen=True)
class SceneCake:
    x_m: float
    y_m: float
    layers: tuple[str, ...]  # colours bottom -> top
    cherry: bool = False


@dataclass(frozen=True)
class CameraScene:
    """What the camera sees: robots (by marker) and cakes or stacks (as layer colours)."""

    robots: tuple[SceneRobot, ...]
    cakes: tuple[SceneCake, ...]


def marker_corners_field(x_m: float, y_m: float, yaw_rad: float,
                         size_m: float = MARKER_SIZE_M, height_m: float = ROBOT_TOP_HEIGHT_M) -> np.ndarray:
    """(4, 3) field coordinates of a robot's marker corners, ArUco order TL, TR, BR, BL."""
    out = np.empty((1, 4, 3))
    _marker_corners(np.array([[x_m]]), np.array([[y_m]]), [yaw_rad], out, size_m, height_m)
    return out[0]


def _marker_corners(xs: np.ndarray, ys: np.ndarray, yaws: list[float], out: np.ndarray,
                    size_m: float = MARKER_SIZE_M, height_m: float = ROBOT_TOP_HEIGHT_M) -> None:
    """The marker corners of robots at (R, 1) ``xs``, ``ys`` into ``out`` (R, 4, 3): robot-frame offsets
    (a, b) = (h, h), (h, -h), (-h, -h), (-h, h), rotated by the yaw (cos and sin from math) and moved."""
    h = size_m / 2.0
    a, b = np.array([h, h, -h, -h]), np.array([h, -h, -h, h])
    cos = np.array([math.cos(y) for y in yaws])[:, None]
    sin = np.array([math.sin(y) for y in yaws])[:, None]
    out[..., 0] = xs + cos * a - sin * b
    out[..., 1] = ys + sin * a + cos * b
    out[..., 2] = height_m


_SHIFT = 4  # sub-pixel bits for anti-aliased polygons
_CIRCLE = np.stack([np.cos(np.linspace(0, 2 * np.pi, 20, endpoint=False)),
                    np.sin(np.linspace(0, 2 * np.pi, 20, endpoint=False))], axis=1)


def _fill(img: np.ndarray, pixels: np.ndarray, color: tuple[int, int, int]) -> None:
    # rint is what np.round does with no decimals (half to even), without its wrapper
    cv2.fillPoly(img, [np.rint(pixels * (1 << _SHIFT)).astype(np.int32)], color, cv2.LINE_AA, _SHIFT)


def _disc(cx: float, cy: float, r: float, z: float) -> np.ndarray:
    pts = np.empty((len(_CIRCLE), 3))
    pts[:, 0] = cx + r * _CIRCLE[:, 0]
    pts[:, 1] = cy + r * _CIRCLE[:, 1]
    pts[:, 2] = z
    return pts


@lru_cache(maxsize=1)
def _background() -> np.ndarray:
    f = load_field()
    img = np.full((CAMERA.height_px, CAMERA.width_px, 3), 70, np.uint8)  # the floor around the table
    w, ln = f.width_m, f.length_m
    _fill(img, CAMERA.project(np.array([(0, 0, 0), (w, 0, 0), (w, ln, 0), (0, ln, 0)], float)), _MAT_BGR)
    half = float(f.raw["plate_size_m"]) / 2.0
    for name, (px, py) in f.plates.items():
        team = name.split("_")[1]
        quad = [(px - half, py - half, 0), (px + half, py - half, 0), (px + half, py + half, 0), (px - half, py + half, 0)]
        _fill(img, CAMERA.project(np.array(quad, float)), _PLATE_BGR[team])
    for spec in f.supports.values():
        cx, cy = spec["xy"]
        hx, hy = spec["size_m"][0] / 2.0, spec["size_m"][1] / 2.0
        quad = [(cx - hx, cy - hy, 0.02), (cx + hx, cy - hy, 0.02), (cx + hx, cy + hy, 0.02), (cx - hx, cy + hy, 0.02)]
        _fill(img, CAMERA.project(np.array(quad, float)), (40, 40, 160))
    bh = float(f.raw["border_height_m"])
    for a, b in (((0, 0), (w, 0)), ((w, 0), (w, ln)), ((0, ln), (w, ln)), ((0, 0), (0, ln))):
        quad = [(a[0], a[1], 0), (b[0], b[1], 0), (b[0], b[1], bh), (a[0], a[1], bh)]
        _fill(img, CAMERA.project(np.array(quad, float)), (30, 30, 30))
    return img


@lru_cache(maxsize=64)
def _marker_bitmap(marker_id: int, side_px: int = 60) -> np.ndarray:
    dictionary = cv2.aruco.getPredefinedDictionary(ARUCO_DICT_ID)
    return cv2.cvtColor(cv2.aruco.generateImageMarker(dictionary, marker_id, side_px), cv2.COLOR_GRAY2BGR)


@lru_cache(maxsize=1)
def _noise_bank() -> np.ndarray:
    """A fixed noise texture; each frame adds a randomly offset window of it (fast, seeded by offset)."""
    gen = np.random.default_rng([0, 304])
    return gen.integers(0, 2 * PIXEL_NOISE + 1, (CAMERA.height_px + 64) * CAMERA.width_px * 3, dtype=np.uint8)


@lru_cache(maxsize=8)
def _bitmap_corners(side: int) -> np.ndarray:
    """(4, 2) pixel-edge corners of a side x side bitmap, ArUco order."""
    return np.array([(-0.5, -0.5), (side - 0.5, -0.5), (side - 0.5, side - 0.5), (-0.5, side - 0.5)], np.float32)


def _draw_marker(img: np.ndarray, marker_id: int, corners_px: np.ndarray) -> None:
    bitmap = _marker_bitmap(marker_id)
    src = _bitmap_corners(bitmap.shape[0])
    xs, ys = corners_px.T.tolist()  # four corners: Python's min and floor are quicker than numpy's here
    x0, y0 = math.floor(min(xs)) - 1, math.floor(min(ys)) - 1
    x1, y1 = math.ceil(max(xs)) + 2, math.ceil(max(ys)) + 2
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, img.shape[1]), min(y1, img.shape[0])
    if x1 <= x0 or y1 <= y0:
        return
    h = cv2.getPerspectiveTransform(src, (corners_px - (x0, y0)).astype(np.float32))
    # The ROI is a view with the frame's row stride, which OpenCV takes as it is: the warp writes in place.
    roi = img[y0:y1, x0:x1]
    out = cv2.warpPerspective(bitmap, h, (x1 - x0, y1 - y0), flags=cv2.INTER_AREA, borderMode=cv2.BORDER_TRANSPARENT,
                              dst=roi)
    if out is not roi and not np.shares_memory(out, roi):  # an OpenCV that copied the view: write it back
        roi[:] = out


@lru_cache(maxsize=8)
def _field_with_cakes(cakes: tuple[SceneCake, ...]) -> np.ndarray:
    """The field with its cakes and stacks drawn, far to near (read-only).

    Cakes are always drawn under the robots, and they change only when an element
    moves (a handful of times a match), so each arrangement is drawn once and
    frames start from a copy of it.
    """
    img = _background().copy()
    cam_x, cam_y = CAMERA.position_m[:2]
    for cake in sorted(cakes, key=lambda k: -math.hypot(k.x_m - cam_x, k.y_m - cam_y)):
        if not cake.layers:
            continue
        top = LAYER_THICKNESS_M * len(cake.layers)
        side = np.vstack([_disc(cake.x_m, cake.y_m, LAYER_RADIUS_M, 0.0), _disc(cake.x_m, cake.y_m, LAYER_RADIUS_M, top)])
        hull = cv2.convexHull(CAMERA.project(side).astype(np.float32))[:, 0, :]
        _fill(img, hull, tuple(int(v * 0.7) for v in COLORS_BGR[cake.layers[0]]))  # type: ignore[arg-type]
        _fill(img, CAMERA.project(_disc(cake.x_m, cake.y_m, LAYER_RADIUS_M, top)), COLORS_BGR[cake.layers[-1]])
        if cake.cherry:
            _fill(img, CAMERA.project(_disc(cake.x_m, cake.y_m, 0.012, top + 0.02)), (20, 20, 200))
    img.flags.writeable = False
    return img


_N_RIM = len(_CIRCLE)


def _robot_points(robots: list[SceneRobot]) -> np.ndarray:
    """(R, 2 * rim + 4, 3) field points per robot: body bottom rim, top rim, marker corners."""
    pts = np.empty((len(robots), 2 * _N_RIM + 4, 3))
    xs = np.array([r.x_m for r in robots])[:, None]
    ys = np.array([r.y_m for r in robots])[:, None]
    rim_x, rim_y = xs + ROBOT_RADIUS_M * _CIRCLE[:, 0], ys + ROBOT_RADIUS_M * _CIRCLE[:, 1]  # (R, rim)
    for k, z in enumerate((0.0, ROBOT_TOP_HEIGHT_M)):
        rim = pts[:, k * _N_RIM:(k + 1) * _N_RIM]
        rim[..., 0], rim[..., 1], rim[..., 2] = rim_x, rim_y, z
    _marker_corners(xs, ys, [r.yaw_rad for r in robots], pts[:, 2 * _N_RIM:])  # every robot's at once
    return pts


@dataclass(frozen=True)
class FrameNoise:
    """A frame's random draws: each robot's marker-corner jitter (far to near) and the noise window's start.

    Drawn apart from the pixels so that a frame can be drawn later, elsewhere (a worker
    process), from the same draws: ``render_image(scene, rng)`` is
    ``draw_image(scene, frame_noise(scene, rng))``.
    """

    corners_px: tuple[np.ndarray, ...]  # (4, 2) per robot, in drawing order (far to near)
    window_start: int  # offset into the noise bank, in bytes


def frame_noise(scene: CameraScene, rng: np.random.Generator) -> FrameNoise:
    """The draws ``render_image`` makes, in its order: corners robot by robot, then the window."""
    corners = tuple(rng.normal(0.0, CORNER_NOISE_PX, (4, 2)) for _ in scene.robots)
    return FrameNoise(corners, int(rng.integers(0, 64 * CAMERA.width_px)) * 3)


def render_image(scene: CameraScene, rng: np.random.Generator) -> np.ndarray:
    """The frame as a BGR array (before JPEG)."""
    return draw_image(scene, frame_noise(scene, rng))


def draw_image(scene: CameraScene, noise: FrameNoise) -> np.ndarray:
    """The frame as a BGR array (before JPEG), from its draws."""
    img = _field_with_cakes(scene.cakes).copy()
    cam_x, cam_y = CAMERA.position_m[:2]
    robots = sorted(scene.robots, key=lambda r: -math.hypot(r.x_m - cam_x, r.y_m - cam_y))
    if robots:
        pixels = CAMERA.project(_robot_points(robots).reshape(-1, 3)).reshape(len(robots), -1, 2)
    for robot, px, jitter in zip(robots, pixels if robots else (), noise.corners_px):
        hull = cv2.convexHull(px[:2 * _N_RIM].astype(np.float32))[:, 0, :]
        _fill(img, hull, (55, 55, 55))
        _fill(img, px[_N_RIM:2 * _N_RIM], (235, 235, 235))
        _draw_marker(img, robot.marker_id, px[2 * _N_RIM:] + jitter)
    n = CAMERA.height_px * CAMERA.width_px * 3
    start = noise.window_start  # a contiguous window: a fast add
    cv2.add(img, _noise_bank()[start:start + n].reshape(img.shape), dst=img)
    return cv2.subtract(img, (PIXEL_NOISE, PIXEL_NOISE, PIXEL_NOISE, 0), dst=img)


def encode_jpeg(img: np.ndarray) -> bytes:
    """A frame's JPEG bytes (what CompressedImage carries, base64-encoded)."""
    ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
    if not ok:
        raise RuntimeError("cv2.imencode failed to encode the camera frame")
    return buf.tobytes()


def render_frame(scene: CameraScene, rng: np.random.Generator) -> bytes:
    """The frame as JPEG bytes (what CompressedImage carries, base64-encoded)."""
    return encode_jpeg(render_image(scene, rng))


def frame_data(scene: CameraScene, noise: FrameNoise) -> bytes:
    """The frame drawn from its draws, as CompressedImage's data: base64 of the JPEG (ASCII bytes)."""
    return base64.b64encode(encode_jpeg(draw_image(scene, noise)))
