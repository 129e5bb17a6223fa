#!/usr/bin/env python3
"""Scaling study (issue 11): pdt's per-frame cost on one core against what is in view.

Generated SYNTHETIC sequences (3 s, 15 Hz, the living room of the flat) with 0-8 people
standing in view at 640x480, and with 3 people at 320x240, 640x480 and 1280x960 (intrinsics
scaled to match). Each runs through pdt_offline (shipped config, Haar synchronous; its cost
is reported apart) pinned to one core. Prints median ms per frame by people count and by
resolution, and writes a three-panel plot: ms vs people, ms vs resolution, ms vs the number
of blobs segmentation found (every frame of every run).

    python scripts/bench_scaling.py [--core 1] [--out out/bench/scaling]
"""

import argparse
import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
from pdt_synth import generate, scenarios  # noqa: E402
from pdt_synth.motion import Pause, PersonScript  # noqa: E402
from pdt_synth.types import Intrinsics  # noqa: E402

RUNNER = ROOT / ".ws/devel/lib/pdt/pdt_offline"


def crowd(n: int, seed: int = 11):
    """walk_by's robot and room with n people standing 2-4.5 m ahead, spread across the
    view (every third one turned side-on)."""
    base = scenarios.get("walk_by", "eval")
    rx, ry, yaw = base.robot.start
    ahead = np.array([math.cos(yaw), math.sin(yaw)])
    left = np.array([-ahead[1], ahead[0]])
    rng = np.random.default_rng(seed)
    people = []
    for i in range(n):
        d = 2.0 + 2.5 * (i % 4) / 3.0 + rng.uniform(-0.1, 0.1)
        lat = (i - (n - 1) / 2.0) * 0.55 + rng.uniform(-0.05, 0.05)
        p = np.array([rx, ry]) + d * ahead + lat * left
        heading = yaw + math.pi + (math.pi / 2 if i % 3 == 2 else 0.0)
        people.append(PersonScript(start=(float(p[0]), float(p[1])), heading=heading,
                                   actions=(Pause(10.0),), sway=0.03))
    return dataclasses.replace(base, name=f"crowd{n}", people=tuple(people), duration=3.0,
                               target=0 if people else None, checks=())


def run(scn, intr: Intrinsics, out: Path, core: int) -> pd.DataFrame:
    bag = out / f"{scn.name}_{intr.width}x{intr.height}.bag"
    if not bag.exists():
        generate.generate(scn, bag, generate.Options(duration=3.0, intrinsics=intr,
                                                     progress=False))
    run_dir = out / "runs" / bag.stem
    subprocess.run(["taskset", "-c", str(core), str(RUNNER), str(bag), "--out", str(run_dir),
                    "--quiet"], check=True)
    t = pd.read_csv(run_dir / "timings.csv")
    f = pd.read_csv(run_dir / "frames.csv")
    t = t.merge(f[["frame", "n_blobs"]], on="frame", how="left")
    t["critical_ms"] = t["total_ms"] - t["haar_ms"]
    return t


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--core", type=int, default=1)
    p.add_argument("--out", default=str(ROOT / "out/bench/scaling"))
    args = p.parse_args()
    if not RUNNER.is_file():
        sys.exit(f"bench_scaling: {RUNNER} not built")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    vga = Intrinsics()
    rows, frames = [], []
    for n in range(9):
        print(f"[scaling] {n} people, 640x480", flush=True)
        t = run(crowd(n), vga, out, args.core)
        rows.append(dict(study="people", people=n, width=640, median_ms=t["critical_ms"].median(),
                         p90_ms=t["critical_ms"].quantile(0.9), haar_ms=t["haar_ms"].median(),
                         blobs=t["n_blobs"].median()))
        frames.append(t.assign(study="people", people=n, width=640))
    for scale in (0.5, 1.0, 2.0):
        intr = Intrinsics(fx=525.0 * scale, fy=525.0 * scale, cx=(640 * scale - 1) / 2,
                          cy=(480 * scale - 1) / 2, width=int(640 * scale), height=int(480 * scale))
        print(f"[scaling] 3 people, {intr.width}x{intr.height}", flush=True)
        t = run(crowd(3), intr, out, args.core)
        rows.append(dict(study="resolution", people=3, width=intr.width,
                         median_ms=t["critical_ms"].median(), p90_ms=t["critical_ms"].quantile(0.9),
                         haar_ms=t["haar_ms"].median(), blobs=t["n_blobs"].median()))
        frames.append(t.assign(study="resolution", people=3, width=intr.width))
    table = pd.DataFrame(rows)
    allf = pd.concat(frames, ignore_index=True)
    print("\nSYNTHETIC, pdt_offline shipped config on one core; ms per frame without Haar "
          "(Haar median beside it)")
    print(table.to_string(index=False, float_format=lambda v: f"{v:.2f}"))
    (out / "scaling.json").write_text(json.dumps(rows, indent=1))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    ppl = table[table.study == "people"]
    ax[0].errorbar(ppl.people, ppl.median_ms, yerr=[np.zeros(len(ppl)),
                   ppl.p90_ms - ppl.median_ms], marker="o", capsize=3)
    ax[0].set(xlabel="people in view", ylabel="ms per frame (median, p90 bar)",
              title="cost vs people (640x480)")
    res = table[table.study == "resolution"]
    ax[1].plot(res.width * res.width * 3 / 4 / 1e6, res.median_ms, marker="o")
    for _, r in res.iterrows():
        ax[1].annotate(f"{int(r.width)}x{int(r.width * 3 / 4)}",
                       (r.width * r.width * 3 / 4 / 1e6, r.median_ms), fontsize=8)
    ax[1].set(xlabel="megapixels", ylabel="ms per frame (median)",
              title="cost vs resolution (3 people)")
    ax[2].scatter(allf.n_blobs, allf.critical_ms, s=6, alpha=0.4)
    ax[2].set(xlabel="blobs segmentation found", ylabel="ms per frame",
              title="cost vs blobs (every frame)")
    fig.tight_layout()
    fig.savefig(out / "scaling.png", dpi=110)
    print(f"written: {out / 'scaling.png'}")


if __name__ == "__main__":
    main()
