"""The scenario library: named, seeded scripts of people, robot and light in the flat.

A scenario is built by a function of (world, rng); the rng (from the scenario seed) jitters
waypoints, speeds and pauses, so 'train' and 'eval' variants of one name play the same
situation with different paths, timing and (through body.sample_body(rng, split)) different
people. Every scenario declares `checks`: the condition its name promises, verified on the
rendered images by the tests (test_sequence_scenarios.py) and by `pdt_generate --check`.
Coordinates are world metres in the flat of world.py (see its docstring for the layout).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .motion import Drive, Follow, Hold, Pause, PersonScript, RobotScript, Sit, Turn, Wait, Walk
from .types import CameraMount

SPLITS = ("train", "eval")
SEED_BASE = {"train": 100_000, "eval": 900_000}  # seeds of the two splits never overlap
PI = math.pi


@dataclass(frozen=True)
class Check:
    """A condition that must hold in at least one frame of [t0, t1] (s from the start)."""

    kind: str  # see scenario_checks.py
    t0: float
    t1: float
    person: int = 0
    other: int = 1


@dataclass(frozen=True)
class Scenario:
    name: str
    split: str
    seed: int
    duration: float  # s
    people: tuple  # PersonScript per person
    robot: RobotScript
    lighting: str = "normal"  # lighting.lighting_at profile
    difficulty: str = "easy"  # easy | medium | hard
    target: int | None = 0  # person the ISR GT message reports
    description: str = ""
    checks: tuple = ()
    world_seed: int = 0
    fixed_mount: object = None  # a types.CameraMount, or None: randomised from the seed


@dataclass(frozen=True)
class Spec:
    index: int
    duration: float
    difficulty: str
    lighting: str
    description: str
    build: Callable  # (J, duration) -> (people, robot, checks)
    fixed_mount: bool = False  # True: the default CameraMount instead of a random one


class J:
    """Jitter helper: small seeded perturbations that keep points in free space."""

    def __init__(self, world, rng: np.random.Generator):
        self.world, self.rng = world, rng

    def p(self, name_or_xy, r: float = 0.15, clearance: float = 0.22):
        xy = self.world.waypoints[name_or_xy] if isinstance(name_or_xy, str) else name_or_xy
        for _ in range(20):
            q = (xy[0] + self.rng.uniform(-r, r), xy[1] + self.rng.uniform(-r, r))
            if self.world.is_free(q[0], q[1], clearance):
                return (round(q[0], 3), round(q[1], 3))
        return tuple(xy)

    def exact(self, name: str):
        return tuple(self.world.waypoints[name])

    def v(self, speed: float, rel: float = 0.12) -> float:
        return round(speed * self.rng.uniform(1 - rel, 1 + rel), 3)

    def s(self, seconds: float, rel: float = 0.25) -> float:
        return round(seconds * self.rng.uniform(1 - rel, 1 + rel), 2)

    def sway(self) -> float:
        return round(self.rng.uniform(0.02, 0.06), 3)

    def yaw(self, yaw: float, r: float = 0.06) -> float:
        return round(yaw + self.rng.uniform(-r, r), 3)

    def seat(self, name: str) -> Sit:
        w = self.world
        return Sit(tuple(w.waypoints[name]), w.seat_headings[name], self.s(8.0, 0.2))

    def wall(self, name: str, seconds: float) -> tuple:
        """Walk to a wall-touching spot and stand there with the back to the wall."""
        return (Walk((self.exact(name),), self.v(0.8)),
                Pause(self.s(seconds, 0.15), self.world.wall_headings[name]))


def _person(j: J, start, heading, *actions) -> PersonScript:
    return PersonScript(start=j.p(start), heading=j.yaw(heading, 0.2), actions=tuple(actions),
                        sway=j.sway())


# ----------------------------------------------------------------------------- scenarios
def walk_by(j: J, dur: float):
    """Robot stands in the living room's SE corner; a person crosses its view and back."""
    a = _person(j, (6.5, 3.3), PI,
                Walk((j.p("door_living_kitchen", 0.05), j.p((4.0, 3.45)), j.p((2.3, 3.55))),
                     j.v(1.1)),
                Pause(j.s(2.0), -PI / 2),
                Walk((j.p((3.9, 3.35)), j.p((5.0, 2.6)), j.p((4.7, 1.8))), j.v(1.0)),
                Pause(j.s(1.5)),
                Walk((j.p((4.2, 3.2)), j.p((2.5, 3.5))), j.v(1.2)))
    robot = RobotScript((5.4, 1.1, j.yaw(2.1)), (Wait(dur),))
    checks = (Check("visible", 2.0, 8.0),)
    return (a,), robot, checks


