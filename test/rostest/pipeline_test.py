#!/usr/bin/env python3
"""Rostest: a generated bag through the full nodelet graph gives detections and tracks on
the ground-truth people, and the offline runner computes the same detections.

The bounds below are regression floors for the short demo sequence (measured on it with
margin), not the project's accuracy targets, which the evaluation benchmark reports.
"""

import csv
import os
import subprocess
import threading
import unittest

import numpy as np
import rosbag
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from graph_play import generate_bag, people, play_into_graph
from pdt.msg import (
    DepthBlobArray,
    DetectedPersonArray,
    MBOTpersonGTData,
    PersonGroundTruthArray,
    TrackedPersonArray,
)
from scipy.optimize import linear_sum_assignment

MATCH_M = 0.5          # a detection is on a person within 0.5 m on the ground (per instance)
MIN_VISIBLE = 0.5      # GT persons counted as "must detect": at least half the body visible
MAX_RANGE_M = 5.0      # ... and within 5 m of the robot
# The graph's floor (on /pdt/blobs) and the runner's (frames.csv) agree within the CSV's
# precision once both have seen the same frames.
SAME_FLOOR_M, SAME_FLOOR_DEG = 5e-6, 5e-5


def floor_gap(blobs, frame):
    """(|height|, |pitch|, |roll|) differences (m, deg, deg) between the graph's floor on a
    DepthBlobArray and the runner's frames.csv row; None when either has none."""
    if blobs is None or frame is None or not frame["camera_height"]:
        return None
    nx, ny, nz, d = blobs.floor_plane  # n = (cos p sin r, -cos p cos r, -sin p), d = height
    pitch = np.degrees(np.arcsin(np.clip(-nz, -1.0, 1.0)))
    roll = np.degrees(np.arctan2(nx, -ny))
    return (abs(d - float(frame["camera_height"])),
            abs(pitch - float(frame["camera_pitch_deg"])),
            abs(roll - float(frame["camera_roll_deg"])))


def without_frames(bag: str, stamps: set, out: str) -> str:
    """A copy of `bag` without the images and camera_infos stamped `stamps` (ns): the frames
    the graph never segmented. The floor filter never forgets exactly: after one frame that
    only the runner saw (dropped at start-up while the subscriptions connect, or under load),
    the two floor states differ by micrometres for seconds (measured on this sequence: a
    blob at the HOG threshold flips at frame 7 when any of frames 0-2 is missing), so the
    runner must see the frames the graph saw."""
    with rosbag.Bag(bag) as src, rosbag.Bag(out, "w") as dst:
        for topic, msg, t in src.read_messages():
            if (msg._type in ("sensor_msgs/Image", "sensor_msgs/CameraInfo")
                    and msg.header.stamp.to_nsec() in stamps):
                continue
            dst.write(topic, msg, t)
    return out


def image_stamps(bag: str) -> set:
    with rosbag.Bag(bag) as src:
        return {m.header.stamp.to_nsec() for _, m, _ in src.read_messages()
                if m._type == "sensor_msgs/Image"}


def counted(person):
    dist = float(np.hypot(person.position_robot.x, person.position_robot.y))
    return person.in_view and person.visible_fraction >= MIN_VISIBLE and dist <= MAX_RANGE_M


def match(gt_xy, det_xy):
    """One-to-one matches within MATCH_M: number of matched pairs."""
    if len(gt_xy) == 0 or len(det_xy) == 0:
        return 0
    cost = np.linalg.norm(np.asarray(gt_xy)[:, None, :] - np.asarray(det_xy)[None, :, :], axis=2)
    rows, cols = linear_sum_assignment(np.where(cost <= MATCH_M, cost, 1e6))
    return int(np.sum(cost[rows, cols] <= MATCH_M))


def score_detections(dets, gt):
    """(TP, FP, relevant) of detection messages against GT messages, both by stamp (ns):
    a must-detect person (counted) matched within MATCH_M is a TP; a detection on nobody
    in view (partly visible people count) is an FP."""
    tp = fp = relevant = 0
    for stamp, msg in dets.items():
        if stamp not in gt:
            continue
        persons = gt[stamp].persons
        must = [(p.position_robot.x, p.position_robot.y) for p in persons if counted(p)]
        anyone = [(p.position_robot.x, p.position_robot.y) for p in persons if p.in_view]
        det_xy = [(d.position.x, d.position.y) for d in people(msg)]
        relevant += len(must)
        tp += match(must, det_xy)
        fp += len(det_xy) - match(anyone, det_xy)
    return tp, fp, relevant


class PipelineTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("pipeline_test")
        cls.bag = generate_bag("pdt_pipeline_")
        cls.tmp = os.path.dirname(cls.bag)
        cls.lock = threading.Lock()
        cls.gt, cls.dets, cls.tracks, cls.estimates = {}, {}, {}, []
        cls.floors = {}
        rospy.Subscriber("/pdt/blobs", DepthBlobArray, cls.keep(cls.floors), queue_size=50)
        rospy.Subscriber("/pdt/gt/persons", PersonGroundTruthArray, cls.keep(cls.gt), queue_size=50)
        rospy.Subscriber("/pdt/detections", DetectedPersonArray, cls.keep(cls.dets), queue_size=50)
        rospy.Subscriber("/pdt/tracks", TrackedPersonArray, cls.keep(cls.tracks), queue_size=50)
        cls.diagnostics = {}
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.keep_status, queue_size=50)
        rospy.Subscriber("/mbot_person_estimated_data", MBOTpersonGTData,
                         lambda m: cls.estimates.append(m), queue_size=50)
        play_into_graph(cls.bag, rospy.get_param("~rate"))

    @classmethod
    def keep_status(cls, msg):
        with cls.lock:
            for s in msg.status:
                cls.diagnostics[s.name] = {kv.key: kv.value for kv in s.values}
                cls.diagnostics[s.name]["_message"] = s.message

    @classmethod
    def keep(cls, table):
        def callback(msg):
            with cls.lock:
                table[msg.header.stamp.to_nsec()] = msg
        return callback

    def test_1_every_frame_detected_on(self):
        frames = len(self.gt)
        self.assertGreater(frames, 100)
        self.assertGreaterEqual(len(self.dets), 0.95 * frames,
                                f"detector output for {len(self.dets)} of {frames} frames")

    def test_2_detections_on_ground_truth_people(self):
        for dets in self.dets.values():
            self.assertEqual(dets.header.frame_id, "base_link")
        tp, fp, relevant = score_detections(self.dets, self.gt)
        precision = tp / max(tp + fp, 1)
        recall = tp / max(relevant, 1)
        rospy.loginfo("pipeline rostest: TP %d FP %d relevant %d precision %.3f recall %.3f",
                      tp, fp, relevant, precision, recall)
        self.assertGreater(relevant, 50)
        self.assertGreaterEqual(precision, 0.9)
        self.assertGreaterEqual(recall, 0.9)

    def test_3_confirmed_tracks_follow_people(self):
        stamps = sorted(s for s in self.tracks if s in self.gt)
        self.assertGreater(len(stamps), 100)
        matched = total = 0
        for stamp in stamps[len(stamps) // 3:]:
            must = [(p.position_robot.x, p.position_robot.y)
                    for p in self.gt[stamp].persons if counted(p)]
            confirmed = [(t.position.x, t.position.y) for t in self.tracks[stamp].tracks
                         if t.state == t.STATE_CONFIRMED]
            total += len(must)
            matched += match(must, confirmed)
        rospy.loginfo("pipeline rostest: %d of %d visible GT persons under a confirmed track",
                      matched, total)
        self.assertGreaterEqual(matched, 0.9 * total)
        self.assertTrue(any(e.foundperson for e in self.estimates),
                        "no estimate on mbot_person_estimated_data had foundperson")

    def test_4_offline_runner_matches_nodelet_graph(self):
        runner = os.path.join(os.environ.get("PDT_WS_DEVEL", ""), "lib", "pdt", "pdt_offline")
        if not os.path.exists(runner):
            runner = subprocess.run(["catkin_find", "--first-only", "pdt", "pdt_offline"],
                                    capture_output=True, text=True).stdout.strip()
        self.assertTrue(runner and os.path.exists(runner), "pdt_offline not built")
        # The frames the graph's segmentation never got (the first stateful stage).
        unseen = image_stamps(self.bag) - set(self.floors)
        self.assertLessEqual(len(unseen), 0.05 * len(self.gt), f"graph never segmented {unseen}")
        bag = self.bag if not unseen else without_frames(
            self.bag, unseen, os.path.join(self.tmp, "as_the_graph_saw_it.bag"))
        out = os.path.join(self.tmp, "run")
        subprocess.run([runner, bag, "--out", out, "--quiet"], check=True)
        offline = {}
        with open(os.path.join(out, "detections.csv")) as f:
            for row in csv.DictReader(f):
                offline.setdefault(int(row["stamp_ns"]), []).append(
                    (float(row["x"]), float(row["y"])))
        with open(os.path.join(out, "frames.csv")) as f:
            frames = {int(row["stamp_ns"]): row for row in csv.DictReader(f)}
        self.assertEqual(set(frames), set(self.floors), "the runner and the graph segmented "
                                                        "different frames")
        dropped = [t for t in frames if t not in self.dets]
        self.assertLessEqual(len(dropped), 0.05 * len(frames), f"graph dropped {dropped}")
        for stamp, dets in self.dets.items():
            self.assertIn(stamp, frames, f"the graph detected on frame {stamp}, which it "
                                         "never segmented")
            gap = floor_gap(self.floors[stamp], frames[stamp])
            self.assertIsNotNone(gap, f"frame {stamp}: no floor from the graph or the runner")
            self.assertLessEqual(gap[0], SAME_FLOOR_M, f"frame {stamp}: floor gap {gap}")
            self.assertLessEqual(max(gap[1:]), SAME_FLOOR_DEG, f"frame {stamp}: floor gap {gap}")
            graph = sorted((round(d.position.x, 3), round(d.position.y, 3))
                           for d in dets.detections)
            mine = sorted((round(x, 3), round(y, 3)) for x, y in offline.get(stamp, []))
            self.assertEqual(len(graph), len(mine), f"frame {stamp}: {graph} vs {mine} "
                                                    f"(graph never segmented {sorted(unseen)})")
            np.testing.assert_allclose(np.array(graph).reshape(-1, 2),
                                       np.array(mine).reshape(-1, 2), atol=2e-3)
        rospy.loginfo("pipeline rostest: runner vs graph: %d frames compared, %d never "
                      "segmented by the graph, %d not detected on", len(self.dets), len(unseen),
                      len(dropped))

    def test_5_every_stage_reports_on_diagnostics(self):
        frames = len(self.gt)
        for stage in ("depth_metric", "segmentation", "blob_filter", "detector", "tracker"):
            found = [v for k, v in self.diagnostics.items() if k.endswith(stage)]
            self.assertEqual(len(found), 1, f"{stage}: statuses {sorted(self.diagnostics)}")
            status = found[0]
            # The last report may precede the last frames by up to its 1 s period (15 frames).
            self.assertGreaterEqual(int(status["frames_in"]), frames - 20, f"{stage}: {status}")
            self.assertGreater(float(status["processing_median_ms"]), 0.0, stage)
            self.assertIn("input_rate_hz", status)
        self.assertIn(self.diagnostics_for("segmentation")["floor_source"], ("fitted", "held"))
        self.assertEqual(self.diagnostics_for("tracker")["camera_view"], "from the detections")
        detector = self.diagnostics_for("detector")
        self.assertEqual(detector["haar_layer"], "on")
        # The shipped config puts the asynchronous cascade at idle priority, which needs no
        # privilege: anything else here is the system refusing it.
        self.assertEqual(detector["haar_worker_priority"], "as configured")
        self.assertGreaterEqual(int(detector["haar_cascade_runs"]),
                                int(detector["haar_results_too_old"]))
        # HOG scored blobs; a window whose picture did not change may get an earlier result.
        self.assertGreater(int(detector["hog_windows_scored"]), 0)
        self.assertIn("hog_windows_reused_unchanged", detector)

    def diagnostics_for(self, stage):
        return next(v for k, v in self.diagnostics.items() if k.endswith(stage))


if __name__ == "__main__":
    rostest.rosrun("pdt", "pipeline_plays_bag", PipelineTest)
