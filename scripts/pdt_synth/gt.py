"""Per-frame ground truth: exact per-person GT, and the ISR stereo GT with its dropouts.

Two GT streams, on purpose:
- /pdt/gt/persons: every person, every frame, exact (what the renderer drew), for our own
  detector/tracker metrics;
- mbot_person_gt_data: the ISR dataset's message for ONE target person and the robot, with
  the real system's behaviour: ~30% of frames without GT, in bursts (the GT stereo
  cameras lose the markers), and sometimes the "pixel (0,0)" failure value x > 8, y < -4.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from genpy import Time

from . import msgbuild, msgs
from .bagio import FRAMES
from .types import PersonState, PersonView

# 0-2 as documented in msg/PersonGroundTruth.msg; 3 bending, 4 crouching, 5 standing with
# the arms raised are new codes (to be documented in the .msg)
POSTURE_CODE = {"stand": 0, "walk": 1, "sit": 2, "bend": 3, "crouch": 4, "arms_up": 5}
GT_VAR_XY = 0.03**2  # stated accuracy of the stereo GT, m^2
GT_VAR_YAW = np.deg2rad(3.0) ** 2
BURST_SHAPE = 3.0  # gamma shape of dropout / availability durations
UNUSED_YAW_VAR = 1e6  # the person's orientation is not measured by the GT system


@dataclass(frozen=True)
class GtDropouts:
    """Availability model of the ISR stereo GT (fractions of frames, burst lengths)."""

    shared_frac: float = 0.20  # both markers lost (e.g. the robot occludes the person)
    person_frac: float = 0.07  # only the person's marker lost
    robot_frac: float = 0.05  # only the robot's marker lost
    mean_burst_s: float = 0.8  # mean length of one dropout
    failure_burst_prob: float = 0.3  # share of person dropouts reporting x > 8, y < -4


def burst_mask(n: int, rate: float, frac: float, mean_burst_s: float,
               rng: np.random.Generator) -> np.ndarray:
    """Alternating renewal process: True (dropout) for ~frac of n frames, in bursts."""
    mask = np.zeros(n, bool)
    if frac <= 0 or n == 0:
        return mask
    mean_on = mean_burst_s * (1 - frac) / frac
    t, off = 0.0, rng.random() < frac
    end = n / rate
    while t < end:
        # gamma, not exponential: dropouts come and go at a more regular pace, so a 30 s
        # sequence gets close to the long-run fraction
        dur = rng.gamma(BURST_SHAPE, (mean_burst_s if off else mean_on) / BURST_SHAPE)
        if off:
            mask[int(t * rate):int(np.ceil((t + dur) * rate))] = True
        t += dur
        off = not off
    return mask


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) index pairs of the True runs of a boolean array."""
    d = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1), strict=True))


@dataclass
class Availability:
    found_person: np.ndarray  # bool per frame
    found_robot: np.ndarray
    failure_xy: np.ndarray  # (n, 2) NaN, or the failure value reported in that frame


def availability(n: int, rate: float, p: GtDropouts, rng: np.random.Generator,
                 has_target: bool = True) -> Availability:
    shared = burst_mask(n, rate, p.shared_frac, p.mean_burst_s, rng)
    person = burst_mask(n, rate, p.person_frac, p.mean_burst_s, rng) | shared
    robot = burst_mask(n, rate, p.robot_frac, p.mean_burst_s, rng) | shared
    if not has_target:
        person[:] = True
    fail = np.full((n, 2), np.nan)
    for a, b in runs(person):
        if rng.random() < p.failure_burst_prob:
            fail[a:b] = (rng.uniform(8.05, 9.5), rng.uniform(-5.5, -4.05))
    return Availability(~person, ~robot, fail)


def to_robot_frame(xy, robot_pose) -> tuple[float, float]:
    """A world point in the robot (base_link) frame of a GT pose (x, y, yaw)."""
    dx, dy = xy[0] - robot_pose[0], xy[1] - robot_pose[1]
    c, s = np.cos(robot_pose[2]), np.sin(robot_pose[2])
    return float(c * dx + s * dy), float(-s * dx + c * dy)


def body_centroid_camera(state: PersonState, t_world_cam: np.ndarray) -> tuple:
    """The chest centre (body.body_centre) in the optical frame: the centroid we report for
    a person with no visible pixel (otherwise the renderer's visible-pixel centroid)."""
    from .body import body_centre

    p = np.linalg.inv(t_world_cam) @ np.append(body_centre(state), 1.0)
    return tuple(float(v) for v in p[:3])


def person_record(state: PersonState, view: PersonView, robot_pose, t_world_cam):
    """One pdt/PersonGroundTruth for a person in a frame."""
    cls, _ = msgs.person_gt_classes()
    rx, ry = to_robot_frame((state.x, state.y), robot_pose)
    centroid = view.centroid_camera or body_centroid_camera(state, t_world_cam)
    bx, by, bw, bh = (int(v) for v in view.bbox) if view.in_view and view.bbox else (0, 0, 0, 0)
    return cls(person_id=state.person_id, position_world=msgs.Point(state.x, state.y, 0.0),
               heading_world=state.heading, position_robot=msgs.Point(rx, ry, 0.0),
               centroid_camera=msgs.Point(*centroid), height=state.body.height,
               posture=POSTURE_CODE[state.posture], in_view=bool(view.in_view),
               visible_fraction=float(np.clip(view.visible_fraction, 0.0, 1.0)),
               bbox_x=bx, bbox_y=by, bbox_width=bw, bbox_height=bh)


def persons_msg(states, views, robot_pose, t_world_cam, stamp: Time, seq: int):
    _, arr = msgs.person_gt_classes()
    return arr(header=msgbuild.header(stamp, FRAMES.world, seq),
               robot_pose_world=msgbuild.pose_msg(*robot_pose),
               persons=[person_record(s, v, robot_pose, t_world_cam)
                        for s, v in zip(states, views, strict=True)])


def isr_msg(k: int, avail: Availability, target: PersonState | None, robot_pose,
            stamp: Time):
    """The ISR message for frame k; invalid fields hold zeros (or the failure value)."""
    m = msgs.isr_gt_class()()
    m.header = msgbuild.header(stamp, FRAMES.world, k)
    m.LeftFilename = f"left_{k:06d}.png"
    m.RightFilename = f"right_{k:06d}.png"
    m.foundperson = bool(avail.found_person[k]) and target is not None
    m.foundMBOT = bool(avail.found_robot[k])
    active = int(m.foundperson or m.foundMBOT)
    m.leftcamactive = m.rightcamactive = active
    robot = robot_pose if m.foundMBOT else (0.0, 0.0, 0.0)
    m.poseMBOT = msgbuild.pose_with_cov(msgbuild.pose_msg(*robot), GT_VAR_XY, GT_VAR_YAW)
    if m.foundperson:
        pxy = (target.x, target.y)
    elif not np.isnan(avail.failure_xy[k, 0]):
        pxy = tuple(avail.failure_xy[k])
    else:
        pxy = (0.0, 0.0)
    m.posePerson = msgbuild.pose_with_cov(msgbuild.pose_msg(pxy[0], pxy[1], 0.0), GT_VAR_XY,
                                          UNUSED_YAW_VAR)
    return m

