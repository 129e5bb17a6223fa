"""Sim-to-real table: the same detector runs scored the same way on the synthetic evaluation
split and on the real frames.

    python -m pdt_real.sim_to_real --synthetic-bags out/eval2/bags \\
        --synthetic-runs NAME=out/eval2/runs_new [NAME=...] \\
        --real-bags out/real --real-runs NAME=out/real/runs/integrated [NAME=...] [--out MD]
        [--readme README.md]

Both sets are scored per person with the camera-frame protocol of the real frames
(pdt_eval/camera.py: one-to-one, 0.5 m across and along the optical axis, persons with
visible fraction >= 0.5 required), so the rows differ only in the data. Synthetic runs are
<scenario>/integrated_robust/ folders of a --runs-root (scripts/evaluate_split.sh layout);
real runs are <bag stem>/ folders (scripts/evaluate_real.sh). NAME labels a code version.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pdt_eval import camera
from pdt_eval.report import f3, md_table
from pdt_eval.runner import read_run

from . import table
from .readme import replace_block

HEAD = ["data", "code", "bags", "persons", "TP", "FP", "FN", "precision", "recall",
        "FP/frame (no person)"]


def synthetic(bags: Path, runs: Path, variant: str = "integrated_robust") -> tuple[int, dict]:
    results = []
    for rdir in sorted(runs.glob(f"*/{variant}")):
        bag = bags / f"{rdir.parent.name}_eval.bag"
        cgt = camera.read_camera_gt(bag) if bag.is_file() else None
        if cgt is not None and (rdir / "frames.csv").is_file():
            results.append(camera.evaluate(read_run(rdir), cgt))
    return len(results), camera.combine(results)


def real(bags: Path, runs: Path) -> tuple[int, dict]:
    scores = table.score(bags, runs)
    return len(scores), camera.combine([r for _, r in scores.values()])


def _row(data: str, name: str, n: int, c: dict) -> list[str]:
    return [data, name, str(n), f3(c.get("persons")), f3(c.get("TP")), f3(c.get("FP")),
            f3(c.get("FN")), f3(c.get("precision")), f3(c.get("recall")),
            f3(c.get("fp_per_frame_no_person"))]


def _named(pairs: list[str]) -> list[tuple[str, Path]]:
    out = []
    for p in pairs:
        name, _, path = p.partition("=")
        if not path:
            raise SystemExit(f"sim_to_real: expected NAME=PATH, got {p!r}")
        out.append((name, Path(path)))
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="pdt_real.sim_to_real", description=__doc__.split("\n\n")[0])
    p.add_argument("--synthetic-bags", type=Path, required=True, help="evaluation split bags")
    p.add_argument("--synthetic-runs", nargs="+", default=[], help="NAME=runs root")
    p.add_argument("--real-bags", type=Path, required=True, help="pdt_import_real output")
    p.add_argument("--real-runs", nargs="+", default=[], help="NAME=folder of <bag stem>/")
    p.add_argument("--out", type=Path, default=None, help="Markdown file to write")
    p.add_argument("--readme", type=Path, default=None,
                   help="also write the table between README's sim2real markers")
    opt = p.parse_args(argv)
    rows = []
    for name, runs in _named(opt.synthetic_runs):
        rows.append(_row("SYNTHETIC eval split", name, *synthetic(opt.synthetic_bags, runs)))
    for name, runs in _named(opt.real_runs):
        rows.append(_row("REAL frames", name, *real(opt.real_bags, runs)))
    text = ("Sim-to-real: camera-frame per-person protocol (pdt_eval/camera.py) on both sets\n\n"
            + md_table(HEAD, rows) + "\n")
    print(text)
    if opt.out:
        opt.out.write_text(text + "\ncommand: python -m pdt_real.sim_to_real "
                           + " ".join(sys.argv[1:] if argv is None else argv) + "\n")
    if opt.readme:
        replace_block(opt.readme, "sim2real", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
