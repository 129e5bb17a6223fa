#!/usr/bin/env python3
"""Live-graph latency: replays a bag's frames into the nodelet manager (launch/pdt.launch,
shipped config, the manager pinned to one core) at 15 and 30 Hz, restamped with the wall
clock, and prints, per rate, the median / p90 / max ms from publishing the depth image to
receiving /pdt/detections and /pdt/tracks (--peer: /pdt/depth_metric alone, the transport
into the manager plus the first stage), the frames dropped on the way, the manager's CPU share,
and the share of CPU time the hypervisor stole during the run (pdt_bench/steal.py).

By default the frames come from this process, as from a camera driver in its own process:
every image is serialised and copied into the manager. --in-manager loads pdt/LatencyBench
into the manager instead, a stand-in for a driver loaded as a nodelet beside pdt
(openni2_camera, freenect_camera): the images reach pdt as shared pointers, and arrivals
are timed inside the manager. Its CPU share leaves out the stand-in's own thread.

    python scripts/bench_live_latency.py [--bag out/demo/demo_eval.bag] [--frames 300]
        [--rates 15 30] [--core 1] [--peer | --in-manager] [--json out/bench/live_latency.json]

Needs the built workspace (scripts/setup.sh). Starts its own master on --port.
"""

import argparse
import contextlib
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from pdt_bench.steal import cpu_times, steal_fraction, steal_note  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
TOPICS = {"depth": "/mbot06/camera/depth_registered/image_raw",
          "rgb": "/mbot06/camera/rgb/image_raw",
          "info": "/mbot06/camera/depth_registered/camera_info",
          "odom": "/mbot06/odom"}


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bag", default=str(ROOT / "out/demo/demo_eval.bag"))
    p.add_argument("--frames", type=int, default=300, help="frames per rate (default 300)")
    p.add_argument("--rates", type=float, nargs="+", default=[15.0, 30.0])
    p.add_argument("--core", type=int, default=1, help="CPU the manager is pinned to; -1: none")
    p.add_argument("--port", type=int, default=11422)
    p.add_argument("--peer", action="store_true",
                   help="measure /pdt/depth_metric only (transport + first stage)")
    p.add_argument("--in-manager", action="store_true",
                   help="replay from pdt/LatencyBench inside the manager (zero copy)")
    p.add_argument("--json", default=None,
                   help="default out/bench/live_latency[_peer|_in_manager].json")
    args = p.parse_args()
    if args.peer and args.in_manager:
        p.error("--peer and --in-manager are separate runs")
    if args.json is None:
        suffix = "_peer" if args.peer else "_in_manager" if args.in_manager else ""
        args.json = str(ROOT / f"out/bench/live_latency{suffix}.json")
    return args


