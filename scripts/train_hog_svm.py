#!/usr/bin/env python3
"""Train the project's HOG linear SVM (models/hog_svm_pdt.yml) on the synthetic TRAIN split.

Train (deterministic on one machine; bags are generated on first use):
    .venv/bin/python scripts/train_hog_svm.py --generate
    .venv/bin/python scripts/train_hog_svm.py --generate --posture sit --prior pdt \
        --extra-seeds 3 --out models/hog_svm_seated.yml
    .venv/bin/python scripts/train_hog_svm.py --generate --cue depth \
        --out models/hog_svm_depth.yml
The first no longer reproduces the shipped person model (README, "Tests and benchmarks"):
write to another --out to compare.

Positives: every GT person with visible_fraction >= --min-visible (partial bodies, people
cut by the image border or hidden behind furniture included), cropped with the window the
C++ HogClassifier places from a blob (head top at the visible top or the projected head,
feet at the ground point), jittered and mirrored. Negatives: person-sized windows at random
floor points and on random depth pixels (furniture, walls: where blobs arise), away from
every visible person, then hard negatives mined with a first model. The SVM is regularised
towards OpenCV's default people detector (--prior), so it keeps what real people look like.
Validation holds out whole scenarios (--val-scenarios). Writes window size and the HOG
detector vector (weights, bias: score = w.x + b) as OpenCV YAML.

--cue depth trains the same descriptor on the depth image instead, coded as 8-bit
disparity (pdt_hog.window.depth_code, whose constants the model file carries): a body's
outline in depth, which holds where the RGB image is dark, low in contrast or unlike our
renders. No RGB prior applies there. tune_hog_threshold.py --model depth then chooses
hog/depth_hit_threshold on the training split.

Arguments:
  --bags DIR             train-split bags <scenario>_train.bag (default out/hog_train_bags)
  --generate             render missing bags with pdt_synth (train split, --rate fps)
  --rate HZ              frame rate of generated bags (default 2)
  --scenarios LIST       comma-separated scenario names (default: all library scenarios)
  --val-scenarios LIST   held out for validation (default three_people,lighting_change)
  --min-visible F        smallest visible_fraction of a positive (default 0.3)
  --jitter N             jittered copies per positive, each also mirrored (default 2)
  --neg-per-frame N      random negatives per frame (default 6)
  --mine-per-frame N     windows scored per frame when mining (default 40)
  --max-hard N           hard negatives added (default 6000)
  --lam F                L2 regularisation of the SVM (default 1e-3)
  --prior {none,default,pdt}  regularise towards OpenCV's default people detector (trained
                         on real INRIA people), or towards models/hog_svm_pdt.yml (pdt),
                         instead of 0 (default: default for rgb, none for depth)
  --cue {rgb,depth}      the image the descriptor is computed on (default rgb)
  --posture {any,sit}    positives: every person (any), or seated people only (sit: the
                         seated model, its negatives then have seated heights, 0.95-1.45 m)
                         (default: any)
  --seed N               sampling seed (default 0)
  --extra-seeds N        also N more train-split variants of every training scenario (new
                         scenario seeds, bags <scenario>_s<seed>.bag; default 0)
  --out PATH             model file (default models/hog_svm_pdt.yml; for --cue depth,
                         models/hog_svm_depth.yml)
  --compare MODEL...     train nothing: score each model on one validation sample drawn
                         the same for all (with --posture as it was trained)
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # bit-reproducible sums
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from tqdm import tqdm  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))

from pdt_hog.window import (  # noqa: E402
    DEPTH_CODE,
    WIN,
    PersonWindow,
    depth_code,
    extract_window,
    make_hog,
    train_linear_svm,
    window_rect,
)

RGB_TOPIC = "/mbot06/camera/rgb/image_raw"
DEPTH_TOPIC = "/mbot06/camera/depth_registered/image_raw"
GT_TOPIC = "/pdt/gt/persons"
SIT = 2  # pdt/PersonGroundTruth posture
# Heights of the negative windows' tops above the floor, m: any standing or seated person,
# or a seated one's (the seated model scores only blobs that low).
NEG_HEIGHTS = {"any": (1.0, 2.1), "sit": (0.95, 1.45)}
FX = FY = 525.0
CX, CY = 319.5, 239.5


@dataclass
class Frame:
    bgr: np.ndarray
    depth_mm: np.ndarray  # uint16, 0 = no reading
    t_cw: np.ndarray  # world -> camera optical, 4x4
    persons: list  # pdt/PersonGroundTruth


def yaw_of(q) -> float:
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def project(t_cw: np.ndarray, p_world) -> tuple[float, float, float]:
    p = t_cw @ np.array([p_world[0], p_world[1], p_world[2], 1.0])
    return FX * p[0] / p[2] + CX, FY * p[1] / p[2] + CY, p[2]


# Extra variants' seeds: the library's train seed + k * this (library seeds are 1000 apart).
EXTRA_SEED_STEP = 1


def ensure_bags(args, names: list[str], extra_seeds: int = 0) -> list[Path]:
    """Each scenario's train-split bag, then `extra_seeds` more train-split variants of it
    (new seeds: other jitter, mounting and bodies, same train palette; pdt_generate --seed
    names them <scenario>_s<seed>.bag). Train seeds stay below the eval split's."""
    from pdt_synth import generate, scenarios
    from pdt_synth.cli import bag_path

    out = []
    for name in names:
        base = scenarios.seed_of(name, "train")
        for k in range(extra_seeds + 1):
            seed = None if k == 0 else base + k * EXTRA_SEED_STEP
            assert seed is None or seed < scenarios.SEED_BASE["eval"]
            # pdt_generate's naming first (pdt_generate --split train --rate 2 --all --out DIR)
            path = bag_path(Path(args.bags), name, "train", seed)
            if seed is None and not path.exists() and (Path(args.bags) / f"{name}.bag").exists():
                path = Path(args.bags) / f"{name}.bag"
            if not path.exists():
                if not args.generate:
                    sys.exit(f"missing {path}; run with --generate (or pdt_generate --split train)")
                path.parent.mkdir(parents=True, exist_ok=True)
                print(f"generating {path} (train split, {args.rate} Hz)", flush=True)
                generate.generate(scenarios.get(name, "train", seed), path,
                                  generate.Options(rate=args.rate))
            out.append(path)
    return out


