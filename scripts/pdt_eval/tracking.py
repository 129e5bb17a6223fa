"""Tracking metrics in the world frame.

Track positions are in base_link; they are taken to the world frame with the GT robot pose of
the frame (the paper's eq. 4): q_G = R(theta_G) q_R + (x_G, y_G). Only tracks whose state is
in `states` count as tracker output. The default, "reported", is the tracker's own answer
(tracks.csv `reported`: confirmed, and matched within tracker.yaml report_coast_time); a run
written before that column falls back to "confirmed" (matched in this frame).

1. ISR-style single target (the paper's Table 1): at every runner frame with valid ISR GT
   (foundperson, foundMBOT, not the failure value), the error is ||q_G - p_G|| between the
   target's GT and ONE tracker estimate, in three views:
   - "estimate": the runner's own /mbot_person_estimated_data (estimate.csv: the engaged
     person, posePerson in base_link), taken to the world with the GT robot pose as the ISR
     evaluator does. This is the ISR protocol: what the robot was told, chosen without the GT.
     A frame whose estimate has foundperson false has no error and lowers the coverage.
   - "nearest": the confirmed track nearest the GT target, an optimistic oracle (it picks
     with the GT). Not a strict bound: it sees only tracks in `states`, and the estimate may
     report a coasting track (estimate_includes_coasting) where no confirmed one is near.
   - "primary": the confirmed track with the most hits (ties: the nearer to the robot), the
     estimate's rule before issue 9; kept for runs without estimate.csv.
   A frame with valid GT but no confirmed track has no error and lowers the coverage. mean,
   RMSE, MSE, median, 95th percentile, std and max are all computed from that one series.
   (The paper's Table 1 reports mean 0.34 m with RMSE 0.20 m: impossible for one series,
   since RMSE >= mean of the absolute errors.)
2. Every GT person (/pdt/gt/persons): CLEAR-MOT and identity metrics with py-motmetrics.
   Required GT persons: in_view and visible_fraction >= min_vis. Tracks matched (Hungarian,
   <= max_d) to a non-required GT person (out of view, occluded, or a sliver) are removed
   from that frame first (don't-care, as MOTChallenge does with distractors), so tracking a
   person through an occlusion is not a false positive. The distance matrix is Euclidean on
   the ground plane: sqrt(motmetrics.distances.norm2squared_matrix(gt, hyp, max_d2=max_d^2)),
   NaN beyond max_d (1 m), so MOTP is the mean matched distance in metres (not a squared
   distance, not 1 - overlap).
3. HOTA with TrackEval's HOTA class when the package is importable, with TrackEval's
   3D-point similarity max(0, 1 - d / (2 max_d)) (alpha = 0.5 <-> d = 1 m); otherwise None.
"""

from __future__ import annotations

import math

import motmetrics as mm
import numpy as np
import pandas as pd

from . import gt as gtmod
from .detection import assign, pair_dist

MOT_DIST = 1.0  # m
MOT_METRICS = ["mota", "motp", "idf1", "idp", "idr", "num_switches", "num_fragmentations",
               "num_false_positives", "num_misses", "num_matches", "num_objects",
               "num_unique_objects", "mostly_tracked", "partially_tracked", "mostly_lost",
               "precision", "recall"]


def robot_to_world(q_r, pose) -> np.ndarray:
    """Eq. 4: world position(s) of robot-frame point(s) q_r (..., 2) for robot pose(s)
    (x_G, y_G, theta_G), broadcast along the leading axes."""
    q = np.asarray(q_r, float)
    p = np.asarray(pose, float)
    c, s = np.cos(p[..., 2]), np.sin(p[..., 2])
    x = c * q[..., 0] - s * q[..., 1] + p[..., 0]
    y = s * q[..., 0] + c * q[..., 1] + p[..., 1]
    return np.stack([x, y], axis=-1)


