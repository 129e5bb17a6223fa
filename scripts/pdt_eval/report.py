"""pdt_evaluate: score offline-runner outputs against a bag's ground truth.

    pdt_evaluate --bag BAG --run RUNDIR [--run RUNDIR2 ...] --out REPORTDIR
    pdt_evaluate --runs-root DIR [--bags BAGDIR] [--split eval] --out REPORTDIR
    pdt_evaluate ... --markdown-table        (print only the README results table)

--run: runner output folders of the same bag, one per variant (variant from run.json).
--runs-root: DIR/<scenario>/<variant>/ runner folders; each scenario's bag is the one named in
run.json if it exists, else BAGDIR/<scenario>_<split>.bag, else BAGDIR/<scenario>.bag.
Writes REPORTDIR/report.md, summary.json and PNG figures; prints a summary table.
Metric definitions: pdt_eval/detection.py and pdt_eval/tracking.py module docstrings.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from . import VARIANTS, camera, detection, plots, tracking
from . import gt as gtmod
from .runner import Run, RunFormatError, read_run

PAPER_TABLE1 = {"Dataset 1": (0.34, 0.20, 0.04), "Dataset 2": (0.37, 0.21, 0.05)}


@dataclass
class Job:
    scenario: str
    bag: Path
    runs: list[Run]


def _variant_key(v: str):
    return (VARIANTS.index(v) if v in VARIANTS else len(VARIANTS), v)


def find_bag(scenario: str, runs: list[Run], bags_dir: Path | None, split: str) -> Path | None:
    for r in runs:
        b = r.meta.get("bag")
        if b and Path(b).is_file():
            return Path(b)
    if bags_dir is not None:
        for name in (f"{scenario}_{split}.bag", f"{scenario}.bag"):
            if (bags_dir / name).is_file():
                return bags_dir / name
    return None


def jobs_from_runs_root(root: Path, bags_dir: Path | None, split: str) -> tuple[list, list]:
    """(jobs, skipped messages) for DIR/<scenario>/<variant>/ runner folders."""
    jobs, skipped = [], []
    for sdir in sorted(p for p in root.iterdir() if p.is_dir()):
        vdirs = sorted(p for p in sdir.iterdir() if (p / "frames.csv").is_file())
        if not vdirs:
            continue
        runs = []
        for v in vdirs:
            try:
                runs.append(read_run(v))
            except RunFormatError as e:
                skipped.append(str(e))
        bag = find_bag(sdir.name, runs, bags_dir, split)
        if bag is None:
            skipped.append(f"{sdir.name}: no bag found (looked in run.json and {bags_dir})")
            continue
        if runs:
            jobs.append(Job(sdir.name, bag, sorted(runs, key=lambda r: _variant_key(r.variant))))
    return jobs, skipped


# ---------------------------------------------------------------- evaluation

def timing_summary(run: Run) -> dict:
    t = run.timings
    cols = [c for c in t.columns if c.endswith("_ms")]
    return {c: float(pd.to_numeric(t[c], errors="coerce").mean()) for c in cols
            if len(t) and pd.to_numeric(t[c], errors="coerce").notna().any()}


def evaluate_job(job: Job, opt, progress=None) -> dict:
    pgt = gtmod.read_persons_gt(job.bag, opt.persons_topic)
    isr = gtmod.read_isr_gt(job.bag, opt.isr_topic)
    tol = int(opt.stamp_tol_ms * 1e6)
    res = dict(scenario=job.scenario, bag=str(job.bag), persons_gt=pgt is not None,
               isr_gt=isr is not None, variants={}, _pgt=pgt, _isr=isr, _runs={})
    # Real frames (scripts/pdt_real): per-person GT in the camera frame, world pose unknown
    # (NaN): score in the camera frame only; the world-frame protocols need the pose.
    no_pose = camera.world_pose_unknown(pgt)
    cgt = camera.read_camera_gt(job.bag, opt.persons_topic) if (
        pgt is not None and (no_pose or getattr(opt, "camera_frame", False))) else None
    res["world_pose_unknown"] = no_pose
    for run in job.runs:
        v = dict(run=str(run.path), missing_files=run.missing, timing_ms=timing_summary(run))
        if cgt is not None:
            v["camera"] = camera.evaluate(run, cgt, opt.match_dist, opt.min_visible, tol)
        if pgt is not None and not no_pose:
            v["detection"] = detection.evaluate(run, pgt, opt.match_dist, opt.iou,
                                                opt.min_visible, tol)
        v["tracking"] = tracking.evaluate(run, None if no_pose else pgt, isr,
                                          tuple(opt.track_states), opt.mot_dist,
                                          opt.min_visible, tol)
        name = run.variant
        while name in res["variants"]:
            name += "'"
        res["variants"][name] = v
        res["_runs"][name] = run
        if progress is not None:
            progress.update(1)
    return res


def overall(results: list[dict], opt) -> dict:
    """Per variant, pooled over scenarios."""
    variants = sorted({v for r in results for v in r["variants"]}, key=_variant_key)
    out = {}
    for v in variants:
        rs = [(r["scenario"], r["variants"][v]) for r in results if v in r["variants"]]
        o: dict = dict(scenarios=[s for s, _ in rs])
        dets = [x["detection"] for _, x in rs if "detection" in x]
        if dets:
            o["detection"] = detection.combine(dets)
        cams = [x["camera"] for _, x in rs if "camera" in x]
        if cams:
            o["camera"] = camera.combine(cams)
        series = [x["tracking"]["_single_series"] for _, x in rs
                  if "_single_series" in x["tracking"]]
        if series:
            o["single_target"] = tracking.single_target_summary(
                pd.concat(series, ignore_index=True))
        accs = [(s, x["tracking"]["_acc"]) for s, x in rs if "_acc" in x["tracking"]]
        if accs:
            summ = tracking.mot_summary([a for _, a in accs], [s for s, _ in accs])
            row = summ.loc["OVERALL"] if "OVERALL" in summ.index else summ.iloc[0]
            o["mot"] = {k: _num(row[k], k) for k in tracking.MOT_METRICS}
            o["mot_per_scenario"] = {s: {k: _num(summ.loc[s][k], k)
                                         for k in tracking.MOT_METRICS} for s, _ in accs}
            errs = pd.concat([x["tracking"]["_matched"] for _, x in rs
                              if "_matched" in x["tracking"]], ignore_index=True)
            o["per_person_error"] = tracking.error_stats(errs["err"])
            o["ray_offset"] = tracking.error_stats(errs["ray_offset"])
            # motmetrics 1.4's OVERALL MOTP is NaN once one scenario has no match (0 x NaN
            # weighting); pooled MOTP is by definition the mean matched distance.
            if len(errs):
                o["mot"]["motp"] = float(errs["err"].mean())
            h = tracking.hota({s: x["tracking"]["_hota_data"] for s, x in rs
                               if "_hota_data" in x["tracking"]})
            o["hota"] = h if h is not None else tracking.hota_available()
        out[v] = o
    return out


def _num(x, name: str = ""):
    """A motmetrics value as JSON-able: counts as int, ratios as float, NaN as None."""
    if x is None:
        return None
    x = float(x)
    if math.isnan(x):
        return None
    return int(x) if name.startswith(("num_", "mostly_", "partially_")) else x


# ---------------------------------------------------------------- figures

def make_figures(results: list[dict], ov: dict, outdir: Path, opt) -> dict:
    figs: dict = {"scenarios": {}}
    fl = {v: o["detection"]["frame_level"] for v, o in ov.items() if "detection" in o}
    if fl:
        figs["pr"] = plots.pr_bars(fl, outdir / "pr_frame_level.png").name
    for r in results:
        s = r["scenario"]
        f = figs["scenarios"][s] = {}
        ref = opt.reference_variant if opt.reference_variant in r["_runs"] else \
            next(iter(r["_runs"]))
        run = r["_runs"][ref]
        pgt, isr = r["_pgt"], r["_isr"]
        if r.get("world_pose_unknown"):
            pgt = None  # NaN poses: no world-frame trajectories
        poses = pgt.frames if pgt is not None else \
            (isr[isr["found_robot"]][["stamp_ns", "robot_x", "robot_y", "robot_yaw"]]
             if isr is not None else None)
        if poses is not None and len(poses):
            tw = tracking.tracks_world(run, poses, tuple(opt.track_states),
                                       int(opt.stamp_tol_ms * 1e6))
            people = {} if pgt is None else {
                int(pid): g[["wx", "wy"]].to_numpy() for pid, g in pgt.persons.groupby("person_id")}
            tgt = None
            if isr is not None:
                vi = gtmod.valid_isr(isr)
                tgt = vi[["person_x", "person_y"]].to_numpy()
            tr = {int(t): g[["wx", "wy"]].to_numpy() for t, g in tw.groupby("track_id")}
            f["trajectories"] = plots.trajectories(
                outdir / f"traj_{s}.png", f"{s} / {ref}: GT vs confirmed tracks (world frame)",
                people, poses[["robot_x", "robot_y"]].to_numpy(), tr, tgt).name
        ser = {}
        for v, x in r["variants"].items():
            st = x["tracking"].get("_single_series")
            if st is not None and len(st):
                t0 = st["stamp_ns"].iloc[0]
                # The runner's estimate where it wrote one; older runs: the most-hits track.
                w = "estimate" if st["estimate_written"].any() else "primary"
                ser[f"{v} ({SINGLE_VIEWS[w]})"] = ((st["stamp_ns"] - t0) / 1e9,
                                                   st[f"{w}_err"].to_numpy())
        if ser:
            f["error"] = plots.error_over_time(
                outdir / f"error_{s}.png", f"{s}: single-target error vs ISR-style GT "
                "(gaps: no valid GT or no confirmed track)", ser).name
        if opt.strip_frames > 0:
            p = image_strip(r, ref, outdir / f"strip_{s}.png", opt)
            if p is not None:
                f["strip"] = p.name
    return figs


def image_strip(r: dict, variant: str, path: Path, opt) -> Path | None:
    run, pgt = r["_runs"][variant], r["_pgt"]
    fr = run.frames["stamp_ns"].to_numpy()
    if len(fr) == 0:
        return None
    cand = fr
    if pgt is not None:
        vis = pgt.persons[(pgt.persons["vis"] > 0) & pgt.persons["in_view"]]["stamp_ns"].unique()
        k = gtmod.match_stamps(fr, np.sort(vis), int(opt.stamp_tol_ms * 1e6))
        if (k >= 0).any():
            cand = fr[k >= 0]
    pick = cand[np.linspace(0, len(cand) - 1, min(opt.strip_frames, len(cand))).astype(int)]
    imgs = gtmod.read_images(r["bag"], pick, opt.rgb_topic, int(opt.stamp_tol_ms * 1e6))
    trk = tracking.output_tracks(run, tuple(opt.track_states))
    tiles = []
    for s in pick:
        if int(s) not in imgs:
            continue
        d = run.detections[run.detections["stamp_ns"] == s]
        t = trk[trk["stamp_ns"] == s]
        labels = []
        for _, row in d.iterrows():
            lab = row["layer"]
            if len(t):
                dist = np.hypot(t["x"].to_numpy() - row["x"], t["y"].to_numpy() - row["y"])
                if dist.min() <= opt.match_dist:
                    lab += f" T{int(t['track_id'].iloc[int(np.argmin(dist))])}"
            labels.append(lab)
        boxes = []
        if pgt is not None:
            k = gtmod.match_stamps([s], pgt.frames["stamp_ns"].to_numpy(),
                                   int(opt.stamp_tol_ms * 1e6))[0]
            if k >= 0:
                g = pgt.persons[pgt.persons["stamp_ns"] == pgt.frames["stamp_ns"].iloc[k]]
                boxes = [(int(q.person_id), (q.bbox_x, q.bbox_y, q.bbox_w, q.bbox_h))
                         for q in g.itertuples() if q.vis > 0]
        dets = [(q.layer, q.bbox_x, q.bbox_y, q.bbox_w, q.bbox_h) for q in d.itertuples()]
        cap = f"{variant} t={(s - fr[0]) / 1e9:.1f}s tracks {sorted(t['track_id'].tolist())}"
        tiles.append(plots.draw_frame(imgs[int(s)], boxes, dets, labels, cap))
    return plots.write_strip(path, tiles)


# ---------------------------------------------------------------- tables

def f3(x, d=3):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else (
        f"{x:.{d}f}" if isinstance(x, float) else str(x))


def _hota_val(o):
    h = o.get("hota")
    if isinstance(h, dict):
        return h.get("overall", next(iter(h.values())))["HOTA"]["avg"]
    return None


# Single-target views (pdt_eval/tracking.py): the runner's estimate is the ISR protocol, the
# oracle (nearest track to the GT person) an optimistic bound beside it.
SINGLE_VIEWS = {"estimate": "estimate", "nearest": "oracle: nearest track to GT",
                "primary": "most-hits track"}

RESULT_HEAD = ["method", "RI", "TP", "FP", "precision", "recall", "inst. P", "inst. R",
               "inst. F1", "MOTA", "MOTP (m)", "IDF1", "ID sw.", "HOTA", "RMSE est. (m)",
               "mean err est. (m)", "coverage est.", "RMSE oracle (m)", "ray bias (m)"]


def _single(st: dict, w: str) -> dict:
    """One view's statistics of a single_target summary; {} when absent (no estimate.csv)."""
    return st.get(w) or {}