def read_frames(path: Path) -> list[Frame]:
    import rosbag
    from pdt_synth.render import camera_pose_world

    images, depths, gts = {}, {}, {}
    with rosbag.Bag(str(path)) as bag:
        for topic, msg, _ in bag.read_messages(topics=[RGB_TOPIC, DEPTH_TOPIC, GT_TOPIC]):
            key = msg.header.stamp.to_nsec()
            if topic == RGB_TOPIC:
                images[key] = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width, 3)
            elif topic == DEPTH_TOPIC:
                depths[key] = np.frombuffer(msg.data, "<u2").reshape(msg.height, msg.width)
            else:
                gts[key] = msg
    frames = []
    for key in sorted(set(images) & set(depths) & set(gts)):
        g = gts[key]
        pose = (g.robot_pose_world.position.x, g.robot_pose_world.position.y,
                yaw_of(g.robot_pose_world.orientation))
        t_cw = np.linalg.inv(camera_pose_world(pose))
        frames.append(Frame(images[key], depths[key], t_cw, list(g.persons)))
    return frames


def person_window(f: Frame, p) -> PersonWindow | None:
    """The window C++ derives from the person's blob: body axis at the centroid's column,
    top at the visible head top (projected head when the body is cut at the image top),
    bottom at the projected ground point."""
    c = p.centroid_camera
    if c.z <= 0.3:
        return None
    g = (p.position_world.x, p.position_world.y, 0.0)
    _, v_bottom, zb = project(f.t_cw, g)
    _, v_head, zh = project(f.t_cw, (g[0], g[1], p.height))
    if zb <= 0.3 or zh <= 0.3:
        return None
    v_top = float(p.bbox_y) if p.bbox_y > 2 else v_head
    w = PersonWindow(FX * c.x / c.z + CX, v_top, v_bottom)
    return w if w.v_bottom - w.v_top > 24 else None


