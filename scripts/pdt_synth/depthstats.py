"""Depth-image statistics shared by the sensor-model calibration and its tests.

Every function takes depth in metres along the optical axis with NaN where the sensor gave
no reading (uint16 mm images: `mm_to_m`). The definitions follow
../shared/docs/real-vs-synthetic.md: "jump" = a depth step > 0.1 m between row/column
neighbours (across invalid gaps too); border = the outer 10 px; planar noise = residual std
of a plane fitted to 15x15 patches that are fully valid and contain no jump.
"""

from __future__ import annotations

import numpy as np

JUMP_M = 0.1
BORDER_PX = 10
PATCH = 15
BANDS = ((1.0, 2.0), (2.0, 3.0), (3.0, 4.0), (4.0, 5.0))
BIG_BLOB_PX = 2000


def mm_to_m(d: np.ndarray) -> np.ndarray:
    z = d.astype(np.float64) / 1000.0
    z[d == 0] = np.nan
    return z


def _jump_mask_1d(z: np.ndarray) -> np.ndarray:
    """Pixels at a depth jump along the rows of z (gaps between the two sides included)."""
    h, w = z.shape
    out = np.zeros((h, w), bool)
    for v in range(h):
        idx = np.flatnonzero(np.isfinite(z[v]))
        if idx.size < 2:
            continue
        dz = np.abs(np.diff(z[v, idx]))
        for k in np.flatnonzero(dz > JUMP_M):
            a, b = idx[k], idx[k + 1]
            out[v, a:b + 1] = True
    return out


def jump_mask(z: np.ndarray) -> np.ndarray:
    return _jump_mask_1d(z) | _jump_mask_1d(z.T).T


def invalid_stats(z: np.ndarray) -> dict:
    """Where depth is missing: fractions as in real-vs-synthetic.md's first table."""
    import cv2

    inv = ~np.isfinite(z)
    h, w = z.shape
    border = np.zeros((h, w), bool)
    b = BORDER_PX
    border[:b], border[-b:], border[:, :b], border[:, -b:] = True, True, True, True
    n_inv = max(int(inv.sum()), 1)
    jm = jump_mask(z).astype(np.uint8)
    near_jump = cv2.dilate(jm, np.ones((7, 7), np.uint8)).astype(bool)
    n, lab, st, _ = cv2.connectedComponentsWithStats(inv.astype(np.uint8), connectivity=8)
    big = np.zeros(n, bool)
    big[1:] = st[1:, cv2.CC_STAT_AREA] >= BIG_BLOB_PX
    single = np.zeros(n, bool)
    single[1:] = st[1:, cv2.CC_STAT_AREA] == 1
    interior_inv = inv[~border]
    # border band widths: per side, the first column/row (from the edge) whose invalid
    # share drops below 0.5
    widths = {}
    for side, prof in (("left", inv.mean(0)), ("right", inv.mean(0)[::-1]),
                       ("top", inv.mean(1)), ("bottom", inv.mean(1)[::-1])):
        k = np.flatnonzero(prof < 0.5)
        widths[side] = int(k[0]) if k.size else len(prof)
    zf = z[np.isfinite(z)]
    return dict(
        invalid=float(inv.mean()), interior=float(interior_inv.mean()),
        border=float(inv[border].mean()),
        near_jump=float((inv & near_jump).sum() / n_inv),
        big_blobs=float(big[lab[inv]].sum() / n_inv),
        single=float(single[lab[inv]].sum() / n_inv),
        p995=float(np.percentile(zf, 99.5)) if zf.size else float("nan"),
        widths=widths)


def patch_residuals(z: np.ndarray, stride: int = PATCH):
    """(mean z, residual std, lag autocorrelations dict) of every flat 15x15 patch."""
    h, w = z.shape
    p = PATCH
    vv, uu = np.mgrid[0:p, 0:p]
    a = np.stack([uu.ravel(), vv.ravel(), np.ones(p * p)], 1).astype(float)
    pinv = np.linalg.pinv(a)
    out_z, out_s, acs = [], [], []
    for v0 in range(0, h - p + 1, stride):
        for u0 in range(0, w - p + 1, stride):
            q = z[v0:v0 + p, u0:u0 + p]
            if not np.isfinite(q).all():
                continue
            if np.abs(np.diff(q, axis=0)).max() > JUMP_M or \
                    np.abs(np.diff(q, axis=1)).max() > JUMP_M:
                continue
            c = pinv @ q.ravel()
            r = (q.ravel() - a @ c).reshape(p, p)
            s = r.std()
            if s <= 0:
                continue
            out_z.append(q.mean())
            out_s.append(s)
            acs.append(_autocorr(r))
    return np.array(out_z), np.array(out_s), acs


def _autocorr(r: np.ndarray) -> tuple:
    var = (r * r).mean()

    def lag(dv, du):
        a = r[dv:, du:]
        b = r[:r.shape[0] - dv, :r.shape[1] - du]
        return float((a * b).mean() / var)

    return lag(0, 1), lag(1, 0), lag(0, 3), lag(3, 0)


def noise_stats(frames) -> dict:
    """Planar noise per range band and residual autocorrelation over a list of depth maps."""
    zs, ss, acs = [], [], []
    for z in frames:
        a, b, c = patch_residuals(z)
        zs.append(a)
        ss.append(b)
        acs += c
    zs = np.concatenate(zs) if zs else np.zeros(0)
    ss = np.concatenate(ss) if ss else np.zeros(0)
    bands = {}
    for lo, hi in BANDS:
        m = (zs >= lo) & (zs < hi)
        bands[(lo, hi)] = (float(np.median(ss[m])) if m.any() else float("nan"), int(m.sum()))
    ac = np.array(acs).reshape(-1, 4)
    med = np.median(ac, 0) if len(ac) else np.full(4, np.nan)
    return dict(bands=bands, z=zs, std=ss, lag1_h=float(med[0]), lag1_v=float(med[1]),
                lag3_h=float(med[2]), lag3_v=float(med[3]), patches=int(len(ss)))


def quant_steps(frames, centres=(1.5, 2.5, 3.5, 4.5), half=0.25) -> dict:
    """Median step between neighbouring distinct depth values near each distance (m)."""
    vals = np.unique(np.concatenate([z[np.isfinite(z)] for z in frames]))
    out = {}
    for c in centres:
        s = vals[(vals > c - half) & (vals < c + half)]
        out[c] = float(np.median(np.diff(s))) if s.size > 3 else float("nan")
    return out
