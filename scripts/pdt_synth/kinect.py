"""Kinect v1 sensor model: structured-light depth and the RGB camera.

Depth (KinectDepthModel); the constants marked (cal) are fitted on real Kinect frames by
scripts/calibrate_sensor_model.py and read from sensor_calibration.yaml next to this file:
* range: readings only for 0.5..8.0 m, 0 elsewhere;
* disparity: the sensor measures disparity and reports depth = C / m for an integer
  sub-pixel disparity index m, so the depth step grows as z^2 / C (C (cal) = fx_IR * b *
  subpixel, ~342 for the real frames: the IR camera's ~580 px focal length, b = 7.5 cm, 1/8
  px). Noise is added to the disparity before quantisation with the depth std law
  sigma_z = a z^2 + b (cal);
* noise grain: the sensor correlates 9x9 windows, so the disparity error is a low-pass
  field: a fine component plus a coarse, blotchy one, with separate horizontal and vertical
  widths (cal, from the lag-1/lag-3 autocorrelation of plane residuals);
* projector shadow: the IR projector sits b to the camera's right (+x optical); a pixel
  whose 3D point the projector cannot see has no depth (band of width fx*b*(1/z_near -
  1/z_far) px on the left of foreground edges);
* dropouts, in patches, driven by the returned IR signal: S = albedo_IR * |cos incidence| /
  z^2, P(no depth) = 1 / (1 + (S / S0)^k) (cal S0, k), combined with the material's own
  ir_dropout (shiny, glossy, transparent surfaces that mirror the pattern away). The
  decision compares P with a smooth uniform field (correlation ~ patch_sigma px, cal), so
  holes come as blobs over the weak-signal parts of a surface, not as single pixels; the
  field moves with the camera's yaw, so holes stay on the surface while the robot turns;
* registration border: depth registered to the RGB camera leaves invalid bands at the
  image sides (cal widths, ragged by a couple of pixels);
* a few holes next to depth discontinuities (mixed pixels), rare isolated holes;
* output uint16 millimetres.

RGB (RgbSensorModel): slight optical blur, exposure gain and vignetting on linear radiance,
Gaussian read plus shot noise (before gain, so dim scenes with high gain are noisy),
clipping (saturation in bright areas), sRGB encoding, uint8 BGR.

Random numbers come from noise banks generated once per model (fixed seed) and read at
offsets drawn from the caller's rng: drawing ~1.2 M fresh normals per frame would cost
more than the whole ray cast, while a random window of a 4x larger bank is as good for
the detectors and keeps frames byte-identical for a given rng seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path

import cv2
import numpy as np
from numba import njit

# fast-math without the no-inf/no-nan assumptions: the code relies on inf for "no hit"
FAST = {"contract", "arcp", "afn", "reassoc", "nsz"}
JIT = {"cache": True, "error_model": "numpy", "fastmath": FAST}
CALIBRATION_FILE = Path(__file__).with_name("sensor_calibration.yaml")


@dataclass(frozen=True)
class KinectParams:
    baseline: float = 0.075  # m, IR camera to projector
    projector_side: float = 1.0  # +1: projector at +x optical (shadows left of objects)
    z_min: float = 0.5
    z_max: float = 8.0
    # --- fitted on real frames (sensor_calibration.yaml overrides these defaults) ---
    sigma_a: float = 1.425e-3  # sigma_z = sigma_a * z^2 + sigma_b (m)
    sigma_b: float = 0.0
    disparity_scale: float = 342.0  # C: depth = C / m, m integer (fx_IR * b * subpixel)
    fine_sigma: float = 0.7  # px, Gaussian width of the fine noise component
    coarse_sigma_x: float = 3.0  # px, widths of the coarse (blotchy) component
    coarse_sigma_y: float = 3.0
    coarse_weight: float = 0.3  # share of the noise variance in the coarse component
    signal_s0: float = 0.01  # IR signal (albedo * cos / z^2, 1/m^2) with 50 % dropout
    signal_k: float = 2.0  # steepness of the dropout vs signal law
    ir_albedo_floor: float = 0.25  # NIR reflectance of a visibly black surface (fabrics)
    patch_sigma: float = 8.0  # px, correlation width of the dropout field
    border_left: int = 23  # px, invalid registration bands
    border_right: int = 33
    border_top: int = 23
    border_bottom: int = 15
    border_jitter: float = 2.0  # px, raggedness of the band edges
    edge_drop: float = 0.1  # probability of a hole next to a depth discontinuity
    edge_rel: float = 0.06  # relative depth jump that counts as a discontinuity
    random_drop: float = 0.0002


def load_calibration(path: Path = CALIBRATION_FILE) -> dict:
    """The `params:` mapping of sensor_calibration.yaml ({} when the file is absent)."""
    if not Path(path).exists():
        return {}
    import yaml

    doc = yaml.safe_load(Path(path).read_text()) or {}
    names = {f.name for f in fields(KinectParams)}
    return {k: v for k, v in (doc.get("params") or {}).items() if k in names}


def calibrated_params(path: Path = CALIBRATION_FILE, **override) -> KinectParams:
    return KinectParams(**{**load_calibration(path), **override})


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


def _gauss(a: np.ndarray, sx: float, sy: float) -> np.ndarray:
    """Gaussian low-pass (reflected borders) renormalised to zero mean, unit variance."""
    if sx > 0 or sy > 0:
        kx = int(2 * math.ceil(3 * max(sx, 0.3)) + 1)
        ky = int(2 * math.ceil(3 * max(sy, 0.3)) + 1)
        a = cv2.GaussianBlur(a.astype(np.float32), (kx, ky), max(sx, 0.3), sigmaY=max(sy, 0.3),
                             borderType=cv2.BORDER_REFLECT)
    a = a.astype(np.float64)
    a -= a.mean()
    return (a / a.std()).astype(np.float32)


def _norm_cdf(x: np.ndarray) -> np.ndarray:
    from scipy.special import ndtr

    return ndtr(x).astype(np.float32)


class NoiseBank:
    """Fixed noise fields of twice the image size; windows are picked with the rng."""

    def __init__(self, h: int, w: int, seed: int = 1234,
                 params: KinectParams | None = None) -> None:
        p = params or calibrated_params()
        g = np.random.default_rng(seed)
        self.seed = seed
        self.h, self.w = h, w
        shape = (2 * h, 2 * w)
        self.white = g.standard_normal(shape).astype(np.float32)
        self.corr3 = _smooth(g.standard_normal(shape), 3)
        self.blob = _smooth(_smooth(g.standard_normal(shape), 5), 5)
        self.uniform = g.random(shape).astype(np.float32)
        self.depth_params = p
        fine = _gauss(g.standard_normal(shape), p.fine_sigma, p.fine_sigma)
        coarse = _gauss(g.standard_normal(shape), p.coarse_sigma_x, p.coarse_sigma_y)
        wc = float(np.clip(p.coarse_weight, 0.0, 1.0))
        self.disp_noise = (math.sqrt(1 - wc) * fine + math.sqrt(wc) * coarse).astype(np.float32)
        self.patch = _norm_cdf(_gauss(g.standard_normal(shape), p.patch_sigma, p.patch_sigma))

    def offset(self, rng: np.random.Generator) -> tuple[int, int]:
        return int(rng.integers(0, self.h)), int(rng.integers(0, self.w))


@njit(**JIT)
def _kinect_depth(z, cos_inc, matbuf, mat_p, mat_alb, fx, base, side, z_min, z_max, sig_a,
                  sig_b, cdisp, s0, kexp, edge_drop, edge_rel, rnd_drop, noise, patch, unif,
                  jit, o1, o2, o3, borders, bjit, mm_lut, out):
    h, w = z.shape
    fb = fx * base
    bl, br, bt, bb = borders[0], borders[1], borders[2], borders[3]
    inv_s0 = 1.0 / s0
    for v in range(h):
        # projector visibility: scan away from the projector in projector coordinates
        run = np.inf
        # ragged registration border: the band edge wanders by a few px along the side
        jl = bl + bjit * jit[0, v]
        jr = br + bjit * jit[1, v]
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
            if u < jl or u >= w - jr:
                continue
            if v < bt + bjit * jit[2, u] or v >= h - bb - bjit * jit[3, u]:
                continue
            mi = matbuf[v, u]
            c = cos_inc[v, u]
            sig = mat_alb[mi] * c / (zz * zz)
            # 1 / (1 + (S/S0)^k): weak IR return (far, dark, grazing) -> no depth
            p_sig = 1.0 / (1.0 + (sig * inv_s0) ** kexp) if sig > 0 else 1.0
            pm = mat_p[mi]
            p = 1.0 - (1.0 - p_sig) * (1.0 - pm)
            if patch[v + o2[0], u + o2[1]] < p:
                continue
            r = unif[v + o3[0], u + o3[1]]
            if r > 1.0 - rnd_drop:
                continue
            if 0 < u < w - 1:
                zl, zr = z[v, u - 1], z[v, u + 1]
                if (abs(zl - zz) > edge_rel * zz or abs(zr - zz) > edge_rel * zz) \
                        and r < edge_drop:
                    continue
            # disparity index and its noise in index units: sigma_z * C / z^2
            sd = (sig_a + sig_b / (zz * zz)) * cdisp
            m = int(math.floor(cdisp / zz + sd * noise[v + o1[0], u + o1[1]] + 0.5))
            if m <= 0 or m >= mm_lut.shape[0]:
                continue
            out[v, u] = mm_lut[m]  # 0 where the quantised depth leaves the valid range


def _mm_lut(cdisp: float, z_min: float, z_max: float) -> np.ndarray:
    """Millimetres for each disparity index m (depth C / m)."""
    m = np.arange(1, int(np.ceil(cdisp / z_min)) + 8, dtype=float)
    z = cdisp / m
    mm = np.where((z >= z_min) & (z <= z_max), np.floor(z * 1000.0 + 0.5), 0.0)
    return np.concatenate([[0], mm]).astype(np.uint16)


DEFAULT_KINECT = calibrated_params()
DEFAULT_RGB = RgbParams()


class KinectDepthModel:
    """Kinect v1 depth from true depth; see the module docstring for the effects."""

    def __init__(self, fx: float, h: int, w: int, params: KinectParams | None = None,
                 bank: NoiseBank | None = None) -> None:
        self.p = params = params or DEFAULT_KINECT
        self.fx = fx
        if bank is None:
            bank = NoiseBank(h, w, 1234, params)
        elif bank.depth_params != params:  # same seed, fields for these parameters
            bank = NoiseBank(bank.h, bank.w, bank.seed, params)
        self.bank = bank
        self.mm_lut = _mm_lut(params.disparity_scale, params.z_min, params.z_max)
        g = np.random.default_rng(4321)
        self.jit = g.random((4, max(h, w))).astype(np.float32)

    def material_table(self, ir_dropout, albedo=None):
        """(p, albedo_IR) per material, plus a last entry for 'nothing hit' (index -1).

        albedo: mean linear visible reflectance per material (None: 0.5); the NIR
        reflectance is taken as floor + (1 - floor) * visible (dyes that are black in the
        visible are mostly not black at 830 nm)."""
        p = np.append(np.clip(np.asarray(ir_dropout, np.float64), 0.0, 1.0), 1.0)
        a = np.full(len(p) - 1, 0.5) if albedo is None else np.asarray(albedo, np.float64)
        f = self.p.ir_albedo_floor
        alb = np.append(f + (1.0 - f) * np.clip(a, 0.0, 1.0), 0.0)
        return p, alb

    def __call__(self, depth_true, cos_inc, matbuf, mat_table, rng,
                 yaw: float | None = None) -> np.ndarray:
        """Kinect depth (uint16 mm). yaw: camera yaw (rad) in the world; given, the dropout
        field moves with it (holes stick to surfaces while the robot turns)."""
        p, b = self.p, self.bank
        offs = [np.array(b.offset(rng), np.int64) for _ in range(3)]
        if yaw is not None:
            shift = int(round(-yaw * self.fx)) % b.w
            offs[1] = np.array([b.h // 2, shift], np.int64)
        out = np.empty(depth_true.shape, np.uint16)
        mat_p, mat_alb = mat_table
        borders = np.array([p.border_left, p.border_right, p.border_top, p.border_bottom],
                           np.float64)
        _kinect_depth(depth_true, cos_inc, matbuf, mat_p, mat_alb, self.fx, p.baseline,
                      p.projector_side, p.z_min, p.z_max, p.sigma_a, p.sigma_b,
                      p.disparity_scale, p.signal_s0, p.signal_k, p.edge_drop, p.edge_rel,
                      p.random_drop, b.disp_noise, b.patch, b.uniform, self.jit, offs[0],
                      offs[1], offs[2], borders, p.border_jitter, self.mm_lut, out)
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