def torso_only(j: J, dur: float):
    """A person walks and stands behind the couch: its back hides everything below ~0.85 m."""
    a = _person(j, "living_behind_couch_w", 0.0,
                Pause(j.s(3.0), -PI / 2),
                Walk((j.p((3.1, 3.45), 0.08),), j.v(0.6)),
                Pause(j.s(4.0), -2.2),
                Walk((j.p((2.0, 3.4), 0.08),), j.v(0.5)),
                Pause(j.s(4.0), -PI / 2),
                Walk((j.p((2.9, 3.45), 0.08),), j.v(0.6)),
                Pause(j.s(6.0), -2.0))
    robot = RobotScript((3.95, 1.15, j.yaw(2.15)),
                        (Wait(j.s(8.0)), Turn(j.yaw(2.0), 0.2), Wait(j.s(8.0)),
                         Turn(j.yaw(2.25), 0.2)))
    checks = (Check("torso_only", 0.0, 3.0), Check("torso_only", 8.0, 20.0))
    return (a,), robot, checks


def against_wall(j: J, dur: float):
    """A person leans on the wardrobe front, then on the living room's north wall."""
    a = _person(j, "door_living_kitchen", PI,
                Walk((j.p((5.2, 3.2)),), j.v(0.9)),
                *j.wall("wardrobe_front", 7.0),
                Walk((j.p((3.9, 3.7), 0.1),), j.v(0.8)),
                *j.wall("wall_living_north", 8.0),
                Walk((j.p((4.3, 3.2)), j.p((5.2, 2.6))), j.v(1.0)),
                Pause(j.s(3.0)))
    robot = RobotScript((4.3, 1.45, j.yaw(1.7)), (Wait(dur),))
    checks = (Check("against_wall", 4.0, 10.0), Check("against_wall", 14.0, 22.0))
    return (a,), robot, checks


def two_crossing(j: J, dur: float):
    """Two people walk opposite ways ~1 m apart in depth; in the image they cross."""
    ya, yb = 2.6 + j.rng.uniform(-0.05, 0.05), 3.53 + j.rng.uniform(-0.03, 0.03)
    va, vb = j.v(1.0), j.v(0.9)
    a = _person(j, (5.6, ya), PI,
                Walk(((3.9, ya),), va), Pause(j.s(1.0)), Walk(((5.6, ya),), va),
                Pause(j.s(1.0)), Walk(((3.9, ya),), va), Pause(dur))
    b = _person(j, (3.8, yb), 0.0,
                Walk(((5.5, yb),), vb), Pause(j.s(1.0)), Walk(((3.8, yb),), vb),
                Pause(j.s(1.0)), Walk(((5.5, yb),), vb), Pause(dur))
    robot = RobotScript((4.65, 0.35, j.yaw(PI / 2)), (Wait(dur),))
    checks = (Check("crossing", 0.0, 6.0), Check("crossing", 5.0, 14.0))
    return (a, b), robot, checks


