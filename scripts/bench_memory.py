#!/usr/bin/env python3
"""Memory over a long run (issue 11): the resident set size of the offline runner and of
the nodelet manager, sampled every 0.5 s while each processes the SYNTHETIC long_mixed
evaluation sequence (200 s, 3000 frames). Prints RSS at the start (after the first 10 % of
the run), at the middle and at the end, the peak and the growth from the 10 % mark to the
end, and writes a plot.

    python scripts/bench_memory.py [--bag out/eval2/bags/long_mixed_eval.bag] [--rate 2]
        [--out out/bench/memory]

The manager run is launch/play_bag.launch (rviz off) at --rate.
"""

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RUNNER = ROOT / ".ws/devel/lib/pdt/pdt_offline"


def rss_mb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except FileNotFoundError:
        return None
    return None


def sample(pid, done, period=0.5):
    t0, out = time.time(), []
    while not done():
        r = rss_mb(pid)
        if r is not None:
            out.append((time.time() - t0, r))
        time.sleep(period)
    return out


def summary(samples):
    if len(samples) < 4:
        return None
    n = len(samples)
    start = samples[n // 10][1]
    mid = samples[n // 2][1]
    end = samples[-1][1]
    peak = max(r for _, r in samples)
    return dict(start_mb=start, mid_mb=mid, end_mb=end, peak_mb=peak,
                growth_pct=100.0 * (end - start) / start, seconds=samples[-1][0])


def run_runner(bag, tmp):
    p = subprocess.Popen([str(RUNNER), str(bag), "--out", str(Path(tmp) / "run"), "--quiet"])
    s = sample(p.pid, lambda: p.poll() is not None)
    if p.returncode != 0:
        sys.exit(f"bench_memory: pdt_offline exited {p.returncode}")
    return s


def run_manager(bag, rate, port):
    """launch/play_bag.launch (rviz off): the manager with every stage, rosbag play --clock;
    roslaunch ends when the bag does."""
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}",
               ROS_IP=os.environ.get("ROS_IP", "127.0.0.1"))
    launch = subprocess.Popen(["roslaunch", "-p", str(port), "pdt", "play_bag.launch",
                               f"bag:={bag}", f"rate:={rate}", "rviz:=false"], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    try:
        pid = None
        for _ in range(150):
            out = subprocess.run(["pgrep", "-f", "nodelet manager __name:=pdt_manager"],
                                 capture_output=True, text=True).stdout.split()
            if out:
                pid = int(out[0])
                break
            time.sleep(0.2)
        if pid is None:
            sys.exit("bench_memory: the nodelet manager did not start")
        s = sample(pid, lambda: launch.poll() is not None)
    finally:
        if launch.poll() is None:
            os.killpg(launch.pid, signal.SIGINT)
            launch.wait(timeout=30)
    return s


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bag", default=str(ROOT / "out/eval2/bags/long_mixed_eval.bag"))
    p.add_argument("--rate", type=float, default=2.0)
    p.add_argument("--port", type=int, default=11433)
    p.add_argument("--out", default=str(ROOT / "out/bench/memory"))
    args = p.parse_args()
    if not Path(args.bag).is_file():
        sys.exit(f"bench_memory: {args.bag} missing (bash scripts/evaluate_split.sh makes it)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        print("[memory] pdt_offline ...", flush=True)
        runner = run_runner(args.bag, tmp)
    print(f"[memory] nodelet manager, rosbag play at {args.rate}x ...", flush=True)
    manager = run_manager(args.bag, args.rate, args.port)
    rows = {"pdt_offline": summary(runner), "nodelet manager": summary(manager)}
    print(f"\nSYNTHETIC {Path(args.bag).name}: resident set size, MB")
    print("| process | s | at 10 % | middle | end | peak | growth 10 % -> end |")
    print("|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        if r:
            print(f"| {name} | {r['seconds']:.0f} | {r['start_mb']:.1f} | {r['mid_mb']:.1f} | "
                  f"{r['end_mb']:.1f} | {r['peak_mb']:.1f} | {r['growth_pct']:+.1f} % |")
    (out / "memory.json").write_text(json.dumps({"rows": rows, "runner": runner,
                                                 "manager": manager}))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for name, s in (("pdt_offline", runner), ("nodelet manager", manager)):
        if s:
            ax.plot([t for t, _ in s], [r for _, r in s], label=name)
    ax.set(xlabel="s since start", ylabel="RSS, MB", title=Path(args.bag).name)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "memory.png", dpi=110)
    print(f"written: {out / 'memory.png'}")


if __name__ == "__main__":
    main()
