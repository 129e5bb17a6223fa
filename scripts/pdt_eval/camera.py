"""Per-person detection scoring in the CAMERA frame, for bags whose world pose is unknown
(the real frames of scripts/pdt_real: /pdt/gt/persons with centroid_camera, robot pose NaN).

Per frame, detections (the runner's cam_x, cam_y, cam_z: body centroid in the optical
frame) are matched one-to-one to the GT persons' centroid_camera by the Hungarian algorithm
(scipy linear_sum_assignment) on their distance across and along the optical axis (x and z;
the image-vertical y is ignored, because the layers report different points of the body:
HOG the blob centroid, Haar the upper-body centre ~0.5 m higher, and the tracker uses only
the ground point below either), pairs farther than `max_dist` (0.5 m) forbidden. A GT
person in view with visible_fraction >= `min_vis` is *required*:
matched -> TP, unmatched -> FN; one below min_vis is don't care (a detection matched to it
is neither TP nor FP). Unmatched detections are FP; a detection without a camera position
(empty cam_* cells) cannot match and is an FP.
precision = TP / (TP + FP), recall = TP / (TP + FN); FP per frame over all evaluated frames
and over the frames without any GT person in view (`fp_per_frame_no_person`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from . import gt as gtmod
from .detection import MATCH_DIST, MIN_VIS, assign, ratio

CAM_COLS = ["stamp_ns", "person_id", "cx", "cy", "cz", "in_view", "vis", "bbox_x", "bbox_y",
            "bbox_w", "bbox_h"]


@dataclass
class CameraGT:
    """frames: stamp_ns, pose_known (one row per GT message); persons: CAM_COLS."""

    frames: pd.DataFrame
    persons: pd.DataFrame


def read_camera_gt(path: str | Path, topic: str = gtmod.PERSONS_TOPIC) -> CameraGT | None:
    frames, persons = [], []
    with gtmod._open(path) as bag:
        if topic not in bag.get_type_and_topic_info().topics:
            return None
        for _, m, t in bag.read_messages(topics=[topic]):
            ns = gtmod._stamp_ns(m, t)
            p = m.robot_pose_world.position
            frames.append((ns, all(math.isfinite(v) for v in (p.x, p.y, p.z))))
            for g in m.persons:
                c = g.centroid_camera
                persons.append((ns, int(g.person_id), c.x, c.y, c.z, bool(g.in_view),
                                float(g.visible_fraction), int(g.bbox_x), int(g.bbox_y),
                                int(g.bbox_width), int(g.bbox_height)))
    f = pd.DataFrame(frames, columns=["stamp_ns", "pose_known"])
    f = f.drop_duplicates("stamp_ns").sort_values("stamp_ns", ignore_index=True)
    return CameraGT(f, pd.DataFrame(persons, columns=CAM_COLS))


def world_pose_unknown(pgt: gtmod.PersonsGT | None) -> bool:
    """True if a bag's /pdt/gt/persons carries no usable robot pose (every frame NaN)."""
    if pgt is None or len(pgt.frames) == 0:
        return False
    r = pgt.frames[["robot_x", "robot_y"]].to_numpy(float)
    return bool(np.isnan(r).any(axis=1).all())


def match_frame(det_xyz, gt_xyz, gt_vis=None, gt_in_view=None, max_dist: float = MATCH_DIST,
                min_vis: float = MIN_VIS) -> dict:
    """One frame: {'tp', 'fp', 'fn', 'ignored', 'pairs' [(det, gt, dist)], 'fp_det' [det
    index], 'fn_gt' [gt index]}. det_xyz (n, 3) may hold NaN rows (no camera position)."""
    d = np.asarray(det_xyz, float).reshape(-1, 3)
    g = np.asarray(gt_xyz, float).reshape(-1, 3)
    vis = np.ones(len(g)) if gt_vis is None else np.asarray(gt_vis, float)
    inview = np.ones(len(g), bool) if gt_in_view is None else np.asarray(gt_in_view, bool)
    cand = np.flatnonzero(inview & (vis > 0) & np.isfinite(g).all(axis=1))
    xz = [0, 2]
    dist = np.linalg.norm(d[:, None, xz] - g[None, cand][:, :, xz], axis=2) \
        if len(d) and len(cand) \
        else np.zeros((len(d), len(cand)))
    allowed = np.isfinite(dist) & (dist <= max_dist)
    pairs = assign(np.nan_to_num(dist, nan=1e9), allowed)
    required = inview & (vis >= min_vis)
    hit = set()
    out_pairs, ignored = [], 0
    det_ok = set()
    for i, j in pairs:
        gj = int(cand[j])
        hit.add(gj)
        det_ok.add(i)
        if required[gj]:
            out_pairs.append((i, gj, float(dist[i, j])))
        else:
            ignored += 1
    fp_det = [i for i in range(len(d)) if i not in det_ok]
    fn_gt = [j for j in range(len(g)) if required[j] and j not in hit]
    return dict(tp=len(out_pairs), fp=len(fp_det), fn=len(fn_gt), ignored=ignored,
                pairs=out_pairs, fp_det=fp_det, fn_gt=fn_gt)


