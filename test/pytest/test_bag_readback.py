"""A generated bag reads back with python3-rosbag, with `rosbags` and with ROS's C++ reader,
with the ISR layout: topics, types, counts, encodings, sizes, frame ids, tf, camera_info."""

import collections
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import rosbag
from pdt_synth import msgs, render
from pdt_synth.bagio import FRAMES, TOPICS, read_rosbags, summary_rosbag
from pdt_synth.types import CameraMount, Intrinsics
from seqgen import short_bag

DURATION, RATE = 3.0, 15.0
N_CAM = int(DURATION * RATE)
N_ODOM = int(DURATION * 50) + 1
EXPECTED = {
    TOPICS.rgb: ("sensor_msgs/Image", N_CAM),
    TOPICS.depth: ("sensor_msgs/Image", N_CAM),
    TOPICS.rgb_info: ("sensor_msgs/CameraInfo", N_CAM),
    TOPICS.depth_info: ("sensor_msgs/CameraInfo", N_CAM),
    TOPICS.odom: ("nav_msgs/Odometry", N_ODOM),
    TOPICS.tf: ("tf2_msgs/TFMessage", N_ODOM),
    TOPICS.tf_static: ("tf2_msgs/TFMessage", 1),
    TOPICS.isr_gt: ("read_dsr_dataset/MBOTpersonGTData", N_CAM),
    TOPICS.persons_gt: ("pdt/PersonGroundTruthArray", N_CAM),
}


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    return short_bag(tmp_path_factory.mktemp("readback"), "demo", "train", DURATION, RATE)


def test_topic_names_are_the_isr_layout():
    assert TOPICS.rgb == "/mbot06/camera/rgb/image_raw"
    assert TOPICS.depth == "/mbot06/camera/depth_registered/image_raw"
    assert TOPICS.rgb_info == "/mbot06/camera/rgb/camera_info"
    assert TOPICS.depth_info == "/mbot06/camera/depth_registered/camera_info"
    assert TOPICS.odom == "/mbot06/odom"
    assert (TOPICS.tf, TOPICS.tf_static) == ("/tf", "/tf_static")
    assert TOPICS.isr_gt == "mbot_person_gt_data"
    assert TOPICS.persons_gt == "/pdt/gt/persons"


def test_rosbag_topics_types_counts(bag):
    info = summary_rosbag(bag[0])
    assert info["topics"] == EXPECTED
    assert info["compression"] == "lz4"
    isr = info["headers"][TOPICS.isr_gt]
    assert isr["md5sum"] == msgs.isr_gt_class()._md5sum
    assert info["headers"][TOPICS.tf_static].get("latching") == "1"
    assert info["headers"][TOPICS.tf].get("latching", "0") == "0"


def test_rosbags_reads_every_message(bag):
    counts = collections.Counter()
    for topic, msgtype, _, m in read_rosbags(bag[0]):
        counts[topic] += 1
        assert msgtype == EXPECTED[topic][0].replace("/", "/msg/")
        if topic in (TOPICS.rgb, TOPICS.depth):
            assert (m.width, m.height) == (640, 480)
            assert m.header.frame_id == FRAMES.rgb_optical
            if topic == TOPICS.rgb:
                assert m.encoding == "bgr8" and m.step == 1920 and len(m.data) == 640 * 480 * 3
            else:
                assert m.encoding == "16UC1" and m.step == 1280 and len(m.data) == 640 * 480 * 2
    assert dict(counts) == {t: n for t, (_, n) in EXPECTED.items()}


def test_frames_stamps_and_camera_info(bag):
    intr = Intrinsics()
    stamps = collections.defaultdict(list)
    with rosbag.Bag(str(bag[0])) as b:
        for topic, m, t in b.read_messages():
            if topic in (TOPICS.tf, TOPICS.tf_static):
                continue
            assert m.header.stamp == t, topic  # record time = header stamp
            stamps[topic].append(m.header.stamp.to_sec())
            if topic in (TOPICS.rgb_info, TOPICS.depth_info):
                assert m.header.frame_id == FRAMES.rgb_optical
                assert m.distortion_model == "plumb_bob" and list(m.D) == [0.0] * 5
                assert np.allclose(np.reshape(m.K, (3, 3)),
                                   [[intr.fx, 0, intr.cx], [0, intr.fy, intr.cy], [0, 0, 1]])
                assert np.allclose(np.reshape(m.P, (3, 4))[:, :3], np.reshape(m.K, (3, 3)))
                assert (m.width, m.height) == (intr.width, intr.height)
            elif topic == TOPICS.odom:
                assert (m.header.frame_id, m.child_frame_id) == (FRAMES.odom, FRAMES.base)
                cov = np.reshape(m.pose.covariance, (6, 6))
                assert cov[0, 0] > 0 and cov[5, 5] > 0
                assert np.reshape(m.twist.covariance, (6, 6))[0, 0] > 0
            elif topic in (TOPICS.isr_gt, TOPICS.persons_gt):
                assert m.header.frame_id == FRAMES.world
    # depth and RGB share stamps; the camera runs at RATE, odometry at 50 Hz, from the epoch
    for topic in (TOPICS.depth, TOPICS.rgb_info, TOPICS.depth_info, TOPICS.isr_gt,
                  TOPICS.persons_gt):
        assert stamps[topic] == stamps[TOPICS.rgb]
    assert stamps[TOPICS.rgb][0] == pytest.approx(1400000000.0)
    assert np.allclose(np.diff(stamps[TOPICS.rgb]), 1 / RATE, atol=1e-6)
    assert np.allclose(np.diff(stamps[TOPICS.odom]), 1 / 50, atol=1e-6)


