"""PNG contact sheet of a bag: N evenly spaced frames, each as the RGB image with the GT
boxes and ids drawn, and the colourised depth beside it. Reads the bag with python3-rosbag,
so it also shows what a ROS consumer gets."""

from __future__ import annotations

import argparse
from pathlib import Path

import cv2
import numpy as np
import rosbag

from .bagio import TOPICS

TILE_W, TILE_H = 320, 240
COLORS = [(60, 60, 255), (255, 140, 40), (60, 200, 60), (0, 200, 255), (200, 80, 200)]
DEPTH_MAX_MM = 6000


def _image(msg) -> np.ndarray:
    if msg.encoding == "bgr8":
        return np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width, 3)
    if msg.encoding == "16UC1":
        return np.frombuffer(msg.data, "<u2").reshape(msg.height, msg.width)
    raise ValueError(f"unexpected encoding {msg.encoding}")


def colourise_depth(depth_mm: np.ndarray) -> np.ndarray:
    """Turbo colour map over 0..6 m; no reading (0) is black."""
    d = np.clip(depth_mm.astype(np.float32) / DEPTH_MAX_MM, 0, 1)
    img = cv2.applyColorMap((255 * (1 - d)).astype(np.uint8), cv2.COLORMAP_TURBO)
    img[depth_mm == 0] = 0
    return img


def _text(img, s, org, scale=0.4, color=(255, 255, 255)):
    cv2.putText(img, s, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 0), 3, cv2.LINE_AA)
    cv2.putText(img, s, org, cv2.FONT_HERSHEY_SIMPLEX, scale, color, 1, cv2.LINE_AA)


def draw_gt(tile_bgr: np.ndarray, gt_msg, scale: float) -> np.ndarray:
    """Boxes with id, distance and visible fraction of every person in view, drawn on the
    already downscaled tile (so the labels stay legible)."""
    out = tile_bgr.copy()
    for p in gt_msg.persons if gt_msg is not None else []:
        if not p.in_view:
            continue
        c = COLORS[p.person_id % len(COLORS)]
        x, y = int(p.bbox_x * scale), int(p.bbox_y * scale)
        w, h = int(round(p.bbox_width * scale)), int(round(p.bbox_height * scale))
        cv2.rectangle(out, (x, y), (x + max(w, 1) - 1, y + max(h, 1) - 1), c, 1)
        if w * h < 40:  # a sliver at the border: the box says enough
            continue
        dist = float(np.hypot(p.position_robot.x, p.position_robot.y))
        label = f"{p.person_id}: {dist:.1f}m {100 * p.visible_fraction:.0f}%"
        # above the box, or inside it when the box touches the tile's top caption
        _text(out, label, (min(x + 2, TILE_W - 80), y + 30 if y < 30 else y - 4), 0.38, c)
    return out


def _collect(bag_path: Path, n: int):
    with rosbag.Bag(str(bag_path)) as bag:
        count = bag.get_message_count(TOPICS.rgb)
        want = set(np.linspace(0, count - 1, n).round().astype(int).tolist()) if count else set()
        rgb, stamps = {}, []
        for i, (_, m, _) in enumerate(bag.read_messages([TOPICS.rgb])):
            if i in want:
                rgb[m.header.stamp] = m
                stamps.append(m.header.stamp)
        depth, gt, isr = {}, {}, {}
        for topic, m, _ in bag.read_messages([TOPICS.depth, TOPICS.persons_gt, TOPICS.isr_gt]):
            st = m.header.stamp
            if st in rgb:
                {TOPICS.depth: depth, TOPICS.persons_gt: gt, TOPICS.isr_gt: isr}[topic][st] = m
    return stamps, rgb, depth, gt, isr


def tile(rgb_msg, depth_msg, gt_msg, isr_msg, index: int, t0) -> np.ndarray:
    rgb = _image(rgb_msg)
    dep = colourise_depth(_image(depth_msg)) if depth_msg is not None else np.zeros_like(rgb)
    left = cv2.resize(rgb, (TILE_W, TILE_H), interpolation=cv2.INTER_AREA)
    left = draw_gt(left, gt_msg, TILE_W / rgb.shape[1])
    right = cv2.resize(dep, (TILE_W, TILE_H), interpolation=cv2.INTER_NEAREST)
    t = (rgb_msg.header.stamp - t0).to_sec()
    _text(left, f"#{index}  t={t:.2f}s  stamp {rgb_msg.header.stamp.to_sec():.3f}", (4, 14))
    if isr_msg is not None:
        flags = f"ISR GT person:{int(isr_msg.foundperson)} robot:{int(isr_msg.foundMBOT)}"
        _text(left, flags, (4, TILE_H - 6), 0.4,
              (120, 255, 120) if isr_msg.foundperson and isr_msg.foundMBOT else (80, 80, 255))
    _text(right, "depth 0-6 m (black: no reading)", (4, 14))
    return np.hstack([left, np.full((TILE_H, 2, 3), 255, np.uint8), right])


def make_sheet(bag_path: Path, n: int = 12, cols: int = 3, title: str | None = None):
    stamps, rgb, depth, gt, isr = _collect(bag_path, n)
    if not stamps:
        raise ValueError(f"{bag_path}: no {TOPICS.rgb} messages")
    t0 = stamps[0]
    tiles = [tile(rgb[s], depth.get(s), gt.get(s), isr.get(s), i, t0)
             for i, s in enumerate(stamps)]
    blank = np.zeros_like(tiles[0])
    tiles += [blank] * (-len(tiles) % cols)
    pad = 4
    rows = [np.hstack([np.pad(t, ((pad, pad), (pad, pad), (0, 0)), constant_values=40)
                       for t in tiles[r:r + cols]]) for r in range(0, len(tiles), cols)]
    grid = np.vstack(rows)
    head = np.full((40, grid.shape[1], 3), 30, np.uint8)
    title = title or bag_path.stem
    span = f"{stamps[0].to_sec():.3f} .. {stamps[-1].to_sec():.3f} s"
    _text(head, f"{title}   {len(stamps)} frames, stamps {span}", (10, 27), 0.7)
    return np.vstack([head, grid])


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="pdt_contact_sheet", description=__doc__.split("\n")[0])
    p.add_argument("bag", type=Path)
    p.add_argument("-o", "--output", type=Path, help="PNG path (default: next to the bag)")
    p.add_argument("-n", "--frames", type=int, default=12, help="frames to show (default 12)")
    p.add_argument("--cols", type=int, default=3, help="tiles per row (default 3)")
    p.add_argument("--title", help="title (default: the bag's file name)")
    a = p.parse_args(argv)
    out = a.output or a.bag.with_suffix(".png")
    cv2.imwrite(str(out), make_sheet(a.bag, a.frames, a.cols, a.title))
    print(out)
    return 0
