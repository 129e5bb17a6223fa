"""Detection metrics: the paper's frame-level protocol and a per-instance one.

Positions: a detection's ground point in base_link (runner x, y) is compared with the GT
person's ground point in the GT robot frame (PersonGroundTruth.position_robot), on the
ground plane (2D Euclidean). Both are base_link of the same frame, so this is the world-frame
distance as well (eq. 4 is a rigid motion).

A GT person is *visible* in a frame if in_view and visible_fraction > 0 (the paper counts an
image as relevant "even if a small fraction of the person's body was visible").

Frame-level protocol (paper, section 4.3), per frame:
- RI: the frame shows at least one visible GT person;
- TP: an RI frame with at least one detection within `match_dist` (0.5 m) of a visible GT
  person (many-to-one: any detection near any visible person);
- FP: a frame (RI or not) with at least one detection farther than `match_dist` from every
  visible GT person. A second detection on the same person is NOT an FP here (a person looking
  at the overlay would see the person detected); the per-instance protocol counts it.
  A frame can be TP and FP at once; both counts then include it.
- precision = TP / (TP + FP), recall = TP / RI.

Per-instance protocol, per frame: detections are matched one-to-one to the visible GT persons
by the Hungarian algorithm (scipy linear_sum_assignment) on ground-plane distance, pairs
farther than `match_dist` forbidden (the second view: on 1 - IoU of the pixel boxes, pairs
with IoU < `iou` forbidden; the GT box is the box of the visible pixels). GT persons with
visible_fraction >= `min_vis` (0.1) are *required*: matched -> TP, unmatched -> FN. Visible
persons below min_vis are *don't care*: a detection matched to one is neither TP nor FP,
missing one is no FN. Unmatched detections are FP.
precision = TP / (TP + FP), recall = TP / (TP + FN), F1 = 2 P R / (P + R).
Recall by visibility bucket counts every visible person of the bucket (the sliver bucket
below min_vis included, where a match is one to a don't-care person).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.optimize import linear_sum_assignment

from . import gt as gtmod

MATCH_DIST = 0.5  # m, the paper's 0.5 m
IOU_MIN = 0.5
MIN_VIS = 0.1
BUCKETS = ((0.0, MIN_VIS, "sliver (<0.1)"), (MIN_VIS, 0.4, "heavy / torso-only (0.1-0.4)"),
           (0.4, 0.8, "partial (0.4-0.8)"), (0.8, 1.01, "full (>=0.8)"))
_FORBIDDEN = 1e9


@dataclass
class Frame:
    """Detections and GT of one evaluated frame (arrays may have 0 rows)."""

    stamp_ns: int
    det_xy: np.ndarray  # (n, 2) base_link ground points
    gt_xy: np.ndarray  # (m, 2) GT robot frame ground points
    gt_vis: np.ndarray  # (m,) visible_fraction
    gt_in_view: np.ndarray | None = None  # (m,) bool; None = vis > 0
    det_box: np.ndarray | None = None  # (n, 4) x, y, w, h pixels
    gt_box: np.ndarray | None = None  # (m, 4)
    det_layer: list = field(default_factory=list)
    gt_id: np.ndarray | None = None

    def visible(self) -> np.ndarray:
        v = np.asarray(self.gt_vis, float) > 0
        if self.gt_in_view is not None:
            v &= np.asarray(self.gt_in_view, bool)
        return v


def frame(stamp_ns=0, det_xy=(), gt_xy=(), gt_vis=(), **kw) -> Frame:
    """Convenience constructor from lists (tests)."""
    return Frame(stamp_ns, np.asarray(det_xy, float).reshape(-1, 2),
                 np.asarray(gt_xy, float).reshape(-1, 2), np.asarray(gt_vis, float), **kw)


def pair_dist(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n, m) Euclidean distances between the rows of a (n, 2) and b (m, 2)."""
    return np.linalg.norm(a[:, None, :2] - b[None, :, :2], axis=2)


def iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n, m) IoU of boxes given as x, y, w, h."""
    a, b = np.asarray(a, float).reshape(-1, 4), np.asarray(b, float).reshape(-1, 4)
    ax2, ay2 = a[:, 0] + a[:, 2], a[:, 1] + a[:, 3]
    bx2, by2 = b[:, 0] + b[:, 2], b[:, 1] + b[:, 3]
    iw = np.clip(np.minimum(ax2[:, None], bx2[None]) - np.maximum(a[:, None, 0], b[None, :, 0]),
                 0, None)
    ih = np.clip(np.minimum(ay2[:, None], by2[None]) - np.maximum(a[:, None, 1], b[None, :, 1]),
                 0, None)
    inter = iw * ih
    union = (a[:, 2] * a[:, 3])[:, None] + (b[:, 2] * b[:, 3])[None] - inter
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(union > 0, inter / union, 0.0)


def assign(cost: np.ndarray, allowed: np.ndarray) -> list[tuple[int, int]]:
    """Minimum-cost one-to-one assignment restricted to the allowed pairs."""
    if cost.size == 0 or not allowed.any():
        return []
    c = np.where(allowed, cost, _FORBIDDEN)
    rows, cols = linear_sum_assignment(c)
    return [(int(r), int(k)) for r, k in zip(rows, cols, strict=True) if allowed[r, k]]


def ratio(a: float, b: float) -> float | None:
    return float(a) / float(b) if b else None


def f1(p, r):
    return None if p is None or r is None or p + r == 0 else 2 * p * r / (p + r)


# ---------------------------------------------------------------- frame-level (paper)

def frame_level(frames: list[Frame], match_dist: float = MATCH_DIST) -> dict:
    """The paper's RI / TP / FP frame counts, precision and recall (see module doc)."""
    ri = tp = fp = both = fp_ri = 0
    for f in frames:
        vis = f.visible()
        g = f.gt_xy[vis]
        is_ri = bool(vis.any())
        near = pair_dist(f.det_xy, g) <= match_dist if len(f.det_xy) and len(g) else \
            np.zeros((len(f.det_xy), len(g)), bool)
        is_tp = is_ri and bool(near.any())
        is_fp = bool(len(f.det_xy)) and bool((~near.any(axis=1)).any())
        ri += is_ri
        tp += is_tp
        fp += is_fp
        both += is_tp and is_fp
        fp_ri += is_fp and is_ri
    p, r = ratio(tp, tp + fp), ratio(tp, ri)
    return dict(frames=len(frames), RI=ri, TP=tp, FP=fp, TP_and_FP=both, FP_in_RI=fp_ri,
                precision=p, recall=r, f1=f1(p, r))


# ---------------------------------------------------------------- per instance

def _bucket(v: float) -> str:
    for lo, hi, name in BUCKETS:
        if lo <= v < hi:
            return name
    return BUCKETS[-1][2]


def instance_level(frames: list[Frame], mode: str = "dist", match_dist: float = MATCH_DIST,
                   iou_min: float = IOU_MIN, min_vis: float = MIN_VIS) -> dict:
    """One-to-one TP / FP / FN, precision, recall, F1, recall by visibility bucket and
    detections by layer (see module doc). mode: 'dist' (ground plane) or 'iou' (pixel box)."""
    tp = fp = fn = ign = 0
    bucket_n = {b[2]: 0 for b in BUCKETS}
    bucket_hit = {b[2]: 0 for b in BUCKETS}
    layers: dict[str, dict] = {}
    matched_d = []
    for f in frames:
        vis = f.visible()
        idx = np.flatnonzero(vis)
        n = len(f.det_xy)
        if mode == "dist":
            cost = pair_dist(f.det_xy, f.gt_xy[idx]) if n and len(idx) else np.zeros((n, 0))
            allowed = cost <= match_dist
        elif mode == "iou":
            if f.det_box is None or f.gt_box is None:
                raise ValueError("iou mode needs det_box and gt_box")
            iou = iou_matrix(f.det_box, f.gt_box[idx]) if n and len(idx) else np.zeros((n, 0))
            cost, allowed = 1.0 - iou, iou >= iou_min
        else:
            raise ValueError(mode)
        pairs = assign(cost, allowed)
        det_outcome = ["fp"] * n
        gt_hit = np.zeros(len(idx), bool)
        for d, j in pairs:
            gt_hit[j] = True
            required = f.gt_vis[idx[j]] >= min_vis
            det_outcome[d] = "tp" if required else "ignored"
            if required and mode == "dist":
                matched_d.append(cost[d, j])
        for j, k in enumerate(idx):
            b = _bucket(float(f.gt_vis[k]))
            bucket_n[b] += 1
            bucket_hit[b] += bool(gt_hit[j])
            if f.gt_vis[k] >= min_vis and not gt_hit[j]:
                fn += 1
        for d, o in enumerate(det_outcome):
            layer = f.det_layer[d] if d < len(f.det_layer) else "?"
            layers.setdefault(layer, dict(tp=0, fp=0, ignored=0))[o] += 1
        tp += det_outcome.count("tp")
        fp += det_outcome.count("fp")
        ign += det_outcome.count("ignored")
    p, r = ratio(tp, tp + fp), ratio(tp, tp + fn)
    out = dict(mode=mode, TP=tp, FP=fp, FN=fn, ignored=ign, precision=p, recall=r, f1=f1(p, r),
               recall_by_visibility={b: dict(n=bucket_n[b], detected=bucket_hit[b],
                                             recall=ratio(bucket_hit[b], bucket_n[b]))
                                     for b in bucket_n},
               by_layer=layers)
    if mode == "dist":
        out["mean_match_dist"] = float(np.mean(matched_d)) if matched_d else None
    return out


