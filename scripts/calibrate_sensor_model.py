#!/usr/bin/env python3
"""Calibrate the Kinect v1 depth model (pdt_synth/kinect.py) on real Kinect frames.

Real frames (../shared/data/real, read-only): the three PCL Kinect clouds (organized
640x480, binary_compressed PCD) and the 12 UC3M lab frames (8-bit depth PNG + alpha/beta).
They calibrate the SENSOR only (noise, quantisation, grain, dropout, registration border);
no detector constant is fitted here.

What is measured, and how the constants follow:
* disparity scale C (depth = C / integer index): the C for which C / z of the PCL clouds'
  distinct depth values is closest to integers (circular mean of the fractional part);
* noise law sigma_z = a z^2 + b: plane-fit residual std of flat 15x15 patches per range
  band, real PCL frames (the UC3M 8-bit steps are too coarse); a, b are fitted FORWARD:
  our model renders slanted planes at the band distances and the same patch statistic is
  compared (so quantisation and grain are accounted for exactly as they are measured);
* grain: lag-1 / lag-3 autocorrelation of those residuals, horizontal and vertical (PCL and
  UC3M pooled), fitted forward over the fine/coarse noise mixture;
* dropout: the registration border widths (median over all frames); the signal law
  (S0, k) and the patch width fitted so that rendered reference frames (the 'fit' scenes,
  default mounting) match the real interior invalid fraction and share of invalid pixels in
  big blobs.

Usage:
    calibrate_sensor_model.py                  # measure, fit, write sensor_calibration.yaml
    calibrate_sensor_model.py --measure-only   # print the real-frame measurements
    calibrate_sensor_model.py --compare BAG [--compare-before BAG0]
        # realism table: 30 frames of BAG (and BAG0) vs the real frames
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
os.environ.setdefault("NUMBA_CACHE_DIR", "/tmp/pdt_numba_cache")

from pdt_synth import depthstats as ds  # noqa: E402
from pdt_synth import realdata  # noqa: E402
from pdt_synth.kinect import CALIBRATION_FILE, KinectDepthModel, KinectParams  # noqa: E402

H, W, FX = 480, 640, 525.0
FIT_KEYS = ("sigma_a", "sigma_b", "disparity_scale", "fine_sigma", "coarse_sigma_x",
            "coarse_sigma_y", "coarse_weight", "signal_s0", "signal_k", "patch_sigma",
            "border_left", "border_right", "border_top", "border_bottom")


# ----------------------------------------------------------------------------- real frames
def load_real():
    if not realdata.available():
        raise SystemExit(f"real frames not found under {realdata.REAL_DIR}")
    pcd = {n: realdata.pcd_depth(n)[0] for n in realdata.PCD_FRAMES}
    uc3m = {n: realdata.uc3m_depth(n)[0] for n in realdata.UC3M_FRAMES}
    return pcd, uc3m


def disparity_scale(frames) -> float:
    vals = np.unique(np.concatenate([z[np.isfinite(z) & (z < 5.0)] for z in frames]))
    best = (0.0, 0.0)
    for c in np.arange(300.0, 420.0, 0.05):
        r = abs(np.exp(2j * np.pi * c / vals).mean())
        if r > best[0]:
            best = (r, c)
    return float(round(best[1], 2))


def measure_real(pcd: dict, uc3m: dict) -> dict:
    inv = {n: ds.invalid_stats(z) for n, z in {**pcd, **uc3m}.items()}
    widths = {s: int(np.median([v["widths"][s] for v in inv.values()]))
              for s in ("left", "right", "top", "bottom")}
    noise_pcd = ds.noise_stats(list(pcd.values()))
    noise_uc3m = ds.noise_stats(list(uc3m.values()))
    grain = ds.noise_stats(list(pcd.values()) + list(uc3m.values()))
    return dict(invalid=inv, widths=widths, noise_pcd=noise_pcd, noise_uc3m=noise_uc3m,
                grain=grain, disparity_scale=disparity_scale(list(pcd.values())),
                steps=ds.quant_steps(list(pcd.values())))


# ----------------------------------------------------------------------------- forward model
def _planes(model, z0s, seed=0):
    """Model depth (m, NaN invalid) of slanted planes at distances z0s (no dropout)."""
    out = []
    yy, xx = np.mgrid[0:H, 0:W]
    mat = np.zeros((H, W), np.int16)
    tab = (np.array([0.0, 1.0]), np.array([1e6, 0.0]))  # huge albedo: no signal dropout
    for i, z0 in enumerate(z0s):
        # a plane turned 25 deg about the vertical and 15 deg about the horizontal axis
        xn, yn = (xx - W / 2) / FX, (yy - H / 2) / FX
        z = z0 / (1.0 - 0.47 * xn - 0.27 * yn)
        z = z.astype(np.float32)
        cos = np.full((H, W), 0.85, np.float32)
        d = model(z, cos, mat, tab, np.random.default_rng(seed + i))
        out.append(ds.mm_to_m(d))
    return out


def _no_border(p: KinectParams) -> KinectParams:
    return replace(p, border_left=0, border_right=0, border_top=0, border_bottom=0,
                   edge_drop=0.0, random_drop=0.0)


def model_noise(p: KinectParams, z0s=(1.5, 2.5, 3.5, 4.5), bank=None):
    m = KinectDepthModel(FX, H, W, _no_border(p), bank=bank)
    return ds.noise_stats(_planes(m, z0s)), m.bank


def fit_grain(p: KinectParams, target: dict) -> KinectParams:
    """Fine/coarse mixture whose residual autocorrelation matches the real one."""
    best = None
    tv = np.array([target["lag1_h"], target["lag1_v"], target["lag3_h"], target["lag3_v"]])
    for fs in (0.8, 1.1, 1.4):
        for cw in (0.3, 0.5, 0.7):
            for cx in (1.5, 2.5):
                for cy in (1.5, 2.5):
                    q = replace(p, fine_sigma=fs, coarse_weight=cw, coarse_sigma_x=cx,
                                coarse_sigma_y=cy)
                    ns, _ = model_noise(q, (2.5, 3.5))
                    mv = np.array([ns["lag1_h"], ns["lag1_v"], ns["lag3_h"], ns["lag3_v"]])
                    err = float(np.sum((mv - tv) ** 2))
                    if best is None or err < best[0]:
                        best = (err, q)
    return best[1]


def fit_noise(p: KinectParams, real_bands: dict) -> KinectParams:
    """sigma_a, sigma_b by forward model: least squares on log band medians."""
    bands = [(lo, hi) for lo, hi in ds.BANDS if np.isfinite(real_bands[(lo, hi)][0])]
    z0s = tuple((lo + hi) / 2 for lo, hi in bands)
    tgt = np.log([real_bands[b][0] for b in bands])
    best = None
    bank = None
    for a in np.arange(0.8e-3, 2.01e-3, 0.1e-3):
        for b in (0.0, 0.5e-3, 1.0e-3, 1.5e-3):
            q = replace(p, sigma_a=float(round(a, 6)), sigma_b=b)
            ns, bank = model_noise(q, z0s, bank)
            got = np.log([ns["bands"][bd][0] for bd in bands])
            err = float(np.sum((got - tgt) ** 2))
            if best is None or err < best[0]:
                best = (err, q)
    return best[1]


def reference_inputs(n_frames: int = 12):
    """Sensor-model inputs (true depth, cos, material, table, yaw) of rendered frames of
    a few library scenarios with the default mounting."""
    from pdt_synth import generate, scenarios

    captured = []
    for name, ts in (("demo", (1.0, 6.0, 11.0, 16.0)), ("walk_by", (3.0, 9.0, 15.0, 21.0)),
                     ("three_people", (4.0, 12.0, 20.0, 30.0))):
        scn = scenarios.get(name, "train")
        opt = generate.Options(progress=False, mount=generate.DEFAULT_MOUNT)
        seq = generate.Sequence(generate.make_plan(scn, opt), opt)
        dm = seq.renderer.depth_model

        def grab(z, c, m, tab, rng, yaw=None, _dm=dm):
            captured.append((z.copy(), c.copy(), m.copy(), tab, yaw))
            return np.zeros(z.shape, np.uint16)

        seq.renderer.depth_model = type("G", (), {"__call__": staticmethod(grab),
                                                  "material_table": dm.material_table})()
        for t in ts:
            seq.render(int(t * opt.rate))
    return captured[:n_frames]


def model_invalid(p: KinectParams, inputs, bank=None):
    m = KinectDepthModel(FX, H, W, p, bank=bank)
    stats = []
    for k, (z, c, mat, tab, yaw) in enumerate(inputs):
        d = m(z, c, mat, tab, np.random.default_rng(k), yaw=yaw)
        stats.append(ds.invalid_stats(ds.mm_to_m(d)))
    return stats, m.bank


def fit_dropout(p: KinectParams, real: dict, inputs) -> KinectParams:
    inv = list(real["invalid"].values())
    t_int = float(np.median([v["interior"] for v in inv]))
    t_big = float(np.median([v["big_blobs"] for v in inv]))
    best = None
    for ps in (6.0, 12.0):
        bank = None
        for k in (3.0, 4.0, 6.0):
            for s0 in np.geomspace(0.003, 0.08, 13):
                # physical constraint: a white wall (NIR albedo 0.7) seen head-on at 3 m
                # keeps its depth (dropout <= 1 %): scenes differ, the sensor does not
                s_wall = 0.7 * 0.9 / 9.0
                if 1.0 / (1.0 + (s_wall / s0) ** k) > 0.01:
                    continue
                q = replace(p, signal_s0=float(round(s0, 5)), signal_k=k, patch_sigma=ps)
                st, bank = model_invalid(q, inputs, bank)
                g_int = np.mean([s["interior"] for s in st])
                g_big = np.mean([s["big_blobs"] for s in st])
                err = ((g_int - t_int) / 0.02) ** 2 + ((g_big - t_big) / 0.1) ** 2
                if best is None or err < best[0]:
                    best = (err, q, g_int, g_big)
    print(f"dropout fit: interior {best[2]:.3f} (real {t_int:.3f}), big blobs "
          f"{best[3]:.2f} (real {t_big:.2f})")
    return best[1]


def write_yaml(p: KinectParams, real: dict, path: Path, argv: list) -> None:
    vals = asdict(p)
    lines = [
        "# Kinect v1 depth-model constants fitted on REAL frames by",
        f"#   {' '.join(['scripts/calibrate_sensor_model.py'] + argv)}",
        f"# on {time.strftime('%Y-%m-%d')}, from ../shared/data/real: PCL Kinect clouds "
        f"{', '.join(realdata.PCD_FRAMES)}",
        f"# and UC3M lab frames {', '.join(realdata.UC3M_FRAMES)}.",
        "# Sensor only (noise, quantisation, grain, dropout, border); no detector constant.",
        "# Read by scripts/pdt_synth/kinect.py (KinectParams defaults are overridden).",
        "# Do not edit by hand: rerun the command above.",
        "params:",
    ]
    for k in FIT_KEYS:
        v = vals[k]
        lines.append(f"  {k}: {v:.6g}" if isinstance(v, float) else f"  {k}: {v}")
    npcd = real["noise_pcd"]
    g = real["grain"]
    lines += ["measured:  # the real-frame statistics the fit aimed at",
              "  planar_noise_pcd_mm:  # band: [median residual std, patches]"]
    for (lo, hi), (s, n) in npcd["bands"].items():
        lines.append(f"    {lo:.0f}-{hi:.0f}m: [{1000 * s:.2f}, {n}]")
    lines += [f"  autocorr: {{lag1_h: {g['lag1_h']:.3f}, lag1_v: {g['lag1_v']:.3f}, "
              f"lag3_h: {g['lag3_h']:.3f}, lag3_v: {g['lag3_v']:.3f}}}"]
    inv = list(real["invalid"].values())
    lines += [f"  invalid_fraction_median: {np.median([v['invalid'] for v in inv]):.3f}",
              f"  interior_invalid_median: {np.median([v['interior'] for v in inv]):.3f}",
              f"  invalid_in_big_blobs_median: {np.median([v['big_blobs'] for v in inv]):.3f}",
              "  quant_step_mm: {" + ", ".join(f"{z}: {1000 * s:.1f}" for z, s in
                                                real["steps"].items()) + "}"]
    path.write_text("\n".join(lines) + "\n")


# ----------------------------------------------------------------------------- compare
def bag_frames(bag: Path, n: int = 30) -> list:
    import rosbag
    from pdt_synth.bagio import TOPICS

    with rosbag.Bag(str(bag)) as b:
        total = b.get_message_count(TOPICS.depth)
        keep = set(np.linspace(0, total - 1, min(n, total)).astype(int).tolist())
        out = []
        for k, (_, m, _) in enumerate(b.read_messages([TOPICS.depth])):
            if k in keep:
                d = np.frombuffer(m.data, "<u2").reshape(m.height, m.width)
                out.append(ds.mm_to_m(d))
    return out


def _row(name, frames) -> list:
    inv = [ds.invalid_stats(z) for z in frames]
    ns = ds.noise_stats(frames)

    def pct(k):
        return f"{100 * np.mean([v[k] for v in inv]):.1f} %"

    bands = [f"{1000 * s:.1f} [{c}]" if c else "–" for s, c in ns["bands"].values()]
    return [name, pct("invalid"), pct("interior"), pct("border"), pct("near_jump"),
            pct("big_blobs"), pct("single"),
            f"{np.median([v['p995'] for v in inv]):.1f} m", *bands,
            f"{ns['lag1_h']:.2f} / {ns['lag1_v']:.2f}", f"{ns['lag3_h']:.2f} / {ns['lag3_v']:.2f}"]


def compare(bags: list, real: tuple) -> str:
    pcd, uc3m = real
    head = ["set", "invalid", "interior", "border band", "inv. within 3 px of a jump",
            "inv. in blobs >= 2000 px", "isolated single", "depth p99.5",
            "noise 1-2 m (mm) [n]", "2-3 m", "3-4 m", "4-5 m", "lag-1 h / v", "lag-3 h / v"]
    rows = [_row(f"{label} ({len(fr)} fr.)", fr) for label, fr in
            ((label, bag_frames(Path(b))) for label, b in bags)]
    rows.append(_row("real PCL (3)", list(pcd.values())))
    rows.append(_row("real UC3M (12)", list(uc3m.values())))
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--measure-only", action="store_true")
    ap.add_argument("--compare", type=Path, help="bag to compare with the real frames")
    ap.add_argument("--compare-before", type=Path, help="a second bag (e.g. before a change)")
    ap.add_argument("--out", type=Path, default=CALIBRATION_FILE)
    ap.add_argument("--keep-noise", action="store_true",
                    help="reuse the noise/grain constants of --out, refit only the dropout")
    args = ap.parse_args(argv)
    pcd, uc3m = load_real()
    if args.compare:
        bags = ([("before: " + args.compare_before.stem, args.compare_before)]
                if args.compare_before else [])
        bags.append(((("after: " if args.compare_before else "") + args.compare.stem),
                     args.compare))
        print(compare(bags, (pcd, uc3m)))
        return 0
    real = measure_real(pcd, uc3m)
    npcd, g = real["noise_pcd"], real["grain"]
    print("real: disparity scale C =", real["disparity_scale"], " border widths",
          real["widths"])
    print("real PCL planar noise (mm):",
          {f"{lo:.0f}-{hi:.0f}": (round(1000 * s, 2), n) for (lo, hi), (s, n) in
           npcd["bands"].items()})
    print(f"real grain: lag1 h {g['lag1_h']:.3f} v {g['lag1_v']:.3f}, lag3 h "
          f"{g['lag3_h']:.3f} v {g['lag3_v']:.3f}")
    if args.measure_only:
        return 0
    w = real["widths"]
    p = replace(KinectParams(), disparity_scale=real["disparity_scale"],
                border_left=w["left"], border_right=w["right"], border_top=w["top"],
                border_bottom=w["bottom"])
    t0 = time.time()
    if args.keep_noise:
        from pdt_synth.kinect import load_calibration

        old = load_calibration(args.out)
        p = replace(p, **{k: old[k] for k in ("sigma_a", "sigma_b", "fine_sigma",
                                              "coarse_sigma_x", "coarse_sigma_y",
                                              "coarse_weight") if k in old})
    else:
        p = fit_noise(p, npcd["bands"])
        p = fit_grain(p, g)
        p = fit_noise(p, npcd["bands"])  # the grain changes the plane-fit residual a bit
    print(f"noise: sigma_a {p.sigma_a:.4g} sigma_b {p.sigma_b:.4g}; grain fine "
          f"{p.fine_sigma} coarse {p.coarse_sigma_x}x{p.coarse_sigma_y} w {p.coarse_weight} "
          f"({time.time() - t0:.0f} s)")
    p = fit_dropout(p, real, reference_inputs())
    print(f"dropout: S0 {p.signal_s0:.4g} k {p.signal_k} patch {p.patch_sigma} px")
    write_yaml(p, real, args.out, argv)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
