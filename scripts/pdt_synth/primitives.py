"""Primitive geometry records shared by the flat, the bodies and the ray caster.

Every solid is one row of a float64 table so the numba ray caster can loop over plain
arrays: [type, centre(3), R(9, rows = local axes in world), size(3)]. A point p in world
maps to local coordinates R @ (p - centre); the canonical local shapes are:

* BOX: |x| <= s0, |y| <= s1, |z| <= s2
* ELLIPSOID: (x/s0)^2 + (y/s1)^2 + (z/s2)^2 <= 1 (spheres are ellipsoids)
* CYLINDER: x^2 + y^2 <= s0^2, |z| <= s2 (s1 unused)
* CAPSULE: points within s0 of the segment x = y = 0, |z| <= s2

A parallel int32 table holds [material id, label, part]: label is the person index
(-1 for the flat), part is a free tag (body part for bodies).
"""

from __future__ import annotations

import math

import numpy as np

BOX, ELLIPSOID, CYLINDER, CAPSULE = 0, 1, 2, 3
NF = 16  # floats per primitive row
NI = 3  # ints per primitive row


def rot_z(yaw: float) -> np.ndarray:
    """World->local rotation for a frame turned by yaw about world z."""
    c, s = math.cos(yaw), math.sin(yaw)
    # rows are the local axes expressed in world coordinates
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def frame_from_z(axis: np.ndarray, hint: np.ndarray | None = None) -> np.ndarray:
    """World->local rotation whose local z is `axis` (rows = local axes)."""
    z = np.asarray(axis, float)
    z = z / (np.linalg.norm(z) + 1e-12)
    h = np.array([1.0, 0.0, 0.0]) if hint is None else np.asarray(hint, float)
    if abs(np.dot(h, z)) > 0.95:
        h = np.array([0.0, 1.0, 0.0]) if abs(z[1]) < 0.9 else np.array([0.0, 0.0, 1.0])
    x = h - np.dot(h, z) * z
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.stack([x, y, z])


class PrimList:
    """Accumulates primitive rows; `arrays()` packs them for the ray caster."""

    def __init__(self) -> None:
        self.f: list[np.ndarray] = []
        self.i: list[tuple[int, int, int]] = []

    def _add(self, typ, centre, rot, size, mat, label, part) -> int:
        row = np.empty(NF)
        row[0] = typ
        row[1:4] = centre
        row[4:13] = np.asarray(rot, float).reshape(9)
        row[13:16] = size
        self.f.append(row)
        self.i.append((int(mat), int(label), int(part)))
        return len(self.f) - 1

    def box(self, lo, hi, mat, yaw=0.0, label=-1, part=0) -> int:
        """Box from world-axis corners lo..hi (yaw turns it about its centre)."""
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        return self._add(BOX, (lo + hi) / 2, rot_z(yaw), (hi - lo) / 2, mat, label, part)

    def obox(self, centre, half, rot, mat, label=-1, part=0) -> int:
        return self._add(BOX, centre, rot, half, mat, label, part)

    def ellipsoid(self, centre, radii, mat, rot=None, label=-1, part=0) -> int:
        rot = np.eye(3) if rot is None else rot
        return self._add(ELLIPSOID, centre, rot, radii, mat, label, part)

    def sphere(self, centre, r, mat, label=-1, part=0) -> int:
        return self._add(ELLIPSOID, centre, np.eye(3), (r, r, r), mat, label, part)

    def cylinder(self, x, y, z0, z1, r, mat, label=-1, part=0) -> int:
        """Vertical cylinder standing on z0 up to z1."""
        c = (x, y, (z0 + z1) / 2)
        return self._add(CYLINDER, c, np.eye(3), (r, r, (z1 - z0) / 2), mat, label, part)

    def capsule(self, p0, p1, r, mat, label=-1, part=0, hint=None) -> int:
        p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
        d = p1 - p0
        half = max(np.linalg.norm(d) / 2, 1e-4)
        rot = frame_from_z(d if half > 1e-4 else np.array([0, 0, 1.0]), hint)
        return self._add(CAPSULE, (p0 + p1) / 2, rot, (r, r, half), mat, label, part)

    def extend(self, other: PrimList) -> None:
        self.f.extend(other.f)
        self.i.extend(other.i)

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        if not self.f:
            return np.zeros((0, NF)), np.zeros((0, NI), np.int32)
        return np.stack(self.f), np.array(self.i, np.int32).reshape(-1, NI)


def world_aabb(fl: np.ndarray) -> np.ndarray:
    """(N, 6) world AABB [xmin, ymin, zmin, xmax, ymax, zmax] of packed primitives."""
    half = fl[:, 13:16].copy()
    cap = fl[:, 0] == CAPSULE
    half[cap, 2] += half[cap, 0]
    cyl = (fl[:, 0] == CYLINDER) | cap
    half[cyl, 1] = half[cyl, 0]
    rot = fl[:, 4:13].reshape(-1, 3, 3)
    # world extent of a local box: sum_k |R[k, j]| * half[k]
    ext = np.einsum("nkj,nk->nj", np.abs(rot), half)
    c = fl[:, 1:4]
    return np.concatenate([c - ext, c + ext], axis=1)