def _tf_matrix(tr):
    q = tr.transform.rotation
    x, y, z, w = q.x, q.y, q.z, q.w
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    t = np.eye(4)
    t[:3, :3] = r
    v = tr.transform.translation
    t[:3, 3] = (v.x, v.y, v.z)
    return t


def test_tf_tree_matches_the_renderer_camera(bag):
    """base_link -> camera_link -> optical frames equals the pose the images were rendered
    from, and /tf carries odom -> base_link equal to the odometry messages."""
    with rosbag.Bag(str(bag[0])) as b:
        static = [m for _, m, _ in b.read_messages([TOPICS.tf_static])][0]
        odo = [m for _, m, _ in b.read_messages([TOPICS.odom])]
        tfs = [m for _, m, _ in b.read_messages([TOPICS.tf])]
    edges = {(t.header.frame_id, t.child_frame_id): _tf_matrix(t) for t in static.transforms}
    assert set(edges) == {(FRAMES.base, FRAMES.camera), (FRAMES.camera, FRAMES.rgb_optical),
                          (FRAMES.camera, FRAMES.depth_optical)}
    pose = (1.0, 2.0, 0.7)
    c, s = np.cos(pose[2]), np.sin(pose[2])
    t_wb = np.array([[c, -s, 0, pose[0]], [s, c, 0, pose[1]], [0, 0, 1, 0], [0, 0, 0, 1]])
    for child in (FRAMES.rgb_optical, FRAMES.depth_optical):
        chain = t_wb @ edges[(FRAMES.base, FRAMES.camera)] @ edges[(FRAMES.camera, child)]
        assert np.allclose(chain, render.camera_pose_world(pose, CameraMount()), atol=1e-9)
    for o, t in zip(odo, tfs, strict=True):
        (tr,) = t.transforms
        assert (tr.header.frame_id, tr.child_frame_id) == (FRAMES.odom, FRAMES.base)
        assert tr.header.stamp == o.header.stamp
        assert tr.transform.translation.x == o.pose.pose.position.x
        assert tr.transform.rotation.z == o.pose.pose.orientation.z


CPP_READER = r"""
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <nav_msgs/Odometry.h>
#include <iostream>
#include <map>
int main(int argc, char** argv) {
  rosbag::Bag bag(argv[1], rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::map<std::string, int> n;
  for (const rosbag::MessageInstance& m : view) {
    n[m.getTopic()]++;
    sensor_msgs::Image::ConstPtr img = m.instantiate<sensor_msgs::Image>();
    if (img && img->data.size() != img->step * img->height) return 3;
    nav_msgs::Odometry::ConstPtr od = m.instantiate<nav_msgs::Odometry>();
    if (m.getTopic() == "/mbot06/odom" && !od) return 4;
  }
  for (auto& kv : n) std::cout << kv.first << " " << kv.second << "\n";
  return 0;
}
"""


@pytest.mark.skipif(not (shutil.which("g++") and Path("/usr/include/rosbag/view.h").exists()),
                    reason="needs g++ and librosbag-dev")
def test_cpp_rosbag_reads_the_lz4_bag(bag, tmp_path):
    src = tmp_path / "reader.cpp"
    src.write_text(CPP_READER)
    exe = tmp_path / "reader"
    # Debian nests these headers one level down (/usr/include/<pkg>/<pkg>/...)
    inc = [f"-I/usr/include/{d}" for d in ("pluginlib", "class_loader", "rcpputils",
                                            "rcutils", "ament_index_cpp")
           if Path(f"/usr/include/{d}").is_dir()]
    subprocess.run(["g++", "-O0", "-std=c++17", str(src), "-o", str(exe), *inc, "-lrosbag",
                    "-lrosbag_storage", "-lroscpp_serialization", "-lrostime", "-lcpp_common",
                    "-lconsole_bridge", "-lroslz4", "-lboost_filesystem"],
                   check=True, capture_output=True)
    out = subprocess.run([str(exe), str(bag[0])], check=True, capture_output=True, text=True)
    counts = dict(line.rsplit(" ", 1) for line in out.stdout.strip().splitlines())
    assert {t: int(n) for t, n in counts.items()} == {t: n for t, (_, n) in EXPECTED.items()}
