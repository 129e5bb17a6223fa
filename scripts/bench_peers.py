#!/usr/bin/env python3
"""Peers benchmark (issue 11): pdt beside PCL's GroundBasedPeopleDetectionApp and OpenCV's
full-frame HOG and Haar, on the same frames, in one run, on one core: the REAL frames of
../shared/data/real (imported by scripts/pdt_import_real) and a sample of the SYNTHETIC
evaluation split. Prints per method and data set the median and p90 ms per frame and the
per-person precision and recall (camera-frame matching, pdt_eval/camera.py), the speed
ratios against pdt, and writes a plot and a JSON.

    python scripts/bench_peers.py [--synthetic-bags out/eval2/bags] [--per-bag 4]
        [--runs 4] [--core 1] [--out out/bench/peers]

Needs the built workspace (scripts/setup.sh): .ws/devel/lib/pdt/pdt_bench_peers.
"""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pandas as pd
import rosbag

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
from pdt_bench.steal import cpu_times, steal_fraction, steal_note  # noqa: E402
from pdt_eval.camera import match_frame  # noqa: E402

BENCH = ROOT / ".ws/devel/lib/pdt/pdt_bench_peers"
# PCL's own test gives this floor for five_people.pcd (test_people_groundBasedPeopleDetectionApp).
PCL_FIVE_PEOPLE_FLOOR = "-0.0103586,0.997011,0.0765573,-1.26614"
METHODS = ["pdt", "pcl_gbpd", "pcl_gbpd_ransac", "hog_full", "haar_full"]


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--real", default=str(ROOT / "out/real"))
    p.add_argument("--synthetic-bags", default=str(ROOT / "out/eval2/bags"))
    p.add_argument("--per-bag", type=int, default=4, help="synthetic frames per bag")
    p.add_argument("--runs", type=int, default=4, help="runs per frame and method (first: warm-up)")
    p.add_argument("--core", type=int, default=1)
    p.add_argument("--out", default=str(ROOT / "out/bench/peers"))
    return p.parse_args()


def as_images(rgb, depth):
    a = np.frombuffer(rgb.data, np.uint8).reshape(rgb.height, rgb.width, -1)
    bgr = a[..., ::-1] if rgb.encoding == "rgb8" else a
    if depth.encoding in ("16UC1", "mono16"):
        mm = np.frombuffer(depth.data, np.uint16).reshape(depth.height, depth.width)
    else:
        m = np.frombuffer(depth.data, np.float32).reshape(depth.height, depth.width)
        mm = np.where(np.isfinite(m) & (m > 0), np.round(m * 1000.0), 0).astype(np.uint16)
    return np.ascontiguousarray(bgr[..., :3]), mm


def frames_of(bag_path, picks, name):
    """[(id, bgr, depth_mm, K, gt rows)] for the picked depth frame indices of one bag."""
    with rosbag.Bag(str(bag_path)) as bag:
        info = bag.get_type_and_topic_info().topics
        images = [t for t, v in info.items() if v.msg_type == "sensor_msgs/Image"]
        depth_t = next(t for t in images if "depth" in t)
        rgb_t = next(t for t in images if "rgb" in t or "color" in t)
        info_t = next((t for t, v in info.items() if v.msg_type == "sensor_msgs/CameraInfo"
                       and "depth" in t), None)
        by_stamp, gt, K = {}, {}, None
        for topic, m, _ in bag.read_messages(topics=[depth_t, rgb_t, "/pdt/gt/persons"]
                                             + ([info_t] if info_t else [])):
            if topic == info_t:
                K = K or (m.K[0], m.K[4], m.K[2], m.K[5])
            elif topic == "/pdt/gt/persons":
                gt[m.header.stamp.to_nsec()] = m
            else:
                by_stamp.setdefault(m.header.stamp.to_nsec(), {})[topic] = m
        depth_stamps = sorted(s for s, v in by_stamp.items() if depth_t in v)
        rgb_stamps = np.array(sorted(s for s, v in by_stamp.items() if rgb_t in v))
    out = []
    for i in picks:
        if i >= len(depth_stamps):
            break
        s = depth_stamps[i]
        r = rgb_stamps[np.argmin(np.abs(rgb_stamps - s))]
        g = gt.get(s)
        if g is None:
            continue
        bgr, mm = as_images(by_stamp[r][rgb_t], by_stamp[s][depth_t])
        rows = [(p.centroid_camera.x, p.centroid_camera.y, p.centroid_camera.z,
                 p.visible_fraction, p.in_view) for p in g.persons]
        out.append((f"{name}@{i}", bgr, mm, K or (525.0, 525.0, 319.5, 239.5), rows))
    return out