def three_people(j: J, dur: float):
    """Three people: one sits on the couch, one walks the open floor, one comes and goes."""
    a = _person(j, (4.9, 2.9), PI,
                Walk((j.p((4.0, 1.75), 0.05), j.p("living_couch_front", 0.05)), j.v(0.9)),
                j.seat("couch_seat_2"), Pause(dur))
    b = _person(j, (5.5, 2.3), PI,
                Pause(j.s(3.0)),
                Walk((j.p((4.2, 2.5)), j.p((5.2, 1.95))), j.v(0.8)),
                Pause(j.s(3.0), PI), Walk((j.p((4.1, 2.6)), j.p((5.3, 2.6))), j.v(0.9)),
                Pause(j.s(4.0), -2.5), Walk((j.p((4.5, 2.1)), j.p((4.2, 2.8))), j.v(0.9)),
                *[w for _ in range(3) for w in (
                    Pause(j.s(3.0), -1.5), Walk((j.p((5.3, 2.5)),), j.v(0.8)),
                    Pause(j.s(2.0), 2.5), Walk((j.p((4.2, 2.6)),), j.v(0.8)))],
                Pause(dur, -1.5))
    c = _person(j, (7.2, 3.6), PI,
                Walk((j.p("door_living_kitchen", 0.05), j.p((4.3, 3.6)), j.p((2.4, 3.5))),
                     j.v(1.1)), Pause(j.s(4.0), -PI / 2),
                Walk((j.p((4.0, 3.5)), j.p((5.3, 3.3)), (6.0, 3.2), j.p((7.2, 3.6))), j.v(1.1)),
                Pause(j.s(5.0)), Walk(((6.0, 3.2), j.p((4.6, 3.6))), j.v(1.0)),
                *[w for _ in range(2) for w in (
                    Pause(j.s(3.0), -PI / 2), Walk((j.p((3.8, 3.5)),), j.v(0.7)),
                    Pause(j.s(3.0), -PI / 2), Walk((j.p((4.8, 3.55), 0.05),), j.v(0.7)))],
                Pause(dur, -PI / 2))
    robot = RobotScript((5.3, 1.15, j.yaw(2.3)),
                        (Wait(j.s(10.0)), Turn(j.yaw(2.0), 0.15), Wait(j.s(10.0)),
                         Turn(j.yaw(2.4), 0.15)))
    checks = (Check("count3", 6.0, 14.0),)
    return (a, b, c), robot, checks


def dim_light(j: J, dur: float):
    """The walk-by situation with every light dimmed and the robot creeping forward."""
    people, _, _ = walk_by(j, dur)
    robot = RobotScript((5.4, 1.1, j.yaw(2.1)),
                        (Wait(j.s(6.0)), Drive(((5.15, 1.3),), 0.15, j.yaw(2.15)),
                         Wait(j.s(6.0)), Drive(((5.3, 1.2),), 0.15, j.yaw(2.05))))
    checks = (Check("visible", 2.0, 8.0), Check("dim", 0.0, 2.0))
    return people, robot, checks


def lighting_change(j: J, dur: float):
    """A person walks back and forth while lights switch and auto-exposure lags behind."""
    a = _person(j, (5.4, 3.3), PI,
                *[w for _ in range(3) for w in (
                    Walk((j.p((4.0, 3.45)), j.p((3.9, 2.0))), j.v(0.9)), Pause(j.s(2.0)),
                    Walk((j.p((5.2, 2.2)), j.p((5.3, 3.3))), j.v(0.9)), Pause(j.s(2.0)))])
    robot = RobotScript((5.2, 1.15, j.yaw(2.2)),
                        (Wait(j.s(10.0)), Drive(((4.7, 1.1),), 0.2, j.yaw(2.0)),
                         Wait(j.s(10.0)), Drive(((5.2, 1.15),), 0.2, j.yaw(2.2))))
    checks = (Check("visible", 0.0, 10.0), Check("light_change", 0.0, dur))
    return (a,), robot, checks


def robot_following(j: J, dur: float):
    """The robot follows a person ~1.2 m behind through the living room and the kitchen."""
    a = _person(j, (4.6, 2.2), PI / 2,
                Walk((j.p((4.9, 3.1), 0.05), (6.0, 3.2), j.p((6.6, 3.0), 0.05),
                      j.p((6.6, 1.2), 0.05), j.p((9.3, 1.15), 0.05)), j.v(0.75, 0.05)),
                Pause(j.s(2.0), PI / 2),
                Walk(((9.4, 4.22), (6.7, 4.22), (6.0, 3.2),
                      j.p((4.5, 3.0), 0.05), j.p((4.5, 1.6), 0.05)), j.v(0.75, 0.05)),
                Pause(dur, PI / 2))
    robot = RobotScript((4.6, 1.0, PI / 2), (Follow(0, 1.2, 0.9),))
    checks = (Check("following", 4.0, 12.0), Check("following", 20.0, 30.0))
    return (a,), robot, checks