def result_rows(ov: dict) -> list[list[str]]:
    rows = []
    for v, o in ov.items():
        d = o.get("detection", {})
        fl, inst = d.get("frame_level", {}), d.get("instance_dist", {})
        m = o.get("mot", {})
        single = o.get("single_target", {})
        st, orc = _single(single, "estimate"), _single(single, "nearest")
        rows.append([plots.LABELS.get(v, v), f3(fl.get("RI")), f3(fl.get("TP")), f3(fl.get("FP")),
                     f3(fl.get("precision")), f3(fl.get("recall")), f3(inst.get("precision")),
                     f3(inst.get("recall")), f3(inst.get("f1")), f3(m.get("mota")),
                     f3(m.get("motp")), f3(m.get("idf1")), f3(m.get("num_switches")),
                     f3(_hota_val(o)), f3(st.get("rmse")), f3(st.get("mean")),
                     f3(st.get("coverage"), 2), f3(orc.get("rmse")),
                     f3((o.get("ray_offset") or {}).get("mean"))])
    for v, (tp, fp) in plots.PAPER.items():
        p, r = plots.paper_pr(v)
        tail = ["0.20 / 0.21", "0.34 / 0.37", "–", "–", "–"] if v == "integrated" else ["–"] * 5
        rows.append([f"paper: {plots.LABELS[v]}", str(plots.PAPER_RI), str(tp), str(fp),
                     f"{p:.3f}", f"{r:.3f}"] + ["–"] * 8 + tail)
    return rows


