"""What the overhead camera sees: robots by their ArUco markers, cakes by the Hough circle transform.

Robots. ``cv2.aruco.ArucoDetector`` (DICT_4X4_50, sub-pixel corner refinement)
finds each marker's four corners. The marker lies flat on the robot's top at a
known height (``sim.camera.ROBOT_TOP_HEIGHT_M``), so each corner's pixel ray is
intersected with that plane: the four field points give the robot's centre (their
mean) and heading (TL, TR are on the robot's forward side; see
``sim.camera.marker_corners_field``). With a known plane this is exact up to corner
noise, and better conditioned than a per-marker solvePnP at the grazing angles of
the far field.

Cakes. A cake is a stack of 1..3 layers (radius 6 cm, 2 cm each); the camera sees
its top (the top layer's colour) and its side (the renderer shades it as the
bottom layer's colour at 70 % brightness). Steps:

1. HSV thresholds split the frame into top pixels of each colour (full brightness)
   and cake pixels of any brightness (top or side).
2. The top mask is warped to a bird's-eye view of the plane z = 4 cm (the middle of
   the possible top heights), where every cake top is a circle of ~6 cm whatever
   the perspective; ``cv2.HoughCircles`` finds them there.
3. The top colour is the majority colour of the top pixels inside the circle.
4. Number of layers: the circle's centre fixes a ray from the camera; a cake of k
   layers has its top where that ray crosses z = 2k cm, and its silhouette in the
   image is the hull of its top disc and its bottom disc (z = 0). For k = 1, 2, 3
   the predicted silhouette is drawn and compared with the observed cake pixels
   around it (intersection over union); the best k wins. The cue is the height of
   the side band below the top, which is about f * 2 cm / distance per layer
   (~2 px per layer at the far end of the table, ~9 px near the camera): layer
   counts are reliable near the camera and less so far away.
5. The cake's field position is the ray's crossing at the chosen top height.

Everything here is deterministic (no random draws), and it does no I/O beyond
decoding the JPEG it is given.
"""
from __future__ import annotations

import base64
import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import cv2
import numpy as np

from ..field import load_field
from ..msgs.base import NS_PER_S, Event
from ..msgs.foxglove import CompressedImage
from ..msgs.perception import CakeDetection, CameraDetections, MarkerDetection
from ..msgs.run import RunStarted
from ..record import Record
from ..sim.camera import (ARUCO_DICT_ID, CAMERA, LAYER_RADIUS_M, LAYER_THICKNESS_M, ROBOT_TOP_HEIGHT_M,
                          CameraModel)
from . import kernels

COLOR_NAMES: tuple[str, ...] = ("brown", "yellow", "pink")
# Bird's-eye centres whose layer hypotheses are kept: cakes stay put between moves, so a match finds far
# fewer distinct ones than this; past this many (a long run over many logs) the store starts again.
_LAYER_CACHE_SIZE = 2048


class DetectionError(ValueError):
    """An image the detector cannot read."""


@dataclass(frozen=True)
class HsvRange:
    """A colour in OpenCV HSV (H 0..180, S and V 0..255).

    ``top_v_min``/``top_v_max`` separate the lit top from the shaded side."""

    h_min: int
    h_max: int
    s_min: int
    top_v_min: int
    top_v_max: int


