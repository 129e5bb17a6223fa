"""The malformed-bag suite (issue 12): each case derives a broken bag from a good generated
one, runs pdt_offline on it and records the exit code, the runner's message and what it
left in its output folder. test/pytest/test_malformed_bags.py asserts the expected outcome
of each case; `python -m pdt_faults.malformed` (from scripts/) prints the table.

    python -m pdt_faults.malformed [--out out/malformed] [--runner PATH] [--readme]
"""

from __future__ import annotations

import argparse
import math
import shutil
import struct
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
RUNNER = ROOT / ".ws" / "devel" / "lib" / "pdt" / "pdt_offline"


@dataclass
class Outcome:
    case: str
    code: int
    message: str  # the runner's last stderr line that says what went wrong
    frames: int | None  # frames in frames.csv (None: no frames.csv)
    run_json: bool


def _rewrite(src: Path, dst: Path, edit: Callable) -> None:
    """Copy every message of `src` into `dst` through edit(topic, msg, t) -> [(topic, msg, t)]."""
    import rosbag

    with rosbag.Bag(str(src)) as bi, rosbag.Bag(str(dst), "w") as bo:
        for topic, msg, t in bi.read_messages(raw=False):
            for out in edit(topic, msg, t):
                bo.write(*out)


def _topics():
    from pdt_synth.bagio import TOPICS

    return TOPICS


def truncated(good: Path, dst: Path) -> None:
    """The file cut at 60 %: a recording whose disk filled up (chunks lost, no index)."""
    data = good.read_bytes()
    dst.write_bytes(data[: int(len(data) * 0.6)])


def unindexed(good: Path, dst: Path) -> None:
    """Every chunk intact, the index at the end missing: a recording killed before it closed,
    what `rosbag reindex` repairs."""
    data = good.read_bytes()
    # bag header record (after the 13-byte version line): its index_pos field gives where
    # the connection and chunk-info records start.
    hlen = struct.unpack_from("<i", data, 13)[0]
    header, pos, index_pos = data[17:17 + hlen], 0, None
    while pos < len(header):
        flen = struct.unpack_from("<i", header, pos)[0]
        field = header[pos + 4:pos + 4 + flen]
        name, _, value = field.partition(b"=")
        if name == b"index_pos":
            index_pos = struct.unpack("<Q", value)[0]
        pos += 4 + flen
    assert index_pos, "no index_pos in the bag header"
    patched = bytearray(data[:index_pos])
    # a recording that never closed has index_pos 0 in its header
    off = data.index(b"index_pos=", 17) + len(b"index_pos=")
    patched[off:off + 8] = struct.pack("<Q", 0)
    dst.write_bytes(bytes(patched))


def corrupt_chunk(good: Path, dst: Path) -> None:
    """4 KiB of garbage in the middle of the file (a bad sector): the chunks before it read."""
    data = bytearray(good.read_bytes())
    mid = len(data) // 2
    data[mid:mid + 4096] = b"\xff" * 4096
    dst.write_bytes(bytes(data))


def not_a_bag(good: Path, dst: Path) -> None:
    dst.write_text("this is a CSV file someone named .bag\n1,2,3\n")


def empty(good: Path, dst: Path) -> None:
    import rosbag

    rosbag.Bag(str(dst), "w").close()


def no_images(good: Path, dst: Path) -> None:
    T = _topics()
    _rewrite(good, dst, lambda tp, m, t: [] if tp in (T.rgb, T.depth) else [(tp, m, t)])


def wrong_types(good: Path, dst: Path) -> None:
    """std_msgs/String on the depth and colour topics."""
    from std_msgs.msg import String

    T = _topics()
    _rewrite(good, dst, lambda tp, m, t: [(tp, String(data="not an image"), t)]
             if tp in (T.rgb, T.depth) else [(tp, m, t)])


def zero_size(good: Path, dst: Path) -> None:
    T = _topics()

    def edit(tp, m, t):
        if tp in (T.rgb, T.depth):
            m.width = m.height = m.step = 0
            m.data = b""
        return [(tp, m, t)]
    _rewrite(good, dst, edit)