def md_table(head, rows) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def text_table(head, rows) -> str:
    w = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
    fmt = "  ".join(f"{{:>{n}}}" for n in w)
    return "\n".join([fmt.format(*head), fmt.format(*("-" * n for n in w))] +
                     [fmt.format(*r) for r in rows])


SCEN_HEAD = ["scenario", "method", "frames", "RI", "TP", "FP", "P", "R", "inst. F1",
             "IoU F1", "MOTA", "MOTP", "IDF1", "ID sw.", "FP (MOT)", "misses", "RMSE est.",
             "coverage est.", "RMSE oracle"]


def scenario_rows(results: list[dict], ov: dict) -> list[list[str]]:
    rows = []
    for r in results:
        for v, x in r["variants"].items():
            d = x.get("detection", {})
            fl = d.get("frame_level", {})
            m = ov.get(v, {}).get("mot_per_scenario", {}).get(r["scenario"], {})
            single = x["tracking"].get("single_target", {})
            st, orc = _single(single, "estimate"), _single(single, "nearest")
            rows.append([r["scenario"], v, f3(d.get("frames", {}).get("evaluated_frames")),
                         f3(fl.get("RI")), f3(fl.get("TP")), f3(fl.get("FP")),
                         f3(fl.get("precision")), f3(fl.get("recall")),
                         f3(d.get("instance_dist", {}).get("f1")),
                         f3(d.get("instance_iou", {}).get("f1")), f3(m.get("mota")),
                         f3(m.get("motp")), f3(m.get("idf1")), f3(m.get("num_switches")),
                         f3(m.get("num_false_positives")), f3(m.get("num_misses")),
                         f3(st.get("rmse")), f3(st.get("coverage"), 2), f3(orc.get("rmse"))])
    return rows


