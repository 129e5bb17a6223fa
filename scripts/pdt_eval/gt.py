"""Ground truth from a bag, and matching it to runner frames by stamp.

Two sources (both optional in a bag; the real ISR bags have only the second):
- /pdt/gt/persons (pdt/PersonGroundTruthArray): every person every frame, exact, with the
  GT robot pose (synthetic bags);
- mbot_person_gt_data (read_dsr_dataset/MBOTpersonGTData): the ISR stereo GT of ONE person
  and the robot, world frame. A frame is valid only if foundperson and foundMBOT are true
  and the person is not at the stereo system's failure value (x > 8 and y < -4).

Bags are read with python3-rosbag, which builds message classes from the bag's own
definitions, so no pdt or read_dsr_dataset package needs to be built or sourced.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

PERSONS_TOPIC = "/pdt/gt/persons"
ISR_TOPIC = "mbot_person_gt_data"
RGB_TOPIC = "/mbot06/camera/rgb/image_raw"
STAMP_TOL_NS = 40_000_000  # 40 ms: less than one frame at 15 Hz (67 ms), 30 Hz (33 ms) + jitter


def yaw_of(q) -> float:
    """Yaw (rotation about z) of a geometry_msgs/Quaternion-like object."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _stamp_ns(msg, bag_t) -> int:
    s = msg.header.stamp
    ns = int(s.secs) * 1_000_000_000 + int(s.nsecs)
    return ns if ns > 0 else int(bag_t.to_nsec())  # unstamped message: use the bag time


def _open(path):
    import rosbag

    return rosbag.Bag(str(path))


def bag_topics(path: str | Path) -> dict[str, tuple[str, int]]:
    with _open(path) as bag:
        info = bag.get_type_and_topic_info().topics
    return {t: (v.msg_type, v.message_count) for t, v in info.items()}


@dataclass
class PersonsGT:
    """frames: one row per GT frame (stamp_ns, robot_x, robot_y, robot_yaw);
    persons: one row per person per frame (stamp_ns, person_id, wx, wy, rx, ry, in_view,
    vis, bbox_x, bbox_y, bbox_w, bbox_h, posture)."""

    frames: pd.DataFrame
    persons: pd.DataFrame


PERSON_COLS = ["stamp_ns", "person_id", "wx", "wy", "rx", "ry", "in_view", "vis", "bbox_x",
               "bbox_y", "bbox_w", "bbox_h", "posture"]


def read_persons_gt(path: str | Path, topic: str = PERSONS_TOPIC) -> PersonsGT | None:
    """The per-person GT of a bag, or None if the bag has no such topic."""
    frames, persons = [], []
    with _open(path) as bag:
        if topic not in bag.get_type_and_topic_info().topics:
            return None
        for _, m, t in bag.read_messages(topics=[topic]):
            ns = _stamp_ns(m, t)
            p = m.robot_pose_world
            frames.append((ns, p.position.x, p.position.y, yaw_of(p.orientation)))
            for g in m.persons:
                persons.append((ns, int(g.person_id), g.position_world.x, g.position_world.y,
                                g.position_robot.x, g.position_robot.y, bool(g.in_view),
                                float(g.visible_fraction), int(g.bbox_x), int(g.bbox_y),
                                int(g.bbox_width), int(g.bbox_height), int(g.posture)))
    f = pd.DataFrame(frames, columns=["stamp_ns", "robot_x", "robot_y", "robot_yaw"])
    f = f.drop_duplicates("stamp_ns").sort_values("stamp_ns", ignore_index=True)
    return PersonsGT(f, pd.DataFrame(persons, columns=PERSON_COLS))


def isr_failure(x, y):
    """The ISR stereo GT's failure value ('pixel (0,0)'): x > 8 and y < -4."""
    return (np.asarray(x) > 8.0) & (np.asarray(y) < -4.0)


ISR_COLS = ["stamp_ns", "found_person", "found_robot", "robot_x", "robot_y", "robot_yaw",
            "person_x", "person_y", "failure", "valid"]