def short_data(good: Path, dst: Path) -> None:
    """Odd-sized images: the header says 640x480, the depth data holds half of that."""
    T = _topics()

    def edit(tp, m, t):
        if tp == T.depth:
            m.data = m.data[: len(m.data) // 2]
        return [(tp, m, t)]
    _rewrite(good, dst, edit)


def odd_size(good: Path, dst: Path) -> None:
    """Odd-sized images (639x479) with matching camera_info: a valid but unusual size."""
    T = _topics()

    def edit(tp, m, t):
        if tp in (T.rgb, T.depth):
            ch = 3 if tp == T.rgb else 2
            a = np.frombuffer(m.data, np.uint8).reshape(m.height, m.step)
            a = a[:479, :639 * ch]
            m.height, m.width, m.step = 479, 639, 639 * ch
            m.data = a.tobytes()
        elif tp.endswith("camera_info"):
            m.height, m.width = 479, 639
        return [(tp, m, t)]
    _rewrite(good, dst, edit)


def depth_value(value) -> Callable:
    def build(good: Path, dst: Path) -> None:
        T = _topics()

        def edit(tp, m, t):
            if tp == T.depth:
                if math.isnan(value):
                    m.encoding, m.step = "32FC1", m.width * 4
                    m.data = np.full((m.height, m.width), np.nan, np.float32).tobytes()
                else:
                    m.data = bytes(len(m.data))
            return [(tp, m, t)]
        _rewrite(good, dst, edit)
    return build


def out_of_order(good: Path, dst: Path) -> None:
    """The frames' header stamps reversed in the second half (a bag merged from two)."""
    import rospy

    T = _topics()
    import rosbag

    with rosbag.Bag(str(good)) as b:
        stamps = sorted({m.header.stamp.to_nsec() for _, m, _ in b.read_messages([T.depth])})
    half = stamps[len(stamps) // 2:]
    remap = dict(zip(half, reversed(half), strict=True))

    def edit(tp, m, t):
        if tp in (T.rgb, T.depth) or tp.endswith("camera_info"):
            ns = m.header.stamp.to_nsec()
            if ns in remap:
                m.header.stamp = rospy.Time(nsecs=remap[ns])
        return [(tp, m, t)]
    _rewrite(good, dst, edit)


def compressed(good: Path, dst: Path) -> None:
    """Only the compressed topics (png colour, compressedDepth 16UC1), as image_transport
    records them."""
    sys.path.insert(0, str(ROOT / "test" / "pytest"))
    from test_compressed_bag import _compressed_copy

    _compressed_copy(good, dst)


def array_past_record(good: Path, dst: Path) -> None:
    """One camera_info whose D array claims 2^31 elements (a flipped length byte): rosbag
    alone would allocate 16 GB for it. The record structure is sound, so only that message
    is lost (uncompressed chunks, to reach the serialized message)."""
    tp = _topics()

    def edit(topic, m, t):
        if topic == tp.depth_info:
            m.distortion_model, m.D = "pdt_probe", [0.0] * 5  # a marker to find it by
        return [(topic, m, t)]

    _rewrite(good, dst, edit)
    data = bytearray(dst.read_bytes())
    field = b"\x09\x00\x00\x00pdt_probe\x05\x00\x00\x00"
    at = data.find(field, len(data) // 2)
    if at < 0:
        raise RuntimeError("array_past_record: no camera_info D field found")
    data[at + 13:at + 17] = (0x7FFFFFFF).to_bytes(4, "little")
    dst.write_bytes(bytes(data))


CASES: dict[str, Callable[[Path, Path], None]] = {
    "truncated": truncated,
    "unindexed (reindex repairs)": unindexed,
    "corrupt chunk mid-bag": corrupt_chunk,
    "not a bag": not_a_bag,
    "empty": empty,
    "no image topics": no_images,
    "compressed image topics": compressed,
    "wrong message types": wrong_types,
    "zero-size images": zero_size,
    "depth data shorter than its size": short_data,
    "odd-sized images (639x479)": odd_size,
    "depth all 0": depth_value(0),
    "depth all NaN": depth_value(math.nan),
    "stamps out of order": out_of_order,
    "camera_info array past its record": array_past_record,
}


def run_case(name: str, good: Path, work: Path, runner: Path = RUNNER) -> Outcome:
    slug = "".join(c if c.isalnum() else "_" for c in name)
    bag, out = work / f"{slug}.bag", work / f"{slug}_run"
    shutil.rmtree(out, ignore_errors=True)
    CASES[name](good, bag)
    r = subprocess.run([str(runner), str(bag), "--out", str(out)], capture_output=True,
                       text=True, timeout=600)
    lines = [ln.replace(f"{work}/", "") for ln in r.stderr.splitlines() if ln.strip()]
    said = [ln for ln in lines if ln.startswith(("pdt_offline:", "warning:", "WARNING:"))]
    said = said or [ln for ln in lines if ln.startswith("frames processed")]
    frames = None
    if (out / "frames.csv").is_file():
        frames = max(0, len((out / "frames.csv").read_text().splitlines()) - 1)
    return Outcome(name, r.returncode, " ".join((said or lines or [""])[-1].split()), frames,
                   (out / "run.json").is_file())


def good_bag(work: Path) -> Path:
    """A 2 s generated walk_by sequence (15 Hz, 30 frames), the source of every case."""
    from pdt_synth import generate, scenarios

    bag = work / "good.bag"
    if not bag.is_file():
        generate.generate(scenarios.get("walk_by", "eval", 1), bag,
                          generate.Options(rate=15.0, duration=2.0, progress=False))
    return bag


def table(outcomes: list[Outcome]) -> str:
    rows = ["| case | exit | frames written | run.json | message |", "|---|---|---|---|---|"]
    for o in outcomes:
        msg = o.message.replace("|", "\\|")
        rows.append(f"| {o.case} | {o.code} | {'-' if o.frames is None else o.frames} | "
                    f"{'yes' if o.run_json else 'no'} | {msg} |")
    return "\n".join(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "malformed")
    ap.add_argument("--runner", type=Path, default=RUNNER)
    ap.add_argument("--readme", action="store_true", help="write the table into README.md")
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    good = good_bag(a.out)
    outcomes = []
    for i, name in enumerate(CASES):
        print(f"[{i + 1}/{len(CASES)}] {name}", file=sys.stderr)
        outcomes.append(run_case(name, good, a.out, a.runner))
    text = table(outcomes)
    print(text)
    (a.out / "malformed_bags.md").write_text(text + "\n")
    if a.readme:
        from pdt_real.readme import replace_block

        replace_block(ROOT / "README.md", "malformed", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