TIMING_STAGES = ("segmentation_ms", "filter_ms", "hog_ms", "haar_ms", "detector_ms",
                 "tracker_ms", "total_ms")


def timing_rows(results) -> list[list[str]]:
    """Per method: median and p90 of each stage's ms per frame, pooled over scenarios."""
    per_method: dict[str, list[pd.DataFrame]] = {}
    for r in results:
        for v, run in r["_runs"].items():
            per_method.setdefault(v, []).append(run.timings)
    rows = []
    for v in sorted(per_method, key=_variant_key):
        t = pd.concat(per_method[v], ignore_index=True)
        cells = [plots.LABELS.get(v, v), str(len(t))]
        for c in TIMING_STAGES:
            x = pd.to_numeric(t[c], errors="coerce").dropna() if c in t else pd.Series([], float)
            cells.append(f"{x.median():.2f} / {x.quantile(0.9):.2f}" if len(x) else "–")
        rows.append(cells)
    return rows


CAMERA_HEAD = ["scenario", "method", "frames", "persons", "TP", "FP", "FN", "precision",
               "recall", "FP/frame", "FP/frame (no person)"]


def camera_rows(results: list[dict], ov: dict) -> list[list[str]]:
    """Per scenario and pooled, the camera-frame per-person numbers (pdt_eval/camera.py)."""
    rows = []
    for r in results:
        for v, x in r["variants"].items():
            c = x.get("camera")
            if c:
                rows.append(_camera_cells(r["scenario"], v, c))
    for v, o in ov.items():
        if o.get("camera") and len(o.get("scenarios", [])) > 1:
            rows.append(_camera_cells("all", v, o["camera"]))
    return rows


