"""Numba ray casting / scan conversion of the packed primitives (see primitives.py).

Cost model: boxes (walls, floors, furniture: most of the pixels) are scan-converted face
by face, so they cost one multiply-add and division per covered pixel; curved primitives
(bodies, plants, lamps) are ray cast over their projected bounding box (the box of their
local bounding box's corners after clipping at the near plane). All primitives are drawn
front to back (sorted by nearest camera depth) with a 16x16 tile
depth bound: a tile whose farthest written depth is nearer than the primitive's nearest
point is skipped. So hidden rooms behind a wall cost a tile test, not a ray test per
pixel. Rays are never normalised: the camera ray is (xn, yn, 1), so the ray parameter t
is directly the depth along the optical axis.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

NEAR = 0.05
TILE = 16
# fast-math without the no-inf/no-nan assumptions: the code relies on inf for "no hit"
FAST = {"contract", "arcp", "afn", "reassoc", "nsz"}
JIT = {"cache": True, "error_model": "numpy", "fastmath": FAST}


@njit(**JIT)
def prepare(pf, r_wc, o, fx, fy, cx, cy, ol, mm, bb, zmin):
    """Per primitive: ray origin and direction matrix in its local frame, pixel bbox.

    ol[k]: camera origin in local coords; mm[k]: 3x3 mapping camera ray (xn, yn, 1) to
    local direction. Ellipsoids are pre-scaled to the unit sphere. bb[k] = u0, u1, v0, v1
    (inclusive, unclamped), zmin[k] = nearest camera depth (inf if behind the camera).
    """
    n = pf.shape[0]
    cam = np.empty((8, 3))
    for k in range(n):
        typ = int(pf[k, 0])
        c0, c1, c2 = pf[k, 1], pf[k, 2], pf[k, 3]
        s0, s1, s2 = pf[k, 13], pf[k, 14], pf[k, 15]
        for i in range(3):
            ri0, ri1, ri2 = pf[k, 4 + 3 * i], pf[k, 5 + 3 * i], pf[k, 6 + 3 * i]
            ol[k, i] = ri0 * (o[0] - c0) + ri1 * (o[1] - c1) + ri2 * (o[2] - c2)
            for j in range(3):
                mm[k, i, j] = ri0 * r_wc[0, j] + ri1 * r_wc[1, j] + ri2 * r_wc[2, j]
        if typ == 1:
            for i, s in ((0, s0), (1, s1), (2, s2)):
                ol[k, i] /= s
                for j in range(3):
                    mm[k, i, j] /= s
        e0, e1, e2 = s0, s1, s2
        if typ >= 2:
            e1 = s0
        if typ == 3:
            e2 = s2 + s0
        # corners in camera frame: p_c = r_wc^T (c + R^T e - o)
        for ci in range(8):
            lx = e0 if ci & 1 else -e0
            ly = e1 if ci & 2 else -e1
            lz = e2 if ci & 4 else -e2
            wx = c0 + pf[k, 4] * lx + pf[k, 7] * ly + pf[k, 10] * lz - o[0]
            wy = c1 + pf[k, 5] * lx + pf[k, 8] * ly + pf[k, 11] * lz - o[1]
            wz = c2 + pf[k, 6] * lx + pf[k, 9] * ly + pf[k, 12] * lz - o[2]
            for j in range(3):
                cam[ci, j] = r_wc[0, j] * wx + r_wc[1, j] * wy + r_wc[2, j] * wz
        _clip_bbox(cam, fx, fy, cx, cy, bb, zmin, k)


@njit(**JIT)
def _clip_bbox(cam, fx, fy, cx, cy, bb, zmin, k):
    umin, umax, vmin, vmax, zm = 1e18, -1e18, 1e18, -1e18, np.inf
    for ci in range(8):
        pts = 1
        for p in range(4):  # the corner itself and its 3 edges (each counted once)
            if p == 0:
                if cam[ci, 2] < NEAR:
                    continue
                x, y, z = cam[ci, 0], cam[ci, 1], cam[ci, 2]
            else:
                bit = 1 << (p - 1)
                if ci & bit:
                    continue
                cj = ci | bit
                za, zb = cam[ci, 2], cam[cj, 2]
                if (za < NEAR) == (zb < NEAR):
                    continue
                a = (NEAR - za) / (zb - za)
                x = cam[ci, 0] + a * (cam[cj, 0] - cam[ci, 0])
                y = cam[ci, 1] + a * (cam[cj, 1] - cam[ci, 1])
                z = NEAR
            pts += 1
            u = fx * x / z + cx
            v = fy * y / z + cy
            umin = min(umin, u)
            umax = max(umax, u)
            vmin = min(vmin, v)
            vmax = max(vmax, v)
            zm = min(zm, z)
    lim = 1e6
    bb[k, 0] = int(math.floor(max(umin, -lim)))
    bb[k, 1] = int(math.ceil(min(umax, lim)))
    bb[k, 2] = int(math.floor(max(vmin, -lim)))
    bb[k, 3] = int(math.ceil(min(vmax, lim)))
    zmin[k] = zm


@njit(**JIT)
def hit(typ, s0, s2, ox, oy, oz, dx, dy, dz, s1=0.0):
    """Nearest ray parameter t > NEAR of the canonical local shape, inf if none."""
    if typ == 0:
        # the ray enters a box through one of the (at most 3) faces turned to the camera
        if ox > s0 or ox < -s0:
            f = s0 if ox > 0 else -s0
            t = (f - ox) / dx
            if t > 0 and abs(oy + t * dy) <= s1 and abs(oz + t * dz) <= s2:
                return t if t > NEAR else np.inf
        if oy > s1 or oy < -s1:
            f = s1 if oy > 0 else -s1
            t = (f - oy) / dy
            if t > 0 and abs(ox + t * dx) <= s0 and abs(oz + t * dz) <= s2:
                return t if t > NEAR else np.inf
        if oz > s2 or oz < -s2:
            f = s2 if oz > 0 else -s2
            t = (f - oz) / dz
            if t > 0 and abs(ox + t * dx) <= s0 and abs(oy + t * dy) <= s1:
                return t if t > NEAR else np.inf
        return np.inf
    if typ == 1:
        a = dx * dx + dy * dy + dz * dz
        b = ox * dx + oy * dy + oz * dz
        c = ox * ox + oy * oy + oz * oz - 1.0
        disc = b * b - a * c
        if disc < 0.0:
            return np.inf
        t = (-b - math.sqrt(disc)) / a
        return t if t > NEAR else np.inf
    best = np.inf
    a = dx * dx + dy * dy
    r2 = s0 * s0
    if a > 1e-14:
        b = ox * dx + oy * dy
        c = ox * ox + oy * oy - r2
        disc = b * b - a * c
        if disc < 0.0:
            return np.inf  # misses the infinite cylinder, so caps and end spheres too
        t = (-b - math.sqrt(disc)) / a
        if t > NEAR and abs(oz + t * dz) <= s2:
            return t
    if typ == 2:
        if abs(dz) > 1e-12:
            for zc in (-s2, s2):
                t = (zc - oz) / dz
                if NEAR < t < best:
                    x = ox + t * dx
                    y = oy + t * dy
                    if x * x + y * y <= r2:
                        best = t
        return best
    aa = a + dz * dz
    for zc in (-s2, s2):
        qz = oz - zc
        b = ox * dx + oy * dy + qz * dz
        c = ox * ox + oy * oy + qz * qz - r2
        disc = b * b - aa * c
        if disc >= 0.0:
            t = (-b - math.sqrt(disc)) / aa
            if NEAR < t < best:
                best = t
    return best


@njit(**JIT)
def raycast(order, pf, ol, mm, bb, zmin, r_wc, o, fx, fy, cx, cy, xns, zbuf, ibuf, tmax,
            tdirty, ntests):
    """Z-buffered render of primitives in `order` (front to back) into zbuf/ibuf.

    Boxes are scan-converted face by face (raster_box); curved primitives are ray cast
    over their pixel bbox. ntests[type] counts pixel visits (a cost diagnostic).
    """
    h, w = zbuf.shape
    stamp = np.full(tmax.shape, -1, np.int64)
    verdict = np.zeros(tmax.shape, np.bool_)
    poly = np.empty((8, 5))
    for oi in range(order.shape[0]):
        k = order[oi]
        u0, u1 = max(bb[k, 0], 0), min(bb[k, 1], w - 1)
        v0, v1 = max(bb[k, 2], 0), min(bb[k, 3], h - 1)
        if u0 > u1 or v0 > v1:
            continue
        zk = zmin[k]
        typ = int(pf[k, 0])
        if typ == 0:
            raster_box(k, pf, ol, r_wc, o, fx, fy, cx, cy, xns, zk, zbuf, ibuf, tmax, tdirty,
                       stamp, verdict, poly)
            continue
        s0, s1, s2 = pf[k, 13], pf[k, 14], pf[k, 15]
        ox, oy, oz = ol[k, 0], ol[k, 1], ol[k, 2]
        m = mm[k]
        for ty in range(v0 // TILE, v1 // TILE + 1):
            for tx in range(u0 // TILE, u1 // TILE + 1):
                if not _tile_open(ty, tx, k, zk, zbuf, tmax, tdirty, stamp, verdict):
                    continue
                wrote = False
                ntests[typ] += (min(v1, ty * TILE + TILE - 1) + 1 - max(v0, ty * TILE)) * (
                    min(u1, tx * TILE + TILE - 1) + 1 - max(u0, tx * TILE))
                for v in range(max(v0, ty * TILE), min(v1, ty * TILE + TILE - 1) + 1):
                    yn = (v - cy) / fy
                    bx = m[0, 1] * yn + m[0, 2]
                    by = m[1, 1] * yn + m[1, 2]
                    bz = m[2, 1] * yn + m[2, 2]
                    inside = False
                    for u in range(max(u0, tx * TILE), min(u1, tx * TILE + TILE - 1) + 1):
                        xn = xns[u]
                        t = hit(typ, s0, s2, ox, oy, oz, bx + m[0, 0] * xn, by + m[1, 0] * xn,
                                bz + m[2, 0] * xn, s1)
                        if t == np.inf:
                            if inside:
                                break  # convex shape: one covered interval per row
                            continue
                        inside = True
                        if t < zbuf[v, u]:
                            zbuf[v, u] = t
                            ibuf[v, u] = k
                            wrote = True
                if wrote:
                    tdirty[ty, tx] = True


@njit(**JIT)
def coverage(ids, pf, ol, mm, bb, fx, fy, cx, cy, cu0, cu1, cv0, cv1, max_px):
    """Pixels the primitives `ids` cover together on the canvas [cu0..cu1]x[cv0..cv1].

    No occluders and no image border: this is the denominator of visible_fraction. Large
    (very close) people are sampled on a stride-s grid and the count scaled by s^2.
    """
    u0, u1, v0, v1 = cu1 + 1, cu0 - 1, cv1 + 1, cv0 - 1
    for k in ids:
        u0, u1 = min(u0, max(bb[k, 0], cu0)), max(u1, min(bb[k, 1], cu1))
        v0, v1 = min(v0, max(bb[k, 2], cv0)), max(v1, min(bb[k, 3], cv1))
    if u0 > u1 or v0 > v1:
        return 0.0
    area = (u1 - u0 + 1) * (v1 - v0 + 1)
    st = max(1, int(math.ceil(math.sqrt(area / max_px))))
    mw, mh = (u1 - u0) // st + 1, (v1 - v0) // st + 1
    mask = np.zeros((mh, mw), np.uint8)
    cnt = 0
    for k in ids:
        typ = int(pf[k, 0])
        s0, s1, s2 = pf[k, 13], pf[k, 14], pf[k, 15]
        ox, oy, oz = ol[k, 0], ol[k, 1], ol[k, 2]
        m = mm[k]
        a0 = max(0, (max(bb[k, 0], u0) - u0 + st - 1) // st)
        a1 = min(mw - 1, (min(bb[k, 1], u1) - u0) // st)
        b0 = max(0, (max(bb[k, 2], v0) - v0 + st - 1) // st)
        b1 = min(mh - 1, (min(bb[k, 3], v1) - v0) // st)
        for j in range(b0, b1 + 1):
            yn = (v0 + j * st - cy) / fy
            bx = m[0, 1] * yn + m[0, 2]
            by = m[1, 1] * yn + m[1, 2]
            bz = m[2, 1] * yn + m[2, 2]
            for i in range(a0, a1 + 1):
                if mask[j, i]:
                    continue
                xn = (u0 + i * st - cx) / fx
                t = hit(typ, s0, s2, ox, oy, oz, bx + m[0, 0] * xn, by + m[1, 0] * xn,
                        bz + m[2, 0] * xn, s1)
                if t < np.inf:
                    mask[j, i] = 1
                    cnt += 1
    return float(cnt * st * st)


@njit(**JIT)
def label_stats(ibuf, zbuf, plabel, n_people, fx, fy, cx, cy, labels, stats):
    """Label image from the winning primitive, and per person: count, point sums, bbox.

    stats[p] = [count, sum x, sum y, sum z, umin, umax, vmin, vmax] (camera optical frame).
    """
    h, w = ibuf.shape
    for p in range(n_people):
        stats[p, 0:4] = 0.0
        stats[p, 4] = 1e9
        stats[p, 5] = -1.0
        stats[p, 6] = 1e9
        stats[p, 7] = -1.0
    for v in range(h):
        for u in range(w):
            k = ibuf[v, u]
            lab = -1 if k < 0 else plabel[k]
            labels[v, u] = lab
            if lab >= 0:
                z = zbuf[v, u]
                stats[lab, 0] += 1.0
                stats[lab, 1] += (u - cx) / fx * z
                stats[lab, 2] += (v - cy) / fy * z
                stats[lab, 3] += z
                stats[lab, 4] = min(stats[lab, 4], u)
                stats[lab, 5] = max(stats[lab, 5], u)
                stats[lab, 6] = min(stats[lab, 6], v)
                stats[lab, 7] = max(stats[lab, 7], v)


@njit(**JIT)
def _tile_open(ty, tx, k, zk, zbuf, tmax, tdirty, stamp, verdict):
    """Is tile (ty, tx) possibly visible for primitive k (nearest depth zk)? Cached per k."""
    if stamp[ty, tx] == k:
        return verdict[ty, tx]
    if tdirty[ty, tx]:
        h, w = zbuf.shape
        tm = 0.0
        for v in range(ty * TILE, min(ty * TILE + TILE, h)):
            for u in range(tx * TILE, min(tx * TILE + TILE, w)):
                tm = max(tm, zbuf[v, u])
        tmax[ty, tx] = tm
        tdirty[ty, tx] = False
    ok = tmax[ty, tx] >= zk
    stamp[ty, tx] = k
    verdict[ty, tx] = ok
    return ok


@njit(**JIT)
def raster_box(k, pf, ol, r_wc, o, fx, fy, cx, cy, xns, zk, zbuf, ibuf, tmax, tdirty, stamp,
               verdict, poly):
    """Scan-convert the camera-facing faces of box k: depth from the face plane.

    On a plane 1/z is affine in the normalised image coordinates, so a pixel costs one
    multiply-add and a division instead of a ray-box test, and rows are filled exactly
    over the face's span (no tests outside the silhouette).
    """
    h, w = zbuf.shape
    s = (pf[k, 13], pf[k, 14], pf[k, 15])
    c = (pf[k, 1], pf[k, 2], pf[k, 3])
    for ax in range(3):
        for sg in (-1.0, 1.0):
            if sg * ol[k, ax] <= s[ax]:
                continue  # face turned away (or camera inside its slab)
            a1, a2 = (ax + 1) % 3, (ax + 2) % 3
            # face corners, camera frame
            for q in range(4):
                l1 = s[a1] if (q == 1 or q == 2) else -s[a1]
                l2 = s[a2] if q >= 2 else -s[a2]
                lx = sg * s[ax] if ax == 0 else (l1 if a1 == 0 else l2)
                ly = sg * s[ax] if ax == 1 else (l1 if a1 == 1 else l2)
                lz = sg * s[ax] if ax == 2 else (l1 if a1 == 2 else l2)
                wx = c[0] + pf[k, 4] * lx + pf[k, 7] * ly + pf[k, 10] * lz - o[0]
                wy = c[1] + pf[k, 5] * lx + pf[k, 8] * ly + pf[k, 11] * lz - o[1]
                wz = c[2] + pf[k, 6] * lx + pf[k, 9] * ly + pf[k, 12] * lz - o[2]
                for j in range(3):
                    poly[q, j] = r_wc[0, j] * wx + r_wc[1, j] * wy + r_wc[2, j] * wz
            # face normal (camera frame) and plane offset: n . p = dd
            n0 = sg * (r_wc[0, 0] * pf[k, 4 + 3 * ax] + r_wc[1, 0] * pf[k, 5 + 3 * ax]
                       + r_wc[2, 0] * pf[k, 6 + 3 * ax])
            n1 = sg * (r_wc[0, 1] * pf[k, 4 + 3 * ax] + r_wc[1, 1] * pf[k, 5 + 3 * ax]
                       + r_wc[2, 1] * pf[k, 6 + 3 * ax])
            n2 = sg * (r_wc[0, 2] * pf[k, 4 + 3 * ax] + r_wc[1, 2] * pf[k, 5 + 3 * ax]
                       + r_wc[2, 2] * pf[k, 6 + 3 * ax])
            dd = n0 * poly[0, 0] + n1 * poly[0, 1] + n2 * poly[0, 2]
            npt = _clip_project(poly, fx, fy, cx, cy)
            if npt < 3:
                continue
            _fill(k, poly, npt, n0, n1, n2, dd, fy, cy, xns, zk, zbuf, ibuf, tmax, tdirty,
                  stamp, verdict, h, w)


@njit(**JIT)
def _clip_project(poly, fx, fy, cx, cy):
    """Clip the 4-gon in poly[0:4] at z = NEAR, project; result (u, v) in poly[:, 3:5]."""
    n = 0
    for i in range(4):
        j = (i + 1) % 4
        zi, zj = poly[i, 2], poly[j, 2]
        if zi >= NEAR:
            poly[n, 3] = fx * poly[i, 0] / zi + cx
            poly[n, 4] = fy * poly[i, 1] / zi + cy
            n += 1
        if (zi >= NEAR) != (zj >= NEAR):
            a = (NEAR - zi) / (zj - zi)
            x = poly[i, 0] + a * (poly[j, 0] - poly[i, 0])
            y = poly[i, 1] + a * (poly[j, 1] - poly[i, 1])
            poly[n, 3] = fx * x / NEAR + cx
            poly[n, 4] = fy * y / NEAR + cy
            n += 1
    return n


@njit(**JIT)
def _fill(k, poly, npt, n0, n1, n2, dd, fy, cy, xns, zk, zbuf, ibuf, tmax, tdirty, stamp,
          verdict, h, w):
    vmin, vmax = 1e18, -1e18
    for i in range(npt):
        vmin = min(vmin, poly[i, 4])
        vmax = max(vmax, poly[i, 4])
    v0 = max(0, int(math.ceil(vmin - 1e-6)))
    v1 = min(h - 1, int(math.floor(vmax + 1e-6)))
    for v in range(v0, v1 + 1):
        xl, xr = 1e18, -1e18
        for i in range(npt):
            j = (i + 1) % npt
            va, vb = poly[i, 4], poly[j, 4]
            ua, ub = poly[i, 3], poly[j, 3]
            if (va <= v <= vb) or (vb <= v <= va):
                if vb != va:
                    x = ua + (v - va) * (ub - ua) / (vb - va)
                    xl = min(xl, x)
                    xr = max(xr, x)
                else:
                    xl = min(xl, min(ua, ub))
                    xr = max(xr, max(ua, ub))
        u0 = max(0, int(math.ceil(xl - 1e-4)))
        u1 = min(w - 1, int(math.floor(xr + 1e-4)))
        if u0 > u1:
            continue
        yn = (v - cy) / fy
        den_row = n1 * yn + n2
        ty = v // TILE
        u = u0
        while u <= u1:
            tx = u // TILE
            ue = min(u1, tx * TILE + TILE - 1)
            if _tile_open(ty, tx, k, zk, zbuf, tmax, tdirty, stamp, verdict):
                wrote = False
                for uu in range(u, ue + 1):
                    den = den_row + n0 * xns[uu]
                    if den < 0.0:
                        z = dd / den
                        if NEAR < z < zbuf[v, uu]:
                            zbuf[v, uu] = z
                            ibuf[v, uu] = k
                            wrote = True
                if wrote:
                    tdirty[ty, tx] = True
            u = ue + 1
