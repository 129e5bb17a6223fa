"""Shared by the rostests: play a bag into the nodelet graph once the graph is up."""

import subprocess
import time

import rospy


def play_into_graph(bag: str, rate: float, timeout: float = 60.0) -> None:
    """Waits until the tracker nodelet advertises /pdt/tracks (the last stage), plays `bag`
    at `rate`, and gives the graph 3 s to finish the last frames."""
    deadline = time.time() + timeout
    while "/pdt/tracks" not in dict(rospy.get_published_topics()):
        if time.time() > deadline:
            raise RuntimeError("the tracker nodelet never advertised /pdt/tracks")
        time.sleep(0.2)
    time.sleep(2.0)  # subscriptions settle before the first message
    subprocess.run(["rosbag", "play", "-q", "-r", str(rate), bag], check=True)
    time.sleep(3.0)
