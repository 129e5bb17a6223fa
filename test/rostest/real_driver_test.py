#!/usr/bin/env python3
"""Rostest: the live graph under real-driver behaviour (see real_driver.test).

A generated sequence is published message by message at 15 Hz with its own stamps, twice:
colour stamps jittered 10-30 ms either way from the depth's, camera_info withheld for the
first 30 frames, /tf and /tf_static withheld for the first 45, and the second pass starting
over from the first stamp. Every depth frame must give detections on the ground-truth
people and tracks, in both passes, and the tracker must say it reset.
"""

import random
import threading
import time
import unittest

import rosbag
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from graph_play import generate_bag
from pdt.msg import DetectedPersonArray, TrackedPersonArray
from pipeline_test import score_detections

NO_INFO_FRAMES = 30
NO_TF_FRAMES = 45


class RealDriverTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("real_driver_test")
        bag = generate_bag("pdt_real_driver_")
        cls.lock = threading.Lock()
        cls.dets = [{}, {}]
        cls.tracks = [{}, {}]
        cls.gt = {}
        cls.tracker_status = {}
        cls.statuses = {}
        cls.loop = 0
        rospy.Subscriber("/pdt/detections", DetectedPersonArray, cls.keep(cls.dets),
                         queue_size=50)
        rospy.Subscriber("/pdt/tracks", TrackedPersonArray, cls.keep(cls.tracks), queue_size=50)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.keep_status, queue_size=50)
        cls.sent = cls.replay(bag)

    @classmethod
    def keep(cls, tables):
        def callback(msg):
            with cls.lock:
                tables[cls.loop][msg.header.stamp.to_nsec()] = msg
        return callback

    @classmethod
    def keep_status(cls, msg):
        with cls.lock:
            for s in msg.status:
                values = {kv.key: kv.value for kv in s.values}
                cls.statuses[s.name] = values
                if s.name.endswith("tracker"):
                    cls.tracker_status = values

    @classmethod
    def replay(cls, bag_path):
        msgs = []
        with rosbag.Bag(bag_path) as bag:
            for topic, msg, t in bag.read_messages():
                stamp = msg.header.stamp if hasattr(msg, "header") else None
                msgs.append((t.to_sec(), topic, msg, stamp))
                if topic == "/pdt/gt/persons":
                    cls.gt[msg.header.stamp.to_nsec()] = msg
        pubs = {}
        for _, topic, msg, _ in msgs:
            if topic.startswith("/") and not topic.startswith("/pdt/") and topic not in pubs:
                pubs[topic] = rospy.Publisher(topic, type(msg), queue_size=50,
                                              latch=topic == "/tf_static")

        deadline = time.time() + 60
        while "/pdt/tracks" not in dict(rospy.get_published_topics()):
            if time.time() > deadline:
                raise RuntimeError("the tracker nodelet never advertised /pdt/tracks")
            time.sleep(0.2)
        time.sleep(2.0)
        rng = random.Random(7)
        sent = [0, 0]
        for loop in (0, 1):
            with cls.lock:
                cls.loop = loop
            frame = 0
            t0, w0 = msgs[0][0], time.time()
            for t, topic, msg, stamp in msgs:
                time.sleep(max(0.0, (t - t0) - (time.time() - w0)))
                if msg._type == "sensor_msgs/CameraInfo" and loop == 0 and frame < NO_INFO_FRAMES:
                    continue
                if msg._type == "tf2_msgs/TFMessage" and loop == 0 and frame < NO_TF_FRAMES:
                    continue
                if msg._type == "sensor_msgs/Image" and "rgb" in topic:
                    dt = rng.uniform(0.010, 0.030) * rng.choice((-1, 1))
                    msg.header.stamp = stamp + rospy.Duration.from_sec(dt)  # the bag's, jittered
                if msg._type == "sensor_msgs/Image" and "depth" in topic:
                    frame += 1
                    sent[loop] += 1
                if not topic.startswith("/") or topic.startswith("/pdt/"):
                    continue  # ground truth: read above, not published
                pubs[topic].publish(msg)
            time.sleep(2.0)
        return sent

    def test_1_every_frame_gives_detections_and_tracks_in_both_passes(self):
        for name, values in sorted(self.statuses.items()):
            skipped = {k: v for k, v in values.items() if k.startswith("skipped")}
            rospy.loginfo("real_driver %s: frames_in %s %s", name, values.get("frames_in"),
                          skipped)
        for loop in (0, 1):
            sent = self.sent[loop]
            rospy.loginfo("real_driver pass %d: %d depth frames, %d detection and %d track "
                          "messages", loop, sent, len(self.dets[loop]), len(self.tracks[loop]))
            self.assertGreater(sent, 60)
            # At most the frame in flight at the jump and the last one may be missing.
            self.assertGreaterEqual(len(self.dets[loop]), sent - 2, f"pass {loop}")
            self.assertGreaterEqual(len(self.tracks[loop]), sent - 2, f"pass {loop}")

    def test_2_detections_on_the_people_in_both_passes(self):
        for loop in (0, 1):
            tp, fp, relevant = score_detections(self.dets[loop], self.gt)
            rospy.loginfo("real_driver pass %d: TP %d FP %d relevant %d", loop, tp, fp, relevant)
            self.assertGreater(relevant, 30, f"pass {loop}")
            self.assertGreaterEqual(tp / max(tp + fp, 1), 0.9, f"pass {loop}")
            self.assertGreaterEqual(tp / relevant, 0.8, f"pass {loop}")

    def test_3_confirmed_tracks_after_the_jump_back(self):
        confirmed = sum(1 for m in self.tracks[1].values()
                        if any(t.state == t.STATE_CONFIRMED for t in m.tracks))
        self.assertGreater(confirmed, 0.5 * len(self.tracks[1]))
        self.assertGreaterEqual(int(self.tracker_status.get("resets_time_went_back", 0)), 1,
                                self.tracker_status)


if __name__ == "__main__":
    rostest.rosrun("pdt", "real_driver", RealDriverTest)
