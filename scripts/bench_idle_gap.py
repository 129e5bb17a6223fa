#!/usr/bin/env python3
"""Why a live frame costs more than an offline one: the same detect() call on the same frame,
one core, back to back and after an idle gap as a camera leaves between frames (33 ms at
30 Hz). Offline runs (pdt_offline, bench_peers) process frames back to back; the live graph
wakes from idle for every frame, with caches and the core's clock no longer warm.

    python scripts/bench_idle_gap.py [--gaps 0 10 30] [--rounds 8] [--calls 15] [--cpu 1]

SYNTHETIC frame 60 of a generated three_people sequence (bench_python_binding's frame).
Prints the median and p90 ms per call for each gap, rounds interleaved.
"""

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_python_binding  # noqa: E402
import pdt  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gaps", type=float, nargs="+", default=[0.0, 10.0, 30.0], help="ms")
    ap.add_argument("--rounds", type=int, default=8)
    ap.add_argument("--calls", type=int, default=15, help="calls per round and gap")
    ap.add_argument("--cpu", type=int, default=1, help="pin to this core; -1: unpinned")
    a = ap.parse_args(argv)
    if a.cpu >= 0:
        os.sched_setaffinity(0, {a.cpu})
    name, bgr, depth, camera = bench_python_binding.synthetic_frame()
    det = pdt.PersonDetector.from_config()
    for _ in range(20):  # warm-up: allocations, floor tracker settled
        det.detect(bgr, depth, camera)
    ms = {g: [] for g in a.gaps}
    for r in range(a.rounds):
        for g in a.gaps:  # interleaved, so that a slow spell of the machine hits every gap
            for _ in range(a.calls):
                if g > 0:
                    time.sleep(g / 1e3)
                t0 = time.perf_counter()
                det.detect(bgr, depth, camera)
                ms[g].append((time.perf_counter() - t0) * 1e3)
        print(f"\rround {r + 1}/{a.rounds}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    cpu = f"core {a.cpu}" if a.cpu >= 0 else "unpinned"
    print(f"detect() after an idle gap, {name}, {cpu}, {a.rounds} rounds x {a.calls} calls:")
    print("| idle gap before each call | median ms | p90 ms |")
    print("|---|---|---|")
    for g, v in ms.items():
        p90 = statistics.quantiles(v, n=10)[-1]
        print(f"| {g:.0f} ms | {statistics.median(v):.2f} | {p90:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
