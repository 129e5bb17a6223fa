#!/usr/bin/env python3
"""Rostest: pdt/LatencyBench replays a generated bag inside pdt's manager at two rates, and
the CSV it writes has every frame's /pdt/detections and /pdt/tracks arrival; an unreadable
bag gives its .error file and leaves the manager serving."""

import os
import subprocess
import time
import unittest

import numpy as np
import rospy
import rostest
from graph_play import generate_bag, wait_for_graph

FRAMES = 20
RATES = [15.0, 30.0]


def load_bench(name, params, tmp):
    for key, value in params.items():
        rospy.set_param(f"/{name}/{key}", value)
    return subprocess.Popen(["rosrun", "nodelet", "nodelet", "load", "pdt/LatencyBench",
                             "/pdt_manager", f"__name:={name}"],
                            stdout=open(os.path.join(tmp, f"{name}.log"), "w"),
                            stderr=subprocess.STDOUT)


def wait_for(path, timeout):
    deadline = time.time() + timeout
    while not os.path.exists(path):
        if time.time() > deadline:
            return False
        time.sleep(0.5)
    return True


class LatencyBenchTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("latency_bench_test")
        cls.bag = generate_bag("pdt_latency_bench_")
        cls.tmp = os.path.dirname(cls.bag)
        wait_for_graph()

    def test_every_frame_gets_detections_and_tracks_and_a_bad_bag_an_error(self):
        out = os.path.join(self.tmp, "frames.csv")
        loader = load_bench("pdt_latency_bench", {"bag": self.bag, "frames": FRAMES,
                                                  "rates": RATES, "output": out,
                                                  "start_delay": 2.0}, self.tmp)
        try:
            self.assertTrue(wait_for(out, 90), f"no {out}; error file: "
                            f"{os.path.exists(out + '.error')}")
        finally:
            loader.terminate()
            loader.wait(timeout=30)
        rows = np.genfromtxt(out, delimiter=",", names=True)
        self.assertEqual(rows.size, FRAMES * len(RATES))
        self.assertEqual(sorted(set(rows["rate_hz"].tolist())), RATES)
        self.assertEqual(len(set(rows["stamp_ns"].tolist())), rows.size)  # restamped
        for name in ("detections_s", "tracks_s"):
            self.assertTrue(np.all(np.isfinite(rows[name])), f"{name}: frames without output")
            latency = rows[name] - rows["sent_s"]
            self.assertTrue(np.all(latency > 0.0), name)
            self.assertTrue(np.all(latency < 1.0), f"{name}: max {latency.max():.3f} s")
        cpu = np.genfromtxt(out + ".cpu.csv", delimiter=",", names=True, ndmin=1)
        self.assertEqual(cpu["rate_hz"].tolist(), RATES)
        self.assertTrue(np.all(cpu["wall_s"] > FRAMES / np.array(RATES)))
        self.assertTrue(np.all(cpu["process_cpu_s"] > cpu["source_cpu_s"]))

        bad_out = os.path.join(self.tmp, "bad.csv")
        bad = load_bench("pdt_latency_bench_bad", {"bag": os.path.join(self.tmp, "none.bag"),
                                                   "output": bad_out}, self.tmp)
        try:
            self.assertTrue(wait_for(bad_out + ".error", 30))
        finally:
            bad.terminate()
            bad.wait(timeout=30)
        self.assertIn("none.bag", open(bad_out + ".error").read())
        self.assertFalse(os.path.exists(bad_out))
        # The manager still serves: it lists its nodelets.
        listing = subprocess.run(["rosservice", "call", "/pdt_manager/list"],
                                 capture_output=True, text=True, timeout=30)
        self.assertIn("/pdt/tracker", listing.stdout)


if __name__ == "__main__":
    rostest.rosrun("pdt", "latency_bench_in_manager", LatencyBenchTest)