def out_and_back(j: J, dur: float):
    """A person walks into the kitchen, out of the camera's view, waits, and comes back."""
    a = _person(j, (4.8, 2.4), 0.0,
                Pause(j.s(2.0)),
                Walk((j.p((5.4, 3.1)), (6.0, 3.2), (6.45, 2.8), j.p((6.7, 1.6), 0.1)), j.v(1.0)),
                Pause(j.s(7.0, 0.1), PI),
                Walk(((6.0, 3.2), j.p((5.0, 2.6)), j.p((4.5, 2.2))), j.v(1.0)),
                Pause(j.s(3.0), -PI / 2),
                Walk((j.p((5.3, 3.2)), (6.0, 3.2), j.p((6.8, 2.2), 0.1)), j.v(1.1)),
                Pause(j.s(5.0), PI),
                Walk(((6.0, 3.2), j.p((4.8, 2.6))), j.v(1.0)), Pause(dur, -2.0))
    robot = RobotScript((3.9, 1.3, j.yaw(0.75)), (Wait(dur),))
    checks = (Check("visible", 0.0, 3.0), Check("not_visible", 8.0, 13.0),
              Check("visible", 15.0, 20.0))
    return (a,), robot, checks


def distractors_only(j: J, dur: float):
    """Nobody home: the camera sweeps over wardrobe, plants, lamp, couch, chairs, coat stand."""
    robot = RobotScript((4.5, 2.0, 0.0), (
        Turn(PI / 2, 0.35), Wait(1.0), Turn(PI, 0.35), Wait(1.0), Turn(-2.4, 0.35),
        Turn(-0.6, 0.35),
        Drive(((5.6, 3.2), (6.6, 3.2)), 0.35, 0.0),
        Turn(-0.5, 0.3), Wait(1.0), Turn(0.6, 0.3),
        Drive(((6.95, 4.0), (6.95, 4.9), (7.8, 5.1)), 0.35, "path"),
        Turn(0.1, 0.3), Wait(2.0), Turn(PI, 0.35), Wait(dur)))
    checks = (Check("nobody", 0.0, dur),)
    return (), robot, checks


def sitting(j: J, dur: float):
    """A person sits on the couch, then moves to the armchair; the robot turns to follow."""
    a = _person(j, (5.2, 3.3), PI,
                Walk((j.p((4.0, 1.75), 0.05), j.p("living_couch_front", 0.05)), j.v(0.9)),
                j.seat("couch_seat_1"),
                Walk((j.p("living_couch_front", 0.05), (1.7, 1.75), (1.62, 1.1)), j.v(0.7)),
                j.seat("armchair_seat"),
                Walk(((1.62, 1.1), (1.7, 1.75), j.p((3.8, 1.8), 0.05), j.p((4.6, 3.2))),
                     j.v(0.9)), Pause(dur))
    robot = RobotScript((4.6, 0.9, j.yaw(2.5)),
                        (Wait(j.s(14.0, 0.1)), Turn(3.05, 0.25), Wait(j.s(14.0, 0.1)),
                         Turn(2.3, 0.25)))
    checks = (Check("sitting", 6.0, 14.0),)
    return (a,), robot, checks


