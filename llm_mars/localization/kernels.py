"""The particle filter's inner loops, compiled (numba).

With 500 particles every numpy call costs more in dispatch than in arithmetic:
the filter's ~40 array operations per odometry reading took ~140 us, which
capped a localization replay at ~32x real time. Each kernel here is one loop
over the particles that does what those calls did, in the same order of
operations (with the particles moved in steps of readings, ``consumer``, a
replay runs at >= 100x).

Why numba and not hand-fused numpy: fusing cannot remove the per-call floor
(~1.5 us x the calls a step needs); compiling the loop can. The random draws
stay with the caller's ``numpy.random.Generator`` (the kernels take the drawn
arrays), so every filter draws exactly the stream it drew before.

Determinism: no ``fastmath`` (which would let LLVM reorder sums or fuse
multiply-adds), sequential sums, so a kernel gives the same bits on every run
of the same build. The last bits may differ from numpy's (its sin/cos/exp and
its pairwise sums are other code): the golden corpus records what these give.

``cache=True`` keeps the compiled code in ``__pycache__`` (or numba's user
cache where that is not writable): compiling all of them takes ~8 s here, once
per install; loading them from the cache ~0.4 s.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi
INV_TWO_PI = 1.0 / TWO_PI


@njit(cache=True)
def _wrap(a: float) -> float:
    return a - TWO_PI * np.rint(a * INV_TWO_PI)


@njit(cache=True)
def move(
    particles: np.ndarray,
    noise: np.ndarray,
    slip_u: np.ndarray,
    dx_m: float,
    dy_m: float,
    dyaw_rad: float,
    sigma_t: float,
    sigma_r: float,
    slip_fraction: float,
) -> np.ndarray:
    """``motion_model``'s arithmetic: noisy increment (a slipped part of it where ``slip_u < f``),
    rotated at the mid-increment heading. ``slip_u`` empty: no slip draw was made."""
    n = particles.shape[0]
    out = np.empty_like(particles)
    slip = slip_u.shape[0] > 0
    inv_f = 1.0 / slip_fraction if slip_fraction > 0.0 else 0.0
    for i in range(n):
        part = 1.0
        if slip and slip_u[i] < slip_fraction:
            part = slip_u[i] * inv_f
        ndx = dx_m * part + sigma_t * noise[i, 0]
        ndy = dy_m * part + sigma_t * noise[i, 1]
        ndyaw = dyaw_rad * part + sigma_r * noise[i, 2]
        yaw = particles[i, 2]
        mid = yaw + 0.5 * ndyaw
        c, s = math.cos(mid), math.sin(mid)
        out[i, 0] = particles[i, 0] + c * ndx - s * ndy
        out[i, 1] = particles[i, 1] + s * ndx + c * ndy
        out[i, 2] = _wrap(yaw + ndyaw)
    return out


@njit(cache=True)
def weighted_mean(particles: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Weighted mean pose ``(3,)``; circular mean for yaw."""
    sx = sy = ss = sc = 0.0
    for i in range(particles.shape[0]):
        w = weights[i]
        sx += w * particles[i, 0]
        sy += w * particles[i, 1]
        ss += w * math.sin(particles[i, 2])
        sc += w * math.cos(particles[i, 2])
    mean = np.empty(3)
    mean[0], mean[1], mean[2] = sx, sy, math.atan2(ss, sc)
    return mean


@njit(cache=True)
def weighted_covariance(particles: np.ndarray, weights: np.ndarray, mean: np.ndarray) -> np.ndarray:
    """3x3 covariance about ``mean``, yaw differences wrapped across the +-pi seam."""
    cov = np.zeros((3, 3))
    d = np.empty(3)
    for i in range(particles.shape[0]):
        w = weights[i]
        d[0] = particles[i, 0] - mean[0]
        d[1] = particles[i, 1] - mean[1]
        d[2] = _wrap(particles[i, 2] - mean[2])
        for a in range(3):
            wa = w * d[a]
            for b in range(a, 3):
                cov[a, b] += wa * d[b]
    for a in range(3):
        for b in range(a):
            cov[a, b] = cov[b, a]
    return cov


@njit(cache=True)
def sum_of_squares(weights: np.ndarray) -> float:
    s = 0.0
    for i in range(weights.shape[0]):
        s += weights[i] * weights[i]
    return s


@njit(cache=True)
def _small_atan(t: float) -> float:
    """atan for |t| <= 0.1 by its series to t^11 (error < 1e-13 rad there), else the library's."""
    if abs(t) > 0.1:
        return math.atan(t)
    t2 = t * t
    return t * (1.0 - t2 * (1.0 / 3.0 - t2 * (0.2 - t2 * (1.0 / 7.0 - t2 * (1.0 / 9.0 - t2 / 11.0)))))


