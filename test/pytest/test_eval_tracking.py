"""Tracking metrics of pdt_eval: eq. 4, error statistics, motmetrics events, don't-care."""

import math

import numpy as np
import pandas as pd
import pytest
from pdt_eval import gt, runner, tracking


def test_eq4_on_a_rotated_robot_pose():
    pose = (1.0, 2.0, math.pi / 2)
    assert tracking.robot_to_world([1.0, 0.0], pose) == pytest.approx([1.0, 3.0])
    assert tracking.robot_to_world([0.0, 1.0], pose) == pytest.approx([0.0, 2.0])
    many = tracking.robot_to_world([[1.0, 0.0], [2.0, 0.0]], [pose, (0.0, 0.0, math.pi)])
    assert many == pytest.approx(np.array([[1.0, 3.0], [-2.0, 0.0]]))


def test_error_stats_from_one_series():
    s = tracking.error_stats([3.0, 4.0, np.nan])  # NaN = no estimate, dropped
    assert s["n"] == 2 and s["mean"] == 3.5 and s["mse"] == 12.5
    assert s["rmse"] == pytest.approx(math.sqrt(12.5)) and s["rmse"] >= s["mean"]
    assert s["median"] == 3.5 and s["p95"] == pytest.approx(3.95) and s["max"] == 4.0


def mot(frames):
    acc = tracking.accumulate(frames)
    return tracking.mot_summary([acc], ["x"]).iloc[0], acc


def fr(i, gids, gxy, tids, txy):
    return dict(frame=i, stamp_ns=i, gt_ids=np.array(gids, int),
                gt_xy=np.array(gxy, float).reshape(-1, 2), trk_ids=np.array(tids, int),
                trk_xy=np.array(txy, float).reshape(-1, 2), dont_care=0)


def test_known_id_switch_through_motmetrics():
    frames = [fr(i, [1], [[0.1 * i, 0]], [10 if i < 3 else 11], [[0.1 * i + 0.3, 0]])
              for i in range(6)]
    m, acc = mot(frames)
    assert m["num_switches"] == 1 and m["num_false_positives"] == 0 and m["num_misses"] == 0
    assert m["mota"] == pytest.approx(1 - 1 / 6)
    assert m["idf1"] == pytest.approx(0.5)
    assert m["motp"] == pytest.approx(0.3)  # metres, not 0.09 m^2
    assert list(tracking.matched_errors(acc, frames)["err"]) == pytest.approx([0.3] * 6)


def test_known_false_positive_and_miss_and_gate():
    frames = [fr(0, [1], [[0, 0]], [10, 11], [[0.2, 0], [3, 0]]),  # track 11: FP
              fr(1, [1], [[0, 0]], [], []),  # miss
              fr(2, [1], [[0, 0]], [10], [[1.01, 0]])]  # beyond 1 m: FP + miss
    m, _ = mot(frames)
    assert (m["num_false_positives"], m["num_misses"], m["num_matches"]) == (2, 2, 1)
    assert m["mota"] == pytest.approx(1 - 4 / 3)


def make_run(tracks):
    frames = pd.DataFrame(dict(frame=[0, 1], stamp_ns=[1_000_000_000, 1_066_666_667]))
    t = pd.DataFrame(tracks, columns=["frame", "stamp_ns", "track_id", "state", "x", "y",
                                      "hits"])
    return runner.Run(None, "integrated", {}, frames, runner.empty("detections"), t,
                      runner.empty("timings"))


def persons(rows):
    f = pd.DataFrame(dict(stamp_ns=[1_000_000_000, 1_066_666_667], robot_x=[1.0, 1.0],
                          robot_y=[2.0, 2.0], robot_yaw=[math.pi / 2] * 2))
    p = pd.DataFrame(rows, columns=["stamp_ns", "person_id", "wx", "wy", "rx", "ry", "in_view",
                                    "vis"])
    for c in ("bbox_x", "bbox_y", "bbox_w", "bbox_h", "posture"):
        p[c] = 0
    return gt.PersonsGT(f, p)


def test_track_on_an_occluded_person_is_dont_care_and_tentative_tracks_do_not_count():
    s0, s1 = 1_000_000_000, 1_066_666_667
    pg = persons([(s0, 0, 1.0, 3.0, 1.0, 0.0, True, 0.9),
                  (s1, 0, 1.0, 3.0, 1.0, 0.0, False, 0.0)])  # frame 1: hidden
    run = make_run([(0, s0, 5, "confirmed", 1.1, 0.0, 3), (0, s0, 6, "tentative", 4.0, 0.0, 1),
                    (1, s1, 5, "confirmed", 1.1, 0.0, 4)])
    frames = tracking.mot_frames(run, pg)
    assert [len(f["trk_ids"]) for f in frames] == [1, 0]
    assert frames[1]["dont_care"] == 1
    # eq. 4: robot-frame (1.1, 0) at pose (1, 2, 90 deg) is world (1, 3.1), 0.1 m from GT
    assert frames[0]["trk_xy"][0] == pytest.approx([1.0, 3.1])
    m, _ = mot(frames)
    assert (m["num_false_positives"], m["num_misses"], m["num_matches"]) == (0, 0, 1)
    assert m["motp"] == pytest.approx(0.1)
    with_tentative = tracking.mot_frames(run, pg, states=("confirmed", "tentative"))
    assert mot(with_tentative)[0]["num_false_positives"] == 1


def test_single_target_primary_track_in_world_frame():
    s0, s1 = 1_000_000_000, 1_066_666_667
    target = pd.DataFrame(dict(stamp_ns=[s0, s1], robot_x=1.0, robot_y=2.0,
                               robot_yaw=math.pi / 2, person_x=1.0, person_y=3.2))
    run = make_run([(0, s0, 5, "confirmed", 1.0, 0.0, 10),  # primary (most hits): 0.2 m off
                    (0, s0, 7, "confirmed", 1.2, 0.0, 2)])  # nearest: exact
    series = tracking.single_target(run, target)
    assert list(series["primary_track"]) == [5, -1] and series["nearest_track"][0] == 7
    assert series["primary_err"][0] == pytest.approx(0.2)
    assert series["nearest_err"][0] == pytest.approx(0.0, abs=1e-12)
    summ = tracking.single_target_summary(series)
    assert summ["gt_frames"] == 2 and summ["primary"]["coverage"] == 0.5
    assert summ["primary"]["rmse"] == pytest.approx(0.2)


def test_hota_is_computed_or_reported_unavailable():
    frames = [fr(i, [1], [[0, 0]], [10], [[0.0, 0]]) for i in range(3)]
    h = tracking.hota({"x": tracking.hota_data(frames)})
    if tracking.hota_available() is None:
        assert h["x"]["HOTA"]["alpha_0_5"] == pytest.approx(1.0)
    else:
        assert h is None