def long_mixed(j: J, dur: float):
    """Three minutes and more of everything: following, walls, couch, crossings, 3 people."""
    strip = [w for _ in range(4) for w in (
        Walk((j.p((2.3, 3.5), 0.1),), j.v(0.9)), Pause(j.s(3.0), -1.6),
        Walk((j.p((3.9, 3.4), 0.1),), j.v(0.9)), Pause(j.s(3.0), -1.6))]
    a = _person(j, (4.6, 2.2), PI / 2,
                Walk((j.p((5.0, 3.1), 0.05), (6.0, 3.2), j.p((6.6, 3.0), 0.05),
                      j.p((6.6, 1.2), 0.05), j.p((9.3, 1.15), 0.05)), j.v(0.75, 0.05)),
                Pause(j.s(3.0), PI / 2),
                Walk(((9.4, 4.22), (6.7, 4.22), (6.0, 3.2), j.p((4.6, 3.0), 0.05)),
                     j.v(0.75, 0.05)),
                *j.wall("wardrobe_front", 8.0),
                Walk((j.p((4.1, 1.75), 0.05), j.p("living_couch_front", 0.05)), j.v(0.8)),
                j.seat("couch_seat_0"),
                Walk((j.p("living_couch_front", 0.05), j.p((4.1, 1.8), 0.05),
                      j.p((4.6, 2.9)), j.p((3.9, 3.4))), j.v(0.9)),
                *strip,
                Walk((j.p((4.1, 1.8), 0.05), (1.7, 1.75), (1.62, 1.1)), j.v(0.8)),
                j.seat("armchair_seat"), Pause(j.s(10.0)),
                Walk(((1.62, 1.1), (1.7, 1.75), j.p((3.9, 1.8), 0.05), j.p((4.4, 3.4))),
                     j.v(0.9)),
                Pause(dur, -PI / 2))
    b = _person(j, (8.0, 5.1), PI,
                Pause(j.s(35.0, 0.05)),
                Walk((j.p("hall_a", 0.1), (1.0, 5.1), (0.95, 4.6), (1.0, 3.8),
                      j.p((2.0, 3.45), 0.05)), j.v(1.0)),
                Pause(j.s(3.0), -PI / 2),
                *j.wall("wall_living_north", 10.0),
                Walk((j.p((4.5, 3.2), 0.1),), j.v(0.9)),
                *[w for _ in range(3) for w in (
                    Walk((j.p((5.4, 2.5)), j.p((4.4, 2.2))), j.v(0.9)), Pause(j.s(2.0), 2.0),
                    Walk((j.p((5.0, 2.9)), j.p((4.5, 2.6))), j.v(0.9)), Pause(j.s(2.0), -2.0))],
                Walk((j.p((5.3, 3.2)), (6.0, 3.2), j.p((7.0, 4.1), 0.1)), j.v(1.0)),
                Pause(j.s(15.0)), Walk(((6.0, 3.2), j.p((5.3, 3.45), 0.05)), j.v(1.0)),
                Pause(dur, -2.4))
    c = _person(j, (3.0, 6.8), 0.0,
                Pause(j.s(100.0, 0.03)),
                Walk((j.p((3.5, 6.4), 0.1), (4.25, 5.6), (4.3, 5.1), (5.5, 5.1), (6.95, 4.9),
                      (6.95, 4.1), (6.5, 3.5), (6.0, 3.2), j.p((5.2, 2.4))), j.v(1.1)),
                Pause(j.s(5.0), PI),
                *[w for _ in range(2) for w in (
                    Walk((j.p((4.3, 2.0)), j.p((5.2, 2.6))), j.v(0.9)), Pause(j.s(3.0), -2.4))],
                Walk(((6.0, 3.2), (6.6, 2.6), (6.6, 1.3), (7.6, 1.3)), j.v(1.0)),
                j.seat("dining_seat_0"), Pause(dur))
    robot = RobotScript((4.6, 1.0, PI / 2), (
        Follow(0, 1.2, 0.9, seconds=j.s(27.0, 0.03)),
        Drive(((5.0, 1.7), (5.3, 1.15)), 0.3, j.yaw(2.1)), Wait(j.s(40.0, 0.1)),
        Drive(((4.4, 1.3),), 0.2, j.yaw(1.8)), Wait(j.s(40.0, 0.1)),
        Drive(((5.3, 1.15),), 0.2, j.yaw(2.3)), Turn(1.9, 0.15), Wait(j.s(30.0)),
        Turn(2.6, 0.15), Wait(dur)))
    checks = (Check("following", 4.0, 12.0), Check("count3", 110.0, 150.0, 0))
    return (a, b, c), robot, checks


