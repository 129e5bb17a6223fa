#!/usr/bin/env python3
"""Rostest: with asynchronous Haar (the launch default), a person whom only Haar finds gets a
confirmed track from the Haar detections, and that track keeps one id over the sequence."""

import os
import subprocess
import sys
import tempfile
import threading
import unittest

import rospy
import rostest
from graph_play import play_into_graph
from pdt.msg import DetectedPerson, DetectedPersonArray, TrackedPersonArray

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
REAL = os.environ.get("PDT_SHARED_DATA", os.path.join(HERE, "..", "..", "..", "shared", "data"))


class HaarAsyncTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("haar_async_test")
        cls.missing = not os.path.isdir(os.path.join(REAL, "real", "tue_hsr"))
        if cls.missing:
            return
        cls.tmp = tempfile.mkdtemp(prefix="pdt_haar_async_")
        source = rospy.get_param("~source")
        subprocess.run([sys.executable, os.path.join(SCRIPTS, "pdt_import_real"), "--out",
                        cls.tmp, "--only", source, "--repeat", str(rospy.get_param("~repeat")),
                        "--data", os.path.join(REAL, "real"), "--quiet"], check=True)
        cls.lock = threading.Lock()
        cls.dets, cls.tracks = [], []
        rospy.Subscriber("/pdt/detections", DetectedPersonArray, cls.keep(cls.dets),
                         queue_size=100)
        rospy.Subscriber("/pdt/tracks", TrackedPersonArray, cls.keep(cls.tracks), queue_size=100)
        assert rospy.get_param("/pdt/detector/haar/asynchronous") is True
        play_into_graph(os.path.join(cls.tmp, source + ".bag"), rospy.get_param("~rate"))

    @classmethod
    def keep(cls, table):
        def callback(msg):
            with cls.lock:
                table.append(msg)
        return callback

    def setUp(self):
        if self.missing:
            msg = f"real data missing: {REAL}/real/tue_hsr"
            if os.environ.get("CI"):
                self.fail(msg)  # CI has ../shared: a missing copy is a broken checkout
            self.skipTest(msg)

    def test_1_only_haar_finds_the_person(self):
        layers = [d.detector for m in self.dets for d in m.detections]
        rospy.loginfo("haar_async: %d frames, %d detections, %d by Haar", len(self.dets),
                      len(layers), layers.count(DetectedPerson.DETECTOR_HAAR))
        self.assertGreater(len(self.dets), 60)
        self.assertNotIn(DetectedPerson.DETECTOR_HOG, layers)  # the premise of the test
        # Asynchronous: a frame's result arrives on a later frame, and not on every frame.
        self.assertGreaterEqual(layers.count(DetectedPerson.DETECTOR_HAAR), 0.5 * len(self.dets))

    def test_2_haar_keeps_one_confirmed_track(self):
        confirmed = [[t.track_id for t in m.tracks if t.state == t.STATE_CONFIRMED]
                     for m in self.tracks]
        ids = {i for frame in confirmed for i in frame}
        first = next(k for k, frame in enumerate(confirmed + [[0]]) if frame)
        rospy.loginfo("haar_async: confirmed from frame %d of %d, ids %s", first,
                      len(confirmed), sorted(ids))
        self.assertEqual(len(ids), 1, f"confirmed ids {sorted(ids)}")
        self.assertLess(first, 15)  # confirm_hits 4 of 5, plus the one-frame Haar delay
        held = sum(1 for frame in confirmed[first:] if frame)
        self.assertGreaterEqual(held, 0.9 * (len(confirmed) - first))


if __name__ == "__main__":
    rostest.rosrun("pdt", "haar_async_keeps_track", HaarAsyncTest)
