"""Readers of the real sources. Every reader returns a RealFrame: BGR image, depth in metres
(float32, NaN = no measurement), pinhole intrinsics and, where the source has them, the
original stamps and camera_info. Formats: README.md beside this file."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

KINECT = (525.0, 525.0, 319.5, 239.5)  # fx, fy, cx, cy: Kinect v1 / Xtion defaults


@dataclass
class RealFrame:
    name: str
    bgr: np.ndarray  # (480, 640, 3) uint8
    depth_m: np.ndarray  # (480, 640) float32, NaN invalid
    K: tuple[float, float, float, float]  # fx, fy, cx, cy
    D: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)
    stamp_ns: int | None = None  # the source's RGB stamp, if it has one
    notes: dict = field(default_factory=dict)
    user_mask: np.ndarray | None = None  # UC3M only: (480, 640) uint8 user ids, 0 = none


# ---------------------------------------------------------------- PCL .pcd (organized)

def _pcd_colour(pc) -> np.ndarray:
    """(N,) uint32 packed 0x00RRGGBB from the cloud's rgba (uint32) or rgb (float32) field."""
    f = "rgba" if "rgba" in pc.fields else "rgb"
    c = np.ascontiguousarray(pc.numpy((f,)).ravel())
    return c.view(np.uint32) if c.dtype != np.uint32 else c


def fit_intrinsics(xyz: np.ndarray) -> tuple[float, float, float, float]:
    """fx, fy, cx, cy from an organized cloud (H, W, 3): least squares of column = fx x/z + cx
    and row = fy y/z + cy over the finite points."""
    h, w = xyz.shape[:2]
    v, u = np.mgrid[0:h, 0:w]
    ok = np.isfinite(xyz[..., 2]) & (xyz[..., 2] > 0)
    z = xyz[..., 2][ok]
    fx, cx = np.polyfit(xyz[..., 0][ok] / z, u[ok], 1)
    fy, cy = np.polyfit(xyz[..., 1][ok] / z, v[ok], 1)
    return float(fx), float(fy), float(cx), float(cy)


def read_pcd(path: str | Path) -> RealFrame:
    """An organized PCL XYZRGB(A) cloud -> RealFrame (depth = z; intrinsics fitted from the
    points and rounded to 0.5 px / 0.5 px; the back-projection residual is in notes)."""
    from pypcd4 import PointCloud

    path = Path(path)
    pc = PointCloud.from_path(path)
    h, w = int(pc.metadata.height), int(pc.metadata.width)
    xyz = pc.numpy(("x", "y", "z")).reshape(h, w, 3).astype(np.float32)
    c = _pcd_colour(pc).reshape(h, w)
    bgr = np.stack([c & 255, (c >> 8) & 255, (c >> 16) & 255], -1).astype(np.uint8)
    fx, fy, cx, cy = fit_intrinsics(xyz)
    K = (round(fx * 2) / 2, round(fy * 2) / 2, round(cx * 2) / 2, round(cy * 2) / 2)
    z = xyz[..., 2].copy()
    z[~(np.isfinite(z) & (z > 0))] = np.nan
    v, u = np.mgrid[0:h, 0:w]
    ok = np.isfinite(z)
    res = float(np.abs(xyz[..., 0][ok] * K[0] / z[ok] + K[2] - u[ok]).max())
    return RealFrame(path.stem, np.ascontiguousarray(bgr), z, K,
                     notes=dict(fitted=(fx, fy, cx, cy), max_column_residual_px=res,
                                encoding=str(pc.metadata.data)))


# ---------------------------------------------------------------- UC3M PNG frames

def read_depth_params(path: str | Path) -> tuple[float, float]:
    """alpha, beta of a vision_utils NAME_depth_params.yaml (OpenCV FileStorage YAML)."""
    t = Path(path).read_text()
    num = r"([-+0-9.eE]+)"
    a = float(re.search(r"alpha:\s*" + num, t).group(1))
    b = float(re.search(r"beta:\s*" + num, t).group(1))
    return a, b


