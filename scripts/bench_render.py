#!/usr/bin/env python3
"""Benchmark the synthetic RGB-D renderer per stage, against a plain-numpy ray cast peer.

Scene: the living room with 3 people (one walking, one seated on the couch, one standing
behind the couch), the robot driving a slow arc, lighting profile 'change'. Prints median
and p90 milliseconds per frame for each render stage, frames/s, and the same for the peer:
a vectorised numpy ray cast of the same primitives with the same per-primitive pixel
bounding boxes (but without the tile occlusion culling, which numpy cannot express
without per-pixel loops) -- depth + primitive id only, i.e. comparable to the 'raycast'
stage. The peer's depth is also compared with the numba depth as a correctness check.

Run with /work/main/.venv/bin/python; one core is used (numba without parallel).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from pdt_synth import raycast as rc  # noqa: E402
from pdt_synth.body import sample_body  # noqa: E402
from pdt_synth.lighting import lighting_at  # noqa: E402
from pdt_synth.render import FrameRenderer, camera_pose_world  # noqa: E402
from pdt_synth.types import PersonState  # noqa: E402
from pdt_synth.world import make_flat  # noqa: E402

STAGES = ("raycast", "coverage", "shading", "kinect_depth", "rgb", "total")


def scene(world, k: int, n: int):
    """Robot pose and people at frame k of n (30 Hz)."""
    t = k / 30.0
    a = 2.0 + 0.6 * math.sin(2 * math.pi * k / max(n, 1))
    pose = (4.9 - 0.3 * math.sin(t * 0.5), 0.9 + 0.2 * math.cos(t * 0.5), a)
    rng = np.random.default_rng(0)
    bodies = [sample_body(rng, "train") for _ in range(3)]
    walk_x = 4.6 - 0.4 * math.sin(0.6 * t)
    seat = world.waypoints["couch_seat_0"]
    behind = world.waypoints["living_behind_couch"]
    people = [
        PersonState(0, bodies[0], walk_x, 2.0, math.pi / 2, 1.0, 2 * math.pi * 0.9 * t, "walk"),
        PersonState(1, bodies[1], *seat, -math.pi / 2, 0.0, 0.0, "sit"),
        PersonState(2, bodies[2], *behind, 0.2 * t, 0.0, 0.0, "stand"),
    ]
    return pose, people, t


# ---- plain numpy peer -----------------------------------------------------------------
def _np_hit(typ, s, o, d):
    """Vectorised ray/shape intersection for ray origins o (3,) and directions d (3, n)."""
    inf = np.full(d.shape[1], np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        if typ == 0:
            t0 = np.full(d.shape[1], -np.inf)
            t1 = np.full(d.shape[1], np.inf)
            for i in range(3):
                ta, tb = (-s[i] - o[i]) / d[i], (s[i] - o[i]) / d[i]
                t0 = np.maximum(t0, np.minimum(ta, tb))
                t1 = np.minimum(t1, np.maximum(ta, tb))
            ok = (t0 <= t1) & (t0 > rc.NEAR)
            return np.where(ok, t0, inf)
        if typ == 1:
            a = (d * d).sum(0)
            b = o @ d
            c = o @ o - 1.0
            disc = b * b - a * c
            t = (-b - np.sqrt(np.maximum(disc, 0))) / a
            return np.where((disc >= 0) & (t > rc.NEAR), t, inf)
        r, h = s[0], s[2]
        a = d[0] ** 2 + d[1] ** 2
        b = o[0] * d[0] + o[1] * d[1]
        c = o[0] ** 2 + o[1] ** 2 - r * r
        disc = b * b - a * c
        t = (-b - np.sqrt(np.maximum(disc, 0))) / a
        best = np.where((disc >= 0) & (t > rc.NEAR) & (np.abs(o[2] + t * d[2]) <= h), t, inf)
        for zc in (-h, h):
            if typ == 2:
                tc = (zc - o[2]) / d[2]
                x, y = o[0] + tc * d[0], o[1] + tc * d[1]
                ok = (tc > rc.NEAR) & (x * x + y * y <= r * r)
            else:
                q = o - np.array([0, 0, zc])
                aa = (d * d).sum(0)
                bb = q @ d
                cc = q @ q - r * r
                dd = bb * bb - aa * cc
                tc = (-bb - np.sqrt(np.maximum(dd, 0))) / aa
                ok = (dd >= 0) & (tc > rc.NEAR)
            best = np.where(ok & (tc < best), tc, best)
        return best


def numpy_raycast(pf, ol, mm, bb, K):
    """Z-buffer ray cast, numpy-vectorised over each primitive's pixel bounding box."""
    zbuf = np.full((K.height, K.width), np.inf)
    ibuf = np.full((K.height, K.width), -1, np.int32)
    for k in range(pf.shape[0]):
        u0, u1 = max(bb[k, 0], 0), min(bb[k, 1], K.width - 1)
        v0, v1 = max(bb[k, 2], 0), min(bb[k, 3], K.height - 1)
        if u0 > u1 or v0 > v1:
            continue
        vv, uu = np.mgrid[v0:v1 + 1, u0:u1 + 1]
        dc = np.stack([((uu - K.cx) / K.fx).ravel(), ((vv - K.cy) / K.fy).ravel(),
                       np.ones(uu.size)])
        t = _np_hit(int(pf[k, 0]), pf[k, 13:16], ol[k], mm[k] @ dc).reshape(uu.shape)
        sub = zbuf[v0:v1 + 1, u0:u1 + 1]
        closer = t < sub
        sub[closer] = t[closer]
        ibuf[v0:v1 + 1, u0:u1 + 1][closer] = k
    return zbuf, ibuf


