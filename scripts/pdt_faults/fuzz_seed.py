"""Seed inputs of the fuzz targets (scripts/fuzz.sh): a tiny ISR-layout bag for
pdt_fuzz_bag_input (2 frames of 16x12 depth and colour, camera_info, odometry, tf_static;
uncompressed chunks, so that mutations reach the records rather than an lz4 stream).

    python -m pdt_faults.fuzz_seed OUT_DIR
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np


def tiny_bag(path: Path, frames: int = 2, width: int = 16, height: int = 12) -> None:
    import rosbag
    import rospy
    from geometry_msgs.msg import TransformStamped
    from nav_msgs.msg import Odometry
    from pdt_synth.bagio import TOPICS
    from sensor_msgs.msg import CameraInfo, Image
    from tf2_msgs.msg import TFMessage

    rng = np.random.default_rng(0)
    with rosbag.Bag(str(path), "w") as bag:
        t0 = rospy.Time(1000)
        tf = TransformStamped()
        tf.header.stamp, tf.header.frame_id = t0, "base_link"
        tf.child_frame_id = "camera_depth_optical_frame"
        tf.transform.translation.z = 1.1
        tf.transform.rotation.x, tf.transform.rotation.y = -0.5, 0.5
        tf.transform.rotation.z, tf.transform.rotation.w = -0.5, 0.5
        bag.write(TOPICS.tf_static, TFMessage(transforms=[tf]), t0)
        for i in range(frames):
            t = t0 + rospy.Duration(i / 15.0)
            depth = Image(height=height, width=width, encoding="16UC1", step=2 * width)
            depth.header.stamp, depth.header.frame_id = t, "camera_depth_optical_frame"
            depth.data = rng.integers(500, 4000, (height, width), dtype=np.uint16).tobytes()
            rgb = Image(height=height, width=width, encoding="bgr8", step=3 * width)
            rgb.header = depth.header
            rgb.data = rng.integers(0, 255, (height, width, 3), dtype=np.uint8).tobytes()
            info = CameraInfo(height=height, width=width)
            info.header = depth.header
            info.K = [width * 0.82, 0, width / 2 - 0.5, 0, width * 0.82, height / 2 - 0.5, 0, 0, 1]
            odom = Odometry()
            odom.header.stamp, odom.header.frame_id = t, "odom"
            odom.pose.pose.position.x = 0.05 * i
            odom.pose.pose.orientation.w = 1.0
            bag.write(TOPICS.depth, depth, t)
            bag.write(TOPICS.rgb, rgb, t)
            bag.write(TOPICS.depth_info, info, t)
            bag.write(TOPICS.odom, odom, t)


def main(argv=None) -> int:
    out = Path((argv or sys.argv[1:])[0])
    out.mkdir(parents=True, exist_ok=True)
    tiny_bag(out / "tiny_isr.bag")
    return 0


if __name__ == "__main__":
    sys.exit(main())