def positives(f: Frame, args, rng, hog) -> list[np.ndarray]:
    feats = []
    for p in f.persons:
        if not p.in_view or p.visible_fraction < args.min_visible or p.bbox_width == 0:
            continue
        if args.posture == "sit" and p.posture != SIT:
            continue
        w = person_window(f, p)
        if w is None:
            continue
        for j in range(args.jitter + 1):
            h = w.v_bottom - w.v_top
            s = 1.0 if j == 0 else rng.uniform(0.92, 1.08)
            jw = w if j == 0 else PersonWindow(w.u + rng.normal(0, 0.03) * h,
                                               w.v_top + rng.normal(0, 0.03) * h,
                                               w.v_bottom + rng.normal(0, 0.03) * h)
            win = extract_window(f.bgr, jw, s)
            if win is not None:
                feats += [hog.compute(win).ravel(), hog.compute(cv2.flip(win, 1)).ravel()]
    return feats


def overlaps_person(f: Frame, w: PersonWindow) -> bool:
    x0, y0, x1, y1 = window_rect(w)
    for p in f.persons:
        if not p.in_view or p.bbox_width == 0:
            continue
        ix = max(0.0, min(x1, p.bbox_x + p.bbox_width) - max(x0, p.bbox_x))
        iy = max(0.0, min(y1, p.bbox_y + p.bbox_height) - max(y0, p.bbox_y))
        inter = ix * iy
        if inter > 0.2 * p.bbox_width * p.bbox_height or inter > 0.2 * (x1 - x0) * (y1 - y0):
            return True
    return False


def random_windows(f: Frame, n: int, rng, heights=NEG_HEIGHTS["any"]) -> list[PersonWindow]:
    """Person-shaped windows (standing or seated heights) where a blob could be: half at
    random floor points in view, half standing on a random depth pixel's floor point (on
    walls, furniture, clutter, as the segmentation's candidates are)."""
    t_wc = np.linalg.inv(f.t_cw)
    out = []
    for i in range(n * 4):
        if len(out) == n:
            break
        if i % 2:
            r, b = rng.uniform(0.8, 6.0), rng.uniform(-0.5, 0.5)
            cam_fwd = t_wc[:3, 2] * np.array([1, 1, 0])
            yaw = math.atan2(cam_fwd[1], cam_fwd[0]) + b
            g = t_wc[:3, 3] + r * np.array([math.cos(yaw), math.sin(yaw), 0.0])
        else:
            pu, pv = int(rng.integers(0, f.depth_mm.shape[1])), int(rng.integers(0, 400))
            z = f.depth_mm[pv, pu] * 1e-3
            if not 0.5 < z < 7.0:
                continue
            g = t_wc[:3, :3] @ np.array([(pu - CX) * z / FX, (pv - CY) * z / FY, z]) + t_wc[:3, 3]
        g[2] = 0.0
        u, vb, zb = project(f.t_cw, g)
        _, vt, zt = project(f.t_cw, (g[0], g[1], rng.uniform(*heights)))
        w = PersonWindow(u, vt, vb)
        if zb > 0.5 and zt > 0.5 and -40 < u < 680 and vb - vt > 24 and not overlaps_person(f, w):
            out.append(w)
    return out


def negatives(frames, per_frame: int, rng, hog, heights) -> list[np.ndarray]:
    feats = []
    for f in frames:
        for w in random_windows(f, per_frame, rng, heights):
            win = extract_window(f.bgr, w)
            if win is not None:
                feats.append(hog.compute(win).ravel())
    return feats


def mine_hard(frames, w, b, args, rng, hog) -> list[np.ndarray]:
    scored = []
    for f in tqdm(frames, desc="mining", unit="frame"):
        for pw in random_windows(f, args.mine_per_frame, rng, NEG_HEIGHTS[args.posture]):
            win = extract_window(f.bgr, pw)
            if win is not None:
                x = hog.compute(win).ravel()
                s = float(x @ w + b)
                if s > -1.0:  # inside the margin or misclassified
                    scored.append((s, len(scored), x))
    scored.sort(key=lambda t: (-t[0], t[1]))
    return [x for _, _, x in scored[: args.max_hard]]


def accuracy(x, y, w, b) -> str:
    pred = np.where(x @ w + b > 0, 1, -1)
    pos, neg = y > 0, y < 0
    return (f"acc {np.mean(pred == y):.4f} (pos recall {np.mean(pred[pos] == 1):.4f}, "
            f"neg {np.mean(pred[neg] == -1):.4f}; {pos.sum()} pos / {neg.sum()} neg)")


