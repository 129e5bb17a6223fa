"""Shared data contract between the render side and the sequence side of pdt_synth.

Both sides may append fields with defaults, but never rename existing ones: the other
side codes against these names.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics of the (registered) Kinect v1 RGB camera."""

    fx: float = 525.0
    fy: float = 525.0
    cx: float = 319.5
    cy: float = 239.5
    width: int = 640
    height: int = 480


@dataclass(frozen=True)
class CameraMount:
    """Camera pose on base_link: position (m) and downward tilt (deg, down positive)."""

    x: float = 0.10
    y: float = 0.0
    z: float = 1.10
    tilt_deg: float = 10.0


@dataclass(frozen=True)
class BodyParams:
    """One person's body and clothes, sampled once per person."""

    height: float  # 1.50..1.95 m standing height
    shoulder_width: float  # m
    girth: float  # torso depth scale, m
    skin_bgr: tuple[int, int, int]
    shirt_bgr: tuple[int, int, int]
    pants_bgr: tuple[int, int, int]
    hair_bgr: tuple[int, int, int]
    shirt_texture: str  # 'plain' | 'stripes' | 'checks' | 'noise'
    texture_scale: float  # m


@dataclass
class PersonState:
    """One person at one instant, world frame."""

    person_id: int
    body: BodyParams
    x: float  # ground point between the feet, metres
    y: float
    heading: float  # rad, 0 = +x, CCW
    speed: float  # m/s along heading (0 standing); scales stride
    gait_phase: float  # rad, walking cycle phase (advanced by the sequence side)
    posture: str  # 'stand' | 'walk' | 'sit'


@dataclass
class LightState:
    """Lighting at one instant."""

    ambient: float  # 0..1
    lights: tuple  # ((x, y, z, intensity), ...) point lights in world frame
    exposure: float  # camera auto-exposure gain actually applied this frame


@dataclass
class PersonView:
    """How one input person appears in a rendered frame."""

    visible_fraction: float  # visible px / px the person covers rendered alone, unbounded
    bbox: tuple | None  # (x, y, w, h) of visible pixels, or None
    centroid_camera: tuple | None  # (x, y, z) in camera optical frame, or None
    in_view: bool  # at least one visible pixel
    full_pixels: int = 0  # pixels the person covers rendered alone on an unbounded plane
    visible_pixels: int = 0


@dataclass
class RenderedFrame:
    """Everything one render() call produces."""

    bgr: np.ndarray  # (480,640,3) uint8, what the RGB camera saw (sensor noise included)
    depth_mm: np.ndarray  # (480,640) uint16, Kinect-modelled depth, 0 = no reading
    depth_true: np.ndarray  # (480,640) float32 m along the optical axis, inf where nothing
    labels: np.ndarray  # (480,640) int16: -1 background/furniture, k = index into people
    people: list  # list[PersonView], one per input person
    timings_ms: dict = field(default_factory=dict)  # per-stage wall time, for benchmarks
