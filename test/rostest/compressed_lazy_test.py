#!/usr/bin/env python3
"""Rostest: lazy subscription, then compressed input decoded by pdt/Decompress.

With tracker:=false nobody listens to /pdt/detections, so no stage may subscribe its
input, down to the camera's compressed topics. Once this node subscribes the detections,
every stage must subscribe, and png colour plus 16UC1 compressedDepth frames of a generated
sequence must come out as detections of its people.
"""

import glob
import os
import struct
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import cv2
import numpy as np
import rosbag
import rosgraph
import rospy
import rostest
from graph_play import people
from pdt.msg import DetectedPersonArray
from sensor_msgs.msg import CameraInfo, CompressedImage

RGB = "/mbot06/camera/rgb/image_raw"
DEPTH = "/mbot06/camera/depth_registered/image_raw"
INFO = "/mbot06/camera/depth_registered/camera_info"
SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")


def subscribers(topic):
    _, subs, _ = rosgraph.Master("/compressed_lazy_test").getSystemState()
    return next((nodes for name, nodes in subs if name == topic), [])


def wait_for(predicate, timeout):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return True
        time.sleep(0.2)
    return False


def compressed_colour(img):
    rgb = np.frombuffer(img.data, np.uint8).reshape(img.height, img.width, 3)
    bgr = rgb[..., ::-1] if img.encoding == "rgb8" else rgb
    ok, png = cv2.imencode(".png", np.ascontiguousarray(bgr))
    assert ok
    return CompressedImage(header=img.header, format="bgr8; png compressed bgr8",
                           data=png.tobytes())


def compressed_depth(img):
    assert img.encoding == "16UC1", img.encoding
    d = np.frombuffer(img.data, np.uint16).reshape(img.height, img.width)
    ok, png = cv2.imencode(".png", d)
    assert ok
    header = struct.pack("<iff", 0, 0.0, 0.0)
    return CompressedImage(header=img.header, format="16UC1; compressedDepth png",
                           data=header + png.tobytes())


class CompressedLazyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("compressed_lazy_test")
        cls.tmp = tempfile.mkdtemp(prefix="pdt_compressed_")
        subprocess.run([sys.executable, os.path.join(SCRIPTS, "pdt_generate"),
                        rospy.get_param("~scenario"), "--split", "eval", "--quiet",
                        "--duration", str(rospy.get_param("~duration")), "--out", cls.tmp],
                       check=True, stdout=subprocess.DEVNULL)
        cls.bag = glob.glob(os.path.join(cls.tmp, "*.bag"))[0]
        cls.pub_rgb = rospy.Publisher(RGB + "/compressed", CompressedImage, queue_size=5)
        cls.pub_depth = rospy.Publisher(DEPTH + "/compressedDepth", CompressedImage,
                                        queue_size=5)
        cls.pub_info = rospy.Publisher(INFO, CameraInfo, queue_size=5, latch=True)
        if not wait_for(lambda: "/pdt/detections" in dict(rospy.get_published_topics()), 60):
            raise RuntimeError("the detector nodelet never advertised /pdt/detections")
        time.sleep(2.0)

    def test_1_nothing_subscribed_while_nobody_listens(self):
        for topic in (DEPTH + "/compressedDepth", RGB + "/compressed", "/pdt/depth_metric",
                      "/pdt/blobs_accepted"):
            self.assertEqual(subscribers(topic), [], f"{topic} is subscribed")

    def test_2_compressed_frames_give_detections_once_listened_to(self):
        got, lock = [], threading.Lock()

        def keep(msg):
            with lock:
                got.append(msg)

        sub = rospy.Subscriber("/pdt/detections", DetectedPersonArray, keep, queue_size=50)
        self.assertTrue(wait_for(lambda: subscribers(DEPTH + "/compressedDepth")
                                 and subscribers(RGB + "/compressed"), 20),
                        "the chain did not subscribe the camera after /pdt/detections was")
        time.sleep(1.0)
        frames = {}
        with rosbag.Bag(self.bag) as bag:
            for topic, msg, _ in bag.read_messages(topics=[RGB, DEPTH, INFO]):
                frames.setdefault(msg.header.stamp.to_nsec(), {})[topic] = msg
        sent = 0
        for stamp in sorted(frames):
            f = frames[stamp]
            if len(f) < 3:
                continue
            self.pub_info.publish(f[INFO])
            self.pub_rgb.publish(compressed_colour(f[RGB]))
            self.pub_depth.publish(compressed_depth(f[DEPTH]))
            sent += 1
            time.sleep(1.0 / 10)
        time.sleep(3.0)
        sub.unregister()
        with lock:
            with_people = sum(1 for m in got if people(m))
            n = len(got)
        rospy.loginfo("compressed_lazy: %d frames sent, %d detection messages, %d with persons",
                      sent, n, with_people)
        self.assertGreater(sent, 30)
        self.assertGreaterEqual(n, 0.9 * sent)
        self.assertGreaterEqual(with_people, 0.5 * n)


if __name__ == "__main__":
    rostest.rosrun("pdt", "compressed_lazy", CompressedLazyTest)
