"""Read one offline-runner output folder (format: doc/runner_output.md).

A folder holds frames.csv, detections.csv, tracks.csv, timings.csv, estimate.csv and run.json.
Only frames.csv is required; a missing detections/tracks/timings file reads as empty (a run of a
detector-only variant, or a run that crashed before writing it). estimate.csv (the runner's
/mbot_person_estimated_data) reads as None when absent: runs from before it was written have
no estimate stream, which is not the same as an estimate that never found anyone. Empty cells
read as NaN.

Rows of detections.csv whose layer is "depth" are the detector's unverified depth blobs
(DETECTOR_DEPTH: no image classifier confirmed them), sent so that the tracker can keep a
confirmed track measured (tracker.yaml unverified_support_time). They are no detections:
Run.detections leaves them out and Run.candidates holds them.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

COLUMNS = {
    "frames": ["frame", "stamp_ns", "odom_x", "odom_y", "odom_yaw", "odom_valid", "n_blobs",
               "n_accepted", "n_detections", "n_tracks", "haar_requested"],
    "detections": ["frame", "stamp_ns", "det", "layer", "confidence", "x", "y", "z", "cam_x",
                   "cam_y", "cam_z", "bbox_x", "bbox_y", "bbox_w", "bbox_h"],
    "tracks": ["frame", "stamp_ns", "track_id", "state", "x", "y", "vx", "vy", "var_x", "var_y",
               "age", "hits", "misses", "matched", "reported"],
    "timings": ["frame", "stamp_ns", "segmentation_ms", "filter_ms", "hog_ms", "haar_ms",
                "detector_ms", "tracker_ms", "total_ms"],
    "estimate": ["frame", "stamp_ns", "found", "track_id", "x", "y", "var_x", "var_y"],
}
REQUIRED = {  # columns the evaluation cannot do without
    "frames": ["frame", "stamp_ns"],
    "detections": ["frame", "stamp_ns", "layer", "x", "y", "bbox_x", "bbox_y", "bbox_w",
                   "bbox_h"],
    "tracks": ["frame", "stamp_ns", "track_id", "state", "x", "y"],
    "timings": ["frame", "stamp_ns"],
    "estimate": ["frame", "stamp_ns", "found", "x", "y"],
}
TABLES = ("frames", "detections", "tracks", "timings")  # read as empty when absent
TRACK_STATES = ("tentative", "confirmed", "coasting")
UNVERIFIED_LAYER = "depth"


class RunFormatError(ValueError):
    pass


@dataclass
class Run:
    path: Path
    variant: str
    meta: dict
    frames: pd.DataFrame
    detections: pd.DataFrame
    tracks: pd.DataFrame
    timings: pd.DataFrame
    missing: list[str] = field(default_factory=list)  # files absent from the folder
    # Per tracker-stepped frame: found (bool), track_id (engaged, -1 = none), x, y (base_link);
    # None = the folder has no estimate.csv.
    estimate: pd.DataFrame | None = None
    candidates: pd.DataFrame | None = None  # the "depth" rows of detections.csv

    @property
    def name(self) -> str:
        return self.variant


def _bool_col(s: pd.Series) -> pd.Series:
    """0/1, true/false, True/False (any case) -> bool; empty -> False."""
    if s.dtype == bool:
        return s
    return s.astype(str).str.strip().str.lower().isin(["1", "true", "t", "yes"])


def _read_csv(path: Path, kind: str) -> pd.DataFrame:
    df = pd.read_csv(path, skipinitialspace=True)
    df.columns = [c.strip() for c in df.columns]
    lacking = [c for c in REQUIRED[kind] if c not in df.columns]
    if lacking:
        raise RunFormatError(f"{path}: missing column(s) {', '.join(lacking)}")
    for c in COLUMNS[kind]:  # optional columns absent -> NaN, so code can rely on them
        if c not in df.columns:
            df[c] = pd.NA
    df["stamp_ns"] = df["stamp_ns"].astype("int64")
    df["frame"] = df["frame"].astype("int64")
    return df


def empty(kind: str) -> pd.DataFrame:
    df = pd.DataFrame({c: pd.Series(dtype="float64") for c in COLUMNS[kind]})
    df["frame"] = df["frame"].astype("int64")
    df["stamp_ns"] = df["stamp_ns"].astype("int64")
    if kind == "detections":
        df["layer"] = df["layer"].astype(object)
    if kind == "tracks":
        df["state"] = df["state"].astype(object)
    return df


def read_run(path: str | Path) -> Run:
    """One runner output folder -> Run. The variant comes from run.json, else the folder name."""
    path = Path(path)
    if not (path / "frames.csv").is_file():
        raise RunFormatError(f"{path}: no frames.csv (not a runner output folder?)")
    meta = {}
    if (path / "run.json").is_file():
        meta = json.loads((path / "run.json").read_text())
    tables, missing = {}, []
    for kind in TABLES:
        f = path / f"{kind}.csv"
        if f.is_file() and f.stat().st_size > 0:
            tables[kind] = _read_csv(f, kind)
        else:
            tables[kind] = empty(kind)
            if kind != "frames":
                missing.append(f.name)
    det, trk = tables["detections"], tables["tracks"]
    det["layer"] = det["layer"].astype(str).str.strip().str.lower()
    trk["state"] = trk["state"].astype(str).str.strip().str.lower()
    bad = sorted(set(trk["state"]) - set(TRACK_STATES))
    if bad:
        raise RunFormatError(f"{path}/tracks.csv: unknown state(s) {bad}")
    if len(trk):
        trk["track_id"] = trk["track_id"].astype("int64")
        trk["matched"] = _bool_col(trk["matched"])
        if trk["reported"].notna().any():  # runs before the tracker reported: stays NA
            trk["reported"] = _bool_col(trk["reported"])
    for c in ("x", "y", "bbox_x", "bbox_y", "bbox_w", "bbox_h", "confidence"):
        det[c] = pd.to_numeric(det[c], errors="coerce")
    for c in ("x", "y"):
        trk[c] = pd.to_numeric(trk[c], errors="coerce")
    unverified = det["layer"] == UNVERIFIED_LAYER
    candidates = det[unverified].reset_index(drop=True)
    det = det[~unverified].reset_index(drop=True)
    variant = str(meta.get("variant") or path.name)
    # The paper-mode segmentation is a method of its own in every table ("_paperseg").
    if meta.get("segmentation_mode") == "paper" and variant in ("integrated", "seg_hog"):
        variant += "_paperseg"
    return Run(path, variant, meta, tables["frames"], det, trk, tables["timings"], missing,
               _read_estimate(path / "estimate.csv"), candidates)


def _read_estimate(f: Path) -> pd.DataFrame | None:
    if not f.is_file():
        return None
    est = _read_csv(f, "estimate") if f.stat().st_size > 0 else empty("estimate")
    est["found"] = _bool_col(est["found"])
    est["track_id"] = pd.to_numeric(est["track_id"], errors="coerce").fillna(-1).astype("int64")
    for c in ("x", "y"):
        est[c] = pd.to_numeric(est[c], errors="coerce")
    return est


def write_run(path: str | Path, frames: pd.DataFrame, detections: pd.DataFrame | None = None,
              tracks: pd.DataFrame | None = None, meta: dict | None = None,
              estimate: pd.DataFrame | None = None) -> Path:
    """Write a folder in the documented format (tests, and fake runs for trying the report).
    estimate.csv only when `estimate` is given (None: a run without the estimate stream)."""
    path = Path(path)
    path.mkdir(parents=True, exist_ok=True)
    tables = [("frames", frames), ("detections", detections), ("tracks", tracks)]
    for kind, df in tables + ([("estimate", estimate)] if estimate is not None else []):
        df = empty(kind) if df is None else df.copy()
        for c in COLUMNS[kind]:
            if c not in df.columns:
                df[c] = ""
        df[COLUMNS[kind]].to_csv(path / f"{kind}.csv", index=False)
    (path / "run.json").write_text(json.dumps(meta or {}, indent=1))
    return path
