#!/usr/bin/env python3
"""Feasibility probe for issue 8 (not used by the pipeline): would a HOG on the depth image
(a HOD-like cue, Spinello & Arras 2011) find the REAL people that the shipped RGB HOG misses?

A linear SVM on OpenCV's people-detector HOG of a disparity-coded depth window, trained on
SYNTHETIC train-split frames only. Positives are ground-truth persons, with train_hog_svm.py's
windows. Negatives are random person-shaped windows. No hard negatives are mined and no
threshold is fitted. It then scores the blobs that the shipped pipeline accepts:
SYNTHETIC eval-split bags (every --every-th frame), whose persons come from the bag's ground
truth, and the REAL frames (../shared/data/real), whose persons come from pdt_real's ground
truth. It prints the score distributions; REAL frames only validate here.

    python scripts/probe_depth_hog.py [--train-bags DIR] [--generate]
        [--eval-scenarios three_people sitting ...] [--every 5]

Train bags: DIR/<scenario>_train.bag (pdt_generate --split train --rate 2), made with
--generate when missing.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))

import pdt  # noqa: E402
import train_hog_svm as hogtrain  # noqa: E402
from pdt_hog.window import PersonWindow, extract_window, make_hog, train_linear_svm  # noqa: E402

TRAIN = ("three_people", "walk_by", "bending", "sitting", "against_wall", "distractors_only",
         "robot_following", "two_crossing")
EVAL = ("three_people", "distractors_only", "sitting", "close_upper_body", "out_and_back",
        "dim_light")


HOG_THRESHOLD = float(hogtrain.configured_hog()["hit_threshold"])  # person_detector.yaml


def disparity_image(depth_m: np.ndarray) -> np.ndarray:
    """Depth as 8-bit disparity, 0.5 m -> 255, 8 m and no reading -> 0, in three channels."""
    z = np.where(np.isfinite(depth_m) & (depth_m > 0.3), depth_m, np.nan)
    d = np.clip((1.0 / z - 1.0 / 8.0) / (1.0 / 0.5 - 1.0 / 8.0), 0.0, 1.0)
    img = np.nan_to_num(d * 255.0, nan=0.0).astype(np.uint8)
    return np.repeat(img[..., None], 3, axis=2)


def train(bags: list[Path], hog, seed: int = 0):
    rng = np.random.default_rng(seed)

    class Args:
        min_visible, jitter, posture = 0.3, 1, "any"

    pos, neg = [], []
    for bag in bags:
        for f in hogtrain.read_frames(bag):
            img = disparity_image(f.depth_mm.astype(np.float32) * 1e-3)
            coded = hogtrain.Frame(img, f.depth_mm, f.t_cw, f.persons)
            pos += hogtrain.positives(coded, Args, rng, hog)
            for w in hogtrain.random_windows(f, 6, rng):
                win = extract_window(img, w)
                if win is not None:
                    neg.append(hog.compute(win).ravel())
    x = np.array(pos + neg, np.float64)
    y = np.concatenate([np.ones(len(pos)), -np.ones(len(neg))])
    w, b = train_linear_svm(x, y, 1e-3)
    print(f"SYNTHETIC train: {len(pos)} positive, {len(neg)} negative windows; "
          f"{hogtrain.accuracy(x, y, w, b)}")
    return w, b


def blob_scores(det, bgr, depth_m, cam, stamps, hog, w, b, is_person):
    """(person?, depth-HOG margin, shipped HOG margin) for each accepted blob of the last of
    the detector's runs on the frame, one per stamp (s)."""
    res = None
    for i, t in enumerate(stamps):
        res = det.detect(bgr, depth_m, cam, stamp=t, explain=i == len(stamps) - 1)
    img = disparity_image(depth_m)
    out = []
    for bl in res.blobs:
        if not bl.accepted:
            continue
        x, y, bw, bh = bl.bbox
        win = extract_window(img, PersonWindow(x + bw / 2, y, y + bh))
        if win is not None:
            out.append((is_person(bl), float(hog.compute(win).ravel() @ w + b), bl.hog_score))
    return out


