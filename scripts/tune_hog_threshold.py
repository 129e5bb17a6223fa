#!/usr/bin/env python3
"""Chooses the HOG hit threshold on the TRAINING split (never the evaluation split).

Runs pdt_offline (segmentation + filter + HOG, no Haar) over the training bags with a low
threshold so every scored window is kept, then sweeps the threshold over the recorded SVM
margins and prints precision and recall (per instance, 0.5 m, and the paper's frame-level
protocol) for each. config/person_detector.yaml's hog/hit_threshold is the smallest swept
value whose per-instance precision reaches --target-precision.

usage: tune_hog_threshold.py [--bags DIR] [--runner PATH] [--work DIR] [--target-precision P]
  --bags      training-split bags (default out/hog_train_bags, made by train_hog_svm.py)
  --runner    pdt_offline (default .ws/devel/lib/pdt/pdt_offline)
  --work      scratch folder for the runs (default out/tune_hog)
  --target-precision   (default 0.99)
"""

import argparse
import re
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

from pdt_eval import detection, runner  # noqa: E402
from pdt_eval import gt as gtmod  # noqa: E402

THRESHOLDS = (-0.4, -0.2, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0)
FLOOR = -0.6  # recorded margin floor: below every swept threshold


def scoring_config(work: Path) -> Path:
    cfg = work / "config"
    shutil.rmtree(cfg, ignore_errors=True)
    shutil.copytree(ROOT / "config", cfg)
    det = cfg / "person_detector.yaml"
    text = re.sub(r"(?m)^  hit_threshold: .*$", f"  hit_threshold: {FLOOR}", det.read_text())
    text = re.sub(r"(?m)^  model_path: (?!/)(.*)$", rf"  model_path: {ROOT}/\1", text)
    # The person models' threshold alone: the seated model has its own (train_hog_svm.py
    # --posture sit matches it to this one).
    text = re.sub(r"(?m)^  seated_model_path: .*$", '  seated_model_path: ""', text)
    det.write_text(text)
    return cfg


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bags", type=Path, default=ROOT / "out" / "hog_train_bags")
    p.add_argument("--runner", type=Path, default=ROOT / ".ws" / "devel" / "lib" / "pdt" /
                   "pdt_offline")
    p.add_argument("--work", type=Path, default=ROOT / "out" / "tune_hog")
    p.add_argument("--target-precision", type=float, default=0.99)
    opt = p.parse_args()
    bags = sorted(opt.bags.glob("*_train.bag"))  # the library variants, not --extra-seeds ones
    if not bags:
        print(f"no bags in {opt.bags}: run scripts/train_hog_svm.py --generate first")
        return 2
    cfg = scoring_config(opt.work)
    scored = []
    for bag in bags:
        out = opt.work / "runs" / bag.stem
        print(f"scoring {bag.name}", flush=True)
        subprocess.run([str(opt.runner), str(bag), "--out", str(out), "--variant", "seg_hog",
                        "--config-dir", str(cfg), "--quiet"], check=True)
        scored.append((runner.read_run(out), gtmod.read_persons_gt(bag)))
    print(f"\n{'threshold':>9}  {'inst. P':>7}  {'inst. R':>7}  {'frame P':>7}  {'frame R':>7}")
    chosen = None
    for th in THRESHOLDS:
        results = []
        for run, pgt in scored:
            kept = run.detections[run.detections.confidence > th].copy()
            results.append(detection.evaluate(
                runner.Run(run.path, run.variant, run.meta, run.frames, kept, run.tracks,
                           run.timings), pgt))
        c = detection.combine(results)
        inst, fl = c["instance_dist"], c["frame_level"]
        print(f"{th:>9.2f}  {inst['precision']:>7.3f}  {inst['recall']:>7.3f}  "
              f"{fl['precision']:>7.3f}  {fl['recall']:>7.3f}")
        if chosen is None and inst["precision"] >= opt.target_precision:
            chosen = th
    print(f"\nsmallest threshold with per-instance precision >= {opt.target_precision}: {chosen}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