def _cam(det: pd.DataFrame) -> np.ndarray:
    return np.stack([pd.to_numeric(det[c], errors="coerce").to_numpy(float)
                     for c in ("cam_x", "cam_y", "cam_z")], axis=1) if len(det) else \
        np.zeros((0, 3))


def evaluate(run, cgt: CameraGT, max_dist: float = MATCH_DIST, min_vis: float = MIN_VIS,
             tol_ns: int = gtmod.STAMP_TOL_NS) -> dict:
    """Camera-frame per-person numbers of one run on one bag (module doc). Also keeps
    '_per_frame' (DataFrame: stamp_ns, n_gt, n_det, tp, fp, fn) and '_matches'."""
    gst = cgt.frames["stamp_ns"].to_numpy()
    rst = run.frames["stamp_ns"].to_numpy()
    k = gtmod.match_stamps(rst, gst, tol_ns)
    det_by = {s: g for s, g in run.detections.groupby("stamp_ns")}
    per_by = {s: g for s, g in cgt.persons.groupby("stamp_ns")}
    rows, matches = [], []
    for rs, gi in zip(rst, k, strict=True):
        if gi < 0:
            continue
        p = per_by.get(int(gst[gi]), cgt.persons.iloc[0:0])
        d = det_by.get(rs, run.detections.iloc[0:0])
        r = match_frame(_cam(d), p[["cx", "cy", "cz"]].to_numpy(float),
                        p["vis"].to_numpy(float), p["in_view"].to_numpy(bool), max_dist,
                        min_vis)
        pid = p["person_id"].to_numpy(int)
        matches += [(int(rs), int(pid[j]), dd) for _, j, dd in r["pairs"]]
        n_gt = int((p["in_view"].to_numpy(bool) & (p["vis"].to_numpy(float) > 0)).sum())
        rows.append(dict(stamp_ns=int(rs), n_gt=n_gt, n_det=len(d), tp=r["tp"], fp=r["fp"],
                         fn=r["fn"], ignored=r["ignored"]))
    pf = pd.DataFrame(rows, columns=["stamp_ns", "n_gt", "n_det", "tp", "fp", "fn", "ignored"])
    out = summarize(pf, matches)
    out["runner_frames_without_gt"] = int((k < 0).sum())
    out["_per_frame"], out["_matches"] = pf, matches
    return out


def summarize(pf: pd.DataFrame, matches=()) -> dict:
    tp, fp, fn = int(pf["tp"].sum()), int(pf["fp"].sum()), int(pf["fn"].sum())
    empty = pf[pf["n_gt"] == 0]
    dists = [m[2] for m in matches]
    return dict(frames=int(len(pf)), frames_no_person=int(len(empty)),
                persons=int(tp + fn), TP=tp, FP=fp, FN=fn, ignored=int(pf["ignored"].sum()),
                precision=ratio(tp, tp + fp), recall=ratio(tp, tp + fn),
                fp_per_frame=ratio(fp, len(pf)),
                fp_per_frame_no_person=ratio(int(empty["fp"].sum()), len(empty)),
                mean_match_dist=float(np.mean(dists)) if dists else None)


def combine(results: list[dict]) -> dict:
    """Pooled numbers of several evaluate() results (counts summed, ratios recomputed)."""
    pfs = [r["_per_frame"] for r in results if "_per_frame" in r]
    if not pfs:
        return {}
    pf = pd.concat(pfs, ignore_index=True)
    matches = [m for r in results for m in r.get("_matches", [])]
    return summarize(pf, matches)


def public_summary(result: dict) -> dict:
    """evaluate()'s result without the '_' keys (JSON)."""
    return {k: v for k, v in result.items() if not k.startswith("_")}
