"""The malformed-bag suite (issue 12, scripts/pdt_faults/malformed.py): every case gets a
defined exit code, a message that says what is wrong (and what repairs it), and keeps the
outputs of what it could process. The runner never exits 0 having processed nothing."""

import csv
import json
import os
import re
import shutil
import subprocess

import pytest
from pdt_faults import malformed

# case -> (exit code, regex the runner's message must match, frames written: None = no
# frames.csv, "some" = at least one, or the exact number)
EXPECTED = {
    "truncated": (2, r"it is cut short: \d+ bytes.*rosbag reindex", None),
    "unindexed (reindex repairs)": (2, r"no index: the recording never closed.*rosbag reindex",
                                    None),
    "corrupt chunk mid-bag": (4, r"corrupt part-way: .*the \d+ frames before it were processed",
                              "some"),
    "not a bag": (2, r"not a ROS 1 bag of format 2.0", None),
    "empty": (3, r"nothing to process .*no depth topic", None),
    "no image topics": (3, r"nothing to process .*no depth topic", None),
    "compressed image topics": (0, r"", 30),
    "wrong message types": (3, r"image_raw is std_msgs/String, not sensor_msgs/Image", None),
    "zero-size images": (3, r"0 frames processed .*empty image \(0 pixels\): 30", 0),
    "depth data shorter than its size": (3, r"0 frames processed .*corrupt image: 30", 0),
    "odd-sized images (639x479)": (0, r"", 30),
    "depth all 0": (0, r"30 of 30 frames have no valid depth pixel", 30),
    "depth all NaN": (0, r"30 of 30 frames have no valid depth pixel", 30),
    "stamps out of order": (0, r"", 30),
    "camera_info array past its record": (0, r"1 corrupt messages skipped .*D states 2147483647",
                                          30),
}


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    if not malformed.RUNNER.is_file():
        pytest.fail(f"{malformed.RUNNER} not built")
    d = tmp_path_factory.mktemp("malformed")
    malformed.good_bag(d)
    return d


def test_every_case_has_an_expectation():
    assert set(EXPECTED) == set(malformed.CASES)


@pytest.mark.parametrize("case", list(EXPECTED))
def test_case(case, work):
    code, message, frames = EXPECTED[case]
    o = malformed.run_case(case, work / "good.bag", work)
    assert o.code == code, o
    assert o.code != 0 or (o.frames or 0) > 0, "exit 0 with nothing processed"
    if message:
        assert re.search(message, o.message), o.message
    if frames is None:
        assert o.frames is None, o
    elif frames == "some":
        assert o.frames and o.frames > 0 and o.run_json, o
    else:
        assert o.frames == frames, o
    slug = "".join(c if c.isalnum() else "_" for c in case)
    if o.run_json:
        run = json.loads((work / f"{slug}_run" / "run.json").read_text())
        assert run["frames"] == o.frames
        assert (run["read_error"] is not None) == (code == 4)


def test_out_of_order_stamps_are_processed_in_stamp_order(work):
    slug = "stamps_out_of_order"
    if not (work / f"{slug}_run").is_dir():
        malformed.run_case("stamps out of order", work / "good.bag", work)
    with open(work / f"{slug}_run" / "frames.csv") as f:
        stamps = [int(r["stamp_ns"]) for r in csv.DictReader(f)]
    assert stamps == sorted(stamps) and len(set(stamps)) == len(stamps)


@pytest.mark.parametrize("case, frames", [("unindexed (reindex repairs)", 30),
                                          ("truncated", None)])
def test_rosbag_reindex_repairs_what_the_message_says(case, frames, work):
    """The `rosbag reindex` the message gives makes the bag readable: all 30 frames when
    only the index was lost, the complete chunks' frames when the file was cut short."""
    slug = "".join(c if c.isalnum() else "_" for c in case)
    bag = work / f"{slug}_repair.bag"
    malformed.CASES[case](work / "good.bag", bag)
    reindex = shutil.which("rosbag")
    assert reindex, "rosbag (python3-rosbag) not on PATH"
    r = subprocess.run([reindex, "reindex", str(bag)], capture_output=True, text=True,
                       timeout=300, env={**os.environ, "ROS_HOME": str(work)})
    assert r.returncode == 0, r.stderr
    out = work / f"{slug}_repaired_run"
    r = subprocess.run([str(malformed.RUNNER), str(bag), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    n = len((out / "frames.csv").read_text().splitlines()) - 1
    if frames is None:
        assert 0 < n < 30, n
    else:
        assert n == frames