def error_stats(err) -> dict:
    """Statistics of ONE series of errors (m: absolute 2D errors, or signed offsets); NaNs
    (no estimate) dropped."""
    e = np.asarray(err, float)
    e = e[np.isfinite(e)]
    if len(e) == 0:
        return dict(n=0, mean=None, rmse=None, mse=None, median=None, p95=None, std=None,
                    max=None)
    mse = float(np.mean(e ** 2))
    return dict(n=int(len(e)), mean=float(np.mean(e)), rmse=math.sqrt(mse), mse=mse,
                median=float(np.median(e)), p95=float(np.percentile(e, 95)),
                std=float(np.std(e)), max=float(np.max(e)))


REPORTED = "reported"
OUTPUT = (REPORTED,)


def output_tracks(run, states=OUTPUT) -> pd.DataFrame:
    t = run.tracks
    keep = t["state"].isin(states)
    if REPORTED in states:
        has = "reported" in t and t["reported"].notna().any()
        keep |= t["reported"].astype(bool) if has else t["state"].eq("confirmed")
    return t[keep]


# ---------------------------------------------------------------- single target (ISR style)

def target_gt_from_persons(pgt: gtmod.PersonsGT, person_id: int = 0) -> pd.DataFrame:
    """An ISR-like GT table (stamp_ns, robot_x/y/yaw, person_x/y) from the exact per-person
    GT, for bags without mbot_person_gt_data."""
    p = pgt.persons[pgt.persons["person_id"] == person_id][["stamp_ns", "wx", "wy"]]
    df = pgt.frames.merge(p, on="stamp_ns").rename(columns=dict(wx="person_x", wy="person_y"))
    return df.sort_values("stamp_ns", ignore_index=True)


def single_target(run, target: pd.DataFrame, states=OUTPUT,
                  tol_ns: int = gtmod.STAMP_TOL_NS) -> pd.DataFrame:
    """Per runner frame with valid target GT: stamp_ns, gt_x, gt_y, and for the 'estimate',
    'primary' and 'nearest' views {view}_x/y (world), {view}_track and {view}_err (NaN
    without an estimate); estimate_written is False when the run has no estimate.csv."""
    target = target.sort_values("stamp_ns", ignore_index=True)
    rst = run.frames["stamp_ns"].to_numpy()
    k = gtmod.match_stamps(rst, target["stamp_ns"].to_numpy(), tol_ns)
    trk = output_tracks(run, states)
    by = {s: g for s, g in trk.groupby("stamp_ns")}
    est = _estimates_by_stamp(run)
    rows = []
    for s, gi in zip(rst, k, strict=True):
        if gi < 0:
            continue
        g = target.iloc[gi]
        pose = (g["robot_x"], g["robot_y"], g["robot_yaw"])
        gxy = np.array([g["person_x"], g["person_y"]])
        row = dict(stamp_ns=int(s), gt_x=gxy[0], gt_y=gxy[1], robot_x=pose[0], robot_y=pose[1],
                   estimate_written=est is not None)
        row.update(_estimate_view(est.get(int(s)) if est is not None else None, pose, gxy))
        t = by.get(s)
        if t is None or len(t) == 0:
            for w in ("primary", "nearest"):
                row.update(_view(w, None, -1, gxy))
            rows.append(row)
            continue
        local = t[["x", "y"]].to_numpy(float)
        world = robot_to_world(local, pose)
        err = np.linalg.norm(world - gxy, axis=1)
        hits = pd.to_numeric(t["hits"], errors="coerce").fillna(0).to_numpy()
        rng = np.linalg.norm(local, axis=1)
        primary = int(np.lexsort((rng, -hits))[0])
        nearest = int(np.argmin(err))
        for w, i in (("primary", primary), ("nearest", nearest)):
            row.update(_view(w, world[i], int(t["track_id"].iloc[i]), gxy))
        rows.append(row)
    return pd.DataFrame(rows)


def _estimates_by_stamp(run) -> dict | None:
    """{stamp_ns: estimate.csv row} of the run, None if it wrote no estimate.csv."""
    est = getattr(run, "estimate", None)
    if est is None:
        return None
    return {int(r.stamp_ns): r for r in est.itertuples(index=False)}


