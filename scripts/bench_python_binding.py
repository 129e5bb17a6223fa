#!/usr/bin/env python3
"""Per-call overhead of the Python module (issue 13): pdt.PersonDetector.detect() from Python
against the same C++ PersonDetector::detect loop run inside the module (no Python between
calls), interleaved in rounds in one process on one frame. Both run the whole pipeline
(depth to metres, detection); the difference is the binding: argument checks, the array
views, converting the persons and the frame's information to Python objects.

    python scripts/bench_python_binding.py [--frame REAL|SYNTHETIC] [--rounds 30]
        [--calls 20] [--cpu 1]

REAL = PCL's five_people.pcd (640x480, 5 persons); SYNTHETIC = frame 60 of a generated
three_people sequence. Prints per-call ms for both, the overhead and whether the arrays were
read in place (the C++ view's address is the numpy buffer's).
"""

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import numpy as np  # noqa: E402
import pdt  # noqa: E402


def real_frame():
    from pdt_real import importer, paths, sources

    f = sources.read_pcd(paths.require_real_data() / "five_people.pcd")
    h, w = f.depth_m.shape
    return "REAL five_people.pcd", f.bgr, importer.depth_mm(f.depth_m), pdt.Camera(*f.K, w, h)


def synthetic_frame():
    os.environ.setdefault("NUMBA_CACHE_DIR", str(HERE.parent / "out" / "numba_cache"))
    import rosbag
    from pdt_eval.gt import decode_image
    from pdt_synth import generate, scenarios
    from pdt_synth.bagio import TOPICS

    with tempfile.TemporaryDirectory() as d:
        bag = Path(d) / "s.bag"
        generate.generate(scenarios.get("three_people", "eval", 1), bag,
                          generate.Options(rate=15.0, duration=5.0, progress=False))
        with rosbag.Bag(str(bag)) as b:
            rgb = [decode_image(m) for _, m, _ in b.read_messages([TOPICS.rgb])][60]
            dm = [m for _, m, _ in b.read_messages([TOPICS.depth])][60]
    depth = np.frombuffer(dm.data, np.uint16).reshape(dm.height, dm.width).copy()
    return "SYNTHETIC three_people frame 60", rgb, depth, pdt.Camera(525, 525, 319.5, 239.5,
                                                                      640, 480)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frame", choices=("REAL", "SYNTHETIC"), default="REAL")
    ap.add_argument("--rounds", type=int, default=30)
    ap.add_argument("--calls", type=int, default=20, help="calls per round and side")
    ap.add_argument("--cpu", type=int, default=None, help="pin to this core (taskset -c)")
    a = ap.parse_args(argv)
    if a.cpu is not None:
        os.sched_setaffinity(0, {a.cpu})

    name, bgr, depth, camera = real_frame() if a.frame == "REAL" else synthetic_frame()
    det = pdt.PersonDetector.from_config()
    persons = det.detect(bgr, depth, camera)
    for _ in range(10):  # warm-up: allocations, floor tracker settled
        det.detect(bgr, depth, camera)
    det._impl._detect_loop_ms(bgr, depth, camera, 10)

    # Adjacent runs of the two sides, in alternating order, so that a slow spell of a shared
    # machine hits both: the overhead is the median of the per-round ratios.
    py_ms, cpp_ms = [], []
    for r in range(a.rounds):
        for side in ((0, 1) if r % 2 == 0 else (1, 0)):
            if side == 0:
                t0 = time.perf_counter()
                for _ in range(a.calls):
                    det.detect(bgr, depth, camera)
                py_ms.append((time.perf_counter() - t0) * 1e3 / a.calls)
            else:
                cpp_ms.append(det._impl._detect_loop_ms(bgr, depth, camera, a.calls))
        print(f"\rround {r + 1}/{a.rounds}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    ratio = statistics.median(p / c for p, c in zip(py_ms, cpp_ms, strict=True))
    py, cpp = statistics.median(py_ms), statistics.median(cpp_ms)
    in_place = pdt._core._bgr_view_address(bgr) == bgr.ctypes.data
    cpu = f"core {a.cpu}" if a.cpu is not None else "unpinned"
    print(f"Python binding overhead, {name} ({len(persons)} persons), {cpu}, "
          f"{a.rounds} rounds x {a.calls} calls, medians of the round means:")
    print("| call | ms per frame |")
    print("|---|---|")
    print(f"| pdt.PersonDetector.detect (Python) | {py:.3f} |")
    print(f"| PersonDetector::detect loop (C++, same module) | {cpp:.3f} |")
    print(f"overhead: {100 * (ratio - 1):+.2f} % (median of the per-round ratios; target "
          f"< 5 %), {(py - cpp) * 1e3:+.1f} us per call between the medians; arrays read in "
          f"place: {in_place}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