def load_frames(bag_path, n):
    """The first n (depth, rgb, camera_info, odom) sets of an ISR-layout bag, by depth stamp."""
    import rosbag

    topics = TOPICS
    by_stamp, odom = {}, []
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _ in bag.read_messages(topics=list(topics.values())):
            if topic == topics["odom"]:
                odom.append(msg)
                continue
            key = next(k for k, v in topics.items() if v == topic)
            by_stamp.setdefault(msg.header.stamp.to_nsec(), {})[key] = msg
    sets = [by_stamp[s] for s in sorted(by_stamp) if len(by_stamp[s]) == 3]
    if not sets:
        sys.exit(f"bench_live_latency: no complete depth/rgb/camera_info set in {bag_path}")
    odom_stamps = np.array([o.header.stamp.to_sec() for o in odom]) if odom else None
    out = []
    for i in range(n):
        s = sets[i % len(sets)]
        t = s["depth"].header.stamp.to_sec()
        o = odom[int(np.argmin(np.abs(odom_stamps - t)))] if odom else None
        out.append((s["depth"], s["rgb"], s["info"], o))
    return out, topics


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def manager_pid(timeout=30.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        out = subprocess.run(["pgrep", "-f", "nodelet manager __name:=pdt_manager"],
                             capture_output=True, text=True).stdout.split()
        if out:
            return int(out[0])
        time.sleep(0.2)
    sys.exit("bench_live_latency: the nodelet manager did not start")


@contextlib.contextmanager
def live_graph(port, node_name, topics, launch_args=(), publishers=True):
    """roslaunch pdt.launch on its own master at `port`, wait until /pdt/tracks is advertised,
    yield (manager pid, input publishers by depth/rgb/info/odom, or {} without `publishers`);
    SIGINT to the launch after."""
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}",
               ROS_IP=os.environ.get("ROS_IP", "127.0.0.1"))
    os.environ.update(env)
    launch = subprocess.Popen(["roslaunch", "-p", str(port), "pdt", "pdt.launch", *launch_args],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    try:
        import rospy
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import CameraInfo, Image

        time.sleep(2.0)
        rospy.init_node(node_name, disable_signals=True)
        pid = manager_pid()
        deadline = time.time() + 60
        while "/pdt/tracks" not in dict(rospy.get_published_topics()):
            if time.time() > deadline:
                sys.exit(f"{node_name}: the graph never advertised /pdt/tracks")
            time.sleep(0.2)
        if not publishers:
            yield pid, {}
            return
        yield pid, {"depth": rospy.Publisher(topics["depth"], Image, queue_size=5),
                    "rgb": rospy.Publisher(topics["rgb"], Image, queue_size=5),
                    "info": rospy.Publisher(topics["info"], CameraInfo, queue_size=5),
                    "odom": rospy.Publisher(topics["odom"], Odometry, queue_size=20)}
    finally:
        os.killpg(launch.pid, signal.SIGINT)
        launch.wait(timeout=30)


def stats(ms):
    if not ms:
        return {"median": float("nan"), "p90": float("nan"), "max": float("nan"), "n": 0}
    a = np.asarray(ms)
    return {"median": float(np.median(a)), "p90": float(np.percentile(a, 90)),
            "max": float(a.max()), "n": int(a.size)}


def run_rate(rospy, pubs, frames, rate, received, lock, pid):
    sent = {}
    with lock:
        for table in received.values():
            table.clear()
    period = 1.0 / rate
    cpu0, wall0, host0 = cpu_seconds(pid), time.time(), cpu_times()
    next_t = time.time()
    for i, (depth, rgb, info, odom) in enumerate(frames):
        now = rospy.Time.now()
        for m in (depth, rgb, info):
            m.header.stamp = now
        if odom is not None:
            odom.header.stamp = now
            pubs["odom"].publish(odom)
        pubs["info"].publish(info)
        pubs["rgb"].publish(rgb)
        sent[now.to_nsec()] = time.time()
        pubs["depth"].publish(depth)
        if (i + 1) % 50 == 0:
            print(f"[live latency] {rate:.0f} Hz: {i + 1}/{len(frames)} frames", flush=True)
        next_t += period
        time.sleep(max(0.0, next_t - time.time()))
    time.sleep(1.0)  # the last frames' outputs
    cpu = (cpu_seconds(pid) - cpu0) / (time.time() - wall0)
    row = {"rate_hz": rate, "frames": len(frames), "manager_cpu_share": cpu,
           "steal": steal_fraction(host0, cpu_times())}
    with lock:
        for name, table in received.items():
            ms = [1e3 * (table[s] - sent[s]) for s in sent if s in table]
            row[name] = stats(ms)
            row[name]["dropped"] = len(sent) - len(ms)
    return row


def run_in_manager(args):
    """Loads pdt/LatencyBench into the graph's manager, waits for the CSV it writes at the
    end, and turns it into the same rows as run_rate's."""
    prefix = f"taskset -c {args.core}" if args.core >= 0 else ""
    out = Path(args.json).with_suffix(".frames.csv")
    out.parent.mkdir(parents=True, exist_ok=True)
    for stale in (out, Path(f"{out}.cpu.csv"), Path(f"{out}.error")):
        stale.unlink(missing_ok=True)
    with live_graph(args.port, "bench_live_latency", TOPICS, [f"manager_prefix:={prefix}"],
                    publishers=False):
        import rospy

        name = "/pdt_latency_bench"
        for key, value in {"bag": str(Path(args.bag).resolve()), "frames": args.frames,
                           "rates": [float(r) for r in args.rates],
                           "output": str(out.resolve())}.items():
            rospy.set_param(f"{name}/{key}", value)
        host0 = cpu_times()
        loader = subprocess.Popen(["rosrun", "nodelet", "nodelet", "load", "pdt/LatencyBench",
                                   "/pdt_manager", f"__name:={name[1:]}"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                  start_new_session=True)
        try:
            budget = 60.0 + sum(args.frames / r + 1.0 for r in args.rates)
            t0 = time.time()
            while not out.exists():
                if Path(f"{out}.error").exists():
                    sys.exit("bench_live_latency: pdt/LatencyBench: "
                             + Path(f"{out}.error").read_text().strip())
                if time.time() - t0 > budget:
                    sys.exit(f"bench_live_latency: no {out} after {budget:.0f} s")
                time.sleep(1.0)
                if int(time.time() - t0) % 10 == 0:
                    print(f"[live latency, in manager] {time.time() - t0:.0f} s of at most "
                          f"{budget:.0f}", flush=True)
            steal = steal_fraction(host0, cpu_times())  # the whole run: all rates
        finally:
            os.killpg(loader.pid, signal.SIGINT)
            loader.wait(timeout=30)
    frames = np.genfromtxt(out, delimiter=",", names=True)
    cpu = np.genfromtxt(f"{out}.cpu.csv", delimiter=",", names=True, ndmin=1)
    rows = []
    for c in cpu:
        rate = float(c["rate_hz"])
        f = frames[frames["rate_hz"] == rate]
        row = {"rate_hz": rate, "frames": int(f.size),
               "manager_cpu_share": float((c["process_cpu_s"] - c["source_cpu_s"]) / c["wall_s"]),
               "steal": steal}
        for name in [n[:-2] for n in frames.dtype.names if n.endswith("_s") and n != "sent_s"]:
            ms = 1e3 * (f[f"{name}_s"] - f["sent_s"])
            ms = ms[np.isfinite(ms)]
            row[name] = stats(list(ms))
            row[name]["dropped"] = int(f.size - ms.size)
        rows.append(row)
    return rows


def main():
    args = parse_args()
    if args.in_manager:
        print_rows(args, run_in_manager(args), "in the manager (pdt/LatencyBench, zero copy)")
        return
    frames, topics = load_frames(args.bag, args.frames)
    prefix = f"taskset -c {args.core}" if args.core >= 0 else ""
    with live_graph(args.port, "bench_live_latency", topics,
                    [f"manager_prefix:={prefix}"]) as (pid, pubs):
        import rospy
        from pdt.msg import DetectedPersonArray, TrackedPersonArray
        from sensor_msgs.msg import Image

        lock = threading.Lock()
        received = {"detections": {}, "tracks": {}}
        if args.peer:
            received = {"depth_metric": {}}

        def keep(name):
            def cb(msg):
                t = time.time()
                with lock:
                    received[name][msg.header.stamp.to_nsec()] = t
            return cb

        if args.peer:
            # The peer: transport into the manager and the first stage alone. Subscribing it
            # from this process makes the manager serialise a 1.2 MB image per frame, which
            # slows every stage; so it is a separate run, not beside the others.
            rospy.Subscriber("/pdt/depth_metric", Image, keep("depth_metric"), queue_size=10)
        else:
            rospy.Subscriber("/pdt/detections", DetectedPersonArray, keep("detections"),
                             queue_size=10)
            rospy.Subscriber("/pdt/tracks", TrackedPersonArray, keep("tracks"), queue_size=10)
        time.sleep(2.0)  # subscriptions settle
        rows = [run_rate(rospy, pubs, frames, r, received, lock, pid) for r in args.rates]
    print_rows(args, rows, "from this process (serialised)")


def print_rows(args, rows, source):
    core = f"core {args.core}" if args.core >= 0 else "unpinned"
    print(f"\nLive graph latency, {Path(args.bag).name}, {args.frames} frames per rate, "
          f"manager on {core}, frames published {source}; ms from publishing the depth image "
          "to receiving each output")
    print("| rate | output | median ms | p90 ms | max ms | dropped | manager CPU | CPU stolen |")
    print("|---|---|---|---|---|---|---|---|")
    for row in rows:
        for name in [k for k in ("depth_metric", "detections", "tracks") if k in row]:
            s = row[name]
            print(f"| {row['rate_hz']:.0f} Hz | /pdt/{name} | {s['median']:.2f} | {s['p90']:.2f} "
                  f"| {s['max']:.2f} | {s['dropped']} | {100 * row['manager_cpu_share']:.0f} % "
                  f"| {100 * row['steal']:.1f} % |")
    print(steal_note(max(row["steal"] for row in rows)))
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps({"bag": args.bag, "core": args.core,
                                           "source": source, "rows": rows}, indent=1))
    print(f"written: {args.json}")


if __name__ == "__main__":
    main()
