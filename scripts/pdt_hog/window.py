"""Person windows: crop geometry (as the C++ extractWindowRegion), HOG, linear SVM."""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from scipy.optimize import minimize

WIN = (64, 128)  # HOG window (width, height), px
TOP_MARGIN = 16.0  # window px above the head (HogParams.top_margin)
BODY_HEIGHT = 96.0  # window px from head top to feet (HogParams.body_height)


@dataclass(frozen=True)
class PersonWindow:
    """Where a standing person would appear, full-resolution pixels (C++ PersonWindow)."""

    u: float  # column of the body axis
    v_top: float  # row of the head top
    v_bottom: float  # row of the ground point below the body


def make_hog() -> cv2.HOGDescriptor:
    """The descriptor of both sides: OpenCV's default people-detector parameters, spelled
    out (the short constructor silently turns gamma correction off)."""
    return cv2.HOGDescriptor(WIN, (16, 16), (8, 8), (8, 8), 9, 1, -1.0, 0, 0.2, True, 64, False)


# The depth model's input (train_hog_svm.py --cue depth): disparity as 8 bits, NEAR m -> 255,
# FAR m -> 0, no reading (or closer than MIN_VALID m) -> 0. Disparity, not depth, because
# the sensor's noise grows with z^2 and a body's depth steps shrink with distance: in
# disparity a person's outline has about the same contrast at 1 m and at 4 m. Saved in the
# model file; the C++ HogClassifier codes its windows from those values.
DEPTH_CODE = {"near": 0.5, "far": 8.0, "min_valid": 0.3}


def depth_code(depth_m: np.ndarray, near: float = DEPTH_CODE["near"],
               far: float = DEPTH_CODE["far"],
               min_valid: float = DEPTH_CODE["min_valid"]) -> np.ndarray:
    """Depth (m, float; NaN or 0 = no reading) as the depth model's CV_8UC1 image."""
    z = np.asarray(depth_m, np.float32)
    valid = np.isfinite(z) & (z > min_valid)
    gain = np.float32(255.0 / (1.0 / near - 1.0 / far))
    with np.errstate(divide="ignore", invalid="ignore"):
        d = (np.float32(1.0) / z - np.float32(1.0 / far)) * gain
    return np.where(valid, np.clip(d, 0.0, 255.0), 0.0).astype(np.uint8)


def _round(x: float) -> int:
    return int(math.floor(x + 0.5))  # std::lround for the non-negative values that matter


def extract_window(image: np.ndarray, w: PersonWindow, scale: float = 1.0,
                   search_px: int = 0) -> np.ndarray | None:
    """The (WIN + 2 search_px) crop for `w` at `scale`; None if it misses the image."""
    body_px = (w.v_bottom - w.v_top) * scale
    if not body_px > 1.0:
        return None
    k = BODY_HEIGHT / body_px  # window px per image px
    ow, oh = WIN[0] + 2 * search_px, WIN[1] + 2 * search_px
    vc = 0.5 * (w.v_top + w.v_bottom)
    ox = w.u - (0.5 * WIN[0] + search_px) / k
    oy = vc - (TOP_MARGIN + 0.5 * BODY_HEIGHT + search_px) / k
    rows, cols = image.shape[:2]
    sx0, sy0 = max(0, math.floor(ox)), max(0, math.floor(oy))
    sx1, sy1 = min(cols, math.ceil(ox + ow / k)), min(rows, math.ceil(oy + oh / k))
    if sx1 <= sx0 or sy1 <= sy0:
        return None

    def dst(s, o, hi):
        return min(max(_round((s - o) * k), 0), hi)

    dx0, dx1 = dst(sx0, ox, ow), dst(sx1, ox, ow)
    dy0, dy1 = dst(sy0, oy, oh), dst(sy1, oy, oh)
    if dx1 <= dx0 or dy1 <= dy0:
        return None
    src = image[sy0:sy1, sx0:sx1]
    n = max(1, int(1.0 / k))  # integer box average first, as the C++ side (fast INTER_AREA)
    if n >= 2 and src.shape[0] >= n and src.shape[1] >= n:
        src = src[: src.shape[0] // n * n, : src.shape[1] // n * n]
        src = cv2.resize(src, (src.shape[1] // n, src.shape[0] // n), interpolation=cv2.INTER_AREA)
    resized = cv2.resize(src, (dx1 - dx0, dy1 - dy0), interpolation=cv2.INTER_LINEAR)
    return cv2.copyMakeBorder(resized, dy0, oh - dy1, dx0, ow - dx1, cv2.BORDER_REPLICATE)


def window_rect(w: PersonWindow) -> tuple[float, float, float, float]:
    """(x0, y0, x1, y1) of the window's body region in the image."""
    half = 0.5 * WIN[0] * (w.v_bottom - w.v_top) / BODY_HEIGHT
    return w.u - half, w.v_top, w.u + half, w.v_bottom


def train_linear_svm(x: np.ndarray, y: np.ndarray, lam: float, max_iter: int = 400,
                     prior: np.ndarray | None = None):
    """L2-regularised squared-hinge linear SVM (LinearSVC's default loss), classes weighted
    to equal total weight, solved in the primal with L-BFGS. Returns (w, b).

    `prior` (w0, b0): regularise towards w0 instead of 0 (adaptive SVM, Yang et al. 2007),
    so that a detector learnt on real people keeps what the synthetic data cannot teach."""
    y = y.astype(np.float64)
    w0 = np.zeros(x.shape[1]) if prior is None else np.asarray(prior[:-1], np.float64)
    b0 = 0.0 if prior is None else float(prior[-1])
    cw = np.where(y > 0, 0.5 / max((y > 0).sum(), 1), 0.5 / max((y < 0).sum(), 1))

    def objective(wb):
        w, b = wb[:-1], wb[-1]
        m = np.maximum(1.0 - y * (x @ w + b), 0.0)
        g = -2.0 * cw * m * y
        dw = w - w0
        loss = 0.5 * lam * (dw @ dw) + (cw * m * m).sum()
        return loss, np.concatenate([lam * dw + x.T @ g, [g.sum()]])

    res = minimize(objective, np.concatenate([w0, [b0]]), jac=True, method="L-BFGS-B",
                   options=dict(maxiter=max_iter))
    return res.x[:-1], float(res.x[-1])
