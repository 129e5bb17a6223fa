"""The sequence generator: scenario -> motion -> render -> GT -> lz4 bag.

Everything random is drawn from independent streams spawned from the scenario seed, so a
seed gives byte-identical images, and changing e.g. the odometry model does not change the
rendered people.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from genpy import Time

from . import gt, motion, msgbuild, odometry
from .bagio import TOPICS, BagWriter
from .scenarios import Scenario
from .types import CameraMount, Intrinsics, PersonState

EPOCH_S = 1400000000  # s, first stamp of every sequence (fixed for determinism)
ODOM_RATE = 50.0  # Hz
DEFAULT_MOUNT = CameraMount()  # 1.10 m, 10 deg: the demo's, and the ISR robot's
MOUNT_HEIGHT_RANGE = (0.9, 1.5)  # m, camera height of randomised mountings
MOUNT_PITCH_RANGE = (0.0, 20.0)  # deg, downward pitch of randomised mountings
# a mounting must keep a standing adult's head (1.75 m) in view at 3.5 m: a camera that
# cannot see faces at conversation distance is not how a service robot is built
MOUNT_HEAD_VIEW = (1.75, 3.5)


def sample_mount(rng: np.random.Generator, intr: Intrinsics | None = None) -> CameraMount:
    """A random camera mounting: height uniform in MOUNT_HEIGHT_RANGE, then pitch uniform
    in [MOUNT_PITCH_RANGE[0], the largest pitch that keeps MOUNT_HEAD_VIEW in the image]."""
    intr = intr or Intrinsics()
    h = float(rng.uniform(*MOUNT_HEIGHT_RANGE))
    half_vfov = math.degrees(math.atan(intr.cy / intr.fy))
    head_h, head_d = MOUNT_HEAD_VIEW
    p_max = min(MOUNT_PITCH_RANGE[1], half_vfov - math.degrees(math.atan2(head_h - h, head_d)))
    p = float(rng.uniform(MOUNT_PITCH_RANGE[0], max(p_max, MOUNT_PITCH_RANGE[0])))
    return CameraMount(x=DEFAULT_MOUNT.x, y=DEFAULT_MOUNT.y, z=round(h, 4),
                       tilt_deg=round(p, 3))


@dataclass
class Options:
    rate: float = 15.0  # camera frames per second
    duration: float | None = None  # s, None = the scenario's
    seed: int | None = None  # None = the scenario's
    intrinsics: Intrinsics = field(default_factory=Intrinsics)
    # None: the scenario's mounting (randomised from its seed, fixed for 'demo');
    # a CameraMount fixes it for every scenario
    mount: CameraMount | None = None
    # error of the mounting that /tf_static reports (tf = truth + error); the images and
    # /pdt/gt/persons always use the true mounting
    mount_error_height: float = 0.0  # m
    mount_error_pitch: float = 0.0  # deg, positive = tf says more nose-down than the truth
    odom_noise: odometry.OdomNoise = field(default_factory=odometry.OdomNoise)
    dropouts: gt.GtDropouts = field(default_factory=gt.GtDropouts)
    progress: bool = True


@dataclass
class Summary:
    path: Path
    scenario: str
    split: str
    seed: int
    frames: int
    persons: int
    duration: float
    size_bytes: int
    wall_s: float
    gt_available: float  # fraction of frames with both foundperson and foundMBOT
    person_in_view: float  # fraction of frames where the target person has visible pixels
    timings_ms: dict
    cpu_s: float = 0.0  # process CPU time: immune to other processes sharing the core
    mount: CameraMount | None = None  # true camera mounting
    mount_tf: CameraMount | None = None  # mounting written to /tf_static

    @property
    def fps(self) -> float:
        return self.frames / self.wall_s if self.wall_s > 0 else float("nan")

    @property
    def cpu_fps(self) -> float:
        return self.frames / self.cpu_s if self.cpu_s > 0 else float("nan")

    def lines(self) -> list[str]:
        mb = self.size_bytes / 1e6
        return [
            f"bag:        {self.path}",
            f"scenario:   {self.scenario} (split {self.split}, seed {self.seed})",
            f"frames:     {self.frames} over {self.duration:.1f} s",
            f"persons:    {self.persons}",
            f"file size:  {mb:.1f} MB ({mb / max(self.duration, 1e-9) * 60:.0f} MB/min)",
            f"speed:      {self.fps:.1f} frames/s ({self.wall_s:.1f} s wall, "
            f"{self.cpu_fps:.1f} frames/s of CPU time)",
            f"ISR GT available (person and robot): {100 * self.gt_available:.0f}% of frames",
            f"target person visible: {100 * self.person_in_view:.0f}% of frames",
        ] + ([f"camera mount: {self.mount.z:.3f} m, pitch {self.mount.tilt_deg:.2f} deg (tf: "
              f"{self.mount_tf.z:.3f} m, {self.mount_tf.tilt_deg:.2f} deg)"]
             if self.mount and self.mount_tf else [])


def stamp(t: float) -> Time:
    """Stamp at t s after the epoch; integer seconds + nanoseconds, never a float 1.4e18
    (whose resolution is ~256 ns)."""
    return Time(EPOCH_S, int(round(t * 1e9)))


@dataclass
class Plan:
    """Everything about a sequence that does not need the renderer."""

    scenario: Scenario
    bodies: list
    tracks: list
    robot: np.ndarray  # GT robot poses on the motion grid
    cam_times: np.ndarray
    odom_times: np.ndarray
    odom_gt: np.ndarray
    odom: np.ndarray
    odom_std: np.ndarray
    avail: gt.Availability
    render_rng: np.random.Generator
    mount: CameraMount = DEFAULT_MOUNT  # the true mounting (images, GT)
    mount_tf: CameraMount = DEFAULT_MOUNT  # what /tf_static says (truth + Options error)


def make_plan(scn: Scenario, opt: Options) -> Plan:
    from .body import sample_body

    if opt.seed is not None:
        scn = replace(scn, seed=opt.seed)
    if opt.duration is not None:
        scn = replace(scn, duration=opt.duration)
    # spawn(6)'s first five children are spawn(5)'s: adding the mount stream changed no
    # other stream
    r_body, r_motion, r_odom, r_gt, r_render, r_mount = (
        np.random.default_rng(s) for s in np.random.SeedSequence(scn.seed).spawn(6))
    if opt.mount is not None:
        mount = opt.mount
    elif scn.fixed_mount is not None:
        mount = scn.fixed_mount
    else:
        mount = sample_mount(r_mount, opt.intrinsics)
    mount_tf = replace(mount, z=mount.z + opt.mount_error_height,
                       tilt_deg=mount.tilt_deg + opt.mount_error_pitch)
    bodies = [sample_body(r_body, scn.split) for _ in scn.people]
    tracks: list = []
    for p, b in zip(scn.people, bodies, strict=True):
        tracks.append(motion.simulate_person(p, b.height, scn.duration, r_motion, tuple(tracks)))
    robot = motion.simulate_robot(scn.robot, tracks, scn.duration)
    cam_times = np.arange(int(np.floor(scn.duration * opt.rate + 1e-9))) / opt.rate
    odom_times = np.arange(int(np.floor(scn.duration * ODOM_RATE + 1e-9)) + 1) / ODOM_RATE
    odom_gt = motion.sample_poses(robot, odom_times)
    odom = odometry.simulate(odom_gt, opt.odom_noise, r_odom)
    odom_std = odometry.expected_error_std(odom_gt, opt.odom_noise)
    avail = gt.availability(len(cam_times), opt.rate, opt.dropouts, r_gt,
                            has_target=scn.target is not None and bool(scn.people))
    return Plan(scn, bodies, tracks, robot, cam_times, odom_times, odom_gt, odom, odom_std,
                avail, r_render, mount, mount_tf)


def people_at(plan: Plan, t: float) -> list[PersonState]:
    return [PersonState(person_id=i, body=b, **motion.track_at(tr, t))
            for i, (b, tr) in enumerate(zip(plan.bodies, plan.tracks, strict=True))]


def write_odometry(bag: BagWriter, plan: Plan, j: int):
    t = plan.odom_times[j]
    pose = plan.odom[j]
    k = max(j, 1)
    inc = odometry.relative_increments(plan.odom[k - 1:k + 1])[0] * ODOM_RATE
    var = plan.odom_std[j] ** 2 + 1e-8
    twist_var = (0.02**2, 0.02**2, 0.03**2)
    st = stamp(t)
    bag.write(TOPICS.odom, msgbuild.odometry(pose, inc, var, twist_var, st, j), st)
    bag.write(TOPICS.tf, msgbuild.tf_odom(pose, st), st)


class Sequence:
    """Renders and writes one plan; `frames()` yields (k, t, people, frame) for tools."""

    def __init__(self, plan: Plan, opt: Options):
        from .lighting import ExposureState, lighting_at
        from .render import FrameRenderer, camera_pose_world
        from .world import make_flat

        self.plan, self.opt = plan, opt
        self.world = make_flat(plan.scenario.world_seed)
        self.mount = plan.mount  # the true mounting
        self.renderer = FrameRenderer(self.world, opt.intrinsics, plan.mount)
        self._light = lighting_at
        self._exposure = ExposureState()  # auto-exposure lag carried from frame to frame
        self._cam_pose = camera_pose_world

    def render(self, k: int, sequential: bool = False):
        """Render frame k; `sequential` (frames in order) carries the exposure lag along,
        otherwise the lag is recomputed from scratch (random access, for checks/tools)."""
        t = float(self.plan.cam_times[k])
        pose = motion.sample_pose(self.plan.robot, t)
        people = people_at(self.plan, t)
        light = self._light(self.world, t, self.plan.scenario.lighting, (pose[0], pose[1]),
                            self._exposure if sequential else None)
        frame = self.renderer.render(tuple(pose), people, light, self.plan.render_rng)
        return t, pose, people, frame

    def write_frame(self, bag: BagWriter, k: int, timings: dict):
        t, pose, people, frame = self.render(k, sequential=True)
        t0 = time.perf_counter()
        st = stamp(t)
        intr = self.opt.intrinsics
        bag.write(TOPICS.rgb, msgbuild.image_bgr8(frame.bgr, st, k), st)
        bag.write(TOPICS.depth, msgbuild.image_depth16(frame.depth_mm, st, k), st)
        bag.write(TOPICS.rgb_info, msgbuild.camera_info(intr, st, k), st)
        bag.write(TOPICS.depth_info, msgbuild.camera_info(intr, st, k), st)
        t_wc = self._cam_pose(tuple(pose), self.plan.mount)
        bag.write(TOPICS.persons_gt, gt.persons_msg(people, frame.people, pose, t_wc, st, k), st)
        tgt = self.plan.scenario.target
        target = people[tgt] if tgt is not None and people else None
        bag.write(TOPICS.isr_gt, gt.isr_msg(k, self.plan.avail, target, pose, st), st)
        for key, v in frame.timings_ms.items():
            timings[key] = timings.get(key, 0.0) + v
        timings["gt+bag"] = timings.get("gt+bag", 0.0) + 1e3 * (time.perf_counter() - t0)
        tv = frame.people[tgt].in_view if target is not None else False
        return bool(tv)


def generate(scn: Scenario, out: str | Path, opt: Options | None = None) -> Summary:
    """Write one scenario to the bag file `out`; returns the run's summary."""
    opt = opt or Options()
    wall0, cpu0 = time.perf_counter(), time.process_time()
    plan = make_plan(scn, opt)
    seq = Sequence(plan, opt)
    n = len(plan.cam_times)
    timings: dict = {}
    in_view = 0
    bar = _progress(n, plan.scenario.name, opt.progress)
    with BagWriter(out) as bag:
        bag.write_latched(TOPICS.tf_static, msgbuild.tf_static(plan.mount_tf, stamp(0.0)),
                          stamp(0.0))
        j = 0
        for k in range(n):
            while j < len(plan.odom_times) and plan.odom_times[j] <= plan.cam_times[k] + 1e-9:
                write_odometry(bag, plan, j)
                j += 1
            in_view += seq.write_frame(bag, k, timings)
            bar.update(1)
        while j < len(plan.odom_times):
            write_odometry(bag, plan, j)
            j += 1
    bar.close()
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    both = plan.avail.found_person & plan.avail.found_robot
    return Summary(Path(out), plan.scenario.name, plan.scenario.split, plan.scenario.seed, n,
                   len(plan.bodies), plan.scenario.duration, Path(out).stat().st_size, wall,
                   float(both.mean()) if n else 0.0, in_view / max(n, 1),
                   {k: v / max(n, 1) for k, v in timings.items()}, cpu, plan.mount,
                   plan.mount_tf)


def _progress(n: int, name: str, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=n, desc=name, unit="frame", disable=not enabled, leave=False)
