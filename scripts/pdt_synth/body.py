"""Articulated person bodies: sampling of body/clothes parameters and posed primitives.

A body is ~17 primitives (ellipsoid head, hair cap, capsule neck, ellipsoid chest and
pelvis, capsule limbs, ellipsoid hands and feet) posed in a body frame (x forward, y left,
z up, origin at the ground point) and then turned by the heading. Segment lengths follow
standard anthropometric ratios of standing height (Drillis & Contini); the feet are always
put on the floor, which also produces the vertical bob of walking.

Ground point convention: for 'stand'/'walk' (x, y) is between the feet (= under the hip
centre); for 'sit' it is under the pelvis (the seat spot), the feet are ~0.45 m ahead.
"""

from __future__ import annotations

import math

import numpy as np

from .materials import Material
from .primitives import PrimList, rot_z
from .types import BodyParams, PersonState

TRAIN_SHIRTS = (
    (40, 40, 180), (170, 90, 30), (60, 140, 60), (200, 200, 200), (30, 30, 30),
    (0, 160, 220), (130, 60, 120), (90, 90, 90), (180, 150, 100), (50, 80, 140),
    (210, 120, 150), (20, 90, 20),
)
EVAL_SHIRTS = (
    (90, 30, 120), (160, 170, 40), (50, 200, 240), (120, 50, 30), (230, 230, 240),
    (70, 110, 200), (40, 60, 60), (150, 110, 200), (100, 160, 120), (60, 30, 90),
)
TRAIN_PANTS = ((110, 60, 30), (40, 40, 45), (120, 130, 140), (60, 80, 100), (30, 50, 70))
EVAL_PANTS = ((140, 90, 50), (25, 25, 30), (90, 110, 130), (70, 70, 110), (160, 160, 150))
SKINS = ((160, 190, 230), (130, 165, 210), (90, 130, 180), (60, 90, 140), (45, 65, 100),
         (175, 200, 235))
HAIRS = ((20, 25, 30), (30, 45, 70), (50, 80, 120), (110, 150, 190), (150, 150, 150),
         (15, 15, 18))
TEXTURES = {"train": ("plain", "stripes"), "eval": ("checks", "noise")}
SHIRTS = {"train": TRAIN_SHIRTS, "eval": EVAL_SHIRTS}
PANTS = {"train": TRAIN_PANTS, "eval": EVAL_PANTS}

# part tags (the 'part' column of the primitive table)
HEAD, HAIR, NECK, CHEST, PELVIS = 0, 1, 2, 3, 4
N_PERSON_MATS = 5  # skin, hair, shirt, pants, shoes


def sample_body(rng: np.random.Generator, split: str = "train") -> BodyParams:
    """Draw one person's body and clothes.

    Train and eval use disjoint shirt/pants palettes and disjoint shirt texture sets so that
    an eval score measures generalisation to unseen clothing, not memorised colours.
    """
    if split not in SHIRTS:
        raise ValueError(f"split must be 'train' or 'eval', got {split!r}")
    height = float(np.clip(rng.normal(1.72, 0.09), 1.50, 1.95))
    rel = height / 1.75
    shoulder = float(np.clip(rng.normal(0.39, 0.03) * rel, 0.32, 0.47))
    girth = float(np.clip(rng.normal(0.24, 0.03), 0.18, 0.33))
    tex = TEXTURES[split]
    return BodyParams(
        height=height, shoulder_width=shoulder, girth=girth,
        skin_bgr=SKINS[rng.integers(len(SKINS))],
        shirt_bgr=SHIRTS[split][rng.integers(len(SHIRTS[split]))],
        pants_bgr=PANTS[split][rng.integers(len(PANTS[split]))],
        hair_bgr=HAIRS[rng.integers(len(HAIRS))],
        shirt_texture=tex[rng.integers(len(tex))],
        texture_scale=float(rng.uniform(0.03, 0.09)),
    )


def _second_colour(bgr) -> tuple:
    """Pattern colour for stripes/checks: a strong contrast derived from the shirt colour."""
    c = np.asarray(bgr, float)
    lum = c.mean()
    other = 0.25 * c + (200.0 if lum < 110 else 25.0)
    return tuple(np.clip(other, 0, 255))


def person_materials(b: BodyParams) -> list[Material]:
    """Materials in the order skin, hair, shirt, pants, shoes."""
    dark_hair = float(np.mean(b.hair_bgr)) < 40
    shirt2 = _second_colour(b.shirt_bgr) if b.shirt_texture in ("stripes", "checks") else None
    return [
        Material(b.skin_bgr, texture="noise", scale=0.02),
        Material(b.hair_bgr, texture="noise", scale=0.01, ir_dropout=0.3 if dark_hair else 0.05),
        Material(b.shirt_bgr, shirt2, b.shirt_texture if b.shirt_texture != "plain" else "fabric",
                 b.texture_scale if b.shirt_texture != "plain" else 0.005),
        Material(b.pants_bgr, texture="fabric", scale=0.004),
        Material((25, 25, 28), texture="plain", ks=0.2),
    ]