def uchar_to_depth(img: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    """vision_utils' inverse of convert_float_to_uchar (image_val_to_dist in
    compute_alpha_beta.h): depth_m = (val - beta) / alpha, val 0 (NAN_UCHAR) = no depth."""
    v = img.astype(np.float32)
    d = (v - np.float32(beta)) / np.float32(alpha)
    d[img == 0] = np.nan
    return d


def read_uc3m(folder: str | Path, name: str) -> RealFrame:
    import cv2

    folder = Path(folder)
    bgr = cv2.imread(str(folder / f"{name}_rgb.png"), cv2.IMREAD_COLOR)
    raw = cv2.imread(str(folder / f"{name}_depth.png"), cv2.IMREAD_UNCHANGED)
    if bgr is None or raw is None:
        raise FileNotFoundError(f"{folder}/{name}_rgb.png or _depth.png unreadable")
    if raw.ndim == 3:
        raw = raw[..., 0]
    a, b = read_depth_params(folder / f"{name}_depth_params.yaml")
    mask = cv2.imread(str(folder / f"{name}_user_mask.png"), cv2.IMREAD_UNCHANGED)
    if mask is not None and mask.ndim == 3:  # single-user masks are saved as 0/255 BGR
        mask = (mask.max(axis=2) > 0).astype(np.uint8)
    return RealFrame(name, bgr, uchar_to_depth(raw, a, b), KINECT, user_mask=mask,
                     notes=dict(alpha=a, beta=b, depth_step_m=1.0 / a))


def uc3m_names(folder: str | Path) -> list[str]:
    return sorted(p.name[: -len("_rgb.png")] for p in Path(folder).glob("*_rgb.png"))


def read_heights(path: str | Path) -> dict[tuple[str, int], float]:
    """person_heights.txt: 'NAME HEIGHT [USER_ID]' -> {(NAME, user id): height m}; a line
    without a user id is user 1."""
    out = {}
    for line in Path(path).read_text().splitlines():
        p = line.split()
        if len(p) >= 2:
            out[(p[0], int(p[2]) if len(p) > 2 else 1)] = float(p[1])
    return out


# ---------------------------------------------------------------- TU/e HSR bags

TUE_RGB = "/hero/head_rgbd_sensor/rgb/image_raw"
TUE_DEPTH = "/hero/head_rgbd_sensor/depth_registered/image"
TUE_INFO = "/hero/head_rgbd_sensor/rgb/camera_info"


def _ns(stamp) -> int:
    return int(stamp.secs) * 1_000_000_000 + int(stamp.nsecs)


def read_tue(path: str | Path) -> RealFrame:
    """One HSR bag (one rgb8 image, one 32FC1 depth image, one camera_info)."""
    import rosbag

    path = Path(path)
    rgb = depth = info = None
    with rosbag.Bag(str(path)) as bag:
        for topic, m, _ in bag.read_messages(topics=[TUE_RGB, TUE_DEPTH, TUE_INFO]):
            if topic == TUE_RGB and rgb is None:
                rgb = m
            elif topic == TUE_DEPTH and depth is None:
                depth = m
            elif topic == TUE_INFO and info is None:
                info = m
    if rgb is None or depth is None:
        raise ValueError(f"{path}: no {TUE_RGB} or {TUE_DEPTH}")
    if rgb.encoding != "rgb8" or depth.encoding != "32FC1":
        raise ValueError(f"{path}: unexpected encodings {rgb.encoding}, {depth.encoding}")
    img = np.frombuffer(rgb.data, np.uint8).reshape(rgb.height, rgb.step)[:, : 3 * rgb.width]
    bgr = np.ascontiguousarray(img.reshape(rgb.height, rgb.width, 3)[:, :, ::-1])
    dt = ">f4" if depth.is_bigendian else "<f4"
    d = np.frombuffer(depth.data, dt).reshape(depth.height, depth.step // 4)[:, : depth.width]
    d = d.astype(np.float32)
    d[~(np.isfinite(d) & (d > 0))] = np.nan
    if info is not None:
        K = (float(info.K[0]), float(info.K[4]), float(info.K[2]), float(info.K[5]))
        D = tuple(float(x) for x in info.D)
    else:
        K, D = KINECT, (0.0,) * 5
    return RealFrame("tue_" + path.stem, bgr, d, K, D, stamp_ns=_ns(rgb.header.stamp),
                     notes=dict(depth_minus_rgb_s=(_ns(depth.header.stamp)
                                                   - _ns(rgb.header.stamp)) / 1e9,
                                camera_info=info is not None))


def back_project(depth_m: np.ndarray, K, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """(n, 3) optical-frame points of the given pixels (NaN depth stays NaN)."""
    fx, fy, cx, cy = K
    z = depth_m[rows, cols].astype(np.float64)
    return np.stack([(cols - cx) * z / fx, (rows - cy) * z / fy, z], axis=1)
