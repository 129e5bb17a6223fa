"""Figures of the report (matplotlib Agg; images with cv2)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The paper's section 4.3 counts (5161 images, 4496 relevant): method -> (TP, FP).
PAPER_RI = 4496
PAPER = {"haar": (1533, 85), "seg_hog": (2639, 520), "integrated": (3459, 32)}
LABELS = {"integrated": "integrated", "seg_hog": "seg+HOG", "haar": "Haar only",
          "hog_full": "full-frame HOG", "integrated_paperseg": "integrated (paper seg.)",
          "seg_hog_paperseg": "seg+HOG (paper seg.)"}
LAYER_BGR = {"hog": (255, 128, 0), "haar": (0, 140, 255), "depth": (160, 160, 160),
             "head_shoulders": (200, 0, 200)}
GT_BGR = (0, 200, 0)


def paper_pr(method: str) -> tuple[float, float] | None:
    if method not in PAPER:
        return None
    tp, fp = PAPER[method]
    return tp / (tp + fp), tp / PAPER_RI


def pr_bars(results: dict[str, dict], path: Path, title: str = "") -> Path:
    """Frame-level precision / recall per method (paper Fig. 6 left), paper bars beside ours.
    results: {variant: frame_level dict}."""
    names = list(results)
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(max(5.0, 1.6 * len(names) + 1.5), 3.6))
    w = 0.2
    ours_p = [results[n]["precision"] or 0 for n in names]
    ours_r = [results[n]["recall"] or 0 for n in names]
    ax.bar(x - 1.5 * w, ours_p, w, label="precision (ours)", color="tab:blue")
    ax.bar(x - 0.5 * w, ours_r, w, label="recall (ours)", color="tab:orange")
    pp = [paper_pr(n) for n in names]
    if any(pp):
        ax.bar(x + 0.5 * w, [p[0] if p else 0 for p in pp], w, label="precision (paper)",
               color="tab:blue", alpha=0.35, hatch="//", edgecolor="tab:blue")
        ax.bar(x + 1.5 * w, [p[1] if p else 0 for p in pp], w, label="recall (paper)",
               color="tab:orange", alpha=0.35, hatch="//", edgecolor="tab:orange")
    for xi, (p, r) in enumerate(zip(ours_p, ours_r, strict=True)):
        ax.text(xi - 1.5 * w, p + 0.01, f"{p:.2f}", ha="center", fontsize=7)
        ax.text(xi - 0.5 * w, r + 0.01, f"{r:.2f}", ha="center", fontsize=7)
    ax.set_xticks(x, [LABELS.get(n, n) for n in names])
    ax.set_ylim(0, 1.12)
    ax.set_ylabel("frame-level ratio")
    ax.set_title(title or "Detection: frame-level precision / recall (paper protocol)")
    ax.legend(fontsize=7, ncol=2, loc="upper left")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def trajectories(path: Path, title: str, gt_people: dict, robot_xy: np.ndarray | None,
                 tracks: dict, isr_target: np.ndarray | None = None) -> Path:
    """World-frame GT paths vs tracked positions (paper Fig. 6 right).
    gt_people: {person_id: (n, 2)}; tracks: {track_id: (n, 2)}; robot_xy (n, 2)."""
    fig, ax = plt.subplots(figsize=(6, 5))
    for pid, xy in gt_people.items():
        ax.plot(xy[:, 0], xy[:, 1], "-", lw=2.5, alpha=0.5, label=f"GT person {pid}")
    if isr_target is not None and len(isr_target):
        ax.plot(isr_target[:, 0], isr_target[:, 1], "r.", ms=3, label="ISR GT target (valid)")
    if robot_xy is not None and len(robot_xy):
        ax.plot(robot_xy[:, 0], robot_xy[:, 1], "k--", lw=1.2, label="robot GT")
        ax.plot(robot_xy[:1, 0], robot_xy[:1, 1], "ks", ms=6)
    cmap = plt.get_cmap("tab10")
    for i, (tid, xy) in enumerate(sorted(tracks.items())):
        ax.plot(xy[:, 0], xy[:, 1], ".", ms=2.5, color=cmap(i % 10),
                label=f"track {tid}" if i < 12 else None)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("world x (m)")
    ax.set_ylabel("world y (m)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, loc="best", markerscale=3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def error_over_time(path: Path, title: str, series: dict[str, tuple]) -> Path:
    """series: {label: (t_seconds, err_m)}; NaN = no estimate (gap in the line)."""
    fig, ax = plt.subplots(figsize=(7, 2.8))
    for label, (t, e) in series.items():
        t, e = np.asarray(t, float), np.asarray(e, float)
        if len(t) > 2:  # break the line where frames are missing (no valid GT)
            gap = np.flatnonzero(np.diff(t) > 1.5 * np.median(np.diff(t))) + 1
            t, e = np.insert(t, gap, np.nan), np.insert(e, gap, np.nan)
        ax.plot(t, e, ".-", ms=2, lw=0.8, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("error (m)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.set_ylim(bottom=0)
    if series:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def draw_frame(img: np.ndarray, gt_boxes, dets, labels, caption: str) -> np.ndarray:
    """GT boxes (green, person id), detections (colour by layer, 'layer [track]')."""
    import cv2

    out = img.copy()
    for pid, (x, y, w, h) in gt_boxes:
        if w > 0 and h > 0:
            cv2.rectangle(out, (int(x), int(y)), (int(x + w), int(y + h)), GT_BGR, 2)
            cv2.putText(out, f"GT {pid}", (int(x), max(12, int(y) - 4)),
                        cv2.FONT_HERSHEY_SIMPLEX, 0.45, GT_BGR, 1, cv2.LINE_AA)
    for (layer, x, y, w, h), lab in zip(dets, labels, strict=True):
        c = LAYER_BGR.get(layer, (255, 0, 255))
        cv2.rectangle(out, (int(x), int(y)), (int(x + w), int(y + h)), c, 2)
        cv2.putText(out, lab, (int(x) + 2, int(y + h) - 5), cv2.FONT_HERSHEY_SIMPLEX, 0.45, c,
                    1, cv2.LINE_AA)
    cv2.rectangle(out, (0, 0), (out.shape[1], 18), (0, 0, 0), -1)
    cv2.putText(out, caption, (4, 13), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (255, 255, 255), 1,
                cv2.LINE_AA)
    return out


def write_strip(path: Path, tiles: list[np.ndarray], width: int = 400) -> Path | None:
    """Tiles side by side, each scaled to `width` pixels."""
    import cv2

    if not tiles:
        return None
    scaled = [cv2.resize(t, (width, int(t.shape[0] * width / t.shape[1]))) for t in tiles]
    h = max(t.shape[0] for t in scaled)
    scaled = [np.pad(t, ((0, h - t.shape[0]), (0, 0), (0, 0))) for t in scaled]
    cv2.imwrite(str(path), np.concatenate(scaled, axis=1))
    return path
