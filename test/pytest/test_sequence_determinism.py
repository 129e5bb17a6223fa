"""Same scenario and seed -> byte-identical messages; another seed -> other images."""

import hashlib

import rosbag
from pdt_synth.bagio import TOPICS
from seqgen import short_bag


def _digests(path):
    out = {}
    with rosbag.Bag(str(path)) as b:
        for topic, raw, _ in b.read_messages(raw=True):
            out.setdefault(topic, hashlib.sha256())
            out[topic].update(raw[1])
    return {t: h.hexdigest() for t, h in out.items()}


def test_same_seed_same_bytes_other_seed_other_images(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    (tmp_path / "c").mkdir()
    a = _digests(short_bag(tmp_path / "a", "demo", "train", 2.0, 5.0)[0])
    b = _digests(short_bag(tmp_path / "b", "demo", "train", 2.0, 5.0)[0])
    c = _digests(short_bag(tmp_path / "c", "demo", "train", 2.0, 5.0, seed=4242)[0])
    assert a == b
    for topic in (TOPICS.rgb, TOPICS.depth, TOPICS.odom):
        assert a[topic] != c[topic]
