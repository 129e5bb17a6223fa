"""Numba shading of the visible surface: normals, procedural textures, Lambertian lighting.

Lighting model (cheap on purpose, no shadow rays): each point light only lights points in
its own room (walls are opaque); all lights add a smooth indirect term per room
(room_indirect, computed on the CPU per frame from the light list) so that a room next to
a bright one is not pitch black. People darken the floor around their feet with a soft
contact shadow, which matters visually: without it bodies look pasted onto the floor.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .materials import M_COL, M_COL2, M_EMIT, M_KS, M_LIGHT, M_SCALE, M_SHINE, M_TEX

# fast-math without the no-inf/no-nan assumptions: the code relies on inf for "no hit"
FAST = {"contract", "arcp", "afn", "reassoc", "nsz"}
JIT = {"cache": True, "error_model": "numpy", "fastmath": FAST}
BOOK_COLOURS = np.array([[0.05, 0.05, 0.35], [0.3, 0.1, 0.05], [0.05, 0.25, 0.08],
                         [0.5, 0.45, 0.35], [0.08, 0.3, 0.5], [0.3, 0.05, 0.2],
                         [0.6, 0.6, 0.6], [0.02, 0.02, 0.02]])


@njit(**JIT)
def _hash3(ix, iy, iz):
    h = (ix * 73856093) ^ (iy * 19349663) ^ (iz * 83492791)
    h = ((h ^ (h >> 13)) * 1274126177) & 0xFFFFFFFF
    h = h ^ (h >> 16)
    return (h & 0xFFFF) / 65536.0


# value noise lattice, periodic over 32 cells: a table lookup is ~3x cheaper than hashing
NOISE = np.random.default_rng(77).random((32, 32, 32)).astype(np.float32)


@njit(**JIT)
def _noise3(x, y, z):
    """Value noise in [0, 1], trilinear with smoothstep, period 32."""
    fx, fy, fz = math.floor(x), math.floor(y), math.floor(z)
    ix, iy, iz = int(fx) & 31, int(fy) & 31, int(fz) & 31
    jx, jy, jz = (ix + 1) & 31, (iy + 1) & 31, (iz + 1) & 31
    ax, ay, az = x - fx, y - fy, z - fz
    ax = ax * ax * (3 - 2 * ax)
    ay = ay * ay * (3 - 2 * ay)
    az = az * az * (3 - 2 * az)
    n = NOISE
    c00 = n[ix, iy, iz] + ax * (n[jx, iy, iz] - n[ix, iy, iz])
    c10 = n[ix, jy, iz] + ax * (n[jx, jy, iz] - n[ix, jy, iz])
    c01 = n[ix, iy, jz] + ax * (n[jx, iy, jz] - n[ix, iy, jz])
    c11 = n[ix, jy, jz] + ax * (n[jx, jy, jz] - n[ix, jy, jz])
    c0 = c00 + ay * (c10 - c00)
    c1 = c01 + ay * (c11 - c01)
    return c0 + az * (c1 - c0)


@njit(**JIT)
def texture_mix(tex, s, lx, ly, lz, wx, wy):
    """Mix factor 0 (colour 1) .. 1 (colour 2) of the procedural texture `tex`."""
    if tex == 0:
        return 0.0
    if tex == 1:  # horizontal stripes in the part's local frame
        return 1.0 if (math.floor(lz / s) % 2) == 1 else 0.0
    if tex == 2:
        return float((math.floor(lx / s) + math.floor(ly / s) + math.floor(lz / s)) % 2)
    if tex == 3:
        return 0.5 * _noise3(lx / s, ly / s, lz / s)
    if tex == 4:  # wood grain: warped sinusoidal rings
        g = (ly + 0.7 * lz) / s + 3.0 * _noise3(lx * 2.0, ly * 6.0, lz * 6.0)
        return 0.5 + 0.5 * math.sin(6.2832 * g)
    if tex == 5:  # fabric: fine weave noise (it aliases into sensor-like grain at distance)
        return 0.5 * _noise3(lx / s, ly / s, lz / s)
    if tex == 6:  # floor tiles with grout in world xy
        gx, gy = wx / s - math.floor(wx / s), wy / s - math.floor(wy / s)
        if gx < 0.025 or gy < 0.025:
            return 1.0
        return 0.25 * _hash3(int(math.floor(wx / s)), int(math.floor(wy / s)), 7)
    if tex == 7:  # parquet planks along x, staggered rows, grain along the plank
        row = math.floor(wy / s)
        off = _hash3(int(row), 3, 1) * 1.3
        pk = math.floor((wx + off) / 1.1)
        fr = (wx + off) / 1.1 - pk
        gy = wy / s - row
        if fr < 0.006 or gy < 0.03:
            return 1.0
        base = _hash3(int(row), int(pk), 5)
        return 0.55 * base + 0.3 * _noise3(wx * 3.0, wy * 60.0, 0.0)
    if tex == 9:  # leaves: blotchy, high contrast
        n = _noise3(lx / s, ly / s, lz / s)
        return min(1.0, max(0.0, (n - 0.3) * 2.0))
    return 0.0


@njit(**JIT)
def _normal_local(typ, s0, s1, s2, px, py, pz):
    if typ == 0:
        ax, ay, az = abs(px) / s0, abs(py) / s1, abs(pz) / s2
        if ax >= ay and ax >= az:
            return (1.0 if px > 0 else -1.0), 0.0, 0.0
        if ay >= az:
            return 0.0, (1.0 if py > 0 else -1.0), 0.0
        return 0.0, 0.0, (1.0 if pz > 0 else -1.0)
    if typ == 1:  # px.. are unit-sphere coordinates
        return px / s0, py / s1, pz / s2
    if typ == 2:
        if abs(pz) >= s2 - 1e-5:
            return 0.0, 0.0, (1.0 if pz > 0 else -1.0)
        return px / s0, py / s0, 0.0
    zc = min(max(pz, -s2), s2)
    return px / s0, py / s0, (pz - zc) / s0


@njit(**JIT)
def _irradiance(wx, wy, wz, wnx, wny, wnz, vx, vy, vz, ks, shine, room_grid, inv_res,
                lights, light_room, room_indirect, feet):
    """Diffuse irradiance and specular term at a world point with unit normal n."""
    ix = int((wx + 0.06 * wnx) * inv_res)  # room looked up slightly off the surface
    iy = int((wy + 0.06 * wny) * inv_res)
    room = -1
    if 0 <= ix < room_grid.shape[0] and 0 <= iy < room_grid.shape[1]:
        room = room_grid[ix, iy]
    e = room_indirect[room] if room >= 0 else room_indirect[-1]
    spec = 0.0
    for j in range(lights.shape[0]):
        if light_room[j] != room:
            continue
        lx, ly, lz = lights[j, 0] - wx, lights[j, 1] - wy, lights[j, 2] - wz
        ndl = wnx * lx + wny * ly + wnz * lz
        if ndl > 0.0:
            d2 = lx * lx + ly * ly + lz * lz
            d = math.sqrt(d2)
            e += lights[j, 3] * ndl / (d * (d2 + 0.3))
            if ks > 0.0:
                hx, hy, hz = lx / d + vx, ly / d + vy, lz / d + vz
                hn = math.sqrt(hx * hx + hy * hy + hz * hz) + 1e-12
                ndh = max(0.0, (wnx * hx + wny * hy + wnz * hz) / hn)
                spec += ks * lights[j, 3] * ndh ** shine / (d2 + 0.3)
    if wz < 0.03 and wnz > 0.9:
        for q in range(feet.shape[0]):
            fx_, fy_ = wx - feet[q, 0], wy - feet[q, 1]
            r2 = fx_ * fx_ + fy_ * fy_
            if r2 < 0.36:
                e *= 1.0 - 0.45 * math.exp(-r2 / (2 * 0.16 * 0.16))
    return e, spec


@njit(**JIT)
def shade(ibuf, zbuf, pf, pi, ol, mm, r_wc, o, xns, yns, inv_len, mats, mat_gain,
          room_grid, grid_res, lights, light_room, room_indirect, feet,
          radiance, cos_inc, matbuf):
    """Linear radiance (BGR), |cos| of the viewing angle and material id per pixel.

    xns/yns: normalised image coordinates of the columns/rows; inv_len: 1/|(xn, yn, 1)|.
    Irradiance (lights, room, contact shadow) and the viewing cosine are smooth within a
    primitive, so they are computed once per 2x2 block and reused by the block's pixels
    that hit the same primitive; albedo/texture is evaluated at every pixel.
    """
    h, w = ibuf.shape
    inv_res = 1.0 / grid_res
    e_row = np.zeros(w)  # previous row's irradiance, specular and cosine per column
    s_row = np.zeros(w)
    c_row = np.zeros(w)
    for v in range(h):
        yn = yns[v]
        e_l = s_l = c_l = 0.0
        for u in range(w):
            k = ibuf[v, u]
            if k < 0:
                radiance[v, u, 0] = 0.0
                radiance[v, u, 1] = 0.0
                radiance[v, u, 2] = 0.0
                cos_inc[v, u] = 0.0
                matbuf[v, u] = -1
                continue
            t = zbuf[v, u]
            xn = xns[u]
            # no array views in the pixel loop: each costs refcount traffic
            dlx = mm[k, 0, 0] * xn + mm[k, 0, 1] * yn + mm[k, 0, 2]
            dly = mm[k, 1, 0] * xn + mm[k, 1, 1] * yn + mm[k, 1, 2]
            dlz = mm[k, 2, 0] * xn + mm[k, 2, 1] * yn + mm[k, 2, 2]
            px, py, pz = ol[k, 0] + t * dlx, ol[k, 1] + t * dly, ol[k, 2] + t * dlz
            typ = int(pf[k, 0])
            s0, s1, s2 = pf[k, 13], pf[k, 14], pf[k, 15]
            rdx = r_wc[0, 0] * xn + r_wc[0, 1] * yn + r_wc[0, 2]
            rdy = r_wc[1, 0] * xn + r_wc[1, 1] * yn + r_wc[1, 2]
            rdz = r_wc[2, 0] * xn + r_wc[2, 1] * yn + r_wc[2, 2]
            wx, wy, wz = o[0] + t * rdx, o[1] + t * rdy, o[2] + t * rdz
            mi = pi[k, 0]
            matbuf[v, u] = mi
            if (u & 1) and ibuf[v, u - 1] == k:
                e, spec, cs = e_l, s_l, c_l
            elif (v & 1) and ibuf[v - 1, u] == k:
                e, spec, cs = e_row[u], s_row[u], c_row[u]
            else:
                nx, ny, nz = _normal_local(typ, s0, s1, s2, px, py, pz)
                # normal to world: n_w = R^T n_l
                wnx = pf[k, 4] * nx + pf[k, 7] * ny + pf[k, 10] * nz
                wny = pf[k, 5] * nx + pf[k, 8] * ny + pf[k, 11] * nz
                wnz = pf[k, 6] * nx + pf[k, 9] * ny + pf[k, 12] * nz
                if typ == 1:  # only ellipsoid normals are not unit length already
                    inn = 1.0 / (math.sqrt(wnx * wnx + wny * wny + wnz * wnz) + 1e-12)
                    wnx, wny, wnz = wnx * inn, wny * inn, wnz * inn
                il = inv_len[v, u]
                vx, vy, vz = -rdx * il, -rdy * il, -rdz * il
                cs = abs(wnx * vx + wny * vy + wnz * vz)
                e, spec = _irradiance(wx, wy, wz, wnx, wny, wnz, vx, vy, vz, mats[mi, M_KS],
                                      mats[mi, M_SHINE], room_grid, inv_res, lights,
                                      light_room, room_indirect, feet)
            e_l, s_l, c_l = e, spec, cs
            e_row[u], s_row[u], c_row[u] = e, spec, cs
            cos_inc[v, u] = cs
            if typ == 1:  # back to metric local coordinates for the textures
                px, py, pz = px * s0, py * s1, pz * s2
            tex = int(mats[mi, M_TEX])
            if tex == 8:
                bi = int(_hash3(int(math.floor((px + py) / mats[mi, M_SCALE])), int(pz * 3.3), 2)
                         * 8)
                a0, a1, a2 = BOOK_COLOURS[bi, 0], BOOK_COLOURS[bi, 1], BOOK_COLOURS[bi, 2]
            else:
                f = texture_mix(tex, mats[mi, M_SCALE], px, py, pz, wx, wy)
                a0 = (1 - f) * mats[mi, M_COL] + f * mats[mi, M_COL2]
                a1 = (1 - f) * mats[mi, M_COL + 1] + f * mats[mi, M_COL2 + 1]
                a2 = (1 - f) * mats[mi, M_COL + 2] + f * mats[mi, M_COL2 + 2]
            em = mats[mi, M_EMIT]
            if em > 0.0:
                li = int(mats[mi, M_LIGHT])
                g = mat_gain[li] if li >= 0 else (mat_gain[-1] if li == -2 else 1.0)
                em *= g
                e *= 0.3
            radiance[v, u, 0] = a0 * e + spec + em * mats[mi, M_COL]
            radiance[v, u, 1] = a1 * e + spec + em * mats[mi, M_COL + 1]
            radiance[v, u, 2] = a2 * e + spec + em * mats[mi, M_COL + 2]
