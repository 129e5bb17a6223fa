"""Top-down view of a planned sequence: the flat's obstacles, people tracks, robot path and
camera field of view. Used by the contact sheet and to design scenarios."""

from __future__ import annotations

import numpy as np

from . import motion

COLORS = ["tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple"]


def draw(ax, world, plan, times=None, fov_deg: float = 62.7, fov_range: float = 4.0):
    """Draw onto a matplotlib axes (world metres, x right, y up)."""
    from matplotlib.patches import Polygon, Rectangle

    for x0, y0, x1, y1 in world.footprints:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="0.55", lw=0))
    for name, (x, y) in world.waypoints.items():
        del name
        ax.plot(x, y, ".", color="0.8", ms=2)
    for i, tr in enumerate(plan.tracks):
        c = COLORS[i % len(COLORS)]
        ax.plot(tr.x, tr.y, "-", color=c, lw=1)
        ax.plot(tr.x[0], tr.y[0], "o", color=c, ms=4)
        sit = tr.posture == 2
        ax.plot(tr.x[sit], tr.y[sit], "s", color=c, ms=3)
    r = plan.robot
    ax.plot(r[:, 0], r[:, 1], "k-", lw=1.5)
    times = plan.cam_times[:: max(1, len(plan.cam_times) // 6)] if times is None else times
    half = np.deg2rad(fov_deg / 2)
    for t in times:
        x, y, yaw = motion.sample_pose(plan.robot, float(t))
        pts = [(x, y)] + [(x + fov_range * np.cos(yaw + a), y + fov_range * np.sin(yaw + a))
                          for a in np.linspace(-half, half, 8)]
        ax.add_patch(Polygon(pts, closed=True, color="gold", alpha=0.12, lw=0))
        ax.plot([x, x + 0.35 * np.cos(yaw)], [y, y + 0.35 * np.sin(yaw)], "k-", lw=2)
    xmin, ymin, xmax, ymax = world.bounds
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)


def save(path, world, plan, title: str = ""):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 6.6))
    draw(ax, world, plan)
    ax.set_title(title, fontsize=9)
    fig.savefig(path, dpi=90, bbox_inches="tight")
    plt.close(fig)
