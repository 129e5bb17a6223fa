#!/usr/bin/env python3
"""Benchmark the whole generator (plan + render + GT + lz4 bag write) on ONE core.

Prints frames/s, the per-stage time per frame, and the bag's MB per minute of sequence.
Usage: bench_generate.py [SCENARIO] [--duration S] [--rate HZ] [--split S] [--keep DIR]
Goal: >= 20 frames/s at 15 Hz 640x480 (i.e. faster than real time).
"""

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
from pathlib import Path  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
os.environ.setdefault("NUMBA_CACHE_DIR",
                      str(Path(__file__).resolve().parents[1] / "out" / "numba_cache"))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("scenario", nargs="?", default="walk_by")
    p.add_argument("--duration", type=float, default=10.0)
    p.add_argument("--rate", type=float, default=15.0)
    p.add_argument("--split", default="train")
    p.add_argument("--keep", type=Path, help="write the bag here instead of a temp dir")
    a = p.parse_args()
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # one core

    from pdt_synth import generate, scenarios

    scn = scenarios.get(a.scenario, a.split)
    out_dir = a.keep or Path(tempfile.mkdtemp(prefix="pdt_bench_"))
    # warm-up: numba compiles (or loads its cache) outside the timed run
    generate.generate(scn, out_dir / "warmup.bag",
                      generate.Options(rate=a.rate, duration=0.2, progress=False))
    s = generate.generate(scn, out_dir / f"{a.scenario}.bag",
                          generate.Options(rate=a.rate, duration=a.duration, progress=False))
    print(f"scenario {s.scenario} ({s.split}), {s.frames} frames of 640x480 at {a.rate:g} Hz, "
          f"{s.duration:g} s, 1 core (pid affinity {sorted(os.sched_getaffinity(0))})")
    print(f"generator: {s.fps:.1f} frames/s ({1e3 / s.fps:.1f} ms/frame, "
          f"{s.fps / a.rate:.2f}x real time); goal >= 20 frames/s")
    print(f"CPU time: {s.cpu_fps:.1f} frames/s ({1e3 / s.cpu_fps:.1f} ms/frame; wall minus "
          f"time other processes took from this core)")
    stages = ", ".join(f"{k} {v:.1f}" for k, v in s.timings_ms.items())
    print(f"per frame (ms): {stages}")
    mb = s.size_bytes / 1e6
    print(f"bag: {mb:.1f} MB lz4 = {mb / s.duration * 60:.0f} MB per minute of sequence")
    for f in out_dir.glob("*.bag"):
        if not a.keep:
            f.unlink()
    return 0


if __name__ == "__main__":
    sys.exit(main())