@njit(cache=True)
def beacon_log_likelihood(
    particles: np.ndarray,
    range_m: np.ndarray,
    bearing_rad: np.ndarray,
    beacons_xy: np.ndarray,
    range_sigma_m: float,
    range_sigma_per_m: float,
    bearing_sigma_rad: float,
    outlier_sigmas: float,
) -> np.ndarray:
    """Per particle: each observation's squared Mahalanobis distance to its best beacon, floored
    at the outlier level, summed, times -1/2.

    Most (observation, beacon) pairs are not the beacon seen: their range error or their bearing
    error alone reaches the floor. So the range error is tested first, and the bearing error is
    measured as the angle between the observed ray and the beacon's direction (dot and cross
    product, one sin/cos per particle) and only computed (atan) where it is under the floor's
    angle: no atan2 per particle and beacon."""
    n, m, nb = particles.shape[0], range_m.shape[0], beacons_xy.shape[0]
    floor = outlier_sigmas * outlier_sigmas
    inv_sigma_b = 1.0 / bearing_sigma_rad
    max_tan = math.tan(min(outlier_sigmas * bearing_sigma_rad, 1.5))  # |bearing error| under the floor
    inv_sigma_r = np.empty(m)
    cb = np.empty(m)
    sb = np.empty(m)
    for k in range(m):
        inv_sigma_r[k] = 1.0 / (range_sigma_m + range_sigma_per_m * range_m[k])
        cb[k], sb[k] = math.cos(bearing_rad[k]), math.sin(bearing_rad[k])
    pred_r = np.empty(nb)
    vx = np.empty(nb)
    vy = np.empty(nb)
    out = np.empty(n)
    for i in range(n):
        px, py, pyaw = particles[i, 0], particles[i, 1], particles[i, 2]
        cy, sy = math.cos(pyaw), math.sin(pyaw)
        for j in range(nb):
            vx[j] = beacons_xy[j, 0] - px
            vy[j] = beacons_xy[j, 1] - py
            pred_r[j] = math.sqrt(vx[j] * vx[j] + vy[j] * vy[j])
        total = 0.0
        for k in range(m):
            dx, dy = cy * cb[k] - sy * sb[k], sy * cb[k] + cy * sb[k]  # the observed ray in the field
            best = floor
            for j in range(nb):
                er = (range_m[k] - pred_r[j]) * inv_sigma_r[k]
                q = er * er
                if q >= best:
                    continue
                along = dx * vx[j] + dy * vy[j]
                across = dx * vy[j] - dy * vx[j]
                if along <= 0.0 or abs(across) >= max_tan * along:
                    continue  # the bearing error alone is at or over the floor
                eb = _small_atan(across / along) * inv_sigma_b  # observed minus predicted, up to sign
                q += eb * eb
                if q < best:
                    best = q
            total += best
        out[i] = -0.5 * total
    return out


@njit(cache=True)
def camera_log_likelihood(
    particles: np.ndarray, x_m: float, y_m: float, yaw_rad: float,
    sigma_xy_m: float, sigma_yaw_rad: float, outlier_sigmas: float,
) -> np.ndarray:
    n = particles.shape[0]
    floor = -0.5 * outlier_sigmas * outlier_sigmas
    out = np.empty(n)
    for i in range(n):
        ex = (particles[i, 0] - x_m) / sigma_xy_m
        ey = (particles[i, 1] - y_m) / sigma_xy_m
        eyaw = _wrap(particles[i, 2] - yaw_rad) / sigma_yaw_rad
        out[i] = max(-0.5 * (ex * ex + ey * ey + eyaw * eyaw), floor)
    return out


@njit(cache=True)
def reweight(weights: np.ndarray, log_likelihood: np.ndarray) -> np.ndarray:
    """Bayes' rule in the log domain, normalized (stable when every likelihood is tiny)."""
    n = weights.shape[0]
    logw = np.empty(n)
    top = -np.inf
    for i in range(n):
        logw[i] = math.log(max(weights[i], 1e-300)) + log_likelihood[i]
        if logw[i] > top:
            top = logw[i]
    total = 0.0
    for i in range(n):
        logw[i] = math.exp(logw[i] - top)
        total += logw[i]
    for i in range(n):
        logw[i] /= total
    return logw


# -- odometry memory -------------------------------------------------------------------------------


