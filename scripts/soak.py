#!/usr/bin/env python3
"""Soak (issue 12): an hour of generated input through the live graph (launch/pdt.launch,
shipped config), faster than real time on a simulated clock. The frames of a generated
sequence are published in a loop, restamped 1/15 s apart from a simulated start, at
--speed times real time. Every simulated minute it records the manager's RSS, the latency
from publishing the depth image to receiving /pdt/tracks (median, p90), the frames that got
no tracks message, and the track ids first seen (churn: the loop's end jumps the people and
the odometry, so some churn per loop is expected). Prints the table and the RSS growth from
minute 5 to the end (target < 5 %), and writes out/soak/soak.{json,md,png}.

    python scripts/soak.py [--bag out/demo/demo_eval.bag] [--minutes 60]
        [--speed 3] [--loop-frames 300] [--out out/soak]
"""

import argparse
import json
import sys
import threading
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
from bench_live_latency import live_graph, load_frames, manager_pid  # noqa: E402

RATE = 15.0  # simulated frames per second


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bag", default=str(ROOT / "out/demo/demo_eval.bag"))
    p.add_argument("--minutes", type=float, default=60.0, help="simulated minutes")
    p.add_argument("--speed", type=float, default=3.0, help="times real time")
    p.add_argument("--loop-frames", type=int, default=300, help="frames of the bag looped")
    p.add_argument("--port", type=int, default=11433)
    p.add_argument("--out", default=str(ROOT / "out/soak"))
    return p.parse_args()


def minute_rows(sent, received, ids_by_stamp, rss):
    """One row per simulated minute from the per-frame records."""
    per_min = int(60 * RATE)
    stamps = sorted(sent)
    seen, rows = set(), []
    for m in range(len(stamps) // per_min):
        block = stamps[m * per_min:(m + 1) * per_min]
        lat = [1e3 * (received[s] - sent[s]) for s in block if s in received]
        new = 0
        for s in block:
            for i in ids_by_stamp.get(s, ()):
                if i not in seen:
                    seen.add(i)
                    new += 1
        r = [v for t, v in rss if m * 60 <= t < (m + 1) * 60]
        rows.append({"minute": m + 1, "rss_mb": float(np.mean(r)) if r else float("nan"),
                     "latency_median_ms": float(np.median(lat)) if lat else float("nan"),
                     "latency_p90_ms": float(np.percentile(lat, 90)) if lat else float("nan"),
                     "frames": len(block), "no_tracks": len(block) - len(lat), "new_ids": new})
    return rows


def plot(rows, path, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = [r["minute"] for r in rows]
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    ax[0].plot(m, [r["rss_mb"] for r in rows], "o-")
    ax[0].set_ylabel("manager RSS (MB)")
    ax[1].plot(m, [r["latency_median_ms"] for r in rows], "o-", label="median")
    ax[1].plot(m, [r["latency_p90_ms"] for r in rows], "s--", label="p90")
    ax[1].set_ylabel("depth -> tracks (ms)")
    ax[1].legend()
    ax[2].bar(m, [r["new_ids"] for r in rows])
    ax[2].set_ylabel("new track ids")
    ax[2].set_xlabel("simulated minute")
    ax[0].set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    a = parse_args()
    frames, topics = load_frames(a.bag, a.loop_frames)
    sent, received, ids_by_stamp, rss = {}, {}, {}, []
    lock = threading.Lock()
    with live_graph(a.port, "pdt_soak", topics) as (pid, pubs):
        import rospy
        from pdt.msg import TrackedPersonArray

        def on_tracks(msg):
            t = time.time()
            with lock:
                received[msg.header.stamp.to_nsec()] = t
                ids_by_stamp[msg.header.stamp.to_nsec()] = [
                    tr.track_id for tr in msg.tracks if tr.state == tr.STATE_CONFIRMED]

        rospy.Subscriber("/pdt/tracks", TrackedPersonArray, on_tracks, queue_size=20)
        time.sleep(2.0)
        total = int(a.minutes * 60 * RATE)
        sim0 = rospy.Time(1_500_000_000)
        wall0 = time.time()
        for i in range(total):
            depth, rgb, info, odom = frames[i % len(frames)]
            stamp = sim0 + rospy.Duration.from_sec(i / RATE)
            for m in (depth, rgb, info):
                m.header.stamp = stamp
            if odom is not None:
                odom.header.stamp = stamp
                pubs["odom"].publish(odom)
            pubs["info"].publish(info)
            pubs["rgb"].publish(rgb)
            with lock:
                sent[stamp.to_nsec()] = time.time()
            pubs["depth"].publish(depth)
            if i % int(10 * RATE) == 0:  # every 10 simulated seconds
                rss.append((i / RATE, rss_mb(pid)))
            if i % int(60 * RATE) == 0:
                print(f"[soak] simulated minute {i / RATE / 60:.0f}/{a.minutes:.0f}, "
                      f"wall {time.time() - wall0:.0f} s, RSS {rss_mb(pid):.1f} MB", flush=True)
            time.sleep(max(0.0, wall0 + (i + 1) / (RATE * a.speed) - time.time()))
        time.sleep(2.0)
        pid_end = manager_pid()

    with lock:
        rows = minute_rows(sent, received, ids_by_stamp, rss)
    from5 = [r for r in rows if r["minute"] >= 5]
    growth = 100.0 * (from5[-1]["rss_mb"] / from5[0]["rss_mb"] - 1.0) if len(from5) > 1 else 0
    title = (f"SYNTHETIC soak: {Path(a.bag).name} ({a.loop_frames} frames looped), "
             f"{a.minutes:.0f} simulated min at {a.speed:g}x real time; manager pid "
             f"{pid}{'' if pid_end == pid else f' -> {pid_end} (RESPAWNED)'}")
    lines = [title, "", "| minute | RSS MB | latency median ms | p90 ms | frames | no tracks msg "
             "| new ids |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['minute']} | {r['rss_mb']:.1f} | {r['latency_median_ms']:.2f} | "
                     f"{r['latency_p90_ms']:.2f} | {r['frames']} | {r['no_tracks']} | "
                     f"{r['new_ids']} |")
    lat5 = [r["latency_median_ms"] for r in from5]
    lines += ["", f"RSS growth from minute 5 to the end: {growth:+.2f} % (target < 5 %); "
              f"latency median from minute 5: first {lat5[0]:.2f} ms, last {lat5[-1]:.2f} ms, "
              f"max {max(lat5):.2f} ms" if lat5 else "too short for the minute-5 figures"]
    text = "\n".join(lines)
    print(text)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "soak.md").write_text(text + "\n")
    (out / "soak.json").write_text(json.dumps({"args": vars(a), "rows": rows,
                                               "rss_growth_pct": growth}, indent=1))
    plot(rows, out / "soak.png", title)
    print(f"written: {out}/soak.md, soak.json, soak.png")


if __name__ == "__main__":
    main()