def build_frames(args, out):
    subprocess.run([sys.executable, str(ROOT / "scripts/pdt_import_real"), "--out", args.real],
                   check=True, stdout=subprocess.DEVNULL)
    index = json.loads((Path(args.real) / "index.json").read_text())
    sets = {}
    for name, entry in index.items():
        sets.setdefault("REAL", []).extend(
            (f, name) for f in frames_of(Path(args.real) / entry["bag"], [0], name))
    bags = sorted(Path(args.synthetic_bags).glob("*_eval.bag"))
    if not bags:
        sys.exit(f"bench_peers: no *_eval.bag in {args.synthetic_bags} "
                 "(bash scripts/evaluate_split.sh generates them)")
    for bag in bags:
        picks = [30 + 50 * k for k in range(args.per_bag)]
        sets.setdefault("SYNTHETIC", []).extend(
            (f, bag.stem) for f in frames_of(bag, picks, bag.stem))
    fdir = out / "frames"
    fdir.mkdir(parents=True, exist_ok=True)
    lines, gt, group = [], {}, {}
    for set_name, frames in sets.items():
        for (fid, bgr, mm, K, rows), name in frames:
            stem = fid.replace("@", "_")
            cv2.imwrite(str(fdir / f"{stem}_rgb.png"), bgr)
            cv2.imwrite(str(fdir / f"{stem}_depth.png"), mm)
            floor = PCL_FIVE_PEOPLE_FLOOR if name == "five_people" else "-"
            lines.append(f"{fid}\t{fdir / (stem + '_rgb.png')}\t{fdir / (stem + '_depth.png')}\t"
                         f"{K[0]}\t{K[1]}\t{K[2]}\t{K[3]}\t{floor}")
            gt[fid], group[fid] = rows, set_name
            if name == "five_people":  # the frame PCL's test uses: its floor is known
                group[fid + "#"] = "REAL five_people"
    (out / "frames.tsv").write_text("\n".join(lines) + "\n")
    return gt, group


def score(dets, gt, group):
    """{(set, method): dict(frames, ms median/p90, tp, fp, fn, precision, recall)}."""
    res = {}
    timing = dets[dets["run"] > 0].groupby(["frame", "method", "run"])[["ms", "ms_haar"]].first()
    per_frame_ms = timing.groupby(["frame", "method"]).median()
    last = dets[dets["run"] == dets["run"].max()]
    for (fid, method), ms in per_frame_ms.iterrows():
        d = last[(last["frame"] == fid) & (last["method"] == method)].dropna(subset=["cx"])
        rows = np.array(gt[fid], float).reshape(-1, 5)
        r = match_frame(d[["cx", "cy", "cz"]].to_numpy(float), rows[:, :3], rows[:, 3],
                        rows[:, 4].astype(bool))
        for set_name in (group[fid], group.get(fid + "#")):
            if set_name is None:
                continue
            acc = res.setdefault((set_name, method), dict(ms=[], haar=[], tp=0, fp=0, fn=0))
            acc["ms"].append(ms["ms"])
            acc["haar"].append(ms["ms_haar"])
            for k in ("tp", "fp", "fn"):
                acc[k] += r[k]
    for acc in res.values():
        acc["frames"] = len(acc["ms"])
        acc["median_ms"] = float(np.median(acc["ms"]))
        acc["p90_ms"] = float(np.percentile(acc["ms"], 90))
        acc["haar_median_ms"] = float(np.median(acc["haar"]))
        acc["precision"] = acc["tp"] / max(acc["tp"] + acc["fp"], 1)
        acc["recall"] = acc["tp"] / max(acc["tp"] + acc["fn"], 1)
        del acc["ms"], acc["haar"]
    return res