@njit(cache=True)
def poses_at(
    t_query: np.ndarray, t_start: np.ndarray, t_end: np.ndarray, delta: np.ndarray, first: int, end: int
) -> np.ndarray:
    """``OdometryHistory.poses_at`` over its arrays (increments ``first..end-1``, oldest first).

    Row i: the body's pose at ``t_query[i]`` in the body frame at the newest reading's end; NaN where
    older than the memory; extrapolated at the newest increment's rate past its end. Walks back
    from the newest increment only as far as the oldest time asked for."""
    k = t_query.shape[0]
    out = np.full((k, 3), np.nan)
    if end <= first or k == 0:
        return out
    last = end - 1
    span = float(t_end[last] - t_start[last])
    oldest = t_query[0]
    for i in range(k):
        if t_query[i] < oldest:
            oldest = t_query[i]
        if t_query[i] >= t_end[last]:
            f = (t_query[i] - t_end[last]) / span
            out[i, 0], out[i, 1], out[i, 2] = f * delta[last, 0], f * delta[last, 1], f * delta[last, 2]
    # The body at each increment's start, in the newest body frame: compose back through the inverses.
    px = py = pyaw = 0.0
    j = last
    while j >= first:
        dx, dy, dyaw = delta[j, 0], delta[j, 1], delta[j, 2]
        c, s = math.cos(dyaw), math.sin(dyaw)
        ix, iy, iyaw = -(c * dx + s * dy), s * dx - c * dy, -dyaw  # inverse(delta)
        c, s = math.cos(pyaw), math.sin(pyaw)
        px, py, pyaw = px + c * ix - s * iy, py + s * ix + c * iy, pyaw + iyaw  # start of increment j
        t0 = t_start[j]
        for i in range(k):
            tq = t_query[i]
            # The increment a time falls in is the newest one starting at or before it.
            if tq < t_end[last] and tq >= t0 and math.isnan(out[i, 0]):
                f = (tq - t0) / float(t_end[j] - t0)
                ax, ay, ayaw = dx * f, dy * f, dyaw * f
                c2, s2 = math.cos(pyaw), math.sin(pyaw)
                out[i, 0] = px + c2 * ax - s2 * ay
                out[i, 1] = py + s2 * ax + c2 * ay
                out[i, 2] = pyaw + ayaw
        if t0 <= oldest:
            break
        j -= 1
    return out


# -- LiDAR beacons --------------------------------------------------------------------------------


@njit(cache=True)
def beam_times_ns(idx: np.ndarray, n_beams: int, scan_period_s: float, stamp_ns: int) -> np.ndarray:
    """When each beam ``idx`` was taken: beam i at (n-1-i)/n of a turn before the stamp (the scan's end)."""
    out = np.empty(idx.shape[0], dtype=np.int64)
    for i in range(idx.shape[0]):
        age_s = scan_period_s * (n_beams - 1 - idx[i]) / n_beams
        out[i] = stamp_ns - np.int64(np.rint(age_s * 1e9))
    return out


@njit(cache=True)
def bright_beams(ranges: np.ndarray, intensities: np.ndarray, min_intensity: float, min_range_m: float,
                 max_range_m: float) -> np.ndarray:
    """Indices of the retroreflective returns in range (``select_beacon_beams``)."""
    n = ranges.shape[0]
    out = np.empty(n, dtype=np.int64)
    k = 0
    for i in range(n):
        if intensities[i] >= min_intensity and ranges[i] >= min_range_m and ranges[i] <= max_range_m:
            out[k] = i
            k += 1
    return out[:k]


@njit(cache=True)
def beams_to_robot_now(
    r: np.ndarray, b: np.ndarray, then: np.ndarray, mx: float, my: float, myaw: float,
) -> np.ndarray:
    """Beam returns (range ``r``, bearing ``b`` at the laser) seen from the robot's centre now, ``(2, K)``
    rows range and bearing, given the body-then poses ``then`` (K, 3) in body-now (NaN rows: taken as
    if now) and the laser's mount. (One array, not a tuple: numba boxes a tuple of arrays slowly.)"""
    k = r.shape[0]
    out = np.empty((2, k))
    mount = mx != 0.0 or my != 0.0 or myaw != 0.0
    for i in range(k):
        tx, ty, tyaw = then[i, 0], then[i, 1], then[i, 2]
        if math.isnan(tx) or math.isnan(ty) or math.isnan(tyaw):
            tx = ty = tyaw = 0.0  # no memory yet: take the beam as if taken now
        if mount:
            c, s = math.cos(tyaw), math.sin(tyaw)
            tx, ty, tyaw = tx + c * mx - s * my, ty + s * mx + c * my, tyaw + myaw
        a = tyaw + b[i]
        hx = tx + r[i] * math.cos(a)
        hy = ty + r[i] * math.sin(a)
        out[0, i] = math.sqrt(hx * hx + hy * hy)
        out[1, i] = math.atan2(hy, hx)
    return out


