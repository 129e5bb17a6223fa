#!/usr/bin/env python3
"""Chooses the HOG hit threshold on the TRAINING split (never the evaluation split).

Runs pdt_offline (segmentation + filter + HOG, no Haar) over the training bags with a low
threshold so every scored window is kept, then sweeps the threshold over the recorded SVM
margins and prints precision and recall (per instance, 0.5 m, and the paper's frame-level
protocol) for each. config/person_detector.yaml's hog/hit_threshold is the smallest swept
value whose per-instance precision reaches --target-precision.

--model depth sweeps hog/depth_hit_threshold the same way, for the depth model alone: the
colour models' threshold is raised out of reach, so that every detection is the depth
model's, and its margin is read back from the recorded confidence.

usage: tune_hog_threshold.py [--model {rgb,depth}] [--bags DIR] [--runner PATH] [--work DIR]
                             [--target-precision P]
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

THRESHOLDS = {"rgb": (-0.4, -0.2, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0),
              "depth": (0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 3.0)}
FLOOR = -0.6  # recorded margin floor: below every swept threshold
# --model depth: the colour models' threshold, above any margin they give. A depth hit's
# confidence is its margin - depth_hit_threshold + hit_threshold (hog_classifier.h).
OUT_OF_REACH = 1000.0


def scoring_config(work: Path, model: str) -> Path:
    cfg = work / "config"
    shutil.rmtree(cfg, ignore_errors=True)
    shutil.copytree(ROOT / "config", cfg)
    det = cfg / "person_detector.yaml"
    person = FLOOR if model == "rgb" else OUT_OF_REACH
    text = re.sub(r"(?m)^  hit_threshold: .*$", f"  hit_threshold: {person}", det.read_text())
    text = re.sub(r"(?m)^  model_path: (?!/)(.*)$", rf"  model_path: {ROOT}/\1", text)
    # The depth model has its own threshold (--model depth), and is off in the shipped config.
    depth = f"{ROOT}/models/hog_svm_depth.yml" if model == "depth" else ""
    text = re.sub(r"(?m)^  depth_model_path: .*$", f'  depth_model_path: "{depth}"', text)
    text = re.sub(r"(?m)^  depth_hit_threshold: .*$", f"  depth_hit_threshold: {FLOOR}", text)
    # The person models' threshold alone: the seated model has its own (train_hog_svm.py
    # --posture sit matches it to this one).
    text = re.sub(r"(?m)^  seated_model_path: .*$", '  seated_model_path: ""', text)
    det.write_text(text)
    return cfg


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--model", choices=("rgb", "depth"), default="rgb")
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
    cfg = scoring_config(opt.work, opt.model)
    scored = []
    for bag in bags:
        out = opt.work / "runs" / bag.stem
        print(f"scoring {bag.name}", flush=True)
        subprocess.run([str(opt.runner), str(bag), "--out", str(out), "--variant", "seg_hog",
                        "--config-dir", str(cfg), "--quiet"], check=True)
        run = runner.read_run(out)
        if opt.model == "depth":  # the depth margin back from the confidence
            run.detections.confidence -= OUT_OF_REACH - FLOOR
        scored.append((run, gtmod.read_persons_gt(bag)))
    print(f"\n{'threshold':>9}  {'inst. P':>7}  {'inst. R':>7}  {'frame P':>7}  {'frame R':>7}")
    chosen = None
    for th in THRESHOLDS[opt.model]:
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