def _view(w: str, world_xy, track: int, gxy) -> dict:
    if world_xy is None:
        return {f"{w}_x": np.nan, f"{w}_y": np.nan, f"{w}_track": track, f"{w}_err": np.nan}
    return {f"{w}_x": world_xy[0], f"{w}_y": world_xy[1], f"{w}_track": track,
            f"{w}_err": float(np.linalg.norm(world_xy - gxy))}


def _estimate_view(e, pose, gxy) -> dict:
    """The runner's estimate of this frame through eq. 4 with the GT robot pose (the ISR
    evaluator's transform); no row (the tracker dropped the frame) or not found: no error."""
    if e is None:
        return _view("estimate", None, -1, gxy)
    if not e.found or not (np.isfinite(e.x) and np.isfinite(e.y)):
        return _view("estimate", None, int(e.track_id), gxy)
    return _view("estimate", robot_to_world([e.x, e.y], pose), int(e.track_id), gxy)


def _track_changes(tracks: pd.Series) -> int:
    """How often the reported track id changes (-1, no track, counts as an id)."""
    return int((tracks.diff().fillna(0) != 0).sum() - int(tracks.iloc[0] == -1))


def single_target_summary(series: pd.DataFrame) -> dict:
    """Error statistics and coverage per view; 'estimate' is None when no run of the series
    wrote estimate.csv (it is computed over the frames of the runs that did)."""
    if len(series) == 0:
        return dict(gt_frames=0)
    out = dict(gt_frames=int(len(series)))
    for w in ("primary", "nearest"):
        e = series[f"{w}_err"].to_numpy(float)
        out[w] = error_stats(e)
        out[w]["coverage"] = float(np.isfinite(e).mean())
    out["primary"]["track_changes"] = _track_changes(series["primary_track"])
    written = series[series["estimate_written"]] if "estimate_written" in series else series[:0]
    out["estimate"] = None
    if len(written):
        e = written["estimate_err"].to_numpy(float)
        out["estimate"] = error_stats(e)
        out["estimate"]["coverage"] = float(np.isfinite(e).mean())
        out["estimate"]["gt_frames"] = int(len(written))
        out["estimate"]["track_changes"] = _track_changes(written["estimate_track"])
    return out


# ---------------------------------------------------------------- every person: MOT

def mot_frames(run, pgt: gtmod.PersonsGT, states=OUTPUT, max_d: float = MOT_DIST,
               min_vis: float = 0.1, tol_ns: int = gtmod.STAMP_TOL_NS) -> list[dict]:
    """Per evaluated frame: frame id, required GT ids and world xy, kept track ids and world
    xy (after don't-care removal), and the number of tracks removed as don't-care."""
    gst = pgt.frames["stamp_ns"].to_numpy()
    k = gtmod.match_stamps(run.frames["stamp_ns"].to_numpy(), gst, tol_ns)
    trk = output_tracks(run, states)
    tby = {s: g for s, g in trk.groupby("stamp_ns")}
    pby = {s: g for s, g in pgt.persons.groupby("stamp_ns")}
    out = []
    for (fid, s), gi in zip(run.frames[["frame", "stamp_ns"]].to_numpy(), k, strict=True):
        if gi < 0:
            continue
        gf = pgt.frames.iloc[gi]  # (a row Series is float64: take the stamp from gst)
        pose = (gf["robot_x"], gf["robot_y"], gf["robot_yaw"])
        p = pby.get(int(gst[gi]))
        t = tby.get(s)
        gxy = p[["wx", "wy"]].to_numpy(float) if p is not None else np.zeros((0, 2))
        req = (p["in_view"].to_numpy(bool) & (p["vis"].to_numpy(float) >= min_vis)) \
            if p is not None else np.zeros(0, bool)
        gid = p["person_id"].to_numpy(int) if p is not None else np.zeros(0, int)
        txy = robot_to_world(t[["x", "y"]].to_numpy(float), pose) if t is not None \
            else np.zeros((0, 2))
        tid = t["track_id"].to_numpy(int) if t is not None else np.zeros(0, int)
        keep = np.ones(len(tid), bool)
        if len(tid) and (~req).any():
            d = pair_dist(txy, gxy)
            for ti, gj in assign(d, d <= max_d):
                if not req[gj]:
                    keep[ti] = False
        out.append(dict(frame=int(fid), stamp_ns=int(s), gt_ids=gid[req], gt_xy=gxy[req],
                        trk_ids=tid[keep], trk_xy=txy[keep], dont_care=int((~keep).sum()),
                        robot_xy=np.array([gf["robot_x"], gf["robot_y"]], float)))
    return out


