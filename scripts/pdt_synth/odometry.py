"""Wheel odometry that drifts like a real omnidirectional base's, plus its own error model.

The odometry integrates the GT body-frame motion increments after corrupting them the way
wheels do: a per-sequence systematic error (wheel radius -> translation scale, wheel base ->
rotation scale, unequal wheels -> a yaw bias per metre driven) and per-step slip noise whose
variance is proportional to the increment (so it is a random walk in distance, independent
of the odometry rate), plus a tiny rate-dependent Gaussian noise floor (encoder
quantisation). It starts at the identity in the `odom` frame, like a real base at power-up.

`expected_error_std` propagates the same model to first order along the GT trajectory
(with the systematic terms as random states of known variance), which gives the envelope a
test can hold the integrated odometry to.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class OdomNoise:
    """Error model parameters (1-sigma)."""

    trans_scale: float = 0.015  # systematic translation scale error (wheel radius), -
    rot_scale: float = 0.02  # systematic rotation scale error (effective wheel base), -
    yaw_bias_per_m: float = 0.01  # systematic yaw drift per metre driven, rad/m
    trans_slip: float = 0.02  # translational slip random walk, m/sqrt(m)
    rot_slip: float = 0.03  # rotational slip random walk, rad/sqrt(rad)
    rot_slip_per_m: float = 0.01  # yaw random walk from translation, rad/sqrt(m)
    step_noise_m: float = 2e-4  # per-step Gaussian noise on x and y, m
    step_noise_rad: float = 2e-4  # per-step Gaussian noise on yaw, rad


def relative_increments(poses: np.ndarray) -> np.ndarray:
    """Body-frame increments (dx, dy, dyaw) between consecutive (x, y, yaw) poses."""
    d = np.diff(poses, axis=0)
    c, s = np.cos(poses[:-1, 2]), np.sin(poses[:-1, 2])
    dx = c * d[:, 0] + s * d[:, 1]
    dy = -s * d[:, 0] + c * d[:, 1]
    dyaw = np.angle(np.exp(1j * d[:, 2]))
    return np.stack([dx, dy, dyaw], axis=1)


def compose(pose: np.ndarray, inc: np.ndarray) -> np.ndarray:
    """pose (+) inc for SE(2) (x, y, yaw) arrays."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return np.array([pose[0] + c * inc[0] - s * inc[1], pose[1] + s * inc[0] + c * inc[1],
                     pose[2] + inc[2]])


def noisy_increments(inc: np.ndarray, noise: OdomNoise, rng: np.random.Generator) -> np.ndarray:
    """Corrupt GT increments; the systematic errors are drawn once for the whole sequence."""
    s_t, s_r, bias = rng.normal(0.0, [noise.trans_scale, noise.rot_scale, noise.yaw_bias_per_m])
    n = len(inc)
    ad = np.abs(inc)
    dist = np.hypot(inc[:, 0], inc[:, 1])
    z = rng.standard_normal((n, 5))
    out = np.empty_like(inc)
    # slip acts along each wheel-driven axis, so its variance follows that axis's travel
    out[:, 0] = inc[:, 0] * (1 + s_t) + noise.trans_slip * np.sqrt(ad[:, 0]) * z[:, 0]
    out[:, 1] = inc[:, 1] * (1 + s_t) + noise.trans_slip * np.sqrt(ad[:, 1]) * z[:, 1]
    rot_sd = np.sqrt(noise.rot_slip**2 * ad[:, 2] + noise.rot_slip_per_m**2 * dist)
    out[:, 2] = inc[:, 2] * (1 + s_r) + bias * dist + rot_sd * z[:, 2]
    out[:, :2] += noise.step_noise_m * z[:, 3:4] * np.array([1.0, 0.0])
    out[:, :2] += noise.step_noise_m * z[:, 4:5] * np.array([0.0, 1.0])
    out[:, 2] += noise.step_noise_rad * rng.standard_normal(n)
    return out


def integrate(inc: np.ndarray) -> np.ndarray:
    """Odometry poses in the odom frame (start at the identity) from body increments."""
    poses = np.zeros((len(inc) + 1, 3))
    for k, d in enumerate(inc):
        poses[k + 1] = compose(poses[k], d)
    return poses


def simulate(gt_poses: np.ndarray, noise: OdomNoise, rng: np.random.Generator) -> np.ndarray:
    """Drifting odometry (odom frame) for GT robot poses (world frame) sampled at one rate."""
    return integrate(noisy_increments(relative_increments(gt_poses), noise, rng))


def gt_in_odom(gt_poses: np.ndarray) -> np.ndarray:
    """GT poses expressed relative to the first GT pose: what perfect odometry would read."""
    p0 = gt_poses[0]
    c, s = np.cos(p0[2]), np.sin(p0[2])
    d = gt_poses - p0
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1],
                     np.angle(np.exp(1j * d[:, 2]))], axis=1)


def expected_error_std(gt_poses: np.ndarray, noise: OdomNoise) -> np.ndarray:
    """First-order 1-sigma of the odometry error (x, y in the odom frame, and yaw) per pose.

    State error e = (ex, ey, eyaw, s_t, s_r, bias); the last three are the systematic errors
    (constant, prior variance from `noise`), so the envelope grows like bias * distance and
    scale * distance on top of the sqrt(distance) random walk, as wheel odometry does.
    """
    ref = gt_in_odom(gt_poses)
    inc = relative_increments(gt_poses)
    cov = np.diag([0.0, 0.0, 0.0, noise.trans_scale**2, noise.rot_scale**2,
                   noise.yaw_bias_per_m**2])
    out = np.zeros((len(ref), 3))
    for k, d in enumerate(inc):
        yaw = ref[k, 2]
        c, s = np.cos(yaw), np.sin(yaw)
        dist = np.hypot(d[0], d[1])
        wx, wy = c * d[0] - s * d[1], s * d[0] + c * d[1]  # increment in the odom frame
        f = np.eye(6)
        f[0, 2], f[1, 2] = -wy, wx
        f[0, 3], f[1, 3] = wx, wy
        f[2, 4], f[2, 5] = d[2], dist
        g = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        q_body = np.diag([noise.trans_slip**2 * abs(d[0]) + noise.step_noise_m**2,
                          noise.trans_slip**2 * abs(d[1]) + noise.step_noise_m**2,
                          noise.rot_slip**2 * abs(d[2]) + noise.rot_slip_per_m**2 * dist
                          + noise.step_noise_rad**2])
        cov = f @ cov @ f.T
        cov[:3, :3] += g @ q_body @ g.T
        out[k + 1] = np.sqrt(np.diag(cov)[:3])
    return out


def yaw_to_quaternion(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation about z."""
    return (0.0, 0.0, float(np.sin(yaw / 2)), float(np.cos(yaw / 2)))
