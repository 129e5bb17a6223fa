"""Build the bag's ROS messages from numpy data (images, poses, GT records)."""

from __future__ import annotations

import numpy as np
from genpy import Time

from . import msgs
from .bagio import FRAMES
from .odometry import yaw_to_quaternion
from .types import CameraMount, Intrinsics

# Kinect/openni convention: camera_link (x fwd, z up) -> optical (z fwd, x right, y down)
OPTICAL_Q = (-0.5, 0.5, -0.5, 0.5)
UNMEASURED_VAR = 1e6  # covariance for a DOF the sensor does not observe (z, roll, pitch)


def header(stamp: Time, frame_id: str, seq: int = 0) -> msgs.Header:
    return msgs.Header(seq=seq, stamp=stamp, frame_id=frame_id)


def image_bgr8(bgr: np.ndarray, stamp: Time, seq: int) -> msgs.Image:
    h, w = bgr.shape[:2]
    return msgs.Image(header=header(stamp, FRAMES.rgb_optical, seq), height=h, width=w,
                      encoding="bgr8", is_bigendian=0, step=3 * w,
                      data=np.ascontiguousarray(bgr, dtype=np.uint8).tobytes())


def image_depth16(depth_mm: np.ndarray, stamp: Time, seq: int) -> msgs.Image:
    """16UC1 millimetres (openni's depth_registered convention), little endian."""
    h, w = depth_mm.shape
    return msgs.Image(header=header(stamp, FRAMES.rgb_optical, seq), height=h, width=w,
                      encoding="16UC1", is_bigendian=0, step=2 * w,
                      data=np.ascontiguousarray(depth_mm, dtype="<u2").tobytes())


def camera_info(intr: Intrinsics, stamp: Time, seq: int) -> msgs.CameraInfo:
    k = [intr.fx, 0.0, intr.cx, 0.0, intr.fy, intr.cy, 0.0, 0.0, 1.0]
    p = [intr.fx, 0.0, intr.cx, 0.0, 0.0, intr.fy, intr.cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return msgs.CameraInfo(header=header(stamp, FRAMES.rgb_optical, seq), height=intr.height,
                           width=intr.width, distortion_model="plumb_bob", D=[0.0] * 5, K=k,
                           R=[1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0], P=p)


def pose_msg(x: float, y: float, yaw: float, z: float = 0.0) -> msgs.Pose:
    return msgs.Pose(position=msgs.Point(x, y, z), orientation=msgs.Quaternion(
        *yaw_to_quaternion(yaw)))


def _planar_cov(var_xy_yaw) -> list[float]:
    """6x6 row-major covariance of (x, y, z, roll, pitch, yaw) from x, y, yaw variances."""
    c = np.diag([var_xy_yaw[0], var_xy_yaw[1], UNMEASURED_VAR, UNMEASURED_VAR,
                 UNMEASURED_VAR, var_xy_yaw[2]])
    return c.ravel().tolist()


def odometry(pose, twist, pose_var, twist_var, stamp: Time, seq: int) -> msgs.Odometry:
    """nav_msgs/Odometry in `odom`; twist (vx, vy, wz) is in base_link as REP 105 says."""
    m = msgs.Odometry(header=header(stamp, FRAMES.odom, seq), child_frame_id=FRAMES.base)
    m.pose.pose = pose_msg(*pose)
    m.pose.covariance = _planar_cov(pose_var)
    m.twist.twist.linear = msgs.Vector3(twist[0], twist[1], 0.0)
    m.twist.twist.angular = msgs.Vector3(0.0, 0.0, twist[2])
    m.twist.covariance = _planar_cov(twist_var)
    return m


def transform(parent: str, child: str, xyz, quat, stamp: Time) -> msgs.TransformStamped:
    return msgs.TransformStamped(header=header(stamp, parent), child_frame_id=child,
                                 transform=msgs.Transform(msgs.Vector3(*xyz),
                                                          msgs.Quaternion(*quat)))


def tf_odom(pose, stamp: Time) -> msgs.TFMessage:
    q = yaw_to_quaternion(pose[2])
    return msgs.TFMessage([transform(FRAMES.odom, FRAMES.base, (pose[0], pose[1], 0.0), q,
                                     stamp)])


def mount_quaternion(mount: CameraMount) -> tuple[float, float, float, float]:
    """camera_link in base_link: pitched down by tilt_deg (positive pitch = nose down)."""
    half = np.deg2rad(mount.tilt_deg) / 2
    return (0.0, float(np.sin(half)), 0.0, float(np.cos(half)))


def tf_static(mount: CameraMount, stamp: Time) -> msgs.TFMessage:
    return msgs.TFMessage([
        transform(FRAMES.base, FRAMES.camera, (mount.x, mount.y, mount.z),
                  mount_quaternion(mount), stamp),
        transform(FRAMES.camera, FRAMES.rgb_optical, (0.0, 0.0, 0.0), OPTICAL_Q, stamp),
        transform(FRAMES.camera, FRAMES.depth_optical, (0.0, 0.0, 0.0), OPTICAL_Q, stamp),
    ])


def pose_with_cov(pose: msgs.Pose, var_xy: float, var_yaw: float) -> msgs.PoseWithCovariance:
    return msgs.PoseWithCovariance(pose=pose, covariance=_planar_cov((var_xy, var_xy, var_yaw)))