@dataclass(frozen=True)
class DetectorConfig:
    # ArUco.
    aruco_dict_id: int = ARUCO_DICT_ID
    # Adaptive threshold windows (OpenCV's default: 3, 13 and 23 px, one contour pass each). The rendered
    # frames are sharp: the 3 px window alone finds every marker the three found (997 of 996 in 250
    # frames of the bench match, position error to the truth RMS 2.35 mm either way), in a third of
    # the time (2.54 -> 0.82 ms a frame, one thread).
    aruco_thresh_windows_px: tuple[int, int, int] = (3, 3, 10)  # min, max, step
    marker_height_m: float = ROBOT_TOP_HEIGHT_M
    # Cake colours. The renderer's: brown HSV (12,184,125), yellow (25,193,245), pink (166,122,250),
    # sides at 0.7 V; the red supports and cherries are H 0, the plates H 65 and 107, the mat S 30.
    hsv: tuple[tuple[str, HsvRange], ...] = (
        ("brown", HsvRange(6, 19, 100, 107, 170)),
        ("yellow", HsvRange(20, 35, 100, 209, 255)),
        ("pink", HsvRange(155, 175, 70, 213, 255)),
    )
    cake_v_min: int = 50  # any cake pixel, lit or shaded
    # Cake geometry (rules: 120 mm layers, 20 mm thick, at most 3 counted).
    layer_radius_m: float = LAYER_RADIUS_M
    layer_thickness_m: float = LAYER_THICKNESS_M
    max_layers: int = 3
    # Bird's-eye view for the Hough transform.
    birdseye_plane_z_m: float = 0.04
    birdseye_res_m: float = 0.004  # metres per pixel
    birdseye_margin_m: float = 0.05  # around the 2 x 3 m table
    hough_dp: float = 1.0
    hough_param1: float = 100.0  # Canny high threshold on the blurred 0/255 mask
    hough_param2: float = 11.0  # accumulator votes (in px) to accept a circle
    hough_min_dist_m: float = 0.09  # two cakes' centres are at least this far apart (touching: 0.12)
    hough_radius_range_m: tuple[float, float] = (0.045, 0.075)
    min_top_fill: float = 0.35  # share of the circle covered by top pixels of one colour
    layer_roi_margin_px: int = 3


@dataclass(frozen=True)
class _Geometry:
    """The camera model in the form the detector uses."""

    k_inv: np.ndarray  # (3, 3)
    r: np.ndarray  # (3, 3) field -> camera
    centre: np.ndarray  # (3,) camera centre in the field
    camera: CameraModel


def _geometry(camera: CameraModel) -> _Geometry:
    return _Geometry(np.linalg.inv(camera.k_matrix()), camera.r_matrix(), np.array(camera.position_m), camera)


def rays_to_plane(geo: _Geometry, pixels: np.ndarray, z_m: float) -> np.ndarray:
    """(K, 2) pixels -> (K, 3) field points where their rays cross the plane z = z_m."""
    rays = (np.column_stack((pixels, np.ones(len(pixels)))) @ geo.k_inv.T) @ geo.r  # (K, 3) field directions
    t = (z_m - geo.centre[2]) / rays[:, 2]
    return geo.centre + t[:, None] * rays


def marker_pose(geo: _Geometry, corners_px: np.ndarray, height_m: float) -> tuple[float, float, float]:
    """A marker's (x_m, y_m, yaw_rad) from its four pixel corners (ArUco order TL, TR, BR, BL)."""
    p = rays_to_plane(geo, corners_px.reshape(4, 2).astype(np.float64), height_m)[:, :2]
    tl, tr, br, bl = p
    fwd = (tl + tr - br - bl) / 2.0  # along the robot's x axis
    left = (tl + bl - tr - br) / 2.0  # along its y axis
    # Average the two axes' headings (left is forward turned by +90 deg).
    yaw = math.atan2(fwd[1] - left[0], fwd[0] + left[1])
    c = p.mean(axis=0)
    return float(c[0]), float(c[1]), yaw


def _birdseye_homography(geo: _Geometry, cfg: DetectorConfig) -> tuple[np.ndarray, tuple[int, int]]:
    """Homography image -> bird's-eye pixels of the plane z = birdseye_plane_z_m, and the bird's-eye size."""
    f = load_field()
    m, res = cfg.birdseye_margin_m, cfg.birdseye_res_m
    x0, y0, x1, y1 = -m, -m, f.width_m + m, f.length_m + m
    z = cfg.birdseye_plane_z_m
    world = np.array([(x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z)])
    img_pts = geo.camera.project(world).astype(np.float32)
    size = (int(round((x1 - x0) / res)), int(round((y1 - y0) / res)))
    bird = np.array([(0, 0), (size[0], 0), (size[0], size[1]), (0, size[1])], dtype=np.float32)
    return cv2.getPerspectiveTransform(img_pts, bird), size


