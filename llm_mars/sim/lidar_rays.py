"""The LiDAR's rays: what a scan's beams hit, and its returns from its random draws.

Plain numpy and no event models, so that a scan's returns can be computed in the
sensor worker's process as well as in the match's (``sensors.LidarShot``): the
draws are made from the LiDAR's generator wherever the shots are developed, in
the order they were taken.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from ..field import Field
from .config import LidarConfig


def support_boxes(f: Field) -> np.ndarray:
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


@lru_cache(maxsize=8)
def beam_layout(n: int, scan_time_s: float) -> tuple[np.ndarray, np.ndarray, float]:
    """(angles, offsets before the scan's end in ns, end angle) of a scan of n beams."""
    angles = 2.0 * np.pi * np.arange(n) / n
    offsets_ns = (n - 1 - np.arange(n)) * (scan_time_s * 1e9 / n)
    return angles, offsets_ns, float(2.0 * np.pi * (n - 1) / n)


@dataclass(frozen=True, eq=False)
class LidarGeometry:
    """What our LiDARs can hit, and how a scan's rays and draws become its returns (no randomness here).

    Small and picklable: a LidarShot carries it to wherever its returns are computed.
    """

    config: LidarConfig
    border: tuple[float, float, float, float]  # the table, (x_min, y_min, x_max, y_max)
    supports: np.ndarray  # (B, 4) boxes
    beacons: np.ndarray  # (3, 3) our team's beacons (x, y, r)

    @classmethod
    def of(cls, config: LidarConfig, f: Field, team: str) -> LidarGeometry:
        r = float(f.raw["beacons"]["diameter_m"]) / 2.0
        beacons = np.array([(x, y, r) for x, y in f.raw["beacons"][team]], dtype=np.float64)
        return cls(config, (0.0, 0.0, f.width_m, f.length_m), support_boxes(f), beacons)

    def drawn_returns(self, t_end_ns: int, scans: tuple[tuple[str, tuple[np.ndarray, ...], np.ndarray], ...],
                      rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """``returns`` with the scans' noise drawn from ``rng`` now (where a shot is developed)."""
        return self.returns(t_end_ns, scans, draw_scan_noise(rng, len(scans), self.config.beams))

    def returns(self, t_end_ns: int, scans: tuple[tuple[str, tuple[np.ndarray, ...], np.ndarray], ...],
                noise: ScanNoise) -> tuple[np.ndarray, np.ndarray]:
        """The (R, N) ranges and intensities of the scans (0 where lost), from the rays' geometry and the draws.

        The geometry runs on (robots, beams) arrays at once (numpy's per-call cost is most of a
        scan's). Every robot must see the same number of others."""
        cfg = self.config
        n = cfg.beams
        angles, offsets_ns, _ = beam_layout(n, cfg.scan_time_s)
        beam_t = t_end_ns - offsets_ns
        r_count = len(scans)
        ox, oy, theta = np.empty((r_count, n)), np.empty((r_count, n)), np.empty((r_count, n))  # (R, N)
        k = len(scans[0][2])
        circles = np.empty((r_count, k + len(self.beacons), 3))  # rows [0, K): the other robots, then the beacons
        circles[:, k:] = self.beacons
        for i, (_, (times, hx, hy, hyaw), others) in enumerate(scans):
            ox[i], oy[i], theta[i] = np.interp(beam_t, times, hx), np.interp(beam_t, times, hy), np.interp(beam_t, times, hyaw)
            circles[i, :k] = others
        theta += angles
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
        finite = np.isfinite(rng_m)
        noisy = rng_m + noise.gauss * (cfg.noise_base_m + cfg.noise_frac * np.where(finite, rng_m, 0.0))
        lost = (noise.dropped < cfg.dropout_prob) | ~finite | (noisy < cfg.range_min_m) | (noisy > cfg.range_max_m)
        ranges = np.where(lost, 0.0, np.round(noisy, 4))
        intensity = np.where(lost, 0.0, np.round(np.where(on_beacon, noise.bright, noise.dim), 1))
        return ranges, intensity


class ScanNoise(NamedTuple):
    """The random draws of a set of scans, (robots, beams) each: range noise, dropout, beacon and dim intensity."""

    gauss: np.ndarray
    dropped: np.ndarray
    bright: np.ndarray
    dim: np.ndarray


def draw_scan_noise(rng: np.random.Generator, r_count: int, beams: int) -> ScanNoise:
    """The draws of ``r_count`` scans of ``beams``, robot by robot in the order separate scans draw them."""
    gauss, dropped, bright, dim = (np.empty((r_count, beams)) for _ in range(4))
    for i in range(r_count):
        # The draws of normal(0, 1, n), random(n), uniform(205, 250, n) and uniform(10, 55, n), made
        # into the rows: numpy's normal(0, 1) is 0 + 1 * standard_normal() and uniform(a, b) is
        # a + (b - a) * random(), the same values from the same stream.
        rng.standard_normal(beams, out=gauss[i])
        rng.random(beams, out=dropped[i])
        _uniform_into(rng, 205.0, 250.0, bright[i])
        _uniform_into(rng, 10.0, 55.0, dim[i])
    return ScanNoise(gauss, dropped, bright, dim)


def _uniform_into(rng: np.random.Generator, low: float, high: float, out: np.ndarray) -> None:
    """``out[:] = rng.uniform(low, high, out.shape)``, drawn in place (numpy computes low + (high - low) * u)."""
    rng.random(out=out)
    out *= high - low
    out += low
