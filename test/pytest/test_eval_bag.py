"""pdt_eval on bags: the ISR GT reader on a generated bag and on a hand-made ISR-only bag,
and pdt_evaluate end to end on a fake runner output."""

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import genpy
import numpy as np
import pandas as pd
import pytest
import rosbag
from pdt_eval import gt, report, runner
from pdt_synth import msgs

SCRIPTS = Path(__file__).resolve().parents[2] / "scripts"
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(tempfile.gettempdir(), "pdt_numba_cache"))


def seed_with_failure_value(name="walk_by", duration=2.0) -> int:
    """A seed whose first `duration` s of ISR GT has valid frames, dropouts and the failure
    value (found from the generator's plan, which is cheap: no rendering)."""
    from pdt_synth import generate, scenarios

    opt = generate.Options(rate=15.0, duration=duration, progress=False)
    for seed in range(1, 500):
        a = generate.make_plan(scenarios.get(name, "train", seed), opt).avail
        valid = a.found_person & a.found_robot
        if valid.sum() >= 5 and (~np.isnan(a.failure_xy[:, 0])).sum() >= 2:
            return seed
    raise AssertionError("no seed gives a failure value")


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    seed = seed_with_failure_value()
    path = tmp_path_factory.mktemp("evalbag") / "walk_by_train.bag"
    subprocess.run([sys.executable, str(SCRIPTS / "pdt_generate"), "walk_by", "--seed",
                    str(seed), "--duration", "2", "--out", str(path), "--quiet"], check=True,
                   stdout=subprocess.DEVNULL)
    return path


def test_isr_reader_discards_invalid_frames_and_the_failure_value(bag):
    isr = gt.read_isr_gt(bag)
    assert len(isr) == 30
    c = gt.isr_counts(isr)
    assert c["failure_value"] >= 2
    assert 0 < c["valid"] <= 30 - c["failure_value"]
    v = gt.valid_isr(isr)
    assert len(v) == c["valid"]
    assert v["found_person"].all() and v["found_robot"].all()
    assert not gt.isr_failure(v["person_x"], v["person_y"]).any()
    with rosbag.Bag(str(bag)) as b:
        raw = [m for _, m, _ in b.read_messages(["mbot_person_gt_data"])]
    expect = sum(m.foundperson and m.foundMBOT and not (m.posePerson.pose.position.x > 8 and
                                                        m.posePerson.pose.position.y < -4)
                 for m in raw)
    assert len(v) == expect
    # a valid ISR GT equals the exact GT of the target person (person 0) at the same stamp
    pg = gt.read_persons_gt(bag)
    p0 = pg.persons[pg.persons["person_id"] == 0].set_index("stamp_ns")
    for row in v.itertuples():
        assert (row.person_x, row.person_y) == pytest.approx(
            (p0.loc[row.stamp_ns, "wx"], p0.loc[row.stamp_ns, "wy"]))
        f = pg.frames[pg.frames["stamp_ns"] == row.stamp_ns].iloc[0]
        assert (row.robot_x, row.robot_y, row.robot_yaw) == pytest.approx(
            (f.robot_x, f.robot_y, f.robot_yaw))


def isr_message(stamp, found_person, found_robot, px, py, yaw=0.5):
    m = msgs.isr_gt_class()()
    m.header.stamp = stamp
    m.foundperson, m.foundMBOT = found_person, found_robot
    m.poseMBOT.pose.position.x, m.poseMBOT.pose.position.y = 1.0, 2.0
    m.poseMBOT.pose.orientation.z, m.poseMBOT.pose.orientation.w = np.sin(yaw / 2), np.cos(
        yaw / 2)
    m.posePerson.pose.position.x, m.posePerson.pose.position.y = px, py
    m.posePerson.pose.orientation.w = 1.0
    return m


def test_isr_only_bag_like_the_real_dataset(tmp_path):
    path = tmp_path / "isr.bag"
    t0 = genpy.Time(100, 0)
    cases = [(True, True, 3.0, 1.0),  # valid
             (True, True, 8.5, -4.5),  # flags say valid but it is the failure value
             (False, True, 0.0, 0.0),  # person lost
             (True, False, 3.0, 1.0),  # robot lost
             (True, True, 8.5, 1.0)]  # x > 8 alone is no failure
    with rosbag.Bag(str(path), "w") as b:
        for k, (fp, fr, x, y) in enumerate(cases):
            st = t0 + genpy.Duration(0, k * 66_666_667)
            b.write("mbot_person_gt_data", isr_message(st, fp, fr, x, y), st)
        b.write("mbot_person_gt_data", isr_message(genpy.Time(0, 0), True, True, 2.0, 2.0),
                genpy.Time(200, 0))  # unstamped header: the bag time is used
    assert gt.read_persons_gt(path) is None
    isr = gt.read_isr_gt(path)
    assert list(isr["valid"]) == [True, False, False, False, True, True]
    assert list(isr["failure"]) == [False, True, False, False, False, False]
    assert isr["stamp_ns"].iloc[-1] == 200_000_000_000
    assert isr["robot_yaw"].iloc[0] == pytest.approx(0.5)
    c = gt.isr_counts(isr)
    assert c["failure_value_with_foundperson"] == 1 and c["valid"] == 3