def dataset(frames_by_name, names, args, rng, hog):
    pos, neg, frames = [], [], []
    for name in names:
        fr = frames_by_name[name]
        frames += fr
        for f in fr:
            pos += positives(f, args, rng, hog)
        neg += negatives(fr, args.neg_per_frame, rng, hog, NEG_HEIGHTS[args.posture])
    x = np.array(pos + neg, np.float64)
    y = np.concatenate([np.ones(len(pos)), -np.ones(len(neg))])
    return x, y, frames


def load_detector(path: Path) -> np.ndarray:
    """A saved model's detector vector (weights, then the bias)."""
    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    d = fs.getNode("detector").mat()
    fs.release()
    if d is None:
        sys.exit(f"{path}: no detector vector")
    return d.astype(np.float64).ravel()


def coded(f: Frame) -> Frame:
    """The frame with its depth code in place of the colour image (--cue depth)."""
    return Frame(depth_code(f.depth_mm.astype(np.float32) * np.float32(1e-3)), f.depth_mm,
                 f.t_cw, f.persons)


def save(path: Path, w, b, notes: str, cue: str = "rgb"):
    path.parent.mkdir(parents=True, exist_ok=True)
    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_WRITE)
    fs.write("window_width", WIN[0])
    fs.write("window_height", WIN[1])
    fs.write("notes", notes)
    fs.write("cue", cue)
    if cue == "depth":
        for key, value in DEPTH_CODE.items():
            fs.write(f"depth_code_{key}", value)
    fs.write("detector", np.concatenate([w, [b]]).astype(np.float32).reshape(1, -1))
    fs.release()


def main(argv=None):
    from pdt_synth import scenarios

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n", 2)[2])
    ap.add_argument("--bags", default=str(ROOT / "out" / "hog_train_bags"))
    ap.add_argument("--generate", action="store_true")
    ap.add_argument("--rate", type=float, default=2.0)
    ap.add_argument("--scenarios", default=",".join(scenarios.LIBRARY))
    ap.add_argument("--val-scenarios", default="three_people,lighting_change")
    ap.add_argument("--min-visible", type=float, default=0.3)
    ap.add_argument("--jitter", type=int, default=2)
    ap.add_argument("--neg-per-frame", type=int, default=6)
    ap.add_argument("--mine-per-frame", type=int, default=40)
    ap.add_argument("--max-hard", type=int, default=6000)
    ap.add_argument("--lam", type=float, default=1e-3)
    ap.add_argument("--prior", choices=("none", "default", "pdt"))
    ap.add_argument("--cue", choices=("rgb", "depth"), default="rgb")
    ap.add_argument("--posture", choices=("any", "sit"), default="any")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--extra-seeds", type=int, default=0)
    ap.add_argument("--compare", nargs="+", metavar="MODEL")
    ap.add_argument("--out")
    args = ap.parse_args(argv)
    if args.prior is None:
        args.prior = "default" if args.cue == "rgb" else "none"
    if args.cue == "depth" and (args.prior != "none" or args.posture != "any"):
        ap.error("--cue depth takes --prior none and --posture any: the priors are RGB models")
    if args.out is None:
        args.out = str(ROOT / "models" / ("hog_svm_pdt.yml" if args.cue == "rgb"
                                          else "hog_svm_depth.yml"))
    if not 0 <= args.extra_seeds < 1000:
        ap.error("--extra-seeds must be in [0, 1000): library seeds are 1000 apart")

    names = [n for n in args.scenarios.split(",") if n]
    val = [n for n in args.val_scenarios.split(",") if n in names]
    train = [n for n in names if n not in val]
    frames_by_name = {n: read_frames(p) for n, p in tqdm(list(zip(names, ensure_bags(args, names),
                                                                  strict=True)),
                                                        desc="reading bags", unit="bag")}
    for n in [] if args.compare else train:  # validation stays the library variants
        for p in ensure_bags(args, [n], args.extra_seeds)[1:]:
            frames_by_name[n] = frames_by_name[n] + read_frames(p)
    if args.cue == "depth":
        frames_by_name = {n: [coded(f) for f in fr] for n, fr in frames_by_name.items()}
    if args.compare:
        xv, yv, _ = dataset(frames_by_name, val, args, np.random.default_rng(args.seed), make_hog())
        compare(args.compare, xv, yv, args.posture)
        return
    rng = np.random.default_rng(args.seed)
    hog = make_hog()
    x, y, train_frames = dataset(frames_by_name, train, args, rng, hog)
    xv, yv, _ = dataset(frames_by_name, val, args, rng, hog)
    print(f"train: {len(train_frames)} frames of {len(train)} scenarios, "
          f"{int((y > 0).sum())} positives, {int((y < 0).sum())} negatives", flush=True)
    prior = {"none": None,
             "default": lambda: np.array(cv2.HOGDescriptor_getDefaultPeopleDetector(),
                                         np.float64).ravel(),
             "pdt": lambda: load_detector(ROOT / "models" / "hog_svm_pdt.yml")}[args.prior]
    prior = prior() if prior else None
    if prior is not None:
        print(f"prior    train {accuracy(x, y, prior[:-1], prior[-1])}\n"
              f"         val   {accuracy(xv, yv, prior[:-1], prior[-1])}")
    w, b = train_linear_svm(x, y, args.lam, prior=prior)
    print(f"round 0  train {accuracy(x, y, w, b)}\n         val   {accuracy(xv, yv, w, b)}")
    hard = mine_hard(train_frames, w, b, args, rng, hog)
    if hard:
        x = np.vstack([x, np.array(hard, np.float64)])
        y = np.concatenate([y, -np.ones(len(hard))])
        w, b = train_linear_svm(x, y, args.lam, prior=prior)
    print(f"round 1  +{len(hard)} hard negatives")
    print(f"         train {accuracy(x, y, w, b)}\n         val   {accuracy(xv, yv, w, b)}")
    notes = (f"train_hog_svm.py seed={args.seed} lam={args.lam} prior={args.prior} "
             f"posture={args.posture} cue={args.cue} extra_seeds={args.extra_seeds} "
             f"train={','.join(train)} val={','.join(val)} hard={len(hard)}; "
             "score = w.x + b (OpenCV HOG detector)")
    save(Path(args.out), w, b, notes, args.cue)
    print(f"wrote {args.out}")
    if args.posture == "sit":
        matched_threshold(train_frames, w, b, args, rng, hog)


