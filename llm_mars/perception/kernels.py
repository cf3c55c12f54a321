"""The cake detector's per-pixel loops, compiled with numba.

Each replaces a chain of small OpenCV/numpy calls over the same pixels (a
lookup, a comparison, a mask operation each) with one pass, and computes exactly
what the chain did: the same comparisons on the same integers, the same float64
arithmetic in the same order (no fastmath), so the detections do not change (a
test compares each with its OpenCV chain, the masks with one ``cv2.inRange`` per
colour and kind). ``cache=True``: compiled once per
install, loaded afterwards.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def table_masks(hsv: np.ndarray, box: tuple[int, int, int, int], hue_label: np.ndarray, s_min: np.ndarray,
                v_min: np.ndarray, v_max: np.ndarray, cake_v_min: int) -> tuple[np.ndarray, np.ndarray]:
    """The colour masks over ``box`` (x0, y0, x1, y1) of an HSV frame, zero elsewhere: the top label
    (0 none, 1 + colour index) and the 0/1 mask of any cake pixel (``CameraDetector._masks``). A
    pixel's hue names its colour (``hue_label``, 0: none); it is a cake pixel with that colour's
    saturation and the cake brightness, a top pixel when its brightness is also in the colour's lit
    range."""
    h, w = hsv.shape[0], hsv.shape[1]
    labels = np.zeros((h, w), np.uint8)
    cake = np.zeros((h, w), np.uint8)
    x0, y0, x1, y1 = box
    for y in range(y0, y1):
        for x in range(x0, x1):
            c = hue_label[hsv[y, x, 0]]
            if c == 0 or hsv[y, x, 1] < s_min[c]:
                continue
            v = hsv[y, x, 2]
            if v >= cake_v_min:
                cake[y, x] = 1
            if v_min[c] <= v <= v_max[c]:
                labels[y, x] = c
    return labels, cake


@njit(cache=True)
def disc_counts(labels: np.ndarray, u: float, v: float, r: float, n_labels: int) -> np.ndarray:
    """Label counts inside the circle (u, v, r) of a label image, and (last) how many pixels it covers:
    the pixels of its bounding box whose centre is within r, as ``CameraDetector._top_color``."""
    h, w = labels.shape
    x0, x1 = max(int(u - r), 0), min(int(u + r) + 1, w)
    y0, y1 = max(int(v - r), 0), min(int(v + r) + 1, h)
    out = np.zeros(n_labels + 1, np.int64)
    rr = r * r
    for y in range(y0, y1):
        dy = y - v
        for x in range(x0, x1):
            dx = x - u
            if dx * dx + dy * dy <= rr:
                out[labels[y, x]] += 1
                out[n_labels] += 1
    return out


@njit(cache=True)
def silhouette_counts(preds: np.ndarray, observed: np.ndarray) -> np.ndarray:
    """(H, 2) intersection and union pixel counts of each predicted silhouette (``preds``, (H, h, w) 0/1)
    with the observed cake pixels that some silhouette could explain: those within one pixel (3 x 3)
    of the union of the predictions (a neighbouring cake in the region of interest is not evidence)."""
    n, h, w = preds.shape
    union = np.zeros((h, w), np.uint8)
    for k in range(n):
        for y in range(h):
            for x in range(w):
                if preds[k, y, x]:
                    union[y, x] = 1
    out = np.zeros((n, 2), np.int64)
    for y in range(h):
        for x in range(w):
            seen = False
            if observed[y, x]:
                for yy in range(max(y - 1, 0), min(y + 2, h)):
                    for xx in range(max(x - 1, 0), min(x + 2, w)):
                        if union[yy, xx]:
                            seen = True
            for k in range(n):
                p = preds[k, y, x] != 0
                if p and seen:
                    out[k, 0] += 1
                if p or seen:
                    out[k, 1] += 1
    return out