@njit(cache=True)
def cluster_beams(
    idx: np.ndarray, range_m: np.ndarray, bearing_rad: np.ndarray, n_beams: int, beam_step_rad: float,
    max_gap_beams: int, max_range_jump_m: float, radius_m: float, extra_width_beams: float,
    missing_width_beams: float,
) -> np.ndarray:
    """``cluster_beacon_beams`` (see there for the geometry): ``(2, M)`` rows range to the beacon's
    centre and bearing, of the clusters kept."""
    k = idx.shape[0]
    if k == 0:
        return np.empty((2, 0))
    # Runs of neighbouring beams, in scan order; a run straddling beam 0 is the last and the first.
    starts = np.empty(k + 1, dtype=np.int64)
    m = 0
    starts[m] = 0
    m += 1
    for i in range(1, k):
        if idx[i] - idx[i - 1] > 1 + max_gap_beams or abs(range_m[i] - range_m[i - 1]) > max_range_jump_m:
            starts[m] = i
            m += 1
    order = np.arange(k)
    if m > 1:
        gap = idx[0] + n_beams - idx[k - 1]
        jump = abs(range_m[0] - range_m[k - 1])
        if gap <= 1 + max_gap_beams and jump <= max_range_jump_m:
            tail = k - starts[m - 1]
            order = np.roll(order, tail)  # the last run now leads, followed by the first
            for j in range(1, m - 1):
                starts[j] += tail
            m -= 1
    starts[m] = k
    out = np.empty((2, m))
    kept = 0
    for c in range(m):
        lo, hi = starts[c], starts[c + 1]
        count = hi - lo
        first_b = bearing_rad[order[lo]]
        rel_sum = 0.0
        for q in range(lo, hi):
            rel_sum += _wrap(bearing_rad[order[q]] - first_b)  # contiguous across +-pi within a cluster
        centre_rel = rel_sum / count
        d_sum = 0.0
        for q in range(lo, hi):
            r = range_m[order[q]]
            phi = _wrap(bearing_rad[order[q]] - first_b) - centre_rel
            across = r * math.sin(phi)
            d_sum += r * math.cos(phi) + math.sqrt(max(radius_m * radius_m - across * across, 0.0))
        d = d_sum / count
        width = (idx[order[hi - 1]] - idx[order[lo]]) % n_beams + 1
        span = 2.0 * math.asin(min(1.0, radius_m / max(d, radius_m))) / abs(beam_step_rad)
        # Wider: a reflective wall, not a beacon. Narrower: a beacon partly hidden.
        if width <= span + extra_width_beams and width >= span - missing_width_beams:
            out[0, kept] = d
            out[1, kept] = _wrap(first_b + centre_rel)
            kept += 1
    return out[:, :kept]


@njit(cache=True)
def gate(poses: np.ndarray, range_m: np.ndarray, bearing_rad: np.ndarray, beacons_xy: np.ndarray,
         gate_m: float) -> np.ndarray:
    """Which sightings land within ``gate_m`` of a known beacon seen from any of ``poses`` (P, 3)."""
    m = range_m.shape[0]
    keep = np.zeros(m, dtype=np.bool_)
    g2 = gate_m * gate_m
    for k in range(m):
        for p in range(poses.shape[0]):
            a = poses[p, 2] + bearing_rad[k]
            wx = poses[p, 0] + range_m[k] * math.cos(a)
            wy = poses[p, 1] + range_m[k] * math.sin(a)
            for j in range(beacons_xy.shape[0]):
                dx, dy = wx - beacons_xy[j, 0], wy - beacons_xy[j, 1]
                if dx * dx + dy * dy <= g2:
                    keep[k] = True
    return keep


# -- weights and recovery ---------------------------------------------------------------------------


@njit(cache=True)
def average_likelihood(weights: np.ndarray, log_likelihood: np.ndarray, inv_n_obs: float) -> float:
    """``sum_i w_i * exp(ll_i / M)`` (``recovery.average_likelihood``)."""
    s = 0.0
    for i in range(weights.shape[0]):
        s += weights[i] * math.exp(log_likelihood[i] * inv_n_obs)
    return s


