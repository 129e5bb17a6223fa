"""pdt_generate: write synthetic ISR-layout ROS 1 bags (lz4) from the scenario library.

Examples:
    pdt_generate                          # the 20 s 'demo' scenario, train split
    pdt_generate walk_by --split eval     # one scenario of the eval split
    pdt_generate --all --split eval --out /data/bags
    pdt_generate --list                   # the library
    pdt_generate torso_only --check       # verify the scenario's promised conditions
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

DEFAULT_OUT = Path(__file__).resolve().parents[2] / "out" / "bags"


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="pdt_generate", description=__doc__.split("\n")[0],
        epilog="Bags are named <scenario>_<split>.bag (or _s<seed> with --seed).",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario", nargs="?", default="demo",
                   help="scenario name (default: demo); see --list")
    p.add_argument("--split", default="train", choices=("train", "eval"),
                   help="which variant: body/clothing palette and seed (default: train)")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT,
                   help=f"output directory, or a .bag file path (default: {DEFAULT_OUT})")
    p.add_argument("--duration", type=float, help="seconds (default: the scenario's)")
    p.add_argument("--rate", type=float, default=15.0, help="camera rate, Hz (default: 15)")
    p.add_argument("--seed", type=int, help="seed replacing the library's (a new variant)")
    p.add_argument("--all", action="store_true", help="write every scenario of --split")
    p.add_argument("--list", action="store_true", help="print the scenario library and exit")
    p.add_argument("--check", action="store_true",
                   help="render a few frames and verify the scenario's conditions; no bag")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    g = p.add_argument_group("camera mounting (default: random per scenario from its seed, "
                             "height 0.9-1.5 m, pitch 0-20 deg; 'demo' 1.10 m, 10 deg)")
    g.add_argument("--mount-height", type=float,
                   help="fix the true camera height, m (pitch: --mount-pitch or 10 deg)")
    g.add_argument("--mount-pitch", type=float,
                   help="fix the true downward pitch, deg (height: --mount-height or 1.10)")
    g.add_argument("--mount-error-height", type=float, default=0.0,
                   help="/tf_static reports height + this (m); images and GT use the truth")
    g.add_argument("--mount-error-pitch", type=float, default=0.0,
                   help="/tf_static reports pitch + this (deg); images and GT use the truth")
    return p


def _options(args, **kw):
    from . import generate
    from .types import CameraMount

    mount = None
    if args.mount_height is not None or args.mount_pitch is not None:
        d = CameraMount()
        mount = CameraMount(z=d.z if args.mount_height is None else args.mount_height,
                            tilt_deg=d.tilt_deg if args.mount_pitch is None
                            else args.mount_pitch)
    return generate.Options(rate=args.rate, duration=args.duration, mount=mount,
                            mount_error_height=args.mount_error_height,
                            mount_error_pitch=args.mount_error_pitch, **kw)


def bag_path(out: Path, name: str, split: str, seed: int | None) -> Path:
    """<out>/<name>_<split>.bag, or <name>_s<seed>.bag for a --seed variant."""
    if out.suffix == ".bag":
        return out
    tag = f"s{seed}" if seed is not None else split
    return out / f"{name}_{tag}.bag"


def _check(name: str, args) -> int:
    from . import generate, scenario_checks, scenarios

    scn = scenarios.get(name, args.split, args.seed)
    opt = _options(args, progress=False)
    seq = generate.Sequence(generate.make_plan(scn, opt), opt)
    problems = scenario_checks.path_problems(seq.world, seq.plan)
    problems += scenario_checks.visual_failures(seq)
    for line in problems or [f"{name}/{args.split}: all {len(scn.checks)} checks hold"]:
        print(line)
    return 1 if problems else 0


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    os.environ.setdefault("NUMBA_CACHE_DIR", str(DEFAULT_OUT.parent / "numba_cache"))
    from . import generate, scenarios

    if args.list:
        print("\n".join(scenarios.describe()))
        return 0
    names = list(scenarios.LIBRARY) if args.all else [args.scenario]
    unknown = [n for n in names if n not in scenarios.LIBRARY]
    if unknown:
        print(f"unknown scenario {unknown[0]!r}; try --list", file=sys.stderr)
        return 2
    if args.check:
        return max(_check(n, args) for n in names)
    if args.all and args.out.suffix == ".bag":
        print("--all needs a directory for --out", file=sys.stderr)
        return 2
    opt = _options(args, progress=not args.quiet)
    total_frames, total_wall = 0, 0.0
    for name in names:
        scn = scenarios.get(name, args.split, args.seed)
        path = bag_path(args.out, name, args.split, args.seed)
        s = generate.generate(scn, path, opt)
        print("\n".join(s.lines()), end="\n\n", flush=True)
        total_frames += s.frames
        total_wall += s.wall_s
    if len(names) > 1:
        print(f"{len(names)} bags, {total_frames} frames, {total_wall:.0f} s wall")
    return 0
