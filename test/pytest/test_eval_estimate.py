"""The single-target metric on the runner's own estimate (estimate.csv, the ISR protocol)
beside the oracle view (nearest track to the GT person), on a hand-made three-frame run."""

import math

import numpy as np
import pandas as pd
import pytest
from pdt_eval import report, runner, tracking

S = [1_000_000_000, 1_066_666_667, 1_133_333_333]
FRAMES = pd.DataFrame(dict(frame=[0, 1, 2], stamp_ns=S))
# Robot at world (1, 2) facing +y: base_link (x, y) is world (1 - y, 2 + x).
TARGET = pd.DataFrame(dict(stamp_ns=S, robot_x=1.0, robot_y=2.0, robot_yaw=math.pi / 2,
                           person_x=1.0, person_y=3.2))
# Two confirmed tracks per frame: 5 (engaged, 0.2 m short of the GT person) and 7 (exact).
TRACKS = pd.DataFrame([(f, s, tid, "confirmed", x, 0.0, hits)
                       for f, s in enumerate(S) for tid, x, hits in ((5, 1.0, 3), (7, 1.2, 9))],
                      columns=["frame", "stamp_ns", "track_id", "state", "x", "y", "hits"])
# Frame 0: track 5 reported; frame 1: engaged but coasting, not reported; frame 2: 0.4 m off.
ESTIMATE = pd.DataFrame(dict(frame=[0, 1, 2], stamp_ns=S, found=[1, 0, 1], track_id=[5, 5, 5],
                             x=[1.0, np.nan, 0.8], y=[0.0, np.nan, 0.0]))


def written_run(tmp_path, estimate=ESTIMATE):
    d = runner.write_run(tmp_path / "run", FRAMES, None, TRACKS, {"variant": "integrated"},
                         estimate)
    return runner.read_run(d)


def test_estimate_csv_reads_back_with_found_and_engaged_track(tmp_path):
    r = written_run(tmp_path)
    assert list(r.estimate["found"]) == [True, False, True]
    assert list(r.estimate["track_id"]) == [5, 5, 5]
    assert r.estimate["x"].isna().tolist() == [False, True, False]
    assert written_run(tmp_path / "old", estimate=None).estimate is None


def test_estimate_rmse_is_the_runners_stream_beside_the_oracle(tmp_path):
    series = tracking.single_target(written_run(tmp_path), TARGET)
    # eq. 4: base_link (1.0, 0) -> world (1, 3.0), 0.2 m from the GT (1, 3.2); (0.8, 0) -> 0.4 m
    assert series["estimate_err"].tolist()[0] == pytest.approx(0.2)
    assert math.isnan(series["estimate_err"][1])  # foundperson false: no error, no coverage
    assert series["estimate_err"][2] == pytest.approx(0.4)
    assert series["nearest_err"].tolist() == pytest.approx([0.0] * 3, abs=1e-12)
    assert list(series["nearest_track"]) == [7] * 3
    summ = tracking.single_target_summary(series)
    est, oracle = summ["estimate"], summ["nearest"]
    assert est["n"] == 2 and est["coverage"] == pytest.approx(2 / 3)
    assert est["rmse"] == pytest.approx(math.sqrt((0.2 ** 2 + 0.4 ** 2) / 2))
    assert est["mean"] == pytest.approx(0.3) and est["track_changes"] == 0
    assert oracle["rmse"] == pytest.approx(0.0, abs=1e-12) and oracle["coverage"] == 1.0


def test_both_views_in_the_tables_and_est_empty_without_estimate_csv(tmp_path):
    ov = {"integrated": {"single_target": tracking.single_target_summary(
        tracking.single_target(written_run(tmp_path), TARGET))}}
    head, row = report.RESULT_HEAD, report.result_rows(ov)[0]
    cell = dict(zip(head, row, strict=True))
    assert cell["RMSE est. (m)"] == f"{math.sqrt(0.1):.3f}"
    assert cell["coverage est."] == "0.67" and cell["RMSE oracle (m)"] == "0.000"
    assert "| RMSE est. (m) |" in report.md_table(head, [row])
    old = tracking.single_target(written_run(tmp_path / "old", estimate=None), TARGET)
    summ = tracking.single_target_summary(old)
    assert summ["estimate"] is None and summ["nearest"]["n"] == 3
    cell = dict(zip(head, report.result_rows({"x": {"single_target": summ}})[0], strict=True))
    assert cell["RMSE est. (m)"] == "–" and cell["RMSE oracle (m)"] == "0.000"