class _Skeleton:
    """Joint positions of one posed body in the body frame."""

    def __init__(self, b: BodyParams, posture: str, speed: float, phase: float) -> None:
        h = b.height
        self.h = h
        self.thigh, self.shin = 0.245 * h, 0.246 * h
        self.upper_arm, self.forearm = 0.186 * h, 0.146 * h
        self.ankle_z = 0.039 * h
        self.hip_half = 0.052 * h
        self.sh_half = b.shoulder_width / 2 - 0.025
        if posture == "sit":
            self._sit()
        elif posture == "crouch":
            self._crouch()
        else:
            self._walk(speed if posture == "walk" else 0.0, phase)
            if posture == "bend":  # bending forward at the hips, arms hanging
                self.lean = 1.15
                self.arms = [(1, 0.0, 0.1), (-1, 0.0, 0.1)]
            elif posture == "arms_up":  # both arms raised (waving, stretching)
                self.arms = [(1, 2.75, 0.35), (-1, 2.6, 0.5)]

    def _leg(self, side, flex, knee, hip_z):
        hip = np.array([0.0, side * self.hip_half, hip_z])
        knee_p = hip + self.thigh * np.array([math.sin(flex), 0.0, -math.cos(flex)])
        a = flex - knee
        ankle = knee_p + self.shin * np.array([math.sin(a), 0.0, -math.cos(a)])
        return hip, knee_p, ankle

    def _walk(self, speed: float, phase: float) -> None:
        amp = 0.32 * min(speed / 1.0, 1.4)
        hip_z = 0.53 * self.h
        legs = []
        for side, ph in ((1, phase), (-1, phase + math.pi)):
            flex = amp * math.sin(ph)
            knee = 0.05 + 1.7 * amp * max(0.0, math.cos(ph)) ** 1.5
            legs.append((side, flex, knee))
        joints = [self._leg(s, f, k, hip_z) for s, f, k in legs]
        drop = min(j[2][2] for j in joints) - self.ankle_z
        self.hip_z = hip_z - drop
        self.legs = [self._leg(s, f, k, self.hip_z) for s, f, k in legs]
        self.upper_z = self.hip_z  # upper body rides on the pelvis
        arm_amp = 0.7 * amp
        self.arms = [(1, -arm_amp * math.sin(phase), 0.25 + 0.5 * amp),
                     (-1, arm_amp * math.sin(phase), 0.25 + 0.5 * amp)]
        self.lean = 0.08 * amp

    def _sit(self) -> None:
        self.hip_z = 0.48
        self.upper_z = self.hip_z
        drop = self.hip_z - self.ankle_z
        # shin tilts forward when it is longer than the seat height
        a = math.acos(min(1.0, drop / self.shin))
        self.legs = [self._leg(s, math.pi / 2, math.pi / 2 - a, self.hip_z) for s in (1, -1)]
        self.arms = [(1, 0.35, 1.1), (-1, 0.35, 1.1)]
        self.lean = -0.05

    def _crouch(self) -> None:
        flex, knee = 1.3, 2.3  # thighs nearly horizontal, shins tilted back: squatting
        a = flex - knee
        self.hip_z = self.ankle_z + self.thigh * math.cos(flex) + self.shin * math.cos(a)
        self.upper_z = self.hip_z
        self.legs = [self._leg(s, flex, knee, self.hip_z) for s in (1, -1)]
        self.arms = [(1, 0.9, 0.4), (-1, 0.9, 0.4)]  # forearms over the knees
        self.lean = 0.45

    def arm(self, side, flex, elbow, shoulder):
        d1 = np.array([math.sin(flex), side * 0.1, -math.cos(flex)])
        elb = shoulder + self.upper_arm * d1 / np.linalg.norm(d1)
        a = flex + elbow
        d2 = np.array([math.sin(a), side * 0.05, -math.cos(a)])
        wrist = elb + self.forearm * d2 / np.linalg.norm(d2)
        return elb, wrist, d2 / np.linalg.norm(d2)


