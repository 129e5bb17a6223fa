"""Why was a real person missed? Runs the shipped detector (Python API, config/*.yaml) on
each real frame as its bag does (the frame repeated, so the floor tracker settles) and draws
the last run: ground-truth boxes, every blob with its fate (accepted with its HOG score,
rejected with the filter's reason) and the detections.

    python -m pdt_real.explain [--only STEM ...] [--out out/real/explain]   (from scripts/)

Prints one line per blob and writes OUT/<stem>.png. Validation only: nothing here tunes.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import pdt  # noqa: E402

from . import importer, paths, sources  # noqa: E402

LAYER_COLOURS = {"hog": "lime", "haar": "orange", "head_shoulders": "cyan", "depth": "magenta"}


def run_frame(detector, frame: sources.RealFrame, repeat: int):
    h, w = frame.depth_m.shape
    cam = pdt.Camera(*frame.K, w, h)
    result = None
    for i in range(repeat):
        result = detector.detect(frame.bgr, frame.depth_m, cam, stamp=i / importer.RATE_HZ,
                                 explain=i == repeat - 1)
    return result


def describe(stem: str, gt, result) -> list[str]:
    f = result.floor
    lines = [f"{stem}: {len(gt)} GT, {len(result)} detected; floor {f['source']} "
             f"{f['camera_height']:.2f} m {f['pitch_deg']:.1f} deg"]
    for g in gt:
        lines.append(f"  GT {g.person_id} bbox {g.bbox} z {g.centroid[2]:.2f} ({g.how})")
    for b in result.blobs:
        hs = b.head_shoulders
        lines.append(f"  {b!r} head-shoulders {hs['person']}: head {hs['head_width']:.2f} "
                     f"shoulders {hs['shoulder_width']:.2f} offset {hs['head_offset']:.2f}")
    for p in result:
        lines.append(f"  DET {p.layer} {p.confidence:.2f} bbox {tuple(p.bbox)} "
                     f"z {p.position_camera[2]:.2f}")
    return lines


def draw(stem: str, frame: sources.RealFrame, gt, result, out: Path) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(14, 5.5))
    axes[0].imshow(frame.bgr[..., ::-1])
    axes[1].imshow(frame.depth_m, cmap="viridis", vmin=0.4, vmax=6.0)
    for ax in axes:
        for g in gt:
            x, y, bw, bh = g.bbox
            ax.add_patch(patches.Rectangle((x, y), bw, bh, fill=False, lw=1, ec="white", ls="--"))
        for b in result.blobs:
            x, y, bw, bh = b.bbox
            c = "yellow" if b.accepted else "red"
            label = f"hog {b.hog_score:.2f}" if b.accepted else b.rejection
            ax.add_patch(patches.Rectangle((x, y), bw, bh, fill=False, lw=1, ec=c))
            ax.text(x, y + bh, f"{label}\nz{b.centroid[2]:.1f} w{b.width:.2f} h{b.height:.2f}"
                    f" t{b.top_height:.2f}", color=c, fontsize=6, va="top")
        for p in result:
            x, y, bw, bh = p.bbox
            ax.add_patch(patches.Rectangle((x, y), bw, bh, fill=False, lw=2.5,
                                           ec=LAYER_COLOURS[p.layer]))
        ax.axis("off")
    f = result.floor
    fig.suptitle(f"{stem} (REAL, shipped config): {len(gt)} GT (white), {len(result)} "
                 f"detected; yellow accepted blob, red rejected; floor {f['source']} "
                 f"{f['camera_height']:.2f} m {f['pitch_deg']:.1f} deg", fontsize=9)
    fig.savefig(out / f"{stem}.png", dpi=90, bbox_inches="tight")
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", default=None, help="bag stems (default: all)")
    ap.add_argument("--out", type=Path, default=Path("../out/real/explain"))
    ap.add_argument("--config-dir", default=None)
    ap.add_argument("--repeat", type=int, default=importer.REPEAT)
    a = ap.parse_args(argv)
    data = paths.require_real_data()
    ann = importer.gtbuild.load_annotations()
    hfile = data / "uc3m_lab" / "person_heights.txt"
    heights = sources.read_heights(hfile) if hfile.is_file() else {}
    a.out.mkdir(parents=True, exist_ok=True)
    for stem, _group, load in importer.samples(data):
        if a.only and stem not in a.only:
            continue
        frame = load()
        gt = importer.ground_truth(stem, frame, ann, heights)
        result = run_frame(pdt.PersonDetector.from_config(a.config_dir), frame, a.repeat)
        print("\n".join(describe(stem, gt, result)))
        draw(stem, frame, gt, result, a.out)
    print(f"wrote {a.out}/*.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