def configured_hog() -> dict:
    """The hog section of the shipped config/person_detector.yaml."""
    import yaml

    return yaml.safe_load((ROOT / "config" / "person_detector.yaml").read_text())["hog"]


def compare(paths: list[str], x, y, posture: str) -> None:
    """Each model on one validation sample, the same for all (a training run draws its
    validation sample after its training sample, so runs on other data print other ones),
    at margin 0 and at the configured threshold."""
    thr = float(configured_hog()["seated_hit_threshold" if posture == "sit" else "hit_threshold"])
    pos = y > 0
    for path in paths:
        d = load_detector(Path(path))
        s = x @ d[:-1] + d[-1]
        print(f"{path}: {accuracy(x, y, d[:-1], d[-1])}\n    at {thr}: pos recall "
              f"{np.mean(s[pos] > thr):.4f}, neg false alarms {np.mean(s[~pos] > thr):.4f}")


def matched_threshold(frames, w, b, args, rng, hog):
    """The seated model's margin with the shipped person models' false-alarm rate: on fresh
    seated-height windows away from people in the training frames, the share that
    max(pdt, OpenCV default) scores above hog/hit_threshold; the seated threshold is the
    margin the seated model exceeds on that same share (at least hit_threshold)."""
    person_threshold = float(configured_hog()["hit_threshold"])
    pdt_svm = load_detector(ROOT / "models" / "hog_svm_pdt.yml")
    default = np.array(cv2.HOGDescriptor_getDefaultPeopleDetector(), np.float64).ravel()
    x = np.array(negatives(frames, args.neg_per_frame, rng, hog, NEG_HEIGHTS["sit"]))
    person = np.maximum(x @ pdt_svm[:-1] + pdt_svm[-1], x @ default[:-1] + default[-1])
    seated = x @ w + b
    rate = float(np.mean(person > person_threshold))
    thr = max(person_threshold, float(np.quantile(seated, 1.0 - rate)))
    print(f"false alarms on {len(x)} seated-height windows: person models "
          f"{rate:.4f} above {person_threshold}; seated model matches at {thr:.3f} "
          f"(hog/seated_hit_threshold)")
    return thr


if __name__ == "__main__":
    main()
