"""Shared by the rostests: generate a sequence, play a bag into the nodelet graph once the
graph is up."""

import glob
import os
import subprocess
import sys
import tempfile
import time

import rospy

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")


def people(msg) -> list:
    """The entries of a DetectedPersonArray that are people: DETECTOR_DEPTH entries are
    unverified blobs sent for the tracker's support, not detections."""
    return [d for d in msg.detections if d.detector != d.DETECTOR_DEPTH]


def generate_bag(prefix: str) -> str:
    """The test's ~scenario (eval split, ~duration seconds) generated into a fresh temporary
    folder; returns the bag's path."""
    tmp = tempfile.mkdtemp(prefix=prefix)
    subprocess.run([sys.executable, os.path.join(SCRIPTS, "pdt_generate"),
                    rospy.get_param("~scenario"), "--split", "eval", "--quiet",
                    "--duration", str(rospy.get_param("~duration")), "--out", tmp],
                   check=True, stdout=subprocess.DEVNULL)
    return glob.glob(os.path.join(tmp, "*.bag"))[0]


def wait_for_graph(timeout: float = 60.0) -> None:
    """Waits until the tracker nodelet advertises /pdt/tracks (the last stage)."""
    deadline = time.time() + timeout
    while "/pdt/tracks" not in dict(rospy.get_published_topics()):
        if time.time() > deadline:
            raise RuntimeError("the tracker nodelet never advertised /pdt/tracks")
        time.sleep(0.2)


def play_into_graph(bag: str, rate: float, timeout: float = 60.0) -> None:
    """Waits for the graph (wait_for_graph), plays `bag` at `rate`, and gives the graph 3 s
    to finish the last frames."""
    wait_for_graph(timeout)
    time.sleep(2.0)  # subscriptions settle before the first message
    # --delay: rosbag play advertises each topic and publishes at once, before the graph's
    # subscribers have connected to it, so the first messages of some topics but not of
    # others could be lost, and the graph would start on another frame from run to run.
    subprocess.run(["rosbag", "play", "-q", "--delay", "0.5", "-r", str(rate), bag], check=True)
    time.sleep(3.0)
