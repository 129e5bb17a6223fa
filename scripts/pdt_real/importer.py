"""pdt_import_real: write the real frames as ISR-layout bags with per-person GT.

    pdt_import_real --out out/real [--data DIR] [--repeat 10] [--force]

One bag per source frame (five_people.bag, no_people_desk.bag, office_no_people.bag,
uc3m_<name>.bag, tue_<stamp>.bag), the frame repeated --repeat times at 15 Hz, in the layout
of the synthetic bags (scripts/pdt_synth/bagio.py; lz4 via python3-rosbag):
/mbot06/camera/rgb/image_raw (bgr8), /mbot06/camera/depth_registered/image_raw (16UC1 mm,
0 = no depth), both camera_info topics, /pdt/gt/persons. No /tf, no odometry (the sources
have none). GT: centroid_camera, bbox, in_view, visible_fraction, height (NaN if unknown);
position_world, position_robot and robot_pose_world are NaN: the world pose is unknown.
Also writes OUT/index.json (bag -> source, group, persons, notes). Bags present and newer
than the sources and annotations are kept (cached) unless --force.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict
from pathlib import Path

import numpy as np

from . import gtbuild, paths, sources

RATE_HZ = 15.0
REPEAT = 10
T0_NS = 1_000_000_000_000  # stamp of frame 0 of sources without a stamp (1000 s)
GROUPS = ("five_people", "uc3m", "tue", "no-person")


def samples(data: Path):
    """Yield (bag stem, group, loader) for every real frame, without reading it yet."""
    yield "five_people", "five_people", lambda: sources.read_pcd(data / "five_people.pcd")
    for n in ("no_people_desk", "office_no_people"):
        yield n, "no-person", (lambda n=n: sources.read_pcd(data / f"{n}.pcd"))
    u = data / "uc3m_lab"
    for n in sources.uc3m_names(u):
        yield f"uc3m_{n}", "uc3m", (lambda n=n: sources.read_uc3m(u, n))
    for b in sorted((data / "tue_hsr").glob("*.bag")):
        yield f"tue_{b.stem}", "tue", (lambda b=b: sources.read_tue(b))


def ground_truth(stem: str, frame: sources.RealFrame, ann: dict, heights: dict):
    if stem == "five_people":
        return gtbuild.persons_five_people(frame, ann)
    if stem.startswith("tue_"):
        return gtbuild.persons_tue(frame, ann)
    if stem.startswith("uc3m_"):
        return gtbuild.persons_uc3m(frame, ann, heights)
    return []


def depth_mm(depth_m: np.ndarray) -> np.ndarray:
    d = np.where(np.isfinite(depth_m), np.round(depth_m * 1000.0), 0.0)
    return np.clip(d, 0, 65535).astype(np.uint16)


def _camera_info(msgs, frame: sources.RealFrame, stamp, seq):
    from pdt_synth.bagio import FRAMES

    fx, fy, cx, cy = frame.K
    h, w = frame.depth_m.shape
    return msgs.CameraInfo(
        header=msgs.Header(seq=seq, stamp=stamp, frame_id=FRAMES.rgb_optical), height=h,
        width=w, distortion_model="plumb_bob", D=list(frame.D),
        K=[fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0], R=[1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0],
        P=[fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0])


def gt_message(persons, stamp, seq):
    from pdt_synth import msgs

    PG, PGA = msgs.person_gt_classes()
    nan = math.nan
    m = PGA()
    m.header = msgs.Header(seq=seq, stamp=stamp, frame_id="world")
    m.robot_pose_world = msgs.Pose(position=msgs.Point(nan, nan, nan),
                                   orientation=msgs.Quaternion(nan, nan, nan, nan))
    for p in persons:
        g = PG()
        g.person_id = p.person_id
        g.position_world = msgs.Point(nan, nan, nan)
        g.heading_world = nan
        g.position_robot = msgs.Point(nan, nan, nan)
        g.centroid_camera = msgs.Point(*p.centroid)
        g.height = p.height
        g.posture = p.posture
        g.in_view = True
        g.visible_fraction = p.visible_fraction
        g.bbox_x, g.bbox_y, g.bbox_width, g.bbox_height = (int(v) for v in p.bbox)
        m.persons.append(g)
    return m


def write_bag(path: Path, frame: sources.RealFrame, persons, repeat: int = REPEAT):
    import genpy
    from pdt_synth import msgbuild, msgs
    from pdt_synth.bagio import TOPICS, BagWriter

    t0 = frame.stamp_ns if frame.stamp_ns else T0_NS
    dmm = depth_mm(frame.depth_m)
    tmp = path.with_suffix(".bag.part")
    with BagWriter(tmp) as w:
        for i in range(repeat):
            st = genpy.Time(*divmod(t0 + int(round(i * 1e9 / RATE_HZ)), 1_000_000_000))
            info = _camera_info(msgs, frame, st, i)
            w.write(TOPICS.rgb_info, info, st)
            w.write(TOPICS.depth_info, info, st)
            w.write(TOPICS.rgb, msgbuild.image_bgr8(frame.bgr, st, i), st)
            w.write(TOPICS.depth, msgbuild.image_depth16(dmm, st, i), st)
            w.write(TOPICS.persons_gt, gt_message(persons, st, i), st)
    tmp.replace(path)


def _fresh(bag: Path, deps: list[Path]) -> bool:
    return bag.is_file() and all(bag.stat().st_mtime >= d.stat().st_mtime for d in deps
                                 if d.exists())


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="pdt_import_real", description=__doc__.split("\n\n")[0],
                                epilog=__doc__.split("\n\n", 2)[2],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, required=True, help="output folder (created)")
    p.add_argument("--data", type=Path, default=None,
                   help="real data folder (default $PDT_SHARED_DATA/real, else "
                   "<repo>/../shared/data/real)")
    p.add_argument("--repeat", type=int, default=REPEAT,
                   help=f"times each frame is written, at 15 Hz (default {REPEAT})")
    p.add_argument("--only", default=None, help="comma-separated bag stems to import")
    p.add_argument("--force", action="store_true", help="rewrite bags that are up to date")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def main(argv=None) -> int:
    opt = parser().parse_args(argv)
    data = opt.data or paths.real_dir()
    if not data.is_dir():
        print(f"pdt_import_real: no real data folder {data} (set PDT_SHARED_DATA)",
              file=sys.stderr)
        return 2
    from tqdm import tqdm

    ann = gtbuild.load_annotations()
    hfile = data / "uc3m_lab" / "person_heights.txt"
    heights = sources.read_heights(hfile) if hfile.is_file() else {}
    todo = list(samples(data))
    if opt.only:
        keep = set(opt.only.split(","))
        todo = [t for t in todo if t[0] in keep]
    opt.out.mkdir(parents=True, exist_ok=True)
    index_path = opt.out / "index.json"
    index = json.loads(index_path.read_text()) if index_path.is_file() else {}
    deps = [gtbuild.ANNOTATIONS, Path(__file__), Path(gtbuild.__file__),
            Path(sources.__file__)]
    written = cached = 0
    bar = tqdm(todo, desc="importing", unit="bag", disable=opt.quiet, file=sys.stderr)
    for stem, group, load in bar:
        bar.set_postfix_str(stem)
        bag = opt.out / f"{stem}.bag"
        if not opt.force and stem in index and _fresh(bag, deps):
            cached += 1
            continue
        frame = load()
        persons = ground_truth(stem, frame, ann, heights)
        write_bag(bag, frame, persons, opt.repeat)
        if not persons:  # e.g. uc3m_empty_lab: a no-person frame whatever its source
            group = "no-person"
        index[stem] = dict(bag=bag.name, group=group, source=stem.split("_")[0], frames=opt.repeat,
                           K=list(frame.K), persons=[asdict(p) for p in persons],
                           notes={k: v for k, v in frame.notes.items()})
        written += 1
    bar.close()
    index_path.write_text(json.dumps(index, indent=1, default=str))
    by_group = {g: [s for s, v in index.items() if v["group"] == g] for g in GROUPS}
    print(f"pdt_import_real: {written} written, {cached} cached, in {opt.out}")
    for g, stems in by_group.items():
        n = sum(len(index[s]["persons"]) for s in stems)
        print(f"  {g:12s} {len(stems):2d} bags, {n:2d} persons")
    return 0
