#!/usr/bin/env python3
"""Detector ms per frame on the whole SYNTHETIC evaluation split, on one core, for one or
more builds run alternately per bag in one pass (issue 11's budget: median <= 3 ms, p90 <=
8 ms without Haar, which the graph runs off the critical path).

    python scripts/bench_split.py [--lib-dirs DIR [DIR ...]] [--bags out/eval/bags] [--core 1]

Each DIR is a build's devel/lib (default: this checkout's .ws/devel/lib); a copy of another
commit's devel/lib runs with its own libraries. Every eval bag goes through
`pdt_offline --variant integrated --segmentation-mode robust` once per build, the builds in
turn, and the medians and p90s are over all frames' `detector_ms - haar_ms` and
`segmentation_ms` (timings.csv).
"""

import argparse
import csv
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
from pdt_bench.steal import cpu_times, steal_fraction, steal_note  # noqa: E402


def quantile(values: list[float], q: float) -> float:
    v = sorted(values)
    return v[min(len(v) - 1, int(q * (len(v) - 1) + 0.5))]


def run_bag(lib: Path, bag: Path, core: int) -> list[dict]:
    env = dict(os.environ, LD_LIBRARY_PATH=f"{lib}:{os.environ.get('LD_LIBRARY_PATH', '')}")
    with tempfile.TemporaryDirectory() as out:
        subprocess.run(["taskset", "-c", str(core), str(lib / "pdt" / "pdt_offline"), str(bag),
                        "--out", out, "--quiet", "--variant", "integrated",
                        "--segmentation-mode", "robust"], env=env, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        with open(Path(out) / "timings.csv") as f:
            return list(csv.DictReader(f))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--lib-dirs", nargs="+", type=Path, default=[ROOT / ".ws/devel/lib"])
    p.add_argument("--bags", type=Path, default=ROOT / "out/eval/bags")
    p.add_argument("--core", type=int, default=1)
    args = p.parse_args()
    bags = sorted(args.bags.glob("*_eval.bag"))
    if not bags:
        print(f"bench_split: no *_eval.bag in {args.bags} (scripts/evaluate_split.sh makes them)",
              file=sys.stderr)
        return 2
    for lib in args.lib_dirs:
        if not (lib / "pdt" / "pdt_offline").exists():
            print(f"bench_split: {lib}/pdt/pdt_offline not found", file=sys.stderr)
            return 2
    rows: dict[Path, list[dict]] = {lib: [] for lib in args.lib_dirs}
    before = cpu_times()
    for i, bag in enumerate(bags, 1):
        print(f"[{i}/{len(bags)}] {bag.name}", file=sys.stderr, flush=True)
        for lib in args.lib_dirs:
            rows[lib] += run_bag(lib, bag, args.core)
    stolen = steal_fraction(before, cpu_times())
    print(f"SYNTHETIC eval split ({len(bags)} bags), one core (core {args.core}), builds "
          "alternately per bag\n")
    print("| build | frames | detector median ms | detector p90 ms | segmentation median ms |")
    print("|---|---|---|---|---|")
    for lib, rs in rows.items():
        det = [float(r["detector_ms"]) - float(r["haar_ms"]) for r in rs]
        seg = [float(r["segmentation_ms"]) for r in rs]
        print(f"| {lib} | {len(rs)} | {quantile(det, 0.5):.3f} | {quantile(det, 0.9):.3f} | "
              f"{quantile(seg, 0.5):.3f} |")
    print(f"\n{steal_note(stolen)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