def accumulate(frames: list[dict], max_d: float = MOT_DIST) -> mm.MOTAccumulator:
    """A motmetrics accumulator over mot_frames() output, Euclidean distances gated at max_d."""
    acc = mm.MOTAccumulator(auto_id=False)
    for f in frames:
        d2 = mm.distances.norm2squared_matrix(f["gt_xy"], f["trk_xy"], max_d2=max_d ** 2)
        acc.update(list(f["gt_ids"]), list(f["trk_ids"]), np.sqrt(d2), frameid=f["frame"])
    return acc


def mot_summary(accs: list, names: list[str], overall: bool = True) -> pd.DataFrame:
    mh = mm.metrics.create()
    return mh.compute_many(accs, metrics=MOT_METRICS, names=names,
                           generate_overall=overall and len(accs) > 1)


def ray_offset(f: dict, person, track) -> float:
    """Signed offset (m) of the track from the GT person along the robot-to-person ray:
    negative = nearer the robot (a depth camera sees the body's front, not its centre)."""
    g = f["gt_xy"][list(f["gt_ids"]).index(person)]
    t = f["trk_xy"][list(f["trk_ids"]).index(track)]
    ray = g - f["robot_xy"]
    n = float(np.linalg.norm(ray))
    return float((t - g) @ ray / n) if n > 1e-6 else float("nan")


def matched_errors(acc: mm.MOTAccumulator, frames: list[dict]) -> pd.DataFrame:
    """Per matched (GT person, track) pair: frame, stamp_ns, person, track, err (m) and
    ray_offset (m, ray_offset())."""
    ev = acc.mot_events.reset_index()
    ev = ev[ev["Type"].isin(["MATCH", "SWITCH"])]
    by_frame = {f["frame"]: f for f in frames}
    # Frames built without a robot position (by hand, in tests) have no ray: NaN.
    ray = [ray_offset(by_frame[i], o, h) if "robot_xy" in by_frame[i] else float("nan")
           for i, o, h in zip(ev["FrameId"], ev["OId"], ev["HId"], strict=True)]
    return pd.DataFrame(dict(frame=ev["FrameId"].to_numpy(int),
                             stamp_ns=[by_frame[i]["stamp_ns"] for i in ev["FrameId"]],
                             person=ev["OId"].to_numpy(), track=ev["HId"].to_numpy(),
                             err=ev["D"].to_numpy(float), ray_offset=np.array(ray, float)))


# ---------------------------------------------------------------- HOTA (TrackEval)

def hota_available() -> str | None:
    """None if TrackEval's HOTA can be used, else why not."""
    import contextlib
    import io

    try:  # trackeval prints a warning about its optional COCO datasets on import
        with contextlib.redirect_stdout(io.StringIO()):
            from trackeval.metrics import HOTA  # noqa: F401
    except Exception as e:  # ImportError, or a broken install
        return f"TrackEval not importable ({type(e).__name__}: {e})"
    return None


