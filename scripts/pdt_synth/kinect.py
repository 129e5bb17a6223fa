"""Kinect v1 sensor model: structured-light depth and the RGB camera.

Depth (KinectDepthModel):
* range: readings only for 0.5..8.0 m, 0 elsewhere;
* disparity: z -> d = fx * b / z (b = 0.075 m), Gaussian noise added in disparity with a
  constant sigma = 1.425e-3 * fx * b px, which is sigma_z = 1.425e-3 * z^2 m (Khoshelham &
  Elberink 2012), then quantised to 1/8 px, so the depth step also grows ~ z^2. The noise is
  spatially correlated over ~3 px (the sensor correlates 9x9 windows);
* projector shadow: the IR projector sits b to the camera's right (+x optical); a pixel
  whose 3D point the projector cannot see (scan of the row in projector coordinates) has
  no depth, which gives the band of width fx*b*(1/z_near - 1/z_far) px on the left of
  foreground edges;
* dropouts: blotchy holes on materials with ir_dropout (dark, glossy, glass), scattered
  holes at grazing angles and along depth discontinuities;
* output uint16 millimetres.

RGB (RgbSensorModel): slight optical blur, exposure gain and vignetting on linear radiance,
Gaussian read plus
shot noise (before gain, so dim scenes with high gain are noisy), clipping (saturation in
bright areas), sRGB encoding, uint8 BGR.

Random numbers come from noise banks generated once per model (fixed seed) and read at
offsets drawn from the caller's rng: drawing ~1.2 M fresh normals per frame would cost
more than the whole ray cast, while a random window of a 4x larger bank is as good for
the detectors and keeps frames byte-identical for a given rng seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from numba import njit

# fast-math without the no-inf/no-nan assumptions: the code relies on inf for "no hit"
FAST = {"contract", "arcp", "afn", "reassoc", "nsz"}
JIT = {"cache": True, "error_model": "numpy", "fastmath": FAST}


@dataclass(frozen=True)
class KinectParams:
    baseline: float = 0.075  # m, IR camera to projector
    projector_side: float = 1.0  # +1: projector at +x optical (shadows left of objects)
    z_min: float = 0.5
    z_max: float = 8.0
    sigma_coeff: float = 1.425e-3  # sigma_z = coeff * z^2
    subpixel: float = 8.0  # disparity steps per pixel
    grazing_cos: float = 0.2  # below this |cos| holes start to appear
    edge_drop: float = 0.25  # probability of a hole next to a depth discontinuity
    edge_rel: float = 0.06  # relative depth jump that counts as a discontinuity
    random_drop: float = 0.002


@dataclass(frozen=True)
class RgbParams:
    read_sigma: float = 0.0025  # linear units before gain
    shot_coeff: float = 0.0005  # variance per unit linear signal before gain
    vignette: float = 0.25  # relative darkening in the corners
    blur_sigma: float = 0.6  # px, optics/demosaicing softness (0 = off); before the noise


def _smooth(a: np.ndarray, k: int) -> np.ndarray:
    """Separable box filter (wrap-around) then renormalised to unit variance."""
    out = a.copy()
    for axis in (0, 1):
        acc = np.zeros_like(out)
        for s in range(-(k // 2), k // 2 + 1):
            acc += np.roll(out, s, axis=axis)
        out = acc
    out -= out.mean()
    return (out / out.std()).astype(np.float32)


def _inv_norm_cdf(p: float) -> float:
    """Threshold t with P(N(0,1) < t) = p (bisection; only used on a few materials)."""
    if p <= 0.0:
        return -1e9
    if p >= 1.0:
        return 1e9
    lo, hi = -9.0, 9.0
    for _ in range(60):
        mid = (lo + hi) / 2
        if 0.5 * (1 + math.erf(mid / math.sqrt(2))) < p:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


class NoiseBank:
    """Fixed noise fields of twice the image size; windows are picked with the rng."""

    def __init__(self, h: int, w: int, seed: int = 1234) -> None:
        g = np.random.default_rng(seed)
        self.h, self.w = h, w
        shape = (2 * h, 2 * w)
        self.white = g.standard_normal(shape).astype(np.float32)
        self.corr3 = _smooth(g.standard_normal(shape), 3)
        self.blob = _smooth(_smooth(g.standard_normal(shape), 5), 5)
        self.uniform = g.random(shape).astype(np.float32)

    def offset(self, rng: np.random.Generator) -> tuple[int, int]:
        return int(rng.integers(0, self.h)), int(rng.integers(0, self.w))


@njit(**JIT)
def _kinect_depth(z, cos_inc, matbuf, drop_thr, fx, base, side, z_min, z_max, sig_d, sub,
                  graz, edge_drop, edge_rel, rnd_drop, corr, blob, unif, o1, o2, o3, mm_lut,
                  out):
    h, w = z.shape
    fb = fx * base
    for v in range(h):
        # projector visibility: scan away from the projector in projector coordinates
        run = np.inf
        for i in range(w):
            u = w - 1 - i if side > 0 else i
            zz = z[v, u]
            out[v, u] = 0
            if not (zz < np.inf):
                continue
            disp = fb / zz
            up = u - disp if side > 0 else -(u + disp)
            if up > run + 0.25:
                continue  # in the projector's shadow
            run = min(run, up)
            if zz < z_min or zz > z_max:
                continue
            if blob[v + o2[0], u + o2[1]] < drop_thr[matbuf[v, u]]:
                continue
            r = unif[v + o3[0], u + o3[1]]
            c = cos_inc[v, u]
            if c < graz and r < (graz - c) / graz:
                continue
            if r > 1.0 - rnd_drop:
                continue
            if 0 < u < w - 1:
                # test the (rare, predictable) discontinuity before the random number
                zl, zr = z[v, u - 1], z[v, u + 1]
                if (abs(zl - zz) > edge_rel * zz or abs(zr - zz) > edge_rel * zz) \
                        and r < edge_drop:
                    continue
            m = int(math.floor((disp + sig_d * corr[v + o1[0], u + o1[1]]) * sub + 0.5))
            if m <= 0 or m >= mm_lut.shape[0]:
                continue
            out[v, u] = mm_lut[m]  # 0 where the quantised depth leaves the valid range


def _mm_lut(fb: float, sub: float, z_min: float, z_max: float) -> np.ndarray:
    """Millimetres for each quantised disparity index m (disparity m / sub px)."""
    m = np.arange(1, int(np.ceil(fb / z_min * sub)) + 8, dtype=float)
    z = fb * sub / m
    mm = np.where((z >= z_min) & (z <= z_max), np.floor(z * 1000.0 + 0.5), 0.0)
    return np.concatenate([[0], mm]).astype(np.uint16)


DEFAULT_KINECT = KinectParams()
DEFAULT_RGB = RgbParams()


class KinectDepthModel:
    """Kinect v1 depth from true depth; see the module docstring for the effects."""

    def __init__(self, fx: float, h: int, w: int, params: KinectParams = DEFAULT_KINECT,
                 bank: NoiseBank | None = None) -> None:
        self.p = params
        self.fx = fx
        self.bank = bank or NoiseBank(h, w)
        self.mm_lut = _mm_lut(fx * params.baseline, params.subpixel, params.z_min, params.z_max)

    def drop_thresholds(self, ir_dropout: np.ndarray) -> np.ndarray:
        return np.array([_inv_norm_cdf(float(p)) for p in ir_dropout], np.float64)

    def __call__(self, depth_true, cos_inc, matbuf, drop_thr, rng) -> np.ndarray:
        p, b = self.p, self.bank
        offs = [np.array(b.offset(rng), np.int64) for _ in range(3)]
        out = np.empty(depth_true.shape, np.uint16)
        # the last threshold entry serves matbuf == -1 (nothing hit)
        _kinect_depth(depth_true, cos_inc, matbuf, drop_thr, self.fx, p.baseline,
                      p.projector_side, p.z_min, p.z_max,
                      p.sigma_coeff * self.fx * p.baseline, p.subpixel, p.grazing_cos,
                      p.edge_drop, p.edge_rel, p.random_drop, b.corr3, b.blob, b.uniform,
                      offs[0], offs[1], offs[2], self.mm_lut, out)
        return out


def _srgb_lut(n: int = 4096) -> np.ndarray:
    x = np.linspace(0.0, 1.0, n)
    y = np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)
    return (y * 255.0).astype(np.float32)


@njit(**JIT)
def _rgb(rad, gain, vign, read, shot, lut, white, offs, out):
    h, w, _ = rad.shape
    n = lut.shape[0] - 1
    for v in range(h):
        for u in range(w):
            s = vign[v, u]
            # shot noise from the pixel's mean signal: one sqrt per pixel, not per channel
            m = max((rad[v, u, 0] + rad[v, u, 1] + rad[v, u, 2]) * s * (1.0 / 3.0), 0.0)
            sd = math.sqrt(read * read + shot * m)
            for ch in range(3):
                x = rad[v, u, ch] * s
                y = gain * (x + sd * white[v + offs[ch, 0], u + offs[ch, 1]])
                y = min(max(y, 0.0), 1.0)
                q = lut[int(y * n + 0.5)]
                out[v, u, ch] = np.uint8(min(max(q + 0.5, 0.0), 255.0))


class RgbSensorModel:
    """Exposure, noise, saturation and sRGB encoding of the RGB camera."""

    def __init__(self, h: int, w: int, params: RgbParams = DEFAULT_RGB,
                 bank: NoiseBank | None = None) -> None:
        self.p = params
        self.bank = bank or NoiseBank(h, w)
        yy, xx = np.mgrid[0:h, 0:w]
        r2 = ((xx - w / 2) / (w / 2)) ** 2 + ((yy - h / 2) / (w / 2)) ** 2
        self.vign = (1.0 - params.vignette * r2 / r2.max()).astype(np.float32)
        self.lut = _srgb_lut()
        if params.blur_sigma > 0:
            cv2.setNumThreads(1)  # the speed budget is one core; cv2 would spawn a pool

    def __call__(self, radiance: np.ndarray, exposure: float, rng) -> np.ndarray:
        b = self.bank
        offs = np.array([b.offset(rng) for _ in range(3)], np.int64)
        out = np.empty(radiance.shape, np.uint8)
        if self.p.blur_sigma > 0:
            radiance = cv2.GaussianBlur(radiance, (3, 3), self.p.blur_sigma)
        _rgb(radiance, float(exposure), self.vign, self.p.read_sigma, self.p.shot_coeff,
             self.lut, b.white, offs, out)
        return out