def inside(bl, box, z) -> bool:
    x, y, bw, bh = bl.bbox
    cx, cy = x + bw / 2, y + bh / 2
    return box[0] <= cx <= box[0] + box[2] and box[1] <= cy <= box[1] + box[3] and \
        abs(z - bl.centroid[2]) < 0.5


def synthetic_rows(names, every: int, hog, w, b):
    cam = pdt.Camera(hogtrain.FX, hogtrain.FY, hogtrain.CX, hogtrain.CY, 640, 480)
    rows = []
    for name in names:
        frames = hogtrain.read_frames(ROOT / "out" / "eval" / "bags" / f"{name}_eval.bag")
        det = pdt.PersonDetector.from_config()
        for i, f in enumerate(frames[::every]):
            depth = np.where(f.depth_mm > 0, f.depth_mm * 1e-3, np.nan).astype(np.float32)
            persons = [(p.bbox_x, p.bbox_y, p.bbox_width, p.bbox_height, p.centroid_camera.z)
                       for p in f.persons if p.in_view and p.bbox_width > 0]
            rows += blob_scores(det, np.ascontiguousarray(f.bgr), depth, cam,
                                [i * every / 15.0], hog, w, b,
                                lambda bl, ps=persons: any(inside(bl, p[:4], p[4]) for p in ps))
    return rows


def real_rows(hog, w, b):
    from pdt_real import importer, paths, sources

    data = paths.require_real_data()
    ann = importer.gtbuild.load_annotations()
    heights = sources.read_heights(data / "uc3m_lab" / "person_heights.txt")
    rows = []
    for stem, _group, load in importer.samples(data):
        fr = load()
        gt = importer.ground_truth(stem, fr, ann, heights)
        h, wd = fr.depth_m.shape
        for r in blob_scores(pdt.PersonDetector.from_config(), fr.bgr, fr.depth_m,
                             pdt.Camera(*fr.K, wd, h), [0.0, 1 / 15.0, 2 / 15.0], hog, w, b,
                             lambda bl, gt=gt: any(inside(bl, g.bbox, g.centroid[2]) for g in gt)):
            rows.append((stem,) + r)
    return rows


def summary(label: str, rows) -> None:
    r = np.array([row[-3:] for row in rows], np.float64)
    pos, neg = r[r[:, 0] == 1], r[r[:, 0] == 0]
    missed = pos[:, 2] <= HOG_THRESHOLD
    print(f"{label}: {len(pos)} person blobs ({int(missed.sum())} under the shipped HOG "
          f"threshold), {len(neg)} other accepted blobs")
    for t in (0.0, 0.5, 1.0, 1.5, 2.0):
        print(f"  depth-HOG > {t:.1f}: persons {np.mean(pos[:, 1] > t):.3f}, "
              f"HOG-missed persons {int(np.sum(missed & (pos[:, 1] > t)))}, "
              f"other blobs {int(np.sum(neg[:, 1] > t))}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train-bags", type=Path, default=ROOT / "out" / "hod_train_bags")
    ap.add_argument("--generate", action="store_true")
    ap.add_argument("--eval-scenarios", nargs="*", default=list(EVAL))
    ap.add_argument("--every", type=int, default=5)
    a = ap.parse_args(argv)

    class GenArgs:
        bags, generate, rate = a.train_bags, a.generate, 2.0

    bags = hogtrain.ensure_bags(GenArgs, list(TRAIN))
    hog = make_hog()
    w, b = train(bags, hog)
    summary("SYNTHETIC eval split", synthetic_rows(a.eval_scenarios, a.every, hog, w, b))
    rows = real_rows(hog, w, b)
    summary("REAL frames", rows)
    print(f"REAL person blobs the shipped HOG misses (<= {HOG_THRESHOLD}):")
    for stem, person, s, h in rows:
        if person and h <= HOG_THRESHOLD:
            print(f"  {stem}: depth-HOG {s:+.2f}, HOG {h:+.2f}")
    others = sorted((r for r in rows if not r[1]), key=lambda r: -r[2])[:5]
    print("REAL other blobs, highest depth-HOG: " +
          ", ".join(f"{s:+.2f} ({stem})" for stem, _, s, _ in others))
    return 0


if __name__ == "__main__":
    sys.exit(main())
