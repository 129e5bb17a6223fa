"""Time-varying lighting of the flat and the camera's auto-exposure.

Profiles:
* 'normal': daylight through the south windows plus lamps: the living room and kitchen are
  bright (saturating near the windows), the north rooms (halls, bedroom, study) are dim;
* 'dim': evening, daylight almost gone, a few lamps on, everything dark and noisy;
* 'change': daylight fades with passing clouds and lamps switch off/on on a schedule
  (periods of 20-50 s, phases from the world seed), so every sequence sees changes.

Auto-exposure: the camera aims at a fixed mean level, using the illumination at the robot's
position; it reacts with a first-order lag (tau ~ 1 s). lighting_at() is stateless: it
integrates the target over the last few seconds of the light schedule at the current
robot position (the robot moves slowly, so the spatial part of the lag is neglected). A
caller that wants the exact recursive filter along the robot path passes an
ExposureState, which lighting_at() updates in place.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .types import LightState

TAU = 1.0  # s, auto-exposure time constant
KEY = 0.55  # exposure * illumination the camera aims at
EXPOSURE_RANGE = (0.25, 1.8)  # beyond the longest exposure dim rooms simply get dark
PROFILES = ("normal", "dim", "change")


@dataclass
class ExposureState:
    """Recursive auto-exposure filter state (optional, see module docstring)."""

    t: float | None = None
    exposure: float = 1.0


def _schedule(seed: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Phases and periods of the 'change' profile, a cheap deterministic hash of the seed."""
    i = np.arange(n + 1)
    h1 = np.modf(np.abs(np.sin(seed * 12.9898 + i * 78.233)) * 43758.5453)[0]
    h2 = np.modf(np.abs(np.sin(seed * 39.3467 + i * 11.135)) * 24634.6345)[0]
    return h1 * 2 * math.pi, 20.0 + 30.0 * h2


def _gains(world, t: float, profile: str) -> tuple[np.ndarray, float]:
    """Per world light intensity factor and the ambient level at time t."""
    n = len(world.lights)
    g = np.ones(n)
    kinds = [s.kind for s in world.lights]
    if profile == "normal":
        return g, 0.04
    if profile == "dim":
        for i, k in enumerate(kinds):
            g[i] = {"window": 0.04, "ceiling": 0.0, "lamp": 0.6}[k]  # evening, lamps only
        return g, 0.008
    if profile != "change":
        raise ValueError(f"unknown lighting profile {profile!r}; use one of {PROFILES}")
    phases, periods = _schedule(world.seed, n)
    cloud = 0.5 + 0.5 * math.cos(2 * math.pi * t / 40.0 + phases[n])
    for i, k in enumerate(kinds):
        if k == "window":
            g[i] = 0.2 + 0.8 * cloud
        else:
            # on 60 % of its period; short ramps mimic a dimmer rather than a hard switch
            x = ((t / periods[i]) + phases[i] / (2 * math.pi)) % 1.0
            g[i] = 1.0 if x < 0.6 else (max(0.0, 1.0 - (x - 0.6) / 0.05) if x < 0.65 else 0.0)
            if x > 0.97:
                g[i] = (x - 0.97) / 0.03
    return g, 0.02 + 0.03 * cloud


def light_tuple(world, gains: np.ndarray) -> tuple:
    return tuple((s.x, s.y, s.z, s.intensity * float(g))
                 for s, g in zip(world.lights, gains, strict=True))


def indirect_matrix(world, light_xy) -> np.ndarray:
    """(rooms + 1, lights) bounce coefficients; last row is 'outside' (zeros).

    Same-room lights bounce 12 % of their power, lights in other rooms leak 2.5 % (through
    doors), both falling off with the distance to the room centre.
    """
    names = world.room_names
    a = np.zeros((len(names) + 1, len(light_xy)))
    rooms = np.array([world.room_at(x, y) for x, y in light_xy])
    for r, name in enumerate(names):
        x0, y0, x1, y1 = world.rooms[name]
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        d2 = np.array([(x - cx) ** 2 + (y - cy) ** 2 for x, y in light_xy])
        a[r] = np.where(rooms == r, 0.12, 0.025) / (1.0 + d2 / 4.0)
    return a


def room_indirect(world, lights, ambient: float) -> np.ndarray:
    """Indirect light per room (+ 'outside' last) for a light tuple ((x, y, z, I), ...)."""
    if len(lights) == 0:
        return np.full(len(world.room_names) + 1, ambient)
    arr = np.asarray(lights, float).reshape(-1, 4)
    return ambient + indirect_matrix(world, arr[:, :2]) @ arr[:, 3]


def _meter_coeffs(world, x: float, y: float, z: float = 1.1) -> np.ndarray:
    """Illumination at (x, y, z) per unit intensity of each world light."""
    xy = [(s.x, s.y) for s in world.lights]
    r = world.room_at(x, y)
    c = indirect_matrix(world, xy)[r] if r >= 0 else np.zeros(len(xy))
    for i, s in enumerate(world.lights):
        if world.room_at(s.x, s.y) == r:
            # metering sees lit surfaces, not the bulb: soften the close range strongly
            c[i] += 0.5 / ((s.x - x) ** 2 + (s.y - y) ** 2 + (s.z - z) ** 2 + 2.0)
    return c


def illumination_at(world, t: float, profile: str, x: float, y: float) -> float:
    """Scalar illumination at a point at time t, what the auto-exposure meters."""
    g, amb = _gains(world, t, profile)
    base = np.array([s.intensity for s in world.lights])
    return float(amb + _meter_coeffs(world, x, y) @ (base * g))


def _target(coeffs, base, world, t, profile) -> float:
    g, amb = _gains(world, t, profile)
    e = amb + coeffs @ (base * g)
    return float(np.clip(KEY / max(e, 1e-6), *EXPOSURE_RANGE))


def lighting_at(world, t: float, profile: str, robot_xy, state: ExposureState | None = None,
                tau: float = TAU) -> LightState:
    """Lights, ambient and the lagged auto-exposure at time t (seconds)."""
    g, amb = _gains(world, t, profile)
    lights = light_tuple(world, g)
    coeffs = _meter_coeffs(world, float(robot_xy[0]), float(robot_xy[1]))
    base = np.array([s.intensity for s in world.lights])
    if state is not None:
        target = _target(coeffs, base, world, t, profile)
        if state.t is None:
            state.exposure = target
        else:
            a = 1.0 - math.exp(-max(t - state.t, 0.0) / tau)
            state.exposure += a * (target - state.exposure)
        state.t = t
        exposure = state.exposure
    elif profile != "change":
        exposure = _target(coeffs, base, world, t, profile)  # constant lights: no lag to show
    else:
        dt = 0.1
        ks = np.arange(int(4 * tau / dt))
        w = np.exp(-ks * dt / tau)
        vals = np.array([_target(coeffs, base, world, max(t - k * dt, 0.0), profile)
                         for k in ks])
        exposure = float(np.sum(w * vals) / np.sum(w))
    return LightState(ambient=amb, lights=lights, exposure=exposure)