def _camera_cells(scenario, v, c) -> list[str]:
    return [scenario, plots.LABELS.get(v, v), f3(c["frames"]), f3(c["persons"]), f3(c["TP"]),
            f3(c["FP"]), f3(c["FN"]), f3(c["precision"]), f3(c["recall"]),
            f3(c["fp_per_frame"]), f3(c["fp_per_frame_no_person"])]


def report_md(results, ov, figs, opt, skipped) -> str:
    L = ["# pdt evaluation report", ""]
    L += [f"Scenarios: {len(results)}; methods: {', '.join(ov)}. Match radius "
          f"{opt.match_dist} m (detection), {opt.mot_dist} m (tracking); IoU >= {opt.iou}; "
          f"required GT visibility >= {opt.min_visible}; output tracks: "
          f"{', '.join(opt.track_states)}; stamp tolerance {opt.stamp_tol_ms} ms.", ""]
    L += ["## Results (pooled over all scenarios)", "", md_table(RESULT_HEAD, result_rows(ov)), ""]
    L += ["RI/TP/FP/precision/recall: the paper's frame-level protocol (section 4.3). inst.: "
          "one-to-one ground-plane matching. MOTA/MOTP/IDF1/ID sw.: py-motmetrics, 1 m gate, "
          "MOTP = mean matched distance in metres. HOTA: TrackEval, the standard score (mean "
          "over alpha = 0.05..0.95) with similarity max(0, 1 - d / 2 m). est.: single target "
          "by the ISR protocol, the runner's /mbot_person_estimated_data (estimate.csv: the "
          "engaged person) vs the ISR GT's person, world frame via eq. 4 with the GT robot "
          "pose; coverage = share of valid GT frames with an estimate. oracle: the output "
          "track nearest the GT person in each frame, optimistic since it chooses with the "
          "GT. – for est.: the run has no estimate.csv. Paper rows: section 4.3 counts "
          "(4496 RI) and Table 1 (Dataset 1 / Dataset 2).", ""]
    L += ["Note: the paper's Table 1 (mean 0.34 m, RMSE 0.20 m, MSE 0.04 m^2) is internally "
          "inconsistent: for one error series RMSE >= mean absolute error, so mean 0.34 m "
          "would need RMSE >= 0.34 m (MSE >= 0.116 m^2). RMSE 0.20 matches its MSE 0.04 only. "
          "Every statistic here comes from one series.", ""]
    if "pr" in figs:
        L += [f"![frame-level precision/recall]({figs['pr']})", "",
              "Hatched bars: the paper's numbers (Fig. 6 left: Haar 1533 TP / 85 FP, seg+HOG "
              "2639 / 520, integrated 3459 / 32 of 4496 RI). hog_full has no paper value.", ""]
    hota_note = next((o["hota"] for o in ov.values() if isinstance(o.get("hota"), str)), None)
    if hota_note:
        L += [f"HOTA not available: {hota_note}.", ""]
    L += ["## Per scenario", "", md_table(SCEN_HEAD, scenario_rows(results, ov)), ""]
    cam = camera_rows(results, ov)
    if cam:
        L += ["## Per person, camera frame", "", md_table(CAMERA_HEAD, cam), "",
              "One-to-one (Hungarian) matching of detections' cam_x/y/z to GT centroid_camera "
              f"within {opt.match_dist} m (pdt_eval/camera.py); used for bags whose GT has no "
              "world pose (real frames), where the world-frame columns above are empty.", ""]
    L += ["## Time per frame (ms, median / p90, one thread, all scenarios pooled)", "",
          md_table(["method", "frames"] + [c[:-3] for c in TIMING_STAGES], timing_rows(results)),
          "", "Wall time measured by pdt_offline in one thread (cv::setNumThreads(1)); "
          "haar is the synchronous cascade time (the nodelet runs it asynchronously).", ""]
    L += ["## Detail per method", ""]
    for v, o in ov.items():
        L += [f"### {plots.LABELS.get(v, v)} (`{v}`)", ""]
        d = o.get("detection")
        if d:
            fl = d["frame_level"]
            L += [f"- frames evaluated {d['frames']['evaluated_frames']} "
                  f"(runner frames without GT {d['frames']['runner_frames_without_gt']}, "
                  f"GT frames not processed {d['frames']['gt_frames_not_processed']}); "
                  f"frames both TP and FP {fl['TP_and_FP']}, FP frames among RI "
                  f"{fl['FP_in_RI']}"]
            for key, name in (("instance_dist", "ground plane"), ("instance_iou", "bbox IoU")):
                c = d[key]
                L += [f"- per instance ({name}): TP {c['TP']}, FP {c['FP']}, FN {c['FN']}, "
                      f"ignored {c['ignored']}; P {f3(c['precision'])}, R {f3(c['recall'])}, "
                      f"F1 {f3(c['f1'])}"]
            rb = d["instance_dist"]["recall_by_visibility"]
            L += ["- recall by GT visibility (ground plane): " + "; ".join(
                f"{b}: {f3(x['recall'])} ({x['detected']}/{x['n']})" for b, x in rb.items())]
            L += ["- detections by layer (ground plane): " + "; ".join(
                f"{k}: TP {x['tp']} FP {x['fp']} ignored {x['ignored']}"
                for k, x in d["instance_dist"]["by_layer"].items())]
        st = o.get("single_target")
        if st and st.get("gt_frames"):
            for w in ("estimate", "nearest", "primary"):
                s = st.get(w)
                if not s:
                    L += [f"- single target, {SINGLE_VIEWS[w]}: no estimate.csv in the run"]
                    continue
                L += [f"- single target, {SINGLE_VIEWS[w]}: n {s['n']} of "
                      f"{s.get('gt_frames', st['gt_frames'])} valid GT "
                      f"frames (coverage {f3(s['coverage'], 2)}); mean {f3(s['mean'])} m, RMSE "
                      f"{f3(s['rmse'])} m, MSE {f3(s['mse'], 4)} m^2, median {f3(s['median'])} "
                      f"m, p95 {f3(s['p95'])} m, max {f3(s['max'])} m"]
        pe = o.get("per_person_error")
        if pe and pe["n"]:
            L += [f"- every GT person, matched tracks: n {pe['n']}; mean {f3(pe['mean'])} m, "
                  f"RMSE {f3(pe['rmse'])} m, median {f3(pe['median'])} m, p95 {f3(pe['p95'])} m"]
        ro = o.get("ray_offset")
        if ro and ro["n"]:
            L += [f"- signed offset of matched tracks along the robot-to-person ray (negative: "
                  f"nearer the robot): mean {f3(ro['mean'])} m, median {f3(ro['median'])} m"]
        m = o.get("mot")
        if m:
            L += ["- MOT: " + ", ".join(f"{k} {f3(x)}" for k, x in m.items())]
        if isinstance(o.get("hota"), dict):
            h = o["hota"].get("overall", next(iter(o["hota"].values())))
            L += ["- HOTA (TrackEval): " + ", ".join(
                f"{k} {h[k]['avg']:.3f} (at alpha 0.5: {h[k]['alpha_0_5']:.3f})" for k in h)]
        L += [""]
    L += ["## Figures per scenario", ""]
    for r in results:
        f = figs.get("scenarios", {}).get(r["scenario"], {})
        L += [f"### {r['scenario']}", "", f"bag: `{r['bag']}`"]
        for x in r["variants"].values():
            isr = x["tracking"].get("isr_gt")
            if isr:
                L += ["", f"ISR GT messages {isr['messages']}: valid {isr['valid']}, no person "
                      f"{isr['no_person']}, no robot {isr['no_robot']}, failure value "
                      f"{isr['failure_value']}"]
                break
        L += [""]
        for k, cap in (("trajectories", "trajectories"), ("error", "error over time"),
                       ("strip", "frames: GT green, HOG blue, Haar orange, depth grey, T = track")):
            if k in f:
                L += [f"![{cap}]({f[k]})", ""]
    if skipped:
        L += ["## Skipped", ""] + [f"- {s}" for s in skipped] + [""]
    return "\n".join(L)