def report(res, out, core, steal):
    lines = [f"Peers on one core (core {core}), same frames, one run; ms per frame = median over "
             "runs 2..N of each frame; pdt's Haar (synchronous here) is reported apart, off "
             "the critical path as in the graph",
             "",
             "| data | method | frames | median ms | p90 ms | pdt faster by (median) | TP | FP | "
             "FN | precision | recall |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for set_name in ("REAL five_people", "REAL", "SYNTHETIC"):
        base = res.get((set_name, "pdt"))
        for m in METHODS:
            a = res.get((set_name, m))
            if not a:
                continue
            ratio = a["median_ms"] / base["median_ms"] if base else float("nan")
            name = m if m != "pdt" else f"pdt (+ Haar {a['haar_median_ms']:.2f} ms median)"
            lines.append(f"| {set_name} | {name} | {a['frames']} | {a['median_ms']:.2f} | "
                         f"{a['p90_ms']:.2f} | {ratio:.1f}x | {a['tp']} | {a['fp']} | {a['fn']} "
                         f"| {a['precision']:.3f} | {a['recall']:.3f} |")
    lines += ["", steal_note(steal)]
    text = "\n".join(lines)
    print(text)
    (out / "peers.md").write_text(text + "\n")
    (out / "peers.json").write_text(json.dumps({f"{k[0]}/{k[1]}": v for k, v in res.items()},
                                               indent=1))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, set_name in zip(axes, ("REAL", "SYNTHETIC"), strict=True):
        ms = [res[(set_name, m)]["median_ms"] for m in METHODS if (set_name, m) in res]
        names = [m for m in METHODS if (set_name, m) in res]
        bars = ax.bar(names, ms, color=["tab:green"] + ["tab:grey"] * (len(names) - 1))
        ax.set_yscale("log")
        ax.set_ylabel("ms per frame (median, one core)")
        ax.set_title(f"{set_name} frames")
        for b, m in zip(bars, names, strict=True):
            a = res[(set_name, m)]
            ax.annotate(f"P {a['precision']:.2f}\nR {a['recall']:.2f}",
                        (b.get_x() + b.get_width() / 2, b.get_height()), ha="center",
                        va="bottom", fontsize=8)
        ax.tick_params(axis="x", rotation=30)
    fig.tight_layout()
    fig.savefig(out / "peers.png", dpi=110)
    print(f"written: {out / 'peers.md'}, {out / 'peers.png'}")


def main():
    args = parse_args()
    if not BENCH.is_file():
        sys.exit(f"bench_peers: {BENCH} not built (bash scripts/test.sh or scripts/setup.sh)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    gt, group = build_frames(args, out)
    print(f"[bench peers] {len(gt)} frames ({sum(g == 'REAL' for g in group.values())} real); "
          f"{args.runs} runs per method on core {args.core}", flush=True)
    cmd = ["taskset", "-c", str(args.core), str(BENCH), str(out / "frames.tsv"),
           str(out / "raw.csv"), "--runs", str(args.runs)]
    host0 = cpu_times()
    subprocess.run(cmd, check=True, env=dict(os.environ))
    steal = steal_fraction(host0, cpu_times())
    report(score(pd.read_csv(out / "raw.csv"), gt, group), out, args.core, steal)


if __name__ == "__main__":
    main()
