"""The real-frame results table of scripts/evaluate_real.sh.

    python -m pdt_real.table --bags out/real --runs out/real/runs [--out out/real/results_table.md]

Scores every RUNS/<bag stem>/ runner folder against BAGS/<bag stem>.bag with the camera-frame
per-person protocol (pdt_eval/camera.py) and prints, per source group (five_people, uc3m,
tue, no-person) and pooled, persons, TP, FP, FN, precision, recall and FP/frame; then one row
per bag. Groups come from BAGS/index.json (written by pdt_import_real).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from pdt_eval import camera
from pdt_eval.report import f3, md_table
from pdt_eval.runner import read_run

from .importer import GROUPS

HEAD = ["source", "bags", "frames", "persons", "TP", "FP", "FN", "precision", "recall",
        "FP/frame"]


def score(bags: Path, runs: Path, match_dist: float = camera.MATCH_DIST) -> dict:
    """{stem: (group, camera.evaluate result)} for every bag in the index with a run."""
    index = json.loads((bags / "index.json").read_text())
    out = {}
    for stem, meta in sorted(index.items()):
        rdir = runs / stem
        if not (rdir / "frames.csv").is_file():
            continue
        cgt = camera.read_camera_gt(bags / meta["bag"])
        out[stem] = (meta["group"], camera.evaluate(read_run(rdir), cgt, match_dist))
    return out


def _cells(name, n_bags, c) -> list[str]:
    return [name, str(n_bags), f3(c["frames"]), f3(c["persons"]), f3(c["TP"]), f3(c["FP"]),
            f3(c["FN"]), f3(c["precision"]), f3(c["recall"]), f3(c["fp_per_frame"])]


def tables(scores: dict, variant: str = "integrated", config: str = "shipped config/") -> str:
    rows = []
    for g in GROUPS:
        rs = [r for grp, r in scores.values() if grp == g]
        if rs:
            rows.append(_cells(g, len(rs), camera.combine(rs)))
    people = [r for grp, r in scores.values() if grp != "no-person"]
    if people:
        rows.append(_cells("all with persons", len(people), camera.combine(people)))
    per_bag = [[stem] + _cells(stem, 1, r)[2:] for stem, (_, r) in scores.items()]
    lines = [f"REAL frames (pdt_offline --variant {variant}, {config}; camera-frame "
             "per-person matching within 0.5 m, pdt_eval/camera.py)", "",
             md_table(HEAD, rows), "",
             "Every source frame is repeated 10 times at 15 Hz in its bag, so frames and "
             "person counts are 10 x the unique frames/persons; detection is per frame (the "
             "repeats differ only by the tracker's state). FP/frame on no-person is the false "
             "alarm rate on frames without people.", "", "Per bag:", "",
             md_table(["bag"] + HEAD[2:], per_bag), ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="pdt_real.table", description=__doc__.split("\n\n")[0])
    p.add_argument("--bags", type=Path, required=True, help="pdt_import_real output folder")
    p.add_argument("--runs", type=Path, required=True, help="folder of <bag stem>/ runs")
    p.add_argument("--out", type=Path, default=None, help="Markdown file to write")
    p.add_argument("--variant", default="integrated", help="label only")
    p.add_argument("--config-dir", default=None,
                   help="label only: the --config-dir the runs used (default: shipped config/)")
    opt = p.parse_args(argv)
    scores = score(opt.bags, opt.runs)
    if not scores:
        print(f"no runs under {opt.runs}", file=sys.stderr)
        return 2
    config = f"config from {opt.config_dir}" if opt.config_dir else "shipped config/"
    text = tables(scores, opt.variant, config)
    print(text)
    if opt.out:
        opt.out.write_text(text)
        summary = {s: dict(group=g, **camera.public_summary(r)) for s, (g, r) in scores.items()}
        opt.out.with_suffix(".json").write_text(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