# ---------------------------------------------------------------- from a run and a bag

def build_frames(run, pgt: gtmod.PersonsGT, tol_ns: int = gtmod.STAMP_TOL_NS):
    """Pair each runner frame with the nearest GT frame. Returns (frames, stats) where stats
    counts runner frames without GT and GT frames the runner did not process."""
    gstamps = pgt.frames["stamp_ns"].to_numpy()
    rstamps = run.frames["stamp_ns"].to_numpy()
    k = gtmod.match_stamps(rstamps, gstamps, tol_ns)
    det_by = {s: g for s, g in run.detections.groupby("stamp_ns")}
    per_by = {s: g for s, g in pgt.persons.groupby("stamp_ns")}
    empty_d = run.detections.iloc[0:0]
    empty_p = pgt.persons.iloc[0:0]
    frames = []
    for rs, gi in zip(rstamps, k, strict=True):
        if gi < 0:
            continue
        gs = int(gstamps[gi])
        d = det_by.get(rs, empty_d)
        p = per_by.get(gs, empty_p)
        frames.append(Frame(
            int(rs), d[["x", "y"]].to_numpy(float), p[["rx", "ry"]].to_numpy(float),
            p["vis"].to_numpy(float), p["in_view"].to_numpy(bool),
            d[["bbox_x", "bbox_y", "bbox_w", "bbox_h"]].to_numpy(float),
            p[["bbox_x", "bbox_y", "bbox_w", "bbox_h"]].to_numpy(float),
            list(d["layer"]), p["person_id"].to_numpy(int)))
    used = set(k[k >= 0].tolist())
    stats = dict(runner_frames=int(len(rstamps)), evaluated_frames=len(frames),
                 runner_frames_without_gt=int((k < 0).sum()),
                 gt_frames_not_processed=int(len(gstamps) - len(used)))
    return frames, stats


def evaluate(run, pgt: gtmod.PersonsGT, match_dist=MATCH_DIST, iou_min=IOU_MIN,
             min_vis=MIN_VIS, tol_ns=gtmod.STAMP_TOL_NS) -> dict:
    frames, stats = build_frames(run, pgt, tol_ns)
    return dict(frames=stats, frame_level=frame_level(frames, match_dist),
                instance_dist=instance_level(frames, "dist", match_dist, iou_min, min_vis),
                instance_iou=instance_level(frames, "iou", match_dist, iou_min, min_vis))


SUMMABLE_FL = ("frames", "RI", "TP", "FP", "TP_and_FP", "FP_in_RI")


def combine(results: list[dict]) -> dict:
    """Overall numbers of several scenarios' evaluate() results: counts summed, ratios
    recomputed from the sums (pooled, not averaged)."""
    if not results:
        return {}
    fl = {k: sum(r["frame_level"][k] for r in results) for k in SUMMABLE_FL}
    fl["precision"], fl["recall"] = ratio(fl["TP"], fl["TP"] + fl["FP"]), ratio(fl["TP"], fl["RI"])
    fl["f1"] = f1(fl["precision"], fl["recall"])
    out = dict(frame_level=fl, frames={k: sum(r["frames"][k] for r in results)
                                       for k in results[0]["frames"]})
    for key in ("instance_dist", "instance_iou"):
        c = {k: sum(r[key][k] for r in results) for k in ("TP", "FP", "FN", "ignored")}
        c["mode"] = results[0][key]["mode"]
        c["precision"] = ratio(c["TP"], c["TP"] + c["FP"])
        c["recall"] = ratio(c["TP"], c["TP"] + c["FN"])
        c["f1"] = f1(c["precision"], c["recall"])
        buckets = {}
        for b in results[0][key]["recall_by_visibility"]:
            n = sum(r[key]["recall_by_visibility"][b]["n"] for r in results)
            h = sum(r[key]["recall_by_visibility"][b]["detected"] for r in results)
            buckets[b] = dict(n=n, detected=h, recall=ratio(h, n))
        c["recall_by_visibility"] = buckets
        layers: dict = {}
        for r in results:
            for layer, v in r[key]["by_layer"].items():
                acc = layers.setdefault(layer, dict(tp=0, fp=0, ignored=0))
                for k2 in acc:
                    acc[k2] += v[k2]
        c["by_layer"] = layers
        out[key] = c
    return out


def detections_frame_table(frames: list[Frame]) -> pd.DataFrame:
    """Per-frame RI/TP/FP flags (for plots and debugging)."""
    rows = []
    for f in frames:
        r = frame_level([f])
        rows.append(dict(stamp_ns=f.stamp_ns, RI=r["RI"], TP=r["TP"], FP=r["FP"],
                         n_det=len(f.det_xy), n_visible=int(f.visible().sum())))
    return pd.DataFrame(rows)
