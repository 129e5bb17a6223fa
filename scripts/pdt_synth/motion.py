"""Kinematic simulation of scripted people and of the omnidirectional robot.

Scripts are small action lists (walk a waypoint path, pause/turn, sit; drive, turn, wait,
follow a person). They are simulated once on a fine time grid (SIM_DT) with speed, accel and
turn-rate limits, so that motion is smooth (people do not teleport, the robot's odometry
increments look like a real base's), and then sampled at any stamp by interpolation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

SIM_DT = 0.01  # s


# ----------------------------------------------------------------------------- people
@dataclass(frozen=True)
class Walk:
    """Walk through `path` (points (x, y)) at `speed`, slowing down only at the last point."""

    path: tuple
    speed: float = 1.1


@dataclass(frozen=True)
class Pause:
    """Stand still for `seconds`, turning towards `face` (rad, world) if given."""

    seconds: float
    face: float | None = None


@dataclass(frozen=True)
class Sit:
    """Step slowly to a seat spot, turn to the seat heading, sit for `seconds`, stand up."""

    seat: tuple
    heading: float
    seconds: float


@dataclass(frozen=True)
class Hold:
    """Stand in place in `posture` ('bend', 'crouch', 'arms_up') for `seconds`, facing
    `face` (rad, world) if given (turning first, standing)."""

    posture: str
    seconds: float
    face: float | None = None


@dataclass(frozen=True)
class PersonScript:
    start: tuple  # (x, y)
    heading: float
    actions: tuple
    sway: float = 0.0  # lateral wobble amplitude while walking (m), for natural paths


@dataclass
class Track:
    """A simulated person track on the SIM_DT grid (arrays of equal length)."""

    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    phase: np.ndarray
    posture: np.ndarray  # index into POSTURES (0 stand, 1 walk, 2 sit, 3 bend, 4 crouch,
    # 5 arms_up); gt.POSTURE_CODE maps them to PersonGroundTruth's codes
    arc: np.ndarray = field(default=None)  # cumulative path length, m


POSTURES = ("stand", "walk", "sit", "bend", "crouch", "arms_up")
TURN_RATE = 3.5  # rad/s, people
YIELD_DIST = 0.8  # m, a walker waits while someone stands this close ahead
MAX_YIELD = 4.0  # s, then walks on (scenarios must not rely on longer waits)
ACCEL = 1.2  # m/s^2, people


def _clamp(v, lo, hi):
    """Scalar clip (np.clip on Python floats costs microseconds, and it runs per step)."""
    return min(max(v, lo), hi)


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


class _Person:
    """Integrator state of one person while its script is simulated."""

    def __init__(self, script: PersonScript, height: float, others: list):
        self.others = others  # earlier people's tracks: this one yields to them
        self.yielded = 0
        self.x, self.y = map(float, script.start)
        self.h = float(script.heading)
        self.v = 0.0
        self.phase = 0.0
        self.posture = 0
        self.stride = 0.75 * height  # one gait cycle (two steps) per stride, m
        self.rows: list = []

    def turn_to(self, target, rate=TURN_RATE):
        err = _wrap(target - self.h)
        self.h = _wrap(self.h + _clamp(err, -rate * SIM_DT, rate * SIM_DT))
        return err

    def _blocked(self) -> bool:
        """Someone (already simulated) stands within YIELD_DIST ahead: wait, like people do."""
        k = len(self.rows)
        for o in self.others:
            j = min(k, len(o.x) - 1)
            dx, dy = o.x[j] - self.x, o.y[j] - self.y
            d = np.hypot(dx, dy)
            if d < YIELD_DIST and dx * np.cos(self.h) + dy * np.sin(self.h) > 0.3 * d:
                return True
        return False

    def step(self, v_des, posture=None):
        if v_des > 0 and self.yielded < MAX_YIELD / SIM_DT and self._blocked():
            v_des = 0.0
            self.yielded += 1
        elif v_des > 0:
            self.yielded = 0
        dv = _clamp(v_des - self.v, -ACCEL * SIM_DT, ACCEL * SIM_DT)
        self.v = max(0.0, self.v + dv)
        self.x += self.v * math.cos(self.h) * SIM_DT
        self.y += self.v * math.sin(self.h) * SIM_DT
        self.phase = (self.phase + 2 * math.pi * self.v / self.stride * SIM_DT) % (2 * math.pi)
        self.posture = posture if posture is not None else (1 if self.v > 0.05 else 0)
        self.rows.append((self.x, self.y, self.h, self.v, self.phase, self.posture))

    def walk(self, path, speed):
        for i, p in enumerate(path):
            last = i == len(path) - 1
            for _ in range(int(120 / SIM_DT)):
                dx, dy = p[0] - self.x, p[1] - self.y
                dist = np.hypot(dx, dy)
                if dist < (0.03 if last else 0.25):
                    break
                err = self.turn_to(np.arctan2(dy, dx))
                v = speed * max(0.0, np.cos(err)) ** 2
                if last:
                    v = min(v, np.sqrt(2 * ACCEL * 0.6 * dist))
                self.step(v)

    def pause(self, seconds, face):
        for _ in range(int(round(seconds / SIM_DT))):
            if face is not None:
                self.turn_to(face, rate=2.0)
            self.step(0.0)

    def hold(self, posture, seconds, face):
        if face is not None:
            while abs(self.turn_to(face, 2.0)) > 1e-3:
                self.step(0.0)
        self.v = 0.0
        code = POSTURES.index(posture)
        for _ in range(int(round(seconds / SIM_DT))):
            self.step(0.0, posture=code)
        self.pause(0.3, None)

    def sit(self, seat, heading, seconds):
        self.walk((seat,), 0.4)
        while abs(self.turn_to(heading, 2.0)) > 1e-3:
            self.step(0.0)
        self.v = 0.0
        for _ in range(int(round(seconds / SIM_DT))):
            self.step(0.0, posture=2)
        self.pause(0.5, None)


def simulate_person(script: PersonScript, height: float, duration: float,
                    rng: np.random.Generator, others: tuple = ()) -> Track:
    """Run a script; after its last action the person stands still until `duration`.
    The person yields to the (already simulated) `others`."""
    p = _Person(script, height, list(others))
    for a in script.actions:
        if isinstance(a, Walk):
            p.walk(a.path, a.speed)
        elif isinstance(a, Pause):
            p.pause(a.seconds, a.face)
        elif isinstance(a, Sit):
            p.sit(a.seat, a.heading, a.seconds)
        elif isinstance(a, Hold):
            p.hold(a.posture, a.seconds, a.face)
        else:
            raise TypeError(f"unknown person action {a!r}")
    n = int(np.ceil(duration / SIM_DT)) + 2
    if not p.rows:
        p.step(0.0)
    rows = np.array(p.rows[:n])
    if len(rows) < n:
        rows = np.vstack([rows, np.repeat(rows[-1:], n - len(rows), axis=0)])
        rows[len(p.rows):, 3] = 0.0
        rows[len(p.rows):, 5] = np.where(rows[len(p.rows):, 5] == 2, 2, 0)
    rows = _add_sway(rows, script.sway, rng)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(rows[:, 0]), np.diff(rows[:, 1])))])
    return Track(*rows.T.copy(), arc=arc)


def _add_sway(rows, amp, rng):
    """Small smooth lateral wobble while walking: real people do not walk on rails."""
    if amp <= 0:
        return rows
    t = np.arange(len(rows)) * SIM_DT
    f, ph = rng.uniform(0.15, 0.35), rng.uniform(0, 2 * np.pi)
    w = amp * np.sin(2 * np.pi * f * t + ph) * np.clip(rows[:, 3] / 0.8, 0, 1)
    rows = rows.copy()
    rows[:, 0] += -np.sin(rows[:, 2]) * w
    rows[:, 1] += np.cos(rows[:, 2]) * w
    return rows


# ----------------------------------------------------------------------------- robot
@dataclass(frozen=True)
class Drive:
    """Drive (holonomic) through `path` at `speed`; yaw: None keeps it, a float turns to it,
    'path' faces the direction of travel, or ('look', x, y) keeps a point in view."""

    path: tuple
    speed: float = 0.4
    yaw: object = None


@dataclass(frozen=True)
class Turn:
    """Rotate in place to yaw (rad, world) at up to `rate` rad/s."""

    yaw: float
    rate: float = 0.5


@dataclass(frozen=True)
class Wait:
    seconds: float


@dataclass(frozen=True)
class Follow:
    """Keep `distance` m (along the person's own path) behind person `target`, facing them."""

    target: int
    distance: float = 1.2
    speed: float = 0.8
    seconds: float | None = None  # None: until the end of the sequence


@dataclass(frozen=True)
class RobotScript:
    start: tuple  # (x, y, yaw)
    actions: tuple = ()


R_ACCEL = 0.9  # m/s^2
R_YAW_ACCEL = 1.5  # rad/s^2
R_YAW_RATE = 0.8  # rad/s
R_YIELD_DIST = 0.9  # m


class _Robot:
    def __init__(self, script: RobotScript, tracks: list, n: int):
        self.p = np.array(script.start[:2], float)
        self.yaw = float(script.start[2])
        self.v = np.zeros(2)
        self.w = 0.0
        self.tracks, self.n = tracks, n
        self.rows: list = []

    @property
    def k(self):
        return len(self.rows)

    def _yaw_cmd(self, target_yaw, max_rate=R_YAW_RATE):
        if target_yaw is None:
            return 0.0
        err = _wrap(target_yaw - self.yaw)
        return float(_clamp(np.sign(err) * np.sqrt(2 * R_YAW_ACCEL * 0.5 * abs(err)),
                             -max_rate, max_rate))

    def _yield(self, v_des):
        """Stop rather than drive into a person (the teleoperator would)."""
        v_des = np.asarray(v_des, float)
        sp = np.hypot(*v_des)
        if sp < 1e-6:
            return v_des
        for tr in self.tracks:
            j = min(self.k, len(tr.x) - 1)
            d = np.array([tr.x[j], tr.y[j]]) - self.p
            dist = np.hypot(*d)
            if dist < R_YIELD_DIST and d @ v_des > 0.3 * dist * sp:
                return np.zeros(2)
        return v_des

    def step(self, v_des, w_des):
        dv = self._yield(v_des) - self.v
        lim = R_ACCEL * SIM_DT
        nrm = np.hypot(*dv)
        self.v = self.v + (dv if nrm <= lim else dv * lim / nrm)
        self.w += float(_clamp(w_des - self.w, -R_YAW_ACCEL * SIM_DT, R_YAW_ACCEL * SIM_DT))
        self.p = self.p + self.v * SIM_DT
        self.yaw = _wrap(self.yaw + self.w * SIM_DT)
        self.rows.append((self.p[0], self.p[1], self.yaw))

    def _target_yaw(self, mode, direction):
        if mode is None or isinstance(mode, float | int):
            return mode
        if mode == "path":
            return float(np.arctan2(direction[1], direction[0]))
        _, lx, ly = mode
        return float(np.arctan2(ly - self.p[1], lx - self.p[0]))

    def drive(self, a: Drive):
        for i, q in enumerate(a.path):
            last = i == len(a.path) - 1
            while self.k < self.n:
                d = np.asarray(q, float) - self.p
                dist = np.hypot(*d)
                if dist < (0.02 if last else 0.2):
                    break
                v = min(a.speed, np.sqrt(2 * R_ACCEL * 0.7 * dist)) if last else a.speed
                self.step(d / dist * v, self._yaw_cmd(self._target_yaw(a.yaw, d)))
        if isinstance(a.yaw, float | int):
            self.turn(Turn(float(a.yaw)))

    def turn(self, a: Turn):
        while self.k < self.n and (abs(_wrap(a.yaw - self.yaw)) > 2e-3 or abs(self.w) > 0.02):
            self.step((0.0, 0.0), self._yaw_cmd(a.yaw, a.rate))

    def wait(self, seconds):
        for _ in range(int(round(seconds / SIM_DT))):
            if self.k >= self.n:
                break
            self.step((0.0, 0.0), 0.0)

    @staticmethod
    def _corner_factor(tr, b, k, d, ahead: float = 0.8) -> float:
        """Slow down before the person's path turns, like a driver would."""
        c = min(int(np.searchsorted(tr.arc, tr.arc[b] + ahead)), k)
        d2 = np.array([tr.x[c] - tr.x[b], tr.y[c] - tr.y[b]])
        n1, n2 = np.hypot(*d), np.hypot(*d2)
        if n1 < 1e-3 or n2 < 0.2:
            return 1.0
        return max(0.35, float(d @ d2) / (n1 * n2))

    def follow(self, a: Follow):
        """Drive along the person's own footsteps (breadcrumbs), so the robot goes where the
        person could go, holding `distance` m of path behind them."""
        tr = self.tracks[a.target]
        stop = self.n if a.seconds is None else min(self.n, self.k + int(a.seconds / SIM_DT))
        b = 0  # breadcrumb: index into the person's track the robot heads for
        while self.k < stop:
            k = min(self.k, len(tr.x) - 1)
            while b < k and np.hypot(tr.x[b] - self.p[0], tr.y[b] - self.p[1]) < 0.3:
                b += 1
            crumb = np.array([tr.x[b], tr.y[b]])
            d = crumb - self.p
            dist = np.hypot(*d)
            gap = tr.arc[k] - tr.arc[b] + dist  # path length from robot to person
            v = float(_clamp(1.5 * (gap - a.distance) + tr.speed[k], 0.0, a.speed))
            v *= self._corner_factor(tr, b, k, d)
            if b == k:  # close behind a person standing still: do not overshoot
                v = min(v, 2.0 * dist)
            v_cmd = d / dist * v if dist > 1e-3 else np.zeros(2)
            look = np.array([tr.x[k], tr.y[k]]) - self.p
            self.step(v_cmd, self._yaw_cmd(float(np.arctan2(look[1], look[0])), 1.2))


def simulate_robot(script: RobotScript, tracks: list, duration: float) -> np.ndarray:
    """Robot GT poses (x, y, yaw) on the SIM_DT grid; after the script it stands still."""
    n = int(np.ceil(duration / SIM_DT)) + 2
    r = _Robot(script, tracks, n)
    for a in script.actions:
        if isinstance(a, Drive):
            r.drive(a)
        elif isinstance(a, Turn):
            r.turn(a)
        elif isinstance(a, Wait):
            r.wait(a.seconds)
        elif isinstance(a, Follow):
            r.follow(a)
        else:
            raise TypeError(f"unknown robot action {a!r}")
    while r.k < n:
        r.step((0.0, 0.0), 0.0)
    return np.array(r.rows[:n])


# ----------------------------------------------------------------------------- sampling
def sample_pose(poses: np.ndarray, t: float) -> np.ndarray:
    """(x, y, yaw) at time t from a SIM_DT grid, with angle-aware interpolation."""
    f = t / SIM_DT
    i = int(_clamp(np.floor(f), 0, len(poses) - 2))
    a = float(_clamp(f - i, 0.0, 1.0))
    p0, p1 = poses[i], poses[i + 1]
    yaw = p0[2] + a * _wrap(p1[2] - p0[2])
    return np.array([p0[0] + a * (p1[0] - p0[0]), p0[1] + a * (p1[1] - p0[1]), _wrap(yaw)])


def sample_poses(poses: np.ndarray, times: np.ndarray) -> np.ndarray:
    return np.array([sample_pose(poses, t) for t in times])


def track_at(tr: Track, t: float) -> dict:
    """Person state at time t (nearest grid step for the discrete fields)."""
    k = int(_clamp(round(t / SIM_DT), 0, len(tr.x) - 1))
    return dict(x=float(tr.x[k]), y=float(tr.y[k]), heading=float(tr.heading[k]),
                speed=float(tr.speed[k]), gait_phase=float(tr.phase[k]),
                posture=POSTURES[int(tr.posture[k])])