def test_match_stamps_nearest_within_tolerance():
    ref = np.array([0, 66_666_667, 133_333_333])
    k = gt.match_stamps([1_000_000, 100_000_000, 120_000_000, 300_000_000], ref, 40_000_000)
    assert list(k) == [0, 1, 2, -1]


def fake_run(bag, out, variant):
    """Perfect detections and one track per person with visible_fraction >= 0.1, plus a
    false detection at frame 5."""
    pg = gt.read_persons_gt(bag)
    frames = pd.DataFrame(dict(frame=np.arange(len(pg.frames)), stamp_ns=pg.frames["stamp_ns"]))
    fid = dict(zip(frames["stamp_ns"], frames["frame"], strict=True))
    seen = pg.persons[pg.persons["in_view"] & (pg.persons["vis"] >= 0.1)]
    det = pd.DataFrame(dict(frame=[fid[s] for s in seen["stamp_ns"]], stamp_ns=seen["stamp_ns"],
                            det=0, layer="hog", confidence=1.0, x=seen["rx"], y=seen["ry"], z=0,
                            bbox_x=seen["bbox_x"], bbox_y=seen["bbox_y"],
                            bbox_w=seen["bbox_w"], bbox_h=seen["bbox_h"]))
    fp = dict(frame=5, stamp_ns=frames["stamp_ns"][5], det=1, layer="haar", confidence=1.0,
              x=9.0, y=9.0, z=0, bbox_x=0, bbox_y=0, bbox_w=10, bbox_h=10)
    det = pd.concat([det, pd.DataFrame([fp])], ignore_index=True)
    trk = pd.DataFrame(dict(frame=det["frame"][:-1], stamp_ns=det["stamp_ns"][:-1], track_id=1,
                            state="confirmed", x=det["x"][:-1], y=det["y"][:-1], hits=3,
                            matched=1))
    runner.write_run(out, frames, det, trk, dict(variant=variant, bag=str(bag)))
    visible = pg.persons[pg.persons["in_view"] & (pg.persons["vis"] > 0)]
    return len(seen), visible["stamp_ns"].nunique()


def test_pdt_evaluate_end_to_end(bag, tmp_path, capsys):
    n_seen, n_ri = fake_run(bag, tmp_path / "runs" / "integrated", "integrated")
    assert n_seen > 0
    out = tmp_path / "report"
    rc = report.main(["--bag", str(bag), "--run", str(tmp_path / "runs" / "integrated"),
                      "--out", str(out), "--quiet", "--strip-frames", "2"])
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    d = s["overall"]["integrated"]["detection"]
    assert d["frame_level"]["RI"] == n_ri and d["frame_level"]["FP"] == 1
    assert d["frame_level"]["TP"] == len({*tracks_stamps(tmp_path)})
    assert (d["instance_dist"]["TP"], d["instance_dist"]["FP"], d["instance_dist"]["FN"]) == \
        (n_seen, 1, 0)
    m = s["overall"]["integrated"]["mot"]
    assert m["num_misses"] == 0 and m["num_false_positives"] == 0 and m["num_switches"] == 0
    assert m["motp"] == pytest.approx(0.0, abs=1e-9)
    for f in ("report.md", "pr_frame_level.png", "traj_walk_by_train.png",
              "strip_walk_by_train.png"):
        assert (out / f).is_file(), f
    md = (out / "report.md").read_text()
    assert "internally inconsistent" in md and "![frame-level precision/recall]" in md
    assert "integrated" in capsys.readouterr().out
    report.main(["--bag", str(bag), "--run", str(tmp_path / "runs" / "integrated"),
                 "--markdown-table", "--quiet"])
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == "All scenarios pooled:"
    pooled = lines[2:]
    assert pooled[0].startswith("| method |") and pooled[2].startswith("| integrated |")
    assert any(x.startswith("| scenario | method |") for x in lines)  # per-scenario table
    assert any(x.startswith("| method | frames | segmentation |") for x in lines)  # timings


def tracks_stamps(tmp_path):
    return pd.read_csv(tmp_path / "runs" / "integrated" / "tracks.csv")["stamp_ns"]