def _sampled_box(homography: np.ndarray, bird_size: tuple[int, int], image_size: tuple[int, int],
                 margin_px: int = 2) -> tuple[int, int, int, int]:
    """(x0, y0, x1, y1): the part of the image a warp to the bird's-eye view reads, with a margin.

    A homography maps the bird's-eye rectangle to a convex quadrilateral, so the corners' source
    pixels bound every pixel it samples; the table is about two thirds of the frame."""
    w, h = bird_size
    corners = np.array([(0, 0, 1), (w - 1, 0, 1), (w - 1, h - 1, 1), (0, h - 1, 1)], dtype=np.float64).T
    src = np.linalg.inv(homography) @ corners
    x, y = src[0] / src[2], src[1] / src[2]
    width, height = image_size
    x0, y0 = max(int(np.floor(x.min())) - margin_px, 0), max(int(np.floor(y.min())) - margin_px, 0)
    x1 = min(int(np.ceil(x.max())) + margin_px + 1, width)
    y1 = min(int(np.ceil(y.max())) + margin_px + 1, height)
    return x0, y0, x1, y1


def _bird_to_field(u: float, v: float, cfg: DetectorConfig) -> tuple[float, float]:
    m, res = cfg.birdseye_margin_m, cfg.birdseye_res_m
    return -m + u * res, -m + v * res


def _unit_ring(n: int, radius_m: float) -> np.ndarray:
    """(2, n): radius * (cos, sin) of n angles around a circle."""
    a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return np.stack((radius_m * np.cos(a), radius_m * np.sin(a)))