def _json_default(o):
    if isinstance(o, np.integer | np.bool_):
        return o.item()
    if isinstance(o, np.floating):
        return None if np.isnan(o) else float(o)
    if isinstance(o, Path):
        return str(o)
    return str(o)


def public(x):
    """Drop the '_' keys (series, accumulators) for JSON."""
    if isinstance(x, dict):
        return {k: public(v) for k, v in x.items() if not str(k).startswith("_")}
    if isinstance(x, list):
        return [public(v) for v in x]
    if isinstance(x, float) and math.isnan(x):
        return None
    return x


# ---------------------------------------------------------------- CLI

def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="pdt_evaluate", description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Metric definitions: scripts/pdt_eval/detection.py, tracking.py (docstrings).")
    src = p.add_argument_group("input (one of --bag/--run or --runs-root)")
    src.add_argument("--bag", type=Path, help="the bag the --run folders were produced from")
    src.add_argument("--run", type=Path, action="append", default=[],
                     help="runner output folder (repeat: one per variant)")
    src.add_argument("--scenario", help="scenario name for --bag (default: the bag's stem)")
    src.add_argument("--runs-root", type=Path,
                     help="folder of <scenario>/<variant>/ runner output folders")
    src.add_argument("--bags", type=Path, default=None,
                     help="bags folder for --runs-root (default: RUNS_ROOT/bags if it exists, "
                     "else <repo>/out/bags)")
    src.add_argument("--split", default="eval", help="bag name suffix <scenario>_<split>.bag "
                     "(default: eval)")
    out = p.add_argument_group("output")
    out.add_argument("--out", type=Path, help="report folder (report.md, summary.json, PNGs)")
    out.add_argument("--markdown-table", action="store_true",
                     help="print only the README-ready results table (Markdown) on stdout")
    out.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    out.add_argument("--strip-frames", type=int, default=4,
                     help="RGB frames in each scenario's image strip (0: none; default 4)")
    out.add_argument("--reference-variant", default="integrated",
                     help="variant drawn in trajectories and strips (default integrated)")
    out.add_argument("--quiet", action="store_true", help="no progress bar")
    m = p.add_argument_group("metric parameters")
    m.add_argument("--match-dist", type=float, default=detection.MATCH_DIST,
                   help="detection match radius on the ground plane, m (default 0.5)")
    m.add_argument("--iou", type=float, default=detection.IOU_MIN,
                   help="bbox IoU threshold of the second per-instance view (default 0.5)")
    m.add_argument("--min-visible", type=float, default=detection.MIN_VIS,
                   help="visible_fraction from which a GT person is required (default 0.1)")
    m.add_argument("--camera-frame", action="store_true",
                   help="also score per person in the camera frame (centroid_camera) on bags "
                   "with a world pose (always done on bags without one)")
    m.add_argument("--mot-dist", type=float, default=tracking.MOT_DIST,
                   help="tracking match gate, m (default 1.0)")
    m.add_argument("--track-states", default=tracking.REPORTED, type=lambda s: s.split(","),
                   help="comma-separated track states that count as output: reported (the "
                   "tracker's own flag, default), tentative, confirmed (matched in the frame), "
                   "coasting")
    m.add_argument("--stamp-tol-ms", type=float, default=gtmod.STAMP_TOL_NS / 1e6,
                   help="max |stamp difference| runner frame <-> GT, ms (default 40)")
    t = p.add_argument_group("topics")
    t.add_argument("--persons-topic", default=gtmod.PERSONS_TOPIC,
                   help=f"per-person GT topic (default {gtmod.PERSONS_TOPIC})")
    t.add_argument("--isr-topic", default=gtmod.ISR_TOPIC,
                   help=f"ISR GT topic (default {gtmod.ISR_TOPIC})")
    t.add_argument("--rgb-topic", default=gtmod.RGB_TOPIC,
                   help=f"RGB image topic for the strips (default {gtmod.RGB_TOPIC})")
    return p