def read_isr_gt(path: str | Path, topic: str = ISR_TOPIC) -> pd.DataFrame | None:
    """Every ISR GT message of a bag, one row each, with `valid` (usable for evaluation) and
    `failure` (person at the failure value) flags; None if the bag lacks the topic.
    Use valid_isr() for the rows to evaluate on."""
    rows = []
    with _open(path) as bag:
        if topic not in bag.get_type_and_topic_info().topics:
            return None
        for _, m, t in bag.read_messages(topics=[topic]):
            r, p = m.poseMBOT.pose, m.posePerson.pose
            rows.append((_stamp_ns(m, t), bool(m.foundperson), bool(m.foundMBOT), r.position.x,
                         r.position.y, yaw_of(r.orientation), p.position.x, p.position.y))
    df = pd.DataFrame(rows, columns=ISR_COLS[:-2])
    df["failure"] = isr_failure(df["person_x"], df["person_y"])
    df["valid"] = df["found_person"] & df["found_robot"] & ~df["failure"]
    return df.sort_values("stamp_ns", ignore_index=True)


def valid_isr(df: pd.DataFrame) -> pd.DataFrame:
    return df[df["valid"]].reset_index(drop=True)


def isr_counts(df: pd.DataFrame) -> dict:
    """How many ISR GT messages were discarded, and why (reasons may overlap)."""
    return dict(messages=int(len(df)), valid=int(df["valid"].sum()),
                no_person=int((~df["found_person"]).sum()),
                no_robot=int((~df["found_robot"]).sum()),
                failure_value=int(df["failure"].sum()),
                failure_value_with_foundperson=int((df["failure"] & df["found_person"]).sum()))


def match_stamps(query_ns, ref_ns, tol_ns: int = STAMP_TOL_NS) -> np.ndarray:
    """For each query stamp, the index of the nearest reference stamp within tol_ns, else -1.
    ref_ns must be sorted ascending."""
    q = np.asarray(query_ns, dtype=np.int64)
    r = np.asarray(ref_ns, dtype=np.int64)
    out = np.full(len(q), -1, dtype=np.int64)
    if len(r) == 0 or len(q) == 0:
        return out
    hi = np.clip(np.searchsorted(r, q), 0, len(r) - 1)
    lo = np.clip(hi - 1, 0, len(r) - 1)
    d_hi, d_lo = np.abs(r[hi] - q), np.abs(r[lo] - q)
    best = np.where(d_lo <= d_hi, lo, hi)
    ok = np.minimum(d_lo, d_hi) <= tol_ns
    out[ok] = best[ok]
    return out


def read_images(path: str | Path, stamps_ns, topic: str = RGB_TOPIC,
                tol_ns: int = STAMP_TOL_NS) -> dict[int, np.ndarray]:
    """BGR images (uint8 HxWx3) of the frames nearest the given stamps: {stamp: image}.
    Decodes bgr8 / rgb8 / mono8 / bgra8 / rgba8 without cv_bridge."""
    want = np.sort(np.asarray(list(stamps_ns), dtype=np.int64))
    found: dict[int, tuple[int, np.ndarray]] = {}
    if len(want) == 0:
        return {}
    with _open(path) as bag:
        if topic not in bag.get_type_and_topic_info().topics:
            return {}
        for _, m, t in bag.read_messages(topics=[topic]):
            ns = _stamp_ns(m, t)
            k = match_stamps([ns], want, tol_ns)[0]
            if k < 0:
                if ns > want[-1] + tol_ns:
                    break
                continue
            d = abs(ns - int(want[k]))
            if int(want[k]) in found and found[int(want[k])][0] <= d:
                continue
            img = decode_image(m)
            if img is not None:
                found[int(want[k])] = (d, img)
    return {k: v[1] for k, v in found.items()}


def decode_image(m) -> np.ndarray | None:
    enc = m.encoding.lower()
    ch = {"bgr8": 3, "rgb8": 3, "mono8": 1, "bgra8": 4, "rgba8": 4}.get(enc)
    if ch is None:
        return None
    a = np.frombuffer(m.data, np.uint8).reshape(m.height, m.step)[:, :m.width * ch]
    a = a.reshape(m.height, m.width, ch)
    if enc == "rgb8":
        a = a[:, :, ::-1]
    elif enc == "mono8":
        a = np.repeat(a, 3, axis=2)
    elif enc == "bgra8":
        a = a[:, :, :3]
    elif enc == "rgba8":
        a = a[:, :, 2::-1]
    return np.ascontiguousarray(a)
