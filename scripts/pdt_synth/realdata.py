"""Readers for the real reference frames in ../shared/data/real (calibration only).

* PCL .pcd files (organized XYZRGB(A), DATA ascii / binary / binary_compressed): the
  binary_compressed variant is LZF (liblzf) over the field-major ("SoA") payload; the LZF
  decoder below is the format's 20-line reference algorithm, in numba, so no extra PyPI
  package is needed.
* UC3M 8-bit depth PNGs: metres = (pixel - beta) / alpha, 0 = invalid.

Both return depth along the optical axis in metres with NaN where the sensor gave nothing,
and (when present) the registered BGR image.
"""

from __future__ import annotations

import re
import struct
from pathlib import Path

import numpy as np
from numba import njit

REAL_DIR = Path(__file__).resolve().parents[3] / "shared" / "data" / "real"
PCD_FRAMES = ("five_people", "no_people_desk", "office_no_people")
UC3M_FRAMES = ("alberto1", "alberto2", "alvaro1", "alvaro2", "david_arnaud1", "david_arnaud2",
               "david_arnaud3", "empty_lab", "inside1", "juggling1", "juggling2", "juggling3")


@njit(cache=True)
def _lzf_decompress(src, out):
    i, o, n = 0, 0, src.shape[0]
    while i < n:
        ctrl = src[i]
        i += 1
        if ctrl < 32:  # literal run of ctrl + 1 bytes
            ln = ctrl + 1
            out[o:o + ln] = src[i:i + ln]
            i += ln
            o += ln
        else:  # back reference
            ln = ctrl >> 5
            ref = o - ((ctrl & 0x1F) << 8) - 1
            if ln == 7:
                ln += src[i]
                i += 1
            ref -= src[i]
            i += 1
            ln += 2
            for k in range(ln):  # may overlap: byte by byte
                out[o + k] = out[ref + k]
            o += ln
    return o


def read_pcd(path: str | Path) -> dict:
    """Fields of an organized PCD as (H, W) arrays: {'x','y','z', 'rgb' (H,W,3 BGR)}."""
    raw = Path(path).read_bytes()
    head, pos = {}, 0
    while True:
        end = raw.index(b"\n", pos)
        line = raw[pos:end].decode("ascii").strip()
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        key, *vals = line.split()
        head[key] = vals
        if key == "DATA":
            break
    fields, sizes, types = head["FIELDS"], list(map(int, head["SIZE"])), head["TYPE"]
    counts = list(map(int, head.get("COUNT", ["1"] * len(fields))))
    w, h = int(head["WIDTH"][0]), int(head["HEIGHT"][0])
    n = w * h
    dts = [np.dtype({"F": "f", "U": "u", "I": "i"}[t] + str(s))
           for t, s in zip(types, sizes, strict=True)]
    mode = head["DATA"][0]
    out = {}
    if mode == "binary_compressed":
        csize, usize = struct.unpack("<II", raw[pos:pos + 8])
        buf = np.empty(usize, np.uint8)
        got = _lzf_decompress(np.frombuffer(raw[pos + 8:pos + 8 + csize], np.uint8), buf)
        assert got == usize, (got, usize)
        off = 0
        for f, dt, c in zip(fields, dts, counts, strict=False):  # field-major
            nb = n * c * dt.itemsize
            out[f] = np.frombuffer(buf[off:off + nb].tobytes(), dt).reshape(h, w, c)[..., 0]
            off += nb
    elif mode == "binary":
        rec = np.dtype([(f"{f}_{i}", dt, (c,)) for i, (f, dt, c) in
                        enumerate(zip(fields, dts, counts, strict=False))])
        arr = np.frombuffer(raw[pos:pos + n * rec.itemsize], rec).reshape(h, w)
        for i, f in enumerate(fields):
            out[f] = arr[f"{f}_{i}"][..., 0]
    else:
        txt = np.loadtxt(raw[pos:].decode().splitlines(), dtype=np.float64)
        for i, f in enumerate(fields):
            out[f] = txt[:, i].reshape(h, w)
    res = {k: np.asarray(out[k], np.float64) for k in ("x", "y", "z")}
    col = out.get("rgba", out.get("rgb"))
    if col is not None:
        u = np.asarray(col).view(np.uint32) if col.dtype != np.uint32 else col
        res["bgr"] = np.stack([(u & 255), (u >> 8) & 255, (u >> 16) & 255], -1).astype(np.uint8)
    return res


def pcd_depth(name: str, root: Path = REAL_DIR):
    """(depth m with NaN invalid, bgr) of one PCL frame."""
    d = read_pcd(root / f"{name}.pcd")
    z = d["z"].copy()
    z[~np.isfinite(z) | (z <= 0)] = np.nan
    return z, d.get("bgr")


def uc3m_depth(name: str, root: Path = REAL_DIR):
    """(depth m with NaN invalid, bgr, alpha, beta) of one UC3M frame."""
    import cv2

    base = root / "uc3m_lab" / name
    img = cv2.imread(str(base) + "_depth.png", cv2.IMREAD_UNCHANGED)
    txt = Path(str(base) + "_depth_params.yaml").read_text()
    alpha = float(re.search(r"alpha:\s*([-0-9.eE+]+)", txt).group(1))
    beta = float(re.search(r"beta:\s*([-0-9.eE+]+)", txt).group(1))
    if img.ndim == 3:
        img = img[..., 0]
    z = (img.astype(np.float64) - beta) / alpha
    z[img == 0] = np.nan
    bgr = cv2.imread(str(base) + "_rgb.png", cv2.IMREAD_COLOR)
    return z, bgr, alpha, beta


def available(root: Path = REAL_DIR) -> bool:
    return all((root / f"{n}.pcd").exists() for n in PCD_FRAMES) and \
        (root / "uc3m_lab").is_dir()
