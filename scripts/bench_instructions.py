#!/usr/bin/env python3
"""Instructions per frame inside the detector, counted by valgrind's callgrind: the same count
on every run, where this machine's ms per frame move by up to 50 % between runs of one
binary (a shared virtual machine), so a change of a few per cent shows only here.

    python scripts/bench_instructions.py BAG [--max-frames 60] [--config-dir DIR]
        [--reference-exe PATH] [--reference-config-dir DIR]

BAG goes through pdt_offline (shipped config, or --config-dir); only PersonDetector::detect
is counted, not the bag's decoding. With --reference-exe (a pdt_offline built from another
commit, e.g. in a git worktree), that binary runs on the same frames beside this one, with
its own libraries; with --reference-config-dir, the reference (this build unless
--reference-exe) reads that config instead (a config copy with one key changed).
Prints instructions per frame for detect and its stages (inclusive), the part spent in pdt's
own functions (self cost in libpdt_core; the rest is OpenCV, libc, ...), and the change.
Needs valgrind (`apt-get install valgrind`); about 4 s of wall time per frame.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXE = ROOT / ".ws" / "devel" / "lib" / "pdt" / "pdt_offline"
# (label, demangled-name prefix): inclusive counts of these functions
STAGES = [
    ("detect", "pdt::PersonDetector::detect("),
    ("segmentation", "pdt::segmentDepth(cv::Mat const&, pdt::CameraIntrinsics const&, "
                     "pdt::SegmentationParams const&, std::optional<Eigen::Transform<float, 3, "
                     "1, 0> > const&, pdt::FloorTracker&"),
    ("  walls", "pdt::findWalls(cv::Mat const&, cv::Mat const&, Eigen::Matrix<float, 3, 1, 0, "
                "3, 1> const&, float, pdt::WallParams const&, cv::Mat&, pdt::WallScratch&)"),
    ("blob filter", "pdt::filterBlobs(pdt::SegmentationResult&, pdt::BlobFilterParams const&)"),
    ("classify", "pdt::PersonDetector::classify("),
    # with the reuse of unchanged windows' results where the build has it (hog_reuse.h)
    ("  HOG", ("pdt::HogReuse::classify(", "pdt::HogClassifier::classify(")),
    ("  Haar (off the graph's critical path)", "pdt::PersonDetector::haarLayer("),
]
OWN = "pdt's own code (self cost in libpdt_core)"


def count(exe: Path, bag: str, max_frames: int, workdir: Path,
          config_dir: Path | None) -> tuple[dict, int]:
    """Inclusive instructions per stage, and the frames processed."""
    out = workdir / "callgrind.out"
    env = dict(os.environ)
    if exe.resolve() != EXE.resolve():  # its own libraries first (RUNPATH loses to the env)
        env["LD_LIBRARY_PATH"] = f"{exe.parent.parent}:{env.get('LD_LIBRARY_PATH', '')}"
    run = workdir / "run"
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                    "--toggle-collect=pdt::PersonDetector::detect(*", str(exe), bag,
                    "--out", str(run), "--quiet", "--max-frames", str(max_frames)]
                   + (["--config-dir", str(config_dir)] if config_dir else []),
                   env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", str(out)],
                          capture_output=True, text=True, check=True).stdout
    frames = sum(1 for _ in open(run / "timings.csv")) - 1
    lines = list(annotated(text))
    found = {}
    for label, prefixes in STAGES:
        for prefix in (prefixes,) if isinstance(prefixes, str) else prefixes:
            ir = next((ir for ir, name in lines if name.startswith(prefix)), None)
            if ir is not None:
                found[label] = ir
                break
    # pdt's own code: the self cost of the functions in libpdt_core (the rest is OpenCV,
    # libc, Eigen's out-of-line parts, ...).
    self_text = subprocess.run(["callgrind_annotate", "--threshold=100", str(out)],
                               capture_output=True, text=True, check=True).stdout
    found[OWN] = sum(ir for ir, name in annotated(self_text) if "libpdt_core.so]" in name)
    return found, frames


def annotated(text: str):
    """(instructions, function [object]) per function line of callgrind_annotate."""
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+) \([^)]*\)\s+\S*?:(.*)", line)
        if m:
            yield int(m.group(1).replace(",", "")), m.group(2)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bag")
    ap.add_argument("--max-frames", type=int, default=60)
    ap.add_argument("--config-dir", type=Path, help="stage YAML files for this build")
    ap.add_argument("--reference-exe", type=Path, help="a pdt_offline from another commit")
    ap.add_argument("--reference-config-dir", type=Path,
                    help="stage YAML files for the reference (default: this build)")
    a = ap.parse_args(argv)
    if not shutil.which("valgrind"):
        print("valgrind is not installed: apt-get install valgrind", file=sys.stderr)
        return 2
    runs = [("this build", EXE, a.config_dir)]
    if a.reference_exe or a.reference_config_dir:
        runs.insert(0, ("reference", a.reference_exe or EXE, a.reference_config_dir))
    results = {}
    for name, exe, config_dir in runs:
        with tempfile.TemporaryDirectory(prefix="pdt_instr_") as tmp:
            print(f"{name}: {exe} {config_dir or ''} on {a.bag} ...", flush=True)
            per_stage, frames = count(exe, a.bag, a.max_frames, Path(tmp), config_dir)
        results[name] = {k: v / max(frames, 1) for k, v in per_stage.items()}
        print(f"  {frames} frames")
    print(f"\nmillion instructions per frame (callgrind, inclusive), {a.bag}")
    names = [n for n, _, _ in runs]
    print("| stage | " + " | ".join(names) + (" | change |" if len(names) == 2 else " |"))
    print("|---" * (len(names) + 1 + (len(names) == 2)) + "|")
    for label in [label for label, _ in STAGES] + [OWN]:
        vals = [results[n].get(label) for n in names]
        cells = [f"{v / 1e6:.2f}" if v is not None else "-" for v in vals]
        change = ""
        if len(vals) == 2 and all(v for v in vals):
            change = f" {100.0 * (vals[1] / vals[0] - 1.0):+.1f} % |"
        print(f"| {label} | " + " | ".join(cells) + " |" + change)
    return 0


if __name__ == "__main__":
    sys.exit(main())
