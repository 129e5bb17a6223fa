#!/usr/bin/env python3
"""pdt's Python API on a real Kinect frame: detect the people in PCL's five_people.pcd
(../shared/data/real) with the shipped config and draw them with matplotlib.

    .venv/bin/python examples/detect_real_frame.py [--pcd FILE] [--out PNG]
"""

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import pdt  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "scripts"))
from pdt_real.sources import read_pcd  # noqa: E402  (an organized PCD -> BGR, depth, K)

COLOURS = {"hog": "lime", "haar": "orange", "head_shoulders": "cyan", "depth": "magenta"}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pcd", type=Path, default=REPO.parent / "shared/data/real/five_people.pcd")
    ap.add_argument("--out", type=Path, default=REPO / "out/examples/five_people_detections.png")
    a = ap.parse_args(argv)

    frame = read_pcd(a.pcd)
    h, w = frame.depth_m.shape
    detector = pdt.PersonDetector.from_config()
    persons = detector.detect(frame.bgr, frame.depth_m, pdt.Camera(*frame.K, w, h))

    for p in persons:
        print(p)
    f = persons.floor
    print(f"{len(persons)} persons in {persons.timings['call']:.1f} ms; floor {f['source']}: "
          f"camera {f['camera_height']:.2f} m high, pitch {f['pitch_deg']:.1f} deg")

    fig, ax = plt.subplots(figsize=(8, 6))
    ax.imshow(frame.bgr[..., ::-1])
    for p in persons:
        x, y, bw, bh = p.bbox
        c = COLOURS[p.layer]
        ax.add_patch(patches.Rectangle((x, y), bw, bh, fill=False, lw=2, ec=c))
        ax.text(x, y - 4, f"{p.layer} {p.confidence:.2f}\n{p.position_camera[2]:.2f} m",
                color=c, fontsize=8, va="bottom")
    ax.set_title(f"pdt on {a.pcd.name} (REAL frame, shipped config): {len(persons)} persons")
    ax.axis("off")
    a.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.out, dpi=100, bbox_inches="tight")
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
