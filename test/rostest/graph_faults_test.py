#!/usr/bin/env python3
"""Rostest: the live graph under faults (see graph_faults.test).

The sequence is published at 15 Hz with its own stamps. Phases by sequence time:
  [0, 5) s   no camera_info, no /tf, no /tf_static
  [5, 10) s  odometry at 1 Hz only
  [10, 14) s no odometry
  [14, 17) s everything
  [17, end)  the remaining frames as a burst: 100 frames in 1 s
then the manager is killed (SIGKILL) and the whole sequence is published again once the
respawned graph advertises its outputs.
"""

import os
import signal
import threading
import time
import unittest
import xmlrpc.client

import rosbag
import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from graph_play import generate_bag, people
from pdt.msg import DetectedPersonArray, TrackedPersonArray

NO_CAMERA_UNTIL = 5.0
ODOM_1HZ_UNTIL = 10.0
NO_ODOM_UNTIL = 14.0
BURST_FROM = 17.0
BURST_FRAMES = 100
LOST_FRAMES = 3  # person detections the faults may cost against the fault-free pass


def manager_pid():
    """The nodelet manager's pid, from its own XML-RPC API (None: not running)."""
    try:
        master = rosgraph.Master("/graph_faults_test")
        uri = master.lookupNode("/pdt_manager")
        return xmlrpc.client.ServerProxy(uri).getPid("/graph_faults_test")[2]
    except Exception:  # noqa: BLE001 (not registered yet, or its API is gone)
        return None


class GraphFaultsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("graph_faults_test")
        cls.bag = generate_bag("pdt_graph_faults_")
        cls.lock = threading.Lock()
        cls.passes = [dict(dets={}, tracks={}), dict(dets={}, tracks={})]
        cls.current = 0
        cls.diag = []  # (sequence time, status name, level, values)
        cls.seq_time = 0.0
        rospy.Subscriber("/pdt/detections", DetectedPersonArray, cls.keep("dets"),
                         queue_size=200)
        rospy.Subscriber("/pdt/tracks", TrackedPersonArray, cls.keep("tracks"), queue_size=200)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.keep_status, queue_size=50)
        cls.msgs = cls.read(cls.bag)
        cls.gt_visible = cls.read_gt_visible(cls.bag)
        cls.pubs = {}
        for _, topic, msg in cls.msgs:
            if topic not in cls.pubs:
                cls.pubs[topic] = rospy.Publisher(topic, type(msg), queue_size=200,
                                                  latch=topic == "/tf_static")
        cls.wait_for_graph()
        cls.pid_before = manager_pid()
        cls.sent = [cls.replay(faults=True), 0]
        time.sleep(3.0)  # the burst drains
        cls.pid_after_burst = manager_pid()
        os.kill(cls.pid_after_burst, signal.SIGKILL)
        time.sleep(2.0)
        cls.wait_for_graph(respawned_from=cls.pid_after_burst)
        cls.pid_respawned = manager_pid()
        with cls.lock:
            cls.current = 1
        cls.sent[1] = cls.replay(faults=False)
        time.sleep(2.0)

    @classmethod
    def read(cls, bag_path):
        msgs = []
        with rosbag.Bag(bag_path) as bag:
            for topic, msg, t in bag.read_messages():
                if topic.startswith("/") and not topic.startswith("/pdt/"):
                    msgs.append((t.to_sec(), topic, msg))
        return msgs

    @staticmethod
    def read_gt_visible(bag_path, min_visible=0.4):
        """Bag times of the GT frames in which a person is in view, at least min_visible of
        the body (the evaluation's relevant frames)."""
        with rosbag.Bag(bag_path) as bag:
            return [t.to_sec() for _, m, t in bag.read_messages(topics=["/pdt/gt/persons"])
                    if any(p.in_view and p.visible_fraction >= min_visible for p in m.persons)]

    @classmethod
    def keep(cls, table):
        def callback(msg):
            with cls.lock:
                cls.passes[cls.current][table][msg.header.stamp.to_nsec()] = msg
        return callback

    @classmethod
    def keep_status(cls, msg):
        with cls.lock:
            for s in msg.status:
                cls.diag.append((cls.seq_time, cls.current, s.name, s.level,
                                 {kv.key: kv.value for kv in s.values}))

    @classmethod
    def wait_for_graph(cls, respawned_from=None, timeout=90.0):
        deadline = time.time() + timeout
        while True:
            pid = manager_pid()
            published = dict(rospy.get_published_topics())
            if (pid is not None and pid != respawned_from and "/pdt/tracks" in published
                    and cls.tracker_subscribed() and cls.camera_connected()):
                break
            if time.time() > deadline:
                raise RuntimeError(f"the graph did not come up (manager pid {pid})")
            time.sleep(0.5)
        time.sleep(3.0)  # every loader has loaded its nodelet

    @classmethod
    def camera_connected(cls):
        """The stages subscribe lazily, from the tracker back to the first one: once the
        graph has connected to this test's image publishers, the chain is complete and no
        frame published from then on is lost to a connection still being made."""
        images = [pub for topic, pub in cls.pubs.items() if topic.endswith("image_raw")]
        return bool(images) and all(pub.get_num_connections() > 0 for pub in images)

    @staticmethod
    def tracker_subscribed():
        _, subs, _ = rosgraph.Master("/graph_faults_test").getSystemState()
        return any(topic == "/pdt/detections" for topic, _ in subs)

    @classmethod
    def replay(cls, faults):
        t0, w0 = cls.msgs[0][0], time.time()
        depth_frames, burst_start_wall, burst_sent = 0, None, 0
        last_odom_second = -1
        held_static = []
        for t, topic, msg in cls.msgs:
            st = t - t0
            with cls.lock:
                cls.seq_time = st
            if faults and st >= BURST_FROM:
                burst_start_wall = burst_start_wall or time.time()
                if msg._type == "sensor_msgs/Image" and "depth" in topic:
                    burst_sent += 1
                    if burst_sent > BURST_FRAMES:
                        break
                # 100 frames in 1 s: about 10 ms per frame
                time.sleep(max(0.0, burst_start_wall + burst_sent / BURST_FRAMES - time.time()))
            else:
                time.sleep(max(0.0, st - (time.time() - w0)))
            if faults and st < NO_CAMERA_UNTIL and msg._type in (
                    "sensor_msgs/CameraInfo", "tf2_msgs/TFMessage"):
                if topic == "/tf_static":
                    held_static.append(msg)  # sent when the camera "comes up"
                continue
            if held_static and st >= NO_CAMERA_UNTIL:
                for m in held_static:
                    cls.pubs["/tf_static"].publish(m)
                held_static = []
            if faults and msg._type == "nav_msgs/Odometry":
                if NO_ODOM_UNTIL > st >= ODOM_1HZ_UNTIL:
                    continue
                if ODOM_1HZ_UNTIL > st >= NO_CAMERA_UNTIL:
                    if int(st) == last_odom_second:
                        continue
                    last_odom_second = int(st)
            if msg._type == "sensor_msgs/Image" and "depth" in topic:
                depth_frames += 1
            cls.pubs[topic].publish(msg)
        return depth_frames

    def seq_stamps(self, p, table, lo, hi):
        t0 = self.msgs[0][0]  # the generated bags stamp every message with its bag time
        return {k: m for k, m in self.passes[p][table].items() if lo <= k * 1e-9 - t0 < hi}

    def frames_between(self, lo, hi):
        t0 = self.msgs[0][0]
        return sum(1 for t, topic, m in self.msgs
                   if m._type == "sensor_msgs/Image" and "depth" in topic and lo <= t - t0 < hi)

    def statuses(self, suffix, lo, hi, p=0):
        return [(lvl, v) for st, pp, name, lvl, v in self.diag
                if pp == p and name.endswith(suffix) and lo <= st < hi]

    def test_1_detections_and_tracks_keep_coming_through_the_faults(self):
        """Every frame gives a detection and a track message, and the faults cost (almost)
        no person detection against the second, fault-free pass over the same frames."""
        for lo, hi, what in ((0.0, NO_CAMERA_UNTIL, "no camera_info, no tf"),
                             (NO_CAMERA_UNTIL, ODOM_1HZ_UNTIL, "odometry at 1 Hz"),
                             (ODOM_1HZ_UNTIL, NO_ODOM_UNTIL, "no odometry"),
                             (NO_ODOM_UNTIL, BURST_FROM, "everything")):
            n = self.frames_between(lo, hi)
            dets = self.seq_stamps(0, "dets", lo, hi)
            tracks = len(self.seq_stamps(0, "tracks", lo, hi))
            with_person = sum(1 for m in dets.values() if people(m))
            reference = sum(1 for m in self.seq_stamps(1, "dets", lo, hi).values()
                            if people(m))
            rospy.loginfo("graph_faults %s: %d frames, %d detection and %d track messages, "
                          "%d with a person (fault-free pass: %d)", what, n, len(dets), tracks,
                          with_person, reference)
            self.assertGreaterEqual(len(dets), n - 2, what)
            self.assertGreaterEqual(tracks, n - 2, what)
            self.assertGreaterEqual(with_person, reference - LOST_FRAMES, what)
            # The person is there to be lost: in view in most frames (the bag's GT), and found
            # by the fault-free pass in several times the LOST_FRAMES the faulted pass may
            # lose. (In the no-odometry phase a close person seen from the side with the legs
            # cut: HOG and the profile find him in 13 of 60 frames, all in view; the count is
            # 18, with 5 frames of a head-and-shoulders false positive on the fridge's corner
            # beside him. It was 24 before 2026-12-20, when the head-breadth test removed 6
            # of those 11 false positive frames; code before 2026-12-19 found 33 because a
            # stray floor fit, held 10 s against a right tf, happened to stretch the window.)
            t0 = self.msgs[0][0]
            visible = sum(1 for t in self.gt_visible if lo <= t - t0 < hi)
            self.assertGreater(visible, 0.6 * n, what)
            self.assertGreaterEqual(reference, 4 * LOST_FRAMES, what)

    def test_2_diagnostics_say_what_is_missing(self):
        early = self.statuses("segmentation", 1.0, NO_CAMERA_UNTIL)
        late = self.statuses("segmentation", NO_CAMERA_UNTIL + 2.0, BURST_FROM)
        self.assertTrue(early and late, "no segmentation status on /diagnostics")
        self.assertTrue(any(v.get("intrinsics", "").startswith("fallback") and
                            v.get("mounting_source", "").startswith("camera.yaml: no tf") and
                            lvl >= DiagnosticStatus.WARN for lvl, v in early), early[-1])
        self.assertEqual(late[-1][1].get("intrinsics"), "camera_info", late[-1])
        self.assertEqual(late[-1][1].get("mounting_source"), "tf", late[-1])
        before = self.statuses("tracker", NO_CAMERA_UNTIL - 1.0, NO_CAMERA_UNTIL + 0.9)
        after = self.statuses("tracker", NO_ODOM_UNTIL, BURST_FROM)
        self.assertTrue(before and after, "no tracker status on /diagnostics")
        missing = int(after[-1][1]["frames_without_odometry"]) - \
            int(before[-1][1]["frames_without_odometry"])
        rospy.loginfo("graph_faults: %d frames without odometry reported", missing)
        # 1 Hz odometry is stale (odom_stale_time 0.5 s) half of each second; none for 4 s
        self.assertGreater(missing, 0.5 * self.frames_between(ODOM_1HZ_UNTIL, NO_ODOM_UNTIL))

    def confirmed_ids(self, p, lo, hi):
        ids = []
        for _, m in sorted(self.seq_stamps(p, "tracks", lo, hi).items()):
            confirmed = [t.track_id for t in m.tracks if t.state == t.STATE_CONFIRMED]
            if confirmed:
                ids.append(min(confirmed))
        return ids

    def test_3_the_person_stays_tracked_with_slow_odometry(self):
        """1 Hz odometry is extrapolated with its twist (odom_extrapolate_time), so the
        person keeps a confirmed track in at least 90 % of the frames in which the fault-free
        pass has one. (A turn
        that starts between two messages can still make a second track on the person: the
        ids are logged, not asserted.)"""
        ids = self.confirmed_ids(0, NO_CAMERA_UNTIL, ODOM_1HZ_UNTIL)
        reference = self.confirmed_ids(1, NO_CAMERA_UNTIL, ODOM_1HZ_UNTIL)
        rospy.loginfo("graph_faults 1 Hz odometry: confirmed in %d frames, ids %s (fault-free "
                      "pass: %d frames, ids %s)", len(ids), sorted(set(ids)), len(reference),
                      sorted(set(reference)))
        per_second = [(len(self.confirmed_ids(0, t, t + 1.0)),
                       len(self.confirmed_ids(1, t, t + 1.0)))
                      for t in range(int(NO_CAMERA_UNTIL), int(ODOM_1HZ_UNTIL))]
        rospy.loginfo("graph_faults 1 Hz odometry per second (faults, fault-free): %s", per_second)
        self.assertGreater(len(reference), 40)
        self.assertGreaterEqual(len(ids), 0.9 * len(reference))

    def test_4_no_odometry_is_reported_and_recovered_without_a_reset(self):
        """Without odometry the tracker predicts without ego-motion; when odometry returns
        tracking goes on as in the fault-free pass (confirmed tracks, ids counting on from
        before: no reset of its state)."""
        before = self.confirmed_ids(0, NO_CAMERA_UNTIL, ODOM_1HZ_UNTIL)
        after = self.confirmed_ids(0, NO_ODOM_UNTIL, BURST_FROM)
        reference = self.confirmed_ids(1, NO_ODOM_UNTIL, BURST_FROM)
        rospy.loginfo("graph_faults odometry back: confirmed in %d frames (fault-free pass %d)",
                      len(after), len(reference))
        self.assertGreaterEqual(len(after), 0.9 * len(reference))
        self.assertGreaterEqual(min(after), min(before))
        tracker = self.statuses("tracker", NO_ODOM_UNTIL, BURST_FROM)
        self.assertEqual(int(tracker[-1][1]["resets_time_went_back"]), 0)

    def test_5_the_burst_does_not_take_the_manager_down(self):
        self.assertIsNotNone(self.pid_before)
        self.assertEqual(self.pid_after_burst, self.pid_before)
        burst = self.seq_stamps(0, "dets", BURST_FROM, 1e9)
        rospy.loginfo("graph_faults burst: %d of %d frames got detections", len(burst),
                      BURST_FRAMES)
        self.assertGreater(len(burst), 10)

    def test_6_tracks_come_back_after_the_manager_is_respawned(self):
        self.assertIsNotNone(self.pid_respawned)
        self.assertNotEqual(self.pid_respawned, self.pid_after_burst)
        n = self.sent[1]
        tracks = self.passes[1]["tracks"]
        steady = self.confirmed_ids(1, NO_ODOM_UNTIL, BURST_FROM)
        rospy.loginfo("graph_faults after respawn: %d frames, %d track messages, confirmed "
                      "in %d of %d steady frames", n, len(tracks), len(steady),
                      self.frames_between(NO_ODOM_UNTIL, BURST_FROM))
        self.assertGreaterEqual(len(tracks), n - 2)
        self.assertGreaterEqual(len(steady), 0.9 * self.frames_between(NO_ODOM_UNTIL, BURST_FROM))


if __name__ == "__main__":
    rostest.rosrun("pdt", "graph_faults", GraphFaultsTest)
