"""A wrong camera mounting must not cost recall (issue 8): the same generated sequence with
its /tf_static off from the true mounting by +-0.25 m in height and +-10 deg in pitch, run
through the shipped pipeline (pdt_offline, config/*.yaml, mounting_source tf), loses at most
0.02 of frame-level recall against the bag whose tf is right. The floor tracker must also
say that it overruled the prior (frames.csv prior_disagrees)."""

import os
import subprocess
from pathlib import Path

import pandas as pd
import pytest
from pdt_eval import detection, gt, runner
from pdt_synth import generate, scenarios

REPO = Path(__file__).resolve().parents[2]
RUNNER = REPO / ".ws" / "devel" / "lib" / "pdt" / "pdt_offline"
ERRORS = [(0.0, 0.0), (0.25, 10.0), (0.25, -10.0), (-0.25, 10.0), (-0.25, -10.0)]


def _bag(tmp: Path, dh: float, dp: float) -> Path:
    scn = scenarios.get("walk_by", "eval")
    opt = generate.Options(rate=15.0, duration=10.0, progress=False, mount_error_height=dh,
                           mount_error_pitch=dp)
    path = tmp / f"walk_by_{dh:+.2f}_{dp:+.0f}.bag"
    generate.generate(scn, path, opt)
    return path


def _recall(bag: Path, out: Path) -> tuple[float, pd.DataFrame]:
    r = subprocess.run([str(RUNNER), str(bag), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    run = runner.read_run(out)
    res = detection.evaluate(run, gt.read_persons_gt(bag))
    return res["frame_level"]["recall"], run.frames


def test_wrong_mounting_costs_at_most_002_recall(tmp_path):
    if not RUNNER.is_file():
        if os.environ.get("CI"):
            pytest.fail(f"{RUNNER} not built")
        pytest.skip(f"{RUNNER} not built")
    recall = {}
    for dh, dp in ERRORS:
        recall[(dh, dp)], frames = _recall(_bag(tmp_path, dh, dp), tmp_path / f"run_{dh}_{dp}")
        disagree = frames["prior_disagrees"].astype(int).mean()
        if (dh, dp) == (0.0, 0.0):
            assert disagree < 0.05, "a right tf was overruled"
        else:
            assert disagree > 0.5, f"a tf off by {dh} m / {dp} deg went unnoticed"
    print("frame-level recall by tf error (m, deg):", recall)
    right = recall[(0.0, 0.0)]
    assert right > 0.5  # the sequence is not degenerate
    for err, r in recall.items():
        assert r >= right - 0.02, (err, r, right)