def body_primitives(p: PersonState, label: int, mat0: int) -> PrimList:
    """Posed primitives of person `p` in world frame; materials mat0..mat0+4."""
    b = p.body
    sk = _Skeleton(b, p.posture, p.speed, p.gait_phase)
    skin, hair, shirt, pants, shoes = range(mat0, mat0 + N_PERSON_MATS)
    h, rel = b.height, b.height / 1.75
    body = PrimList()
    up = sk.upper_z - 0.53 * h  # vertical offset of the upper body vs standing
    lean = sk.lean

    def tl(z_rel):  # forward shift from leaning the torso about the hip
        return math.sin(lean) * (z_rel - sk.upper_z)

    def tz(z_rel):  # height after leaning the torso about the hip
        return sk.upper_z + math.cos(lean) * (z_rel - sk.upper_z)

    zs = 0.818 * h + up
    chest_c = np.array([tl(0.70 * h + up), 0.0, tz(0.70 * h + up)])
    chest_r = (b.girth / 2, b.shoulder_width / 2 - 0.01, 0.155 * h)
    body.ellipsoid(chest_c, chest_r, shirt, rot=_lean_rot(lean), label=label, part=CHEST)
    pel_c = np.array([tl(sk.hip_z + 0.05), 0.0, sk.hip_z + 0.05])
    body.ellipsoid(pel_c, (b.girth * 0.47, 0.1 * h, 0.075 * h), pants, label=label, part=PELVIS)
    neck0 = np.array([tl(zs), 0.0, tz(zs)])
    neck1 = np.array([tl(0.89 * h + up), 0.0, tz(0.89 * h + up)])
    body.capsule(neck0, neck1, 0.05 * rel, skin, label=label, part=NECK)
    head_c = np.array([tl(0.935 * h + up) + 0.01, 0.0, tz(0.935 * h + up)])
    head_r = np.array([0.1, 0.08, 0.115]) * rel ** 0.5
    body.ellipsoid(head_c, head_r, skin, label=label, part=HEAD)
    hair_off = _lean_rot(lean).T @ np.array([-0.025, 0.0, 0.012])
    body.ellipsoid(head_c + hair_off, head_r * (0.97, 1.07, 0.92), hair,
                   rot=_lean_rot(lean) if abs(lean) > 0.3 else None, label=label, part=HAIR)
    for k, (side, flex, elbow) in enumerate(sk.arms):
        sh = np.array([tl(zs - 0.03), side * sk.sh_half, tz(zs - 0.03)])
        elb, wrist, d2 = sk.arm(side, flex, elbow, sh)
        body.capsule(sh, elb, 0.045 * rel, shirt, label=label, part=5 + k)
        body.capsule(elb, wrist, 0.037 * rel, shirt, label=label, part=7 + k)
        hand_rot = _frame_z(d2)
        body.ellipsoid(wrist + 0.055 * rel * d2, (0.022, 0.045, 0.06) * np.array(rel), skin,
                       rot=hand_rot, label=label, part=9 + k)
    for k, (hip, knee, ankle) in enumerate(sk.legs):
        body.capsule(hip + np.array([0, 0, 0.02]), knee, 0.068 * rel, pants, label=label,
                     part=11 + k)
        body.capsule(knee, ankle, 0.05 * rel, pants, label=label, part=13 + k)
        foot_c = ankle + np.array([0.06 * rel, 0.0, -0.028 * rel])
        body.ellipsoid(foot_c, np.array([0.125, 0.045, 0.04]) * rel, shoes, label=label,
                       part=15 + k)
    return _to_world(body, p)


def _lean_rot(lean: float) -> np.ndarray:
    c, s = math.cos(lean), math.sin(lean)
    # world->local for a frame pitched forward by `lean` about body y
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _frame_z(d: np.ndarray) -> np.ndarray:
    from .primitives import frame_from_z

    return frame_from_z(d, np.array([1.0, 0.0, 0.0]))


def _to_world(body: PrimList, p: PersonState) -> PrimList:
    """Turn body-frame rows by heading and move them to the ground point."""
    rz = rot_z(p.heading)  # world->body
    rw = rz.T  # body->world
    off = np.array([p.x, p.y, 0.0])
    for row in body.f:
        row[1:4] = rw @ row[1:4] + off
        r_local_body = row[4:13].reshape(3, 3)
        row[4:13] = (r_local_body @ rz).reshape(9)
    return body


def body_centre(p: PersonState) -> np.ndarray:
    """World point at the chest centre (a stable 'where is the person' reference)."""
    if p.posture in ("stand", "walk", "sit", "arms_up"):
        z = 0.70 * p.body.height - (0.53 * p.body.height - 0.48 if p.posture == "sit" else 0.0)
        return np.array([p.x, p.y, z])
    sk = _Skeleton(p.body, p.posture, p.speed, p.gait_phase)
    h = p.body.height
    dz = 0.70 * h + sk.upper_z - 0.53 * h - sk.upper_z
    fwd, z = math.sin(sk.lean) * dz, sk.upper_z + math.cos(sk.lean) * dz
    return np.array([p.x + fwd * math.cos(p.heading), p.y + fwd * math.sin(p.heading), z])