def calibrate() -> float:
    """Wall ns per dependent sqrt+div in a numba loop: tells a loaded machine from a slow one."""
    from numba import njit

    @njit(cache=True)
    def loop(a):
        s = 0.0
        for x in a:
            s += math.sqrt(x) / (x + 1.0)
        return s

    a = np.random.default_rng(0).random(300_000)
    loop(a)
    t0 = time.perf_counter()
    for _ in range(20):
        loop(a)
    return (time.perf_counter() - t0) / 20 / a.size * 1e9


def stats(vals) -> str:
    v = np.asarray(vals)
    return f"median {np.median(v):6.2f}  p90 {np.percentile(v, 90):6.2f}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=100, help="frames to time (default 100)")
    ap.add_argument("--warmup", type=int, default=3, help="untimed frames first (JIT, cache)")
    ap.add_argument("--peer-frames", type=int, default=5,
                    help="frames for the slow numpy peer (default 5, 0 = skip)")
    ap.add_argument("--profile", default="change", choices=("normal", "dim", "change"))
    args = ap.parse_args(argv)

    world = make_flat(0)
    r = FrameRenderer(world)
    n = args.frames
    for k in range(args.warmup):
        pose, people, t = scene(world, k, n)
        r.render(pose, people, lighting_at(world, t, args.profile, pose[:2]),
                 np.random.default_rng(k))
    times = {s: [] for s in STAGES + tuple("cpu_" + s for s in STAGES)}
    light_ms = []
    tests = []
    for k in range(n):
        pose, people, t = scene(world, k, n)
        t0 = time.perf_counter()
        light = lighting_at(world, t, args.profile, pose[:2])
        light_ms.append((time.perf_counter() - t0) * 1e3)
        f = r.render(pose, people, light, np.random.default_rng(k))
        for s in times:
            times[s].append(f.timings_ms[s])
        tests.append(r.ntests.sum() / (r.K.width * r.K.height))
    print(f"renderer: {n} frames 640x480, 3 people, profile {args.profile}, one core")
    print(f"machine calibration: {calibrate():.2f} ns per sqrt+div (quiet machine ~3.7)")
    print("  stage           wall ms                      thread-CPU ms")
    for s in STAGES:
        print(f"  {s:13s} {stats(times[s])}    {stats(times['cpu_' + s])}")
    print(f"  {'lighting_at':13s} ms  {stats(light_ms)}")
    print(f"  ray-primitive tests per pixel: {np.mean(tests):.2f}")
    print(f"  frames/s (render only, 1000 / mean total): wall {1000 / np.mean(times['total']):.1f}"
          f", CPU {1000 / np.mean(times['cpu_total']):.1f}")
    vis = [round(v.visible_fraction, 2) for v in f.people]
    print(f"  last frame visible fractions: {vis}")
    if args.peer_frames > 0:
        _peer(r, world, n, args.peer_frames)
    return 0


def _peer(r, world, n, frames):
    K = r.K
    pt, agree = [], []
    for k in range(frames):
        pose, people, _ = scene(world, k, n)
        pf, _, _ = r._scene(people)
        t0 = time.perf_counter()
        t_wc = camera_pose_world(pose, r.mount)
        m = pf.shape[0]
        ol, mm = np.empty((m, 3)), np.empty((m, 3, 3))
        bb, zmin = np.empty((m, 4), np.int64), np.empty(m)
        rc.prepare(pf, np.ascontiguousarray(t_wc[:3, :3]), np.ascontiguousarray(t_wc[:3, 3]),
                   K.fx, K.fy, K.cx, K.cy, ol, mm, bb, zmin)
        zb, _ = numpy_raycast(pf, ol, mm, bb, K)
        pt.append((time.perf_counter() - t0) * 1e3)
        zn = r._cast(pf, t_wc)[0]
        fin = np.isfinite(zn) | np.isfinite(zb)
        agree.append(np.mean(np.abs(np.nan_to_num(zn[fin] - zb[fin], nan=0.0)) < 1e-6))
    print(f"peer: plain numpy vectorised ray cast, same primitives and bboxes, {frames} frames")
    print(f"  raycast       ms  {stats(pt)}")
    print(f"  depth agreement with numba: {100 * np.mean(agree):.3f} % of pixels")


if __name__ == "__main__":
    sys.exit(main())
