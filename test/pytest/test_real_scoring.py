"""Camera-frame per-person scoring (pdt_eval/camera.py) on hand-made inputs, and
pdt_evaluate's switch to it on a bag whose GT has no world pose."""

import json
import math

import numpy as np
import pandas as pd
import pytest
from pdt_eval import camera
from pdt_eval import report as R
from pdt_eval.runner import read_run, write_run

GT2 = [[0.0, 0.0, 2.0], [1.0, 0.0, 3.0]]


def test_two_people_one_detected_one_false_positive_one_miss():
    det = [[0.1, 0.05, 2.1], [-1.5, 0.0, 2.0]]  # on person 0; on nobody
    r = camera.match_frame(det, GT2, [1.0, 1.0], [True, True])
    assert (r["tp"], r["fp"], r["fn"]) == (1, 1, 1)
    assert r["fp_det"] == [1] and r["fn_gt"] == [1]
    assert r["pairs"][0][:2] == (0, 0)


def test_gate_ignores_height_and_is_one_to_one():
    # 0.6 m above person 0 (a Haar upper-body centre): the same person
    r = camera.match_frame([[0.0, -0.6, 2.0]], GT2)
    assert (r["tp"], r["fp"]) == (1, 0)
    # 0.6 m behind person 0 along the optical axis: outside the 0.5 m gate
    r = camera.match_frame([[0.0, 0.0, 2.6]], GT2[:1])
    assert (r["tp"], r["fp"], r["fn"]) == (0, 1, 1)
    # two detections on one person: one TP, one FP
    r = camera.match_frame([[0.0, 0.0, 2.0], [0.1, 0.0, 2.0]], GT2[:1])
    assert (r["tp"], r["fp"], r["fn"]) == (1, 1, 0)


def test_hungarian_beats_greedy():
    # greedy nearest-first would take det 0 -> gt 1 (0.3 m) and leave gt 0 unmatched
    gt = [[0.0, 0.0, 2.0], [0.6, 0.0, 2.0]]
    det = [[0.35, 0.0, 2.0], [0.95, 0.0, 2.0]]
    r = camera.match_frame(det, gt)
    assert (r["tp"], r["fp"], r["fn"]) == (2, 0, 0)


def test_dont_care_invisible_and_nan_detections():
    # person 0 is a sliver (vis 0.05): matched det ignored, no FN; person 1 out of view
    r = camera.match_frame([[0.0, 0.0, 2.0], [np.nan, np.nan, np.nan]], GT2, [0.05, 1.0],
                           [True, False])
    assert (r["tp"], r["fp"], r["fn"], r["ignored"]) == (0, 1, 0, 1)


def _gt(stamps, persons_per_frame):
    frames = pd.DataFrame(dict(stamp_ns=stamps, pose_known=False))
    rows = []
    for s, ps in zip(stamps, persons_per_frame, strict=True):
        for i, c in enumerate(ps):
            rows.append((s, i, *c, True, 1.0, 0, 0, 10, 10))
    return camera.CameraGT(frames, pd.DataFrame(rows, columns=camera.CAM_COLS))


def test_evaluate_counts_and_fp_per_frame_on_no_person_frames(tmp_path):
    stamps = [100, 200, 300, 400]
    cgt = _gt(stamps, [GT2, GT2, [], []])
    frames = pd.DataFrame(dict(frame=range(4), stamp_ns=stamps))
    det = pd.DataFrame(dict(
        frame=[0, 0, 1, 3], stamp_ns=[100, 100, 200, 400], det=[0, 1, 0, 0],
        layer=["hog", "haar", "hog", "hog"], x=1.0, y=0.0, bbox_x=0, bbox_y=0, bbox_w=1,
        bbox_h=1, cam_x=[0.0, 1.0, 5.0, 0.0], cam_y=0.0, cam_z=[2.0, 3.0, 5.0, 2.0]))
    run = read_run(write_run(tmp_path / "run", frames, det))
    r = camera.evaluate(run, cgt)
    # frame 0: 2 TP; frame 1: 1 FP, 2 FN; frame 2: nothing; frame 3: 1 FP (no person)
    assert (r["TP"], r["FP"], r["FN"], r["persons"]) == (2, 2, 2, 4)
    assert r["precision"] == pytest.approx(0.5) and r["recall"] == pytest.approx(0.5)
    assert r["fp_per_frame"] == pytest.approx(0.5)
    assert r["frames_no_person"] == 2 and r["fp_per_frame_no_person"] == pytest.approx(0.5)
    c = camera.combine([r, r])
    assert (c["TP"], c["FP"], c["FN"], c["frames"]) == (4, 4, 4, 8)


def test_pdt_evaluate_scores_in_the_camera_frame_when_the_world_pose_is_unknown(tmp_path):
    from pdt_real import importer, sources
    from pdt_real.gtbuild import GTPerson

    depth = np.full((480, 640), 4.0, np.float32)
    depth[100:400, 300:360] = 2.0
    frame = sources.RealFrame("toy", np.zeros((480, 640, 3), np.uint8), depth, sources.KINECT)
    person = GTPerson(1, (300, 100, 60, 300), (0.0, 0.0, 2.0), 1.0, height=math.nan)
    bag = tmp_path / "toy.bag"
    importer.write_bag(bag, frame, [person], repeat=3)
    stamps = [importer.T0_NS + int(round(i * 1e9 / importer.RATE_HZ)) for i in range(3)]
    det = pd.DataFrame(dict(frame=[0, 1], stamp_ns=stamps[:2], det=0, layer="hog", x=2.0,
                            y=0.0, bbox_x=0, bbox_y=0, bbox_w=1, bbox_h=1,
                            cam_x=[0.05, 2.0], cam_y=0.0, cam_z=2.0))
    rdir = write_run(tmp_path / "run", pd.DataFrame(dict(frame=range(3), stamp_ns=stamps)),
                     det, meta=dict(variant="integrated"))
    assert R.main(["--bag", str(bag), "--run", str(rdir), "--out", str(tmp_path / "rep"),
                   "--quiet", "--no-plots"]) == 0
    s = json.loads((tmp_path / "rep" / "summary.json").read_text())
    v = s["scenarios"][0]["variants"]["integrated"]
    assert "detection" not in v  # the world-frame protocol needs the pose
    assert (v["camera"]["TP"], v["camera"]["FP"], v["camera"]["FN"]) == (1, 1, 2)
    assert "Per person, camera frame" in (tmp_path / "rep" / "report.md").read_text()
