"""Per-person ground truth of a real frame: pixel box (hand-annotated, or from a user mask)
and 3D body centroid in the camera optical frame from the depth inside it.

Centroid rules (all: median of back-projected points, per axis):
- box with a seed point (five_people): the box's points within `seed_radius` of the seed;
- box without a seed (TU/e, UC3M inside1): the person's depth cluster = the box's points
  whose depth is within `band` of the dominant depth of the box's core (middle 50 % of the
  width, 15-65 % of the height; dominant = fullest 5 cm histogram bin);
- user mask (UC3M): the mask's pixels with depth, then trimmed to `band` around their
  median depth (mask edges bleed onto the background).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from .sources import RealFrame, back_project

ANNOTATIONS = Path(__file__).with_name("annotations.yaml")
BAND = 0.4  # m
MIN_POINTS = 50


@dataclass
class GTPerson:
    person_id: int
    bbox: tuple[int, int, int, int]  # x, y, w, h
    centroid: tuple[float, float, float]  # optical frame, m
    visible_fraction: float
    height: float = math.nan  # m, NaN = unknown
    posture: int = 0
    n_points: int = 0  # depth pixels the centroid was computed from
    pixels: int = 0  # mask pixels (UC3M), else box area
    how: str = ""


def load_annotations(path: str | Path = ANNOTATIONS) -> dict:
    return yaml.safe_load(Path(path).read_text())


def _box_pixels(depth: np.ndarray, bbox) -> tuple[np.ndarray, np.ndarray]:
    x, y, w, h = (int(v) for v in bbox)
    H, W = depth.shape
    rows, cols = np.mgrid[max(0, y):min(H, y + h), max(0, x):min(W, x + w)]
    rows, cols = rows.ravel(), cols.ravel()
    ok = np.isfinite(depth[rows, cols])
    return rows[ok], cols[ok]


def dominant_depth(z: np.ndarray, bin_m: float = 0.05) -> float:
    z = z[np.isfinite(z)]
    if len(z) == 0:
        return math.nan
    edges = np.arange(z.min(), z.max() + 2 * bin_m, bin_m)
    hist, edges = np.histogram(z, edges)
    # the nearest bin holding at least half the fullest one's count: the person in front
    # wins over a far wall or a max-range plateau (HSR depth saturates at 9.87 m)
    k = int(np.flatnonzero(hist >= 0.5 * hist.max())[0])
    return float((edges[k] + edges[k + 1]) / 2)


def centroid_in_box(frame: RealFrame, bbox, seed=None, seed_radius: float = 0.45,
                    band: float = BAND) -> tuple[tuple[float, float, float], int]:
    rows, cols = _box_pixels(frame.depth_m, bbox)
    p = back_project(frame.depth_m, frame.K, rows, cols)
    if seed is not None:
        keep = np.linalg.norm(p - np.asarray(seed, float)[None], axis=1) <= seed_radius
    else:
        x, y, w, h = bbox
        core = ((cols >= x + 0.25 * w) & (cols < x + 0.75 * w) & (rows >= y + 0.15 * h)
                & (rows < y + 0.65 * h))
        z0 = dominant_depth(p[core, 2] if core.any() else p[:, 2])
        keep = np.abs(p[:, 2] - z0) <= band
    q = p[keep]
    if len(q) < MIN_POINTS:
        raise ValueError(f"{frame.name}: only {len(q)} depth points for box {bbox}")
    return tuple(float(v) for v in np.median(q, axis=0)), int(len(q))


def mask_person(frame: RealFrame, uid: int, band: float = BAND):
    """(bbox, pixels, centroid, n_points) of user `uid` in frame.user_mask."""
    m = frame.user_mask == uid
    rows, cols = np.nonzero(m)
    bbox = (int(cols.min()), int(rows.min()), int(cols.max() - cols.min() + 1),
            int(rows.max() - rows.min() + 1))
    ok = np.isfinite(frame.depth_m[rows, cols])
    p = back_project(frame.depth_m, frame.K, rows[ok], cols[ok])
    zmed = np.median(p[:, 2])
    q = p[np.abs(p[:, 2] - zmed) <= band]
    if len(q) < MIN_POINTS:
        raise ValueError(f"{frame.name}: user {uid} has only {len(q)} depth points")
    return bbox, int(m.sum()), tuple(float(v) for v in np.median(q, axis=0)), int(len(q))


def _touches_border(bbox, shape) -> bool:
    x, y, w, h = bbox
    return x <= 1 or y <= 1 or x + w >= shape[1] - 1 or y + h >= shape[0] - 1


def persons_five_people(frame: RealFrame, ann: dict) -> list[GTPerson]:
    a = ann["five_people"]
    out = []
    for p in a["persons"]:
        c, n = centroid_in_box(frame, p["bbox"], p["seed"], a["seed_radius"])
        out.append(GTPerson(int(p["id"]), tuple(p["bbox"]), c, float(p["visible_fraction"]),
                            n_points=n, pixels=p["bbox"][2] * p["bbox"][3],
                            how="hand box + seed (test_person_detector.cpp)"))
    return out


def persons_tue(frame: RealFrame, ann: dict) -> list[GTPerson]:
    p = ann["tue_hsr"][frame.name[len("tue_"):]]
    c, n = centroid_in_box(frame, p["bbox"])
    return [GTPerson(1, tuple(p["bbox"]), c, float(p["visible_fraction"]), n_points=n,
                     pixels=p["bbox"][2] * p["bbox"][3], how="hand box + depth cluster")]


def persons_uc3m(frame: RealFrame, ann: dict, heights: dict) -> list[GTPerson]:
    out = []
    if frame.user_mask is not None:
        users = [int(u) for u in np.unique(frame.user_mask) if u != 0]
        got = {uid: mask_person(frame, uid) for uid in users}
        for uid in sorted(users):
            bbox, pix, c, n = got[uid]
            # reasoned visibility: NiTE segments the visible body, so a box on the image
            # border means the body is cut there (x 0.9), and pixels of a NEARER user inside
            # this user's box count as occluded: vis = own / (own + occluding)
            x, y, w, h = bbox
            box = frame.user_mask[y:y + h, x:x + w]
            occl = sum(int((box == o).sum()) for o in users
                       if o != uid and got[o][2][2] < c[2])
            vis = pix / (pix + occl) * (0.9 if _touches_border(bbox, frame.user_mask.shape)
                                        else 1.0)
            out.append(GTPerson(uid, bbox, c, round(vis, 3),
                                heights.get((frame.name, uid), math.nan), n_points=n,
                                pixels=pix, how="NiTE user mask"))
    hand = (ann.get("uc3m_lab") or {}).get(frame.name)
    if hand and not out:
        for p in hand["persons"]:
            c, n = centroid_in_box(frame, p["bbox"])
            out.append(GTPerson(int(p["id"]), tuple(p["bbox"]), c,
                                float(p["visible_fraction"]), posture=int(p.get("posture", 0)),
                                n_points=n, pixels=p["bbox"][2] * p["bbox"][3],
                                how="hand box + depth cluster (mask empty)"))
    return out