@njit(cache=True)
def mahalanobis2_3(d: np.ndarray, s: np.ndarray) -> float:
    """``d^T S^-1 d`` for a symmetric positive definite 3x3 ``S``, by Cholesky (no inverse)."""
    l00 = math.sqrt(s[0, 0])
    l10 = s[1, 0] / l00
    l20 = s[2, 0] / l00
    l11 = math.sqrt(s[1, 1] - l10 * l10)
    l21 = (s[2, 1] - l20 * l10) / l11
    l22 = math.sqrt(s[2, 2] - l20 * l20 - l21 * l21)
    # Forward substitution L y = d; then d^T S^-1 d = |y|^2.
    y0 = d[0] / l00
    y1 = (d[1] - l10 * y0) / l11
    y2 = (d[2] - l20 * y0 - l21 * y1) / l22
    return y0 * y0 + y1 * y1 + y2 * y2


@njit(cache=True)
def roughen(particles: np.ndarray, noise: np.ndarray, k: float) -> np.ndarray:
    """``particle_filter.roughen``'s arithmetic: jitter of ``k * spread * N^(-1/3)`` per dimension, where
    the spread is measured from the first particle (yaw across the +-pi seam); ``noise`` (N, 3) standard normal."""
    n = particles.shape[0]
    lo = np.zeros(3)
    hi = np.zeros(3)
    for i in range(n):
        for j in range(3):
            d = particles[i, j] - particles[0, j]
            if j == 2:
                d = _wrap(d)
            if d < lo[j]:
                lo[j] = d
            if d > hi[j]:
                hi[j] = d
    scale = k * n ** (-1.0 / 3.0)
    out = np.empty_like(particles)
    for j in range(3):
        sigma = scale * (hi[j] - lo[j])
        for i in range(n):
            out[i, j] = particles[i, j] + noise[i, j] * sigma
    for i in range(n):
        out[i, 2] = _wrap(out[i, 2])
    return out


@njit(cache=True)
def systematic_indexes(weights: np.ndarray, offset: float) -> np.ndarray:
    """filterpy's systematic resampling loop: index i is the first j with ``(offset + i) / N < cumsum(w)[j]``.

    The sum is the running sum ``np.cumsum`` takes (the same bits); its last entry is set to 1 so that
    rounding cannot leave a position past the end."""
    n = weights.shape[0]
    cumulative = np.empty(n)
    total = 0.0
    for j in range(n):
        total += weights[j]
        cumulative[j] = total
    cumulative[n - 1] = 1.0
    out = np.empty(n, dtype=np.intp)
    j = 0
    for i in range(n):
        position = (offset + i) / n
        while j < n - 1 and position >= cumulative[j]:
            j += 1
        out[i] = j
    return out


@njit(cache=True)
def beacon_sightings(
    ranges: np.ndarray, intensities: np.ndarray, start_angle: float, end_angle: float, stamp_ns: int,
    mx: float, my: float, myaw: float, deskew: bool, scan_period_s: float,
    t_start: np.ndarray, t_end: np.ndarray, delta: np.ndarray, first: int, end: int,
    min_intensity: float, min_range_m: float, max_range_m: float, max_gap_beams: int, max_range_jump_m: float,
    radius_m: float, extra_width_beams: float, missing_width_beams: float,
) -> np.ndarray:
    """One scan's beacon sightings, ``(2, M)`` ranges and bearings from the robot's centre at the
    odometry memory's newest time: the bright beams, each brought from where the robot was when it
    was taken (``deskew``, the memory's ``poses_at``) and from the laser's mount, clustered. The
    consumer's path through the functions above in one call (a scan is 10 Hz per robot)."""
    n = ranges.shape[0]
    idx = bright_beams(ranges, intensities, min_intensity, min_range_m, max_range_m)
    if idx.shape[0] == 0:
        return np.empty((2, 0))
    step_rad = (end_angle - start_angle) / (n - 1)
    r = np.empty(idx.shape[0])
    b = np.empty(idx.shape[0])
    for i in range(idx.shape[0]):
        r[i] = ranges[idx[i]]
        b[i] = start_angle + idx[i] * step_rad
    if deskew:
        then = poses_at(beam_times_ns(idx, n, scan_period_s, stamp_ns), t_start, t_end, delta, first, end)
    else:
        then = np.zeros((idx.shape[0], 3))
    now = beams_to_robot_now(r, b, then, mx, my, myaw)
    return cluster_beams(idx, now[0], now[1], n, step_rad, max_gap_beams, max_range_jump_m, radius_m,
                         extra_width_beams, missing_width_beams)
