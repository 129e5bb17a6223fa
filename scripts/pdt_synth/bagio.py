"""Bag layout (topics, frames) and lz4 bag writing / reading.

Written with python3-rosbag, whose lz4 chunks ROS's own C++ and Python readers accept (the
`rosbags` writer's lz4 frames are rejected by them; see docs/ros-on-debian.md). Readback
helpers exist for both python3-rosbag and `rosbags`, so tests can check that both accept
every bag.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import genpy
import rosbag


@dataclass(frozen=True)
class Topics:
    """The ISR dataset's topic names (robot mbot06), plus our exact GT."""

    rgb: str = "/mbot06/camera/rgb/image_raw"
    depth: str = "/mbot06/camera/depth_registered/image_raw"
    rgb_info: str = "/mbot06/camera/rgb/camera_info"
    depth_info: str = "/mbot06/camera/depth_registered/camera_info"
    odom: str = "/mbot06/odom"
    tf: str = "/tf"
    tf_static: str = "/tf_static"
    isr_gt: str = "mbot_person_gt_data"
    persons_gt: str = "/pdt/gt/persons"


@dataclass(frozen=True)
class Frames:
    world: str = "world"
    odom: str = "odom"
    base: str = "base_link"
    camera: str = "camera_link"
    rgb_optical: str = "camera_rgb_optical_frame"
    depth_optical: str = "camera_depth_optical_frame"


TOPICS = Topics()
FRAMES = Frames()


class BagWriter:
    """lz4 bag writer; `write_latched` gives a connection the latching=1 header (tf_static)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._bag = rosbag.Bag(str(self.path), "w", compression="lz4")

    def write(self, topic: str, msg, stamp: genpy.Time):
        self._bag.write(topic, msg, stamp)

    def write_latched(self, topic: str, msg, stamp: genpy.Time):
        header = {
            "topic": topic,
            "type": msg._type,
            "md5sum": msg._md5sum,
            "message_definition": msg._full_text,
            "callerid": "/pdt_generate",
            "latching": "1",
        }
        self._bag.write(topic, msg, stamp, connection_header=header)

    def close(self):
        self._bag.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def summary_rosbag(path: str | Path) -> dict:
    """{topic: (type, count)} and connection headers, read with python3-rosbag."""
    with rosbag.Bag(str(path)) as bag:
        info = bag.get_type_and_topic_info()
        topics = {t: (v.msg_type, v.message_count) for t, v in info.topics.items()}
        headers = {c.topic: {k: v.decode() if isinstance(v, bytes) else v
                             for k, v in c.header.items()} for c in bag._get_connections()}
        compression = bag.get_compression_info().compression
    return dict(topics=topics, headers=headers, compression=compression)


def read_rosbags(path: str | Path, topics: list[str] | None = None):
    """Yield (topic, msgtype, timestamp_ns, message) with the `rosbags` library.

    Types are registered from the bag's own connection definitions, since rosbags' Noetic
    typestore lacks tf2_msgs/TFMessage and knows nothing of our message types.
    """
    from rosbags.rosbag1 import Reader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC)
    with Reader(str(path)) as reader:
        add = {}
        for c in reader.connections:
            if c.msgtype not in store.types:
                add.update(get_types_from_msg(c.msgdef.data, c.msgtype))
        store.register(add)
        conns = [c for c in reader.connections if topics is None or c.topic in topics]
        for c, ts, raw in reader.messages(connections=conns):
            yield c.topic, c.msgtype, ts, store.deserialize_ros1(raw, c.msgtype)
