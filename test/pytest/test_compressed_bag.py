"""A bag of compressed images (image_transport's compressed png colour and compressedDepth
16UC1, as a robot records them) runs through the offline runner like its raw original: the
runner finds the topics by type, decodes them (pdt/ros/decompress.h) and finds the same
people in the same frames. png and compressedDepth png are lossless, so the detections must
be identical."""

import json
import os
import struct
import subprocess
from pathlib import Path

import cv2
import numpy as np
import pandas as pd
import pytest
import rosbag
from pdt_synth import generate, scenarios
from sensor_msgs.msg import CompressedImage

REPO = Path(__file__).resolve().parents[2]
RUNNER = REPO / ".ws" / "devel" / "lib" / "pdt" / "pdt_offline"


def _compress(msg):
    if msg.encoding in ("16UC1", "mono16"):
        d = np.frombuffer(msg.data, np.uint16).reshape(msg.height, msg.width)
        ok, png = cv2.imencode(".png", d)
        assert ok
        return CompressedImage(header=msg.header, format=f"{msg.encoding}; compressedDepth png",
                               data=struct.pack("<iff", 0, 0.0, 0.0) + png.tobytes())
    rgb = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width, 3)
    bgr = rgb[..., ::-1] if msg.encoding == "rgb8" else rgb
    ok, png = cv2.imencode(".png", np.ascontiguousarray(bgr))
    assert ok
    return CompressedImage(header=msg.header, format="bgr8; png compressed bgr8",
                           data=png.tobytes())


def _compressed_copy(raw: Path, out: Path) -> None:
    with rosbag.Bag(str(raw)) as src, rosbag.Bag(str(out), "w") as dst:
        for topic, msg, t in src.read_messages():
            if msg._type == "sensor_msgs/Image":
                suffix = "/compressedDepth" if "depth" in topic else "/compressed"
                dst.write(topic + suffix, _compress(msg), t)
            else:
                dst.write(topic, msg, t)


def _run(bag: Path, out: Path) -> tuple[pd.DataFrame, dict]:
    r = subprocess.run([str(RUNNER), str(bag), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    return pd.read_csv(out / "detections.csv"), json.loads((out / "run.json").read_text())


def test_compressed_bag_gives_the_raw_bags_detections(tmp_path):
    if not RUNNER.is_file():
        if os.environ.get("CI"):
            pytest.fail(f"{RUNNER} not built")
        pytest.skip(f"{RUNNER} not built")
    raw = tmp_path / "walk_by.bag"
    generate.generate(scenarios.get("walk_by", "eval"), raw,
                      generate.Options(rate=15.0, duration=4.0, progress=False))
    comp = tmp_path / "walk_by_compressed.bag"
    _compressed_copy(raw, comp)
    a, _ = _run(raw, tmp_path / "raw")
    b, run = _run(comp, tmp_path / "compressed")
    # Found by type, since the ISR names (.../image_raw) are absent.
    assert run["input"]["depth"]["topic"].endswith("/image_raw/compressedDepth"), run["input"]
    assert run["input"]["rgb"]["topic"].endswith("/image_raw/compressed"), run["input"]
    assert run["frames"] == 60, run["frames"]
    assert len(a) > 20  # the sequence has people
    cols = ["frame", "stamp_ns", "layer", "x", "y", "bbox_x", "bbox_y", "bbox_w", "bbox_h"]
    pd.testing.assert_frame_equal(a[cols], b[cols])