def _rings(x: np.ndarray, y: np.ndarray, tops_m: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """(H, 2, n, 3) field points: for each hypothesis (x, y, top height), its bottom (z = 0) and
    top rings of ``ring`` (``_unit_ring``) around (x, y)."""
    out = np.empty((x.size, 2, ring.shape[1], 3))
    out[:, :, :, 0] = (x[:, None] + ring[0])[:, None, :]
    out[:, :, :, 1] = (y[:, None] + ring[1])[:, None, :]
    out[:, 0, :, 2] = 0.0
    out[:, 1, :, 2] = tops_m[:, None]
    return out


def _hue_luts(cfg: DetectorConfig) -> tuple[np.ndarray, ...]:
    """Lookup tables for ``CameraDetector._masks``: hue -> 1 + colour index (0: no colour's hue);
    and, by that label, the colour's S minimum and lit-top V minimum and maximum."""
    hue = np.zeros(256, np.uint8)
    s_min, v_min, v_max = (np.zeros(256, np.uint8) for _ in range(3))
    for i, (name, rng) in enumerate(cfg.hsv):
        if hue[rng.h_min : rng.h_max + 1].any():
            raise ValueError(f"DetectorConfig.hsv: the hue range of {name!r} overlaps another colour's")
        hue[rng.h_min : rng.h_max + 1] = i + 1
        s_min[i + 1], v_min[i + 1], v_max[i + 1] = rng.s_min, rng.top_v_min, rng.top_v_max
    return hue, s_min, v_min, v_max


@dataclass
class CameraDetector:
    """Stateless detection of markers and cakes in one frame (holds only precomputed geometry)."""

    config: DetectorConfig = field(default_factory=DetectorConfig)
    camera: CameraModel = CAMERA

    def __post_init__(self) -> None:
        self._geo = _geometry(self.camera)
        params = cv2.aruco.DetectorParameters()
        params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
        (params.adaptiveThreshWinSizeMin, params.adaptiveThreshWinSizeMax,
         params.adaptiveThreshWinSizeStep) = self.config.aruco_thresh_windows_px
        dictionary = cv2.aruco.getPredefinedDictionary(self.config.aruco_dict_id)
        self._aruco = cv2.aruco.ArucoDetector(dictionary, params)
        self._homography, self._bird_size = _birdseye_homography(self._geo, self.config)
        image_size = (self.camera.width_px, self.camera.height_px)
        self._mask_box = _sampled_box(self._homography, self._bird_size, image_size)
        self._hue_luts = _hue_luts(self.config)
        cfg = self.config
        self._layer_tops_m = np.arange(1, cfg.max_layers + 1) * cfg.layer_thickness_m  # (H,)
        self._ring_roi = _unit_ring(12, cfg.layer_radius_m)
        self._ring_hull = _unit_ring(24, cfg.layer_radius_m)
        robots = load_field().raw["robots"]
        self._marker_robot = {int(spec["marker_id"]): name for name, spec in robots.items()}
        self._layer_cache: dict[tuple[float, ...], Any] = {}  # ``_layer_hypotheses`` by point and frame size

    # -- robots -----------------------------------------------------------------------------------

    def detect_markers(self, bgr: np.ndarray) -> list[MarkerDetection]:
        gray = cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY)
        corners, ids, _ = self._aruco.detectMarkers(gray)
        if ids is None:
            return []
        out = []
        # Sorted by id: the output order must not depend on where in the image a marker was found.
        for marker_id, c in sorted(zip(ids.ravel().tolist(), corners), key=lambda item: item[0]):
            x, y, yaw = marker_pose(self._geo, np.asarray(c), self.config.marker_height_m)
            out.append(MarkerDetection(marker_id=int(marker_id), robot=self._marker_robot.get(int(marker_id)),
                                       x_m=x, y_m=y, yaw_rad=yaw))
        return out

    # -- cakes ------------------------------------------------------------------------------------

    def _masks(self, bgr: np.ndarray, box: tuple[int, int, int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Top label image (0 none, 1 + colour index) and the 0/1 mask of any cake pixel, over ``box``
        (x0, y0, x1, y1; default the whole frame), zero elsewhere.

        The thresholds of one ``cv2.inRange`` per colour and kind (a test holds them to it), in one
        compiled pass over the HSV pixels (``kernels.table_masks``): the colours' hue ranges are
        disjoint, so hue alone names the colour, whose S and V limits are then compared. The pixels
        are thresholded one by one, so the masks over a box are the frame's there: the detector
        thresholds only the part the bird's-eye view reads (``_mask_box``), a third less."""
        h, w = bgr.shape[:2]
        x0, y0, x1, y1 = box if box is not None else (0, 0, w, h)
        hsv = np.empty(bgr.shape, np.uint8)  # read only inside the box
        hsv[y0:y1, x0:x1] = cv2.cvtColor(bgr[y0:y1, x0:x1], cv2.COLOR_BGR2HSV)
        hue, s_min, v_min, v_max = self._hue_luts
        return kernels.table_masks(hsv, (x0, y0, x1, y1), hue, s_min, v_min, v_max, self.config.cake_v_min)

    def detect_cakes(self, bgr: np.ndarray) -> list[CakeDetection]:
        cfg = self.config
        labels, cake_mask = self._masks(bgr, self._mask_box)
        bird_labels = cv2.warpPerspective(labels, self._homography, self._bird_size, flags=cv2.INTER_NEAREST)
        top = cv2.GaussianBlur(cv2.compare(bird_labels, 0, cv2.CMP_GT), (5, 5), 1.5)  # 0/255 where a top is
        res = cfg.birdseye_res_m
        circles = cv2.HoughCircles(
            top, cv2.HOUGH_GRADIENT, dp=cfg.hough_dp, minDist=cfg.hough_min_dist_m / res,
            param1=cfg.hough_param1, param2=cfg.hough_param2,
            minRadius=int(cfg.hough_radius_range_m[0] / res),
            maxRadius=int(math.ceil(cfg.hough_radius_range_m[1] / res)),
        )
        if circles is None:
            return []
        out: list[CakeDetection] = []
        for u, v, r_px in circles[0].tolist():
            color, fill = self._top_color(bird_labels, u, v, r_px)
            if fill < cfg.min_top_fill:
                continue
            bx, by = _bird_to_field(u, v, cfg)
            z_ref = cfg.birdseye_plane_z_m
            layers, (x, y, z_top) = self._layers(cake_mask, bgr, (bx, by, z_ref))
            # The circle was measured on z_ref; at the top's true height it is scaled by the ratio of depths.
            scale = (self._geo.centre[2] - z_top) / (self._geo.centre[2] - z_ref)
            radius_m = float(r_px * res * scale)
            out.append(CakeDetection(x_m=x, y_m=y, radius_m=radius_m, top_color=color, layers=layers))
        # Stable order: by position, not by Hough's vote order.
        return sorted(out, key=lambda c: (round(c.y_m, 3), round(c.x_m, 3)))

    def _top_color(self, bird_labels: np.ndarray, u: float, v: float, r_px: float) -> tuple[str, float]:
        """The majority top colour inside the circle, and the share of the circle's pixels it covers."""
        n_labels = len(self.config.hsv) + 1
        counts = kernels.disc_counts(bird_labels, u, v, r_px, n_labels)
        total = max(int(counts[n_labels]), 1)
        best = int(np.argmax(counts[1:n_labels]))
        return self.config.hsv[best][0], float(counts[1 + best]) / total

    def _layers(
        self, cake_mask: np.ndarray, bgr: np.ndarray, ref_point: tuple[float, float, float]
    ) -> tuple[int, tuple[float, float, float]]:
        """The layer count whose predicted silhouette best matches the cake pixels; the top's field point."""
        hyps, box, preds = self._layer_hypotheses(ref_point, cake_mask.shape[:2])
        if box is None:
            _, x, y, z = hyps[0]
            return 1, (x, y, z)
        x0, y0, x1, y1 = box
        bx0, by0, bx1, by1 = self._mask_box
        if bx0 <= x0 and by0 <= y0 and x1 <= bx1 and y1 <= by1:
            observed = cake_mask[y0:y1, x0:x1]
        else:  # a cake at the table's edge: its ROI reaches past the masked part of the frame
            observed = self._masks(bgr[y0:y1, x0:x1])[1]
        # Only pixels some hypothesis could explain count (within a pixel of one): a neighbouring cake
        # in the ROI is not evidence. Intersections and unions of all hypotheses in one compiled pass.
        counts = kernels.silhouette_counts(preds, observed)
        best_k, best_iou, best_p = 1, -1.0, hyps[0][1:]
        for (k, x, y, z), (inter, union) in zip(hyps, counts.tolist()):
            iou = inter / union if union else 0.0
            if iou > best_iou:
                best_k, best_iou, best_p = k, iou, (x, y, z)
        return best_k, best_p

    def _layer_hypotheses(self, ref_point: tuple[float, float, float], frame_hw: tuple[int, int]) -> tuple[
            list[tuple[int, float, float, float]], tuple[int, int, int, int] | None, np.ndarray]:
        """For a circle's centre on the bird's-eye plane: each layer count's (k, x, y, top z), the image
        region of a frame of ``frame_hw`` pixels holding every hypothesis' silhouette (None: off the
        frame) and the silhouettes there (H, h, w) 0/1.

        Geometry alone (the camera, the config, the point), so it is kept by point: a cake that
        stays put is found at the same bird's-eye centre frame after frame, and its hypotheses are
        not drawn again (``_LAYER_CACHE_SIZE``). All hypotheses at once: one projection for the
        region's rings, one for the silhouettes' (eight cakes a frame made this a third of the
        detector when done point set by point set)."""
        key = (*ref_point, *frame_hw)
        cached = self._layer_cache.get(key)
        if cached is not None:
            return cached
        cfg, geo = self.config, self._geo
        c = geo.centre
        ray = np.asarray(ref_point) - c
        tops = self._layer_tops_m  # (H,) k layers' top heights
        p = c + ((tops - c[2]) / ray[2])[:, None] * ray  # (H, 3) where the ray crosses each top
        hyps = [(k + 1, float(p[k, 0]), float(p[k, 1]), float(tops[k])) for k in range(tops.size)]
        # One ROI holding every hypothesis' silhouette: its bottom and top rings (12 points each).
        px = geo.camera.project(_rings(p[:, 0], p[:, 1], tops, self._ring_roi).reshape(-1, 3))
        m = cfg.layer_roi_margin_px
        h, w = frame_hw
        x0, y0 = max(int(np.floor(px[:, 0].min())) - m, 0), max(int(np.floor(px[:, 1].min())) - m, 0)
        x1, y1 = min(int(np.ceil(px[:, 0].max())) + m + 1, w), min(int(np.ceil(px[:, 1].max())) + m + 1, h)
        if x1 <= x0 or y1 <= y0:
            out: tuple[list[tuple[int, float, float, float]], tuple[int, int, int, int] | None, np.ndarray] = (
                hyps, None, np.zeros((0, 0, 0), np.uint8))
        else:
            # Predicted silhouettes (0/1): the hull of the bottom and top discs (24 points each).
            hull_px = geo.camera.project(_rings(p[:, 0], p[:, 1], tops, self._ring_hull).reshape(-1, 3))
            hull_px = (hull_px - np.array((x0, y0), dtype=np.float64)).reshape(tops.size, -1, 2).astype(np.float32)
            preds = np.zeros((tops.size, y1 - y0, x1 - x0), np.uint8)
            for pred, pts in zip(preds, hull_px):
                hull = cv2.convexHull(pts)[:, 0, :]
                cv2.fillPoly(pred, [np.round(hull * 16).astype(np.int32)], 1, cv2.LINE_8, 4)
            preds.flags.writeable = False  # shared by every frame that finds this centre
            out = (hyps, (x0, y0, x1, y1), preds)
        if len(self._layer_cache) >= _LAYER_CACHE_SIZE:
            self._layer_cache.clear()
        self._layer_cache[key] = out
        return out

    # -- one frame --------------------------------------------------------------------------------

    def detect(self, jpeg: bytes) -> tuple[list[MarkerDetection], list[CakeDetection]]:
        bgr = decode_jpeg(jpeg)
        return self.detect_markers(bgr), self.detect_cakes(bgr)


def decode_jpeg(jpeg: bytes) -> np.ndarray:
    try:
        bgr = cv2.imdecode(np.frombuffer(jpeg, np.uint8), cv2.IMREAD_COLOR)
    except cv2.error:  # an empty buffer is an assertion in OpenCV, not a None
        bgr = None
    if bgr is None:
        raise DetectionError(f"not a decodable image ({len(jpeg)} bytes)")
    return bgr


@lru_cache(maxsize=1)
def default_detector() -> CameraDetector:
    return CameraDetector()


@dataclass(frozen=True)
class PerceptionConfig:
    detector: DetectorConfig = DetectorConfig()
    latency_s: float = 0.1  # exposure to detection: the CameraDetections event is stamped this much later


class PerceptionConsumer:
    """``/camera/image/compressed`` -> ``/camera/detections``, one event per frame.

    The event's ``frame_t_ns`` is the image's stamp (exposure) and its ``t_ns`` is
    ``latency_s`` later, when a real detector would have published it: a log
    reader delivers it to the localization at that time (log-time order)."""

    name = "perception"
    derived_topics: tuple[str, ...] = (CameraDetections.TOPIC,)
    input_topics: tuple[str, ...] = (CompressedImage.TOPIC,)  # a replay decodes only the frames
    stateless = True  # a frame's detections depend on the frame alone: a replay works ahead (replay.ahead)

    def __init__(self, config: PerceptionConfig | None = None) -> None:
        self.config = config or PerceptionConfig()
        default = self.config.detector == DetectorConfig()
        self._detector = default_detector() if default else CameraDetector(self.config.detector)

    @property
    def latency_ns(self) -> int:
        """How much later than its frame a detection is stamped."""
        return int(round(self.config.latency_s * NS_PER_S))

    def initial(self, run: RunStarted) -> None:
        return None

    def step(self, state: None, record: Record) -> tuple[None, list[tuple[Event, str | None]]]:
        event = record.event
        if not isinstance(event, CompressedImage):
            return state, []
        if event.format.lower() not in ("jpeg", "jpg"):
            raise DetectionError(f"{record.topic}: format {event.format!r} is not jpeg")
        try:
            jpeg = base64.b64decode(event.data, validate=True)
        except ValueError as e:
            raise DetectionError(f"{record.topic} at {event.stamp_ns()} ns: data is not base64 ({e})") from e
        markers, cakes = self._detector.detect(jpeg)
        frame_t = event.stamp_ns()
        det = CameraDetections(
            t_ns=frame_t + self.latency_ns,
            frame_t_ns=frame_t,
            markers=markers,
            cakes=cakes,
        )
        return state, [(det, None)]