def hota_data(frames: list[dict], max_d: float = MOT_DIST) -> dict:
    """TrackEval's per-sequence input (ids remapped to 0..n-1, similarity per frame)."""
    gmap, tmap = {}, {}
    gt_ids, tr_ids, sims = [], [], []
    for f in frames:
        g = np.array([gmap.setdefault(int(i), len(gmap)) for i in f["gt_ids"]], int)
        t = np.array([tmap.setdefault(int(i), len(tmap)) for i in f["trk_ids"]], int)
        d = pair_dist(f["gt_xy"], f["trk_xy"]) if len(g) and len(t) \
            else np.zeros((len(g), len(t)))
        gt_ids.append(g)
        tr_ids.append(t)
        sims.append(np.clip(1.0 - d / (2.0 * max_d), 0.0, None))
    return dict(num_timesteps=len(frames), num_gt_ids=len(gmap), num_tracker_ids=len(tmap),
                num_gt_dets=int(sum(len(g) for g in gt_ids)),
                num_tracker_dets=int(sum(len(t) for t in tr_ids)),
                gt_ids=gt_ids, tracker_ids=tr_ids, similarity_scores=sims)


def hota(seqs: dict[str, dict]) -> dict | None:
    """{name: {HOTA, DetA, AssA, LocA: {avg, alpha_0_5}}} per sequence and 'overall'
    (TrackEval's combine_sequences). 'avg' (mean over alpha = 0.05..0.95) is the standard HOTA
    score. None if TrackEval is missing."""
    if hota_available() is not None:
        return None
    from trackeval.metrics import HOTA

    m = HOTA()
    res = {n: m.eval_sequence(d) for n, d in seqs.items()}
    if len(res) > 1:
        res["overall"] = m.combine_sequences(dict(res))
    a05 = int(np.argmin(np.abs(m.array_labels - 0.5)))
    return {n: {k: dict(avg=float(np.mean(r[k])), alpha_0_5=float(r[k][a05]))
                for k in ("HOTA", "DetA", "AssA", "LocA")} for n, r in res.items()}


def tracks_world(run, poses: pd.DataFrame, states=OUTPUT,
                 tol_ns: int = gtmod.STAMP_TOL_NS) -> pd.DataFrame:
    """Output tracks with world positions wx, wy (eq. 4 with the GT robot pose nearest in
    time; poses: stamp_ns, robot_x, robot_y, robot_yaw). Tracks without a pose are dropped."""
    t = output_tracks(run, states)
    poses = poses.sort_values("stamp_ns", ignore_index=True)
    k = gtmod.match_stamps(t["stamp_ns"].to_numpy(), poses["stamp_ns"].to_numpy(), tol_ns)
    t = t[k >= 0].copy()
    p = poses.iloc[k[k >= 0]][["robot_x", "robot_y", "robot_yaw"]].to_numpy(float)
    w = robot_to_world(t[["x", "y"]].to_numpy(float), p) if len(t) else np.zeros((0, 2))
    t["wx"], t["wy"] = w[:, 0], w[:, 1]
    return t


# ---------------------------------------------------------------- one run

def evaluate(run, pgt: gtmod.PersonsGT | None, isr: pd.DataFrame | None, states=OUTPUT,
             max_d=MOT_DIST, min_vis=0.1, tol_ns=gtmod.STAMP_TOL_NS) -> dict:
    """All tracking numbers of one run; series and accumulators are kept under '_' keys."""
    out: dict = dict(states=list(states))
    target = None
    if isr is not None and len(isr):
        target, out["target_source"] = gtmod.valid_isr(isr), gtmod.ISR_TOPIC
        out["isr_gt"] = gtmod.isr_counts(isr)
    elif pgt is not None:
        target, out["target_source"] = target_gt_from_persons(pgt), "persons GT, person 0"
    if target is not None:
        series = single_target(run, target, states, tol_ns)
        out["single_target"] = single_target_summary(series)
        out["_single_series"] = series
    if pgt is not None:
        frames = mot_frames(run, pgt, states, max_d, min_vis, tol_ns)
        acc = accumulate(frames, max_d)
        errs = matched_errors(acc, frames)
        out["per_person_error"] = error_stats(errs["err"])
        out["ray_offset"] = error_stats(errs["ray_offset"])
        out["dont_care_tracks"] = int(sum(f["dont_care"] for f in frames))
        out["_acc"], out["_mot_frames"], out["_matched"] = acc, frames, errs
        out["_hota_data"] = hota_data(frames, max_d)
    return out