def demo(j: J, dur: float):
    """20 s, two people walking and crossing while the robot drives slowly."""
    a = _person(j, (5.5, 2.6), PI,
                Walk((j.p((4.0, 2.7)), j.p((3.9, 3.5)), j.p((2.4, 3.5))), j.v(0.9)),
                Pause(j.s(3.5, 0.1), -PI / 2), Walk((j.p((4.2, 3.3)), j.p((5.3, 2.4))), j.v(1.0)),
                Pause(j.s(1.5), PI), Walk((j.p((4.3, 2.4)), j.p((3.9, 3.45))), j.v(0.9)),
                Pause(dur, -PI / 2))
    b = _person(j, (3.9, 3.6), 0.0,
                Walk((j.p((5.4, 3.55)), j.p((5.0, 2.2))), j.v(0.8)), Pause(j.s(2.0), PI),
                Walk((j.p((4.2, 2.2)), j.p((4.2, 3.5)), j.p((5.3, 3.4))), j.v(0.9)),
                Pause(j.s(1.0), -2.0), Walk((j.p((5.0, 2.1)),), j.v(0.8)), Pause(dur, 2.3))
    robot = RobotScript((5.0, 1.05, j.yaw(2.0)),
                        (Wait(j.s(4.0)), Drive(((4.7, 1.0),), 0.2, j.yaw(1.8)), Wait(dur)))
    checks = (Check("visible", 0.0, 6.0),)
    return (a, b), robot, checks


def close_upper_body(j: J, dur: float):
    """A person walks up to the standing robot and talks to it at 0.6-1.2 m: feet (and,
    with raised arms, hands) out of view, then steps sideways half out of the image."""
    rx, ry = 4.7 + j.rng.uniform(-0.1, 0.1), 1.0
    face = -PI / 2  # facing the robot (which looks along +y)
    a = _person(j, (rx + 0.2, 3.6), -PI / 2,
                Walk(((rx + 0.1, 2.6), (rx, ry + 1.05 + j.rng.uniform(0.0, 0.1))), j.v(0.8)),
                Pause(j.s(3.0, 0.15), face),
                Hold("arms_up", j.s(3.0, 0.15), face),
                Walk(((rx - 0.5, ry + 0.95),), 0.4), Pause(j.s(3.0, 0.15), face),
                Walk(((rx + 0.25, ry + 0.8),), 0.4), Pause(j.s(2.5, 0.15), face),
                Hold("bend", j.s(2.5, 0.15), face),
                Walk(((rx + 0.55, ry + 1.1),), 0.4), Pause(j.s(3.0, 0.15), face),
                Walk(((rx, 2.9), j.p((4.2, 3.5))), j.v(0.9)), Pause(dur, face))
    robot = RobotScript((rx, ry, j.yaw(PI / 2)), (Wait(dur),))
    checks = (Check("close_upper_body", 3.0, 9.0), Check("partly_out", 9.0, 20.0))
    return (a,), robot, checks


def bending(j: J, dur: float):
    """A person crouches, bends down and raises the arms in the open floor at 1.5-3 m,
    while a second one walks behind."""
    a = _person(j, (5.4, 3.3), PI,
                Walk((j.p((4.3, 2.6), 0.1),), j.v(0.8)),
                Hold("crouch", j.s(4.0, 0.15), j.yaw(-2.2, 0.3)),
                Walk((j.p((5.0, 3.0), 0.1),), j.v(0.7)),
                Hold("bend", j.s(4.0, 0.15), j.yaw(PI, 0.4)),
                Walk((j.p((4.1, 2.2), 0.1),), j.v(0.7)),
                Hold("arms_up", j.s(3.0, 0.15), j.yaw(-1.8, 0.3)),
                Walk((j.p((4.6, 3.2), 0.1),), j.v(0.8)),
                Hold("crouch", j.s(4.0, 0.15), j.yaw(-1.4, 0.3)), Pause(dur))
    b = _person(j, (2.4, 3.6), 0.0,
                Pause(j.s(6.0)), Walk((j.p((3.9, 3.6), 0.05), j.p((5.5, 3.5), 0.05)), j.v(0.9)),
                Pause(j.s(3.0), PI), Walk((j.p((3.8, 3.65), 0.05),), j.v(0.9)), Pause(dur))
    robot = RobotScript((5.0, 1.05, j.yaw(2.0)), (Wait(dur),))
    checks = (Check("bending", 2.0, 12.0), Check("bending", 9.0, 22.0))
    return (a, b), robot, checks