def main(argv=None) -> int:
    opt = parser().parse_args(argv)
    skipped: list[str] = []
    if opt.runs_root:
        bags = opt.bags or (opt.runs_root / "bags" if (opt.runs_root / "bags").is_dir() else
                            Path(__file__).resolve().parents[2] / "out" / "bags")
        jobs, skipped = jobs_from_runs_root(opt.runs_root, bags, opt.split)
    elif opt.bag and opt.run:
        runs = sorted((read_run(r) for r in opt.run), key=lambda r: _variant_key(r.variant))
        jobs = [Job(opt.scenario or opt.bag.stem, opt.bag, runs)]
    else:
        parser().error("give --bag BAG --run RUNDIR [...] or --runs-root DIR")
    if not opt.out and not opt.markdown_table:
        parser().error("--out is required (unless only --markdown-table)")
    if not jobs:
        print("nothing to evaluate:\n" + "\n".join(skipped), file=sys.stderr)
        return 2
    from tqdm import tqdm

    bar = tqdm(total=sum(len(j.runs) for j in jobs), desc="evaluating", unit="run",
               disable=opt.quiet, file=sys.stderr)
    results = []
    for j in jobs:
        bar.set_postfix_str(j.scenario)
        results.append(evaluate_job(j, opt, bar))
    bar.close()
    ov = overall(results, opt)
    if opt.markdown_table:
        ref = opt.reference_variant
        print("All scenarios pooled:\n")
        print(md_table(RESULT_HEAD, result_rows(ov)))
        print(f"\nPer scenario, {plots.LABELS.get(ref, ref)} detector:\n")
        print(md_table(SCEN_HEAD, [row for row in scenario_rows(results, ov) if row[1] == ref]))
        print("\nTime per frame, ms (median / p90), one thread, all scenarios pooled:\n")
        print(md_table(["method", "frames"] + [c[:-3] for c in TIMING_STAGES],
                       timing_rows(results)))
    if opt.out:
        opt.out.mkdir(parents=True, exist_ok=True)
        figs = {} if opt.no_plots else make_figures(results, ov, opt.out, opt)
        (opt.out / "report.md").write_text(report_md(results, ov, figs, opt, skipped))
        summary = dict(options={k: (str(v) if isinstance(v, Path) else v)
                                for k, v in vars(opt).items()},
                       overall=public(ov), scenarios=public(results), figures=figs,
                       skipped=skipped)
        (opt.out / "summary.json").write_text(json.dumps(summary, indent=1,
                                                         default=_json_default))
        if not opt.markdown_table:
            print(text_table(RESULT_HEAD, result_rows(ov)))
            cam = camera_rows(results, ov)
            if cam:
                print("\nPer person, camera frame:\n" + text_table(CAMERA_HEAD, cam))
            print(f"\nreport: {opt.out / 'report.md'}  summary: {opt.out / 'summary.json'}")
    return 0
