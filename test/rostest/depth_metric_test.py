#!/usr/bin/env python3
"""Rostest: a generated bag played through the nodelet manager gives correct metric depth.

Also checks that malformed input (wrong encoding, truncated data) is skipped without taking
the manager down: a good frame sent afterwards must still come out.
"""

import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import Image

DEPTH_IN = "/mbot06/camera/depth_registered/image_raw"
DEPTH_OUT = "/pdt/depth_metric"
SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")


def as_array(msg):
    dtype = {"16UC1": np.uint16, "32FC1": np.float32}[msg.encoding]
    return np.frombuffer(msg.data, dtype=dtype).reshape(msg.height, msg.width)


def expected_metric(raw_mm):
    metres = raw_mm.astype(np.float32) * np.float32(0.001)
    metres[(raw_mm < 500) | (raw_mm > 8000)] = np.nan
    return metres


class DepthMetricTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("depth_metric_test")
        cls.tmp = tempfile.mkdtemp(prefix="pdt_rostest_")
        scenario = rospy.get_param("~scenario")
        duration = str(rospy.get_param("~duration"))
        subprocess.run([sys.executable, os.path.join(SCRIPTS, "pdt_generate"), scenario,
                        "--split", "eval", "--duration", duration, "--out", cls.tmp],
                       check=True, stdout=subprocess.DEVNULL)
        bags = [f for f in os.listdir(cls.tmp) if f.endswith(".bag")]
        assert len(bags) == 1, bags
        cls.bag = os.path.join(cls.tmp, bags[0])
        cls.lock = threading.Lock()
        cls.raw = {}
        cls.out = {}
        rospy.Subscriber(DEPTH_IN, Image, cls.store(cls.raw), queue_size=100)
        rospy.Subscriber(DEPTH_OUT, Image, cls.store(cls.out), queue_size=100)

    @classmethod
    def store(cls, table):
        def callback(msg):
            with cls.lock:
                table[msg.header.stamp.to_nsec()] = msg
        return callback

    def wait_for_output_connection(self):
        deadline = time.time() + 30.0
        while time.time() < deadline and not rospy.is_shutdown():
            topics = dict(rospy.get_published_topics())
            if DEPTH_OUT in topics:
                return
            time.sleep(0.2)
        self.fail(f"{DEPTH_OUT} was never advertised: the nodelet did not load")

    def test_1_bag_frames_converted(self):
        self.wait_for_output_connection()
        time.sleep(1.0)  # let subscriptions connect before playback starts
        subprocess.run(["rosbag", "play", "-q", "-r", "0.5", self.bag], check=True)
        time.sleep(2.0)
        with self.lock:
            raw, out = dict(self.raw), dict(self.out)
        self.assertGreater(len(raw), 20, "too few depth frames received from rosbag play")
        matched = [s for s in raw if s in out]
        self.assertGreaterEqual(len(matched), 0.9 * len(raw),
                                f"only {len(matched)} of {len(raw)} frames came out")
        for stamp in matched:
            result = out[stamp]
            self.assertEqual(result.encoding, "32FC1")
            self.assertEqual(result.header.frame_id, raw[stamp].header.frame_id)
            self.assertEqual((result.height, result.width), (480, 640))
            want = expected_metric(as_array(raw[stamp]))
            got = as_array(result)
            np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
            valid = ~np.isnan(want)
            self.assertGreater(valid.mean(), 0.3, "generated depth frame is mostly invalid")
            np.testing.assert_allclose(got[valid], want[valid], rtol=0, atol=1e-6)

    def test_2_bad_input_skipped_manager_survives(self):
        self.wait_for_output_connection()
        pub = rospy.Publisher(DEPTH_IN, Image, queue_size=10)
        time.sleep(1.0)
        wrong = Image(height=2, width=2, encoding="bgr8", step=6, data=bytes(12))
        truncated = Image(height=480, width=640, encoding="16UC1", step=1280, data=bytes(100))
        good = Image(height=4, width=4, encoding="16UC1", step=8,
                     data=np.full((4, 4), 1500, np.uint16).tobytes())
        for i, msg in enumerate((wrong, truncated, good)):
            msg.header.stamp = rospy.Time(1, 1000 + i)
            msg.header.frame_id = "camera_rgb_optical_frame"
            pub.publish(msg)
            time.sleep(0.3)
        deadline = time.time() + 10.0
        key = rospy.Time(1, 1002).to_nsec()
        while time.time() < deadline and key not in self.out:
            time.sleep(0.1)
        self.assertIn(key, self.out, "a good frame after bad ones produced no output")
        self.assertNotIn(rospy.Time(1, 1000).to_nsec(), self.out)
        self.assertNotIn(rospy.Time(1, 1001).to_nsec(), self.out)
        np.testing.assert_allclose(as_array(self.out[key]), 1.5)


if __name__ == "__main__":
    rostest.rosrun("pdt", "depth_metric_plays_bag", DepthMetricTest)