LIBRARY: dict[str, Spec] = {
    "demo": Spec(0, 20.0, "easy", "normal", demo.__doc__, demo, fixed_mount=True),
    "walk_by": Spec(1, 25.0, "easy", "normal", walk_by.__doc__, walk_by),
    "torso_only": Spec(2, 30.0, "medium", "normal", torso_only.__doc__, torso_only),
    "against_wall": Spec(3, 35.0, "medium", "normal", against_wall.__doc__, against_wall),
    "two_crossing": Spec(4, 30.0, "medium", "normal", two_crossing.__doc__, two_crossing),
    "three_people": Spec(5, 45.0, "hard", "normal", three_people.__doc__, three_people),
    "dim_light": Spec(6, 30.0, "hard", "dim", dim_light.__doc__, dim_light),
    "lighting_change": Spec(7, 40.0, "hard", "change", lighting_change.__doc__,
                            lighting_change),
    "robot_following": Spec(8, 50.0, "medium", "normal", robot_following.__doc__,
                            robot_following),
    "out_and_back": Spec(9, 35.0, "medium", "normal", out_and_back.__doc__, out_and_back),
    "distractors_only": Spec(10, 40.0, "medium", "normal", distractors_only.__doc__,
                             distractors_only),
    "sitting": Spec(11, 45.0, "medium", "normal", sitting.__doc__, sitting),
    "long_mixed": Spec(12, 200.0, "hard", "change", long_mixed.__doc__, long_mixed),
    "close_upper_body": Spec(13, 30.0, "hard", "normal", close_upper_body.__doc__,
                             close_upper_body),
    "bending": Spec(14, 30.0, "medium", "normal", bending.__doc__, bending),
}
REQUIRED = ("walk_by", "torso_only", "against_wall", "two_crossing", "three_people",
            "dim_light", "lighting_change", "robot_following", "out_and_back",
            "distractors_only", "sitting", "long_mixed")


def seed_of(name: str, split: str) -> int:
    return SEED_BASE[split] + 1000 * LIBRARY[name].index


def get(name: str, split: str = "train", seed: int | None = None, world=None) -> Scenario:
    """Build scenario `name` of `split`; `seed` replaces the library seed (new variant)."""
    from .world import make_flat

    if name not in LIBRARY:
        raise KeyError(f"unknown scenario {name!r}; known: {', '.join(LIBRARY)}")
    if split not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}")
    spec = LIBRARY[name]
    seed = seed_of(name, split) if seed is None else int(seed)
    world = world or make_flat(0)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 7]))
    people, robot, checks = spec.build(J(world, rng), spec.duration)
    return Scenario(name=name, split=split, seed=seed, duration=spec.duration,
                    people=tuple(people), robot=robot, lighting=spec.lighting,
                    difficulty=spec.difficulty, target=0 if people else None,
                    description=(spec.description or "").strip(), checks=checks,
                    fixed_mount=CameraMount() if spec.fixed_mount else None)


def describe() -> list[str]:
    """One line per scenario for `pdt_generate --list`."""
    lines = [f"{'name':18s} {'dur':>6s} {'difficulty':10s} {'light':8s} seeds(train/eval)  "
             "description"]
    for name, s in LIBRARY.items():
        desc = (s.description or "").strip().splitlines()[0]
        lines.append(f"{name:18s} {s.duration:5.0f}s {s.difficulty:10s} {s.lighting:8s} "
                     f"{seed_of(name, 'train')}/{seed_of(name, 'eval')}  {desc}")
    return lines
