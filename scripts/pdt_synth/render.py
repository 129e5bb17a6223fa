"""Frame renderer: ray-cast RGB-D frames of the flat with people, plus per-person views.

Pipeline per frame (each stage timed in RenderedFrame.timings_ms):
1. raycast: static flat + posed bodies -> true depth (along the optical axis) and the
   winning primitive per pixel (raycast.py), labels and per-person statistics;
2. coverage: every person rendered alone, without occluders, on an extended canvas three
   times the image in each direction (u in [-W, 2W), v in [-H, 2H)), i.e. practically an
   unbounded image plane. visible_fraction = visible labelled pixels / that count, so both
   occluders and image-border crops count as hidden;
3. shading: normals, textures, lights (shading.py);
4. kinect depth and rgb: sensor models (kinect.py).

PersonView conventions: bbox (x, y, w, h) of the visible pixels; centroid_camera is the
mean of the visible pixels' 3D points (camera optical frame, from depth_true), so it is
the centre of what the camera sees (biased towards the camera by the body's half depth,
like a real depth-based detector's measurement); in_view = at least one visible pixel.
"""

from __future__ import annotations

import math
import time

import numpy as np

from . import raycast as rc
from .body import N_PERSON_MATS, body_primitives, person_materials
from .kinect import KinectDepthModel, NoiseBank, RgbSensorModel
from .lighting import room_indirect
from .materials import M_COL, M_IRDROP, NM
from .primitives import PrimList
from .shading import shade
from .types import CameraMount, Intrinsics, LightState, PersonView, RenderedFrame

# optical frame axes expressed in camera_link (x fwd, y left, z up)
R_LINK_OPT = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
COVERAGE_MAX_PX = 60_000
DEFAULT_INTRINSICS = Intrinsics()
DEFAULT_MOUNT = CameraMount()  # above this a person's alone-render is sampled on a grid


def camera_pose_world(robot_pose_world, mount: CameraMount = DEFAULT_MOUNT) -> np.ndarray:
    """T_world_cameraoptical (4x4) for robot pose (x, y, yaw) and the camera mount."""
    x, y, yaw = robot_pose_world
    c, s = math.cos(yaw), math.sin(yaw)
    t_wb = np.array([[c, -s, 0, x], [s, c, 0, y], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    a = math.radians(mount.tilt_deg)
    ca, sa = math.cos(a), math.sin(a)
    t_bl = np.eye(4)
    t_bl[:3, :3] = np.array([[ca, 0, sa], [0, 1, 0], [-sa, 0, ca]])  # pitch down
    t_bl[:3, 3] = (mount.x, mount.y, mount.z)
    t_lo = np.eye(4)
    t_lo[:3, :3] = R_LINK_OPT
    return t_wb @ t_bl @ t_lo


class FrameRenderer:
    """Renders RenderedFrames of one World; holds the static geometry and noise banks."""

    def __init__(self, world, intrinsics: Intrinsics = DEFAULT_INTRINSICS,
                 mount: CameraMount = DEFAULT_MOUNT, noise_seed: int = 1234) -> None:
        self.world = world
        self.K = intrinsics
        self.mount = mount
        h, w = intrinsics.height, intrinsics.width
        bank = NoiseBank(h, w, noise_seed)
        self.depth_model = KinectDepthModel(intrinsics.fx, h, w, bank=bank)
        self.rgb_model = RgbSensorModel(h, w, bank=bank)
        self.static_f = world.prims_f
        self.static_i = world.prims_i
        self.static_mats = world.materials.packed()
        nt = ((h + rc.TILE - 1) // rc.TILE, (w + rc.TILE - 1) // rc.TILE)
        self._tile_shape = nt
        self.light_rooms_cache: dict = {}
        self._body_cache: dict = {}
        self.xns = (np.arange(w) - intrinsics.cx) / intrinsics.fx
        self.yns = (np.arange(h) - intrinsics.cy) / intrinsics.fy
        self.inv_len = 1.0 / np.sqrt(self.xns[None, :] ** 2 + self.yns[:, None] ** 2 + 1.0)

    # -- geometry -------------------------------------------------------------------------
    def _scene(self, people):
        """Packed primitives and materials of the flat plus the posed people.

        Posing is Python (~0.5 ms a person), so bodies whose state did not change since
        the previous frame (seated, standing people) are reused from a one-frame cache.
        """
        pl = PrimList()
        mats = [self.static_mats]
        m0 = self.static_mats.shape[0]
        cache = {}
        for k, p in enumerate(people):
            key = (k, p.body, p.x, p.y, p.heading, p.speed, p.gait_phase, p.posture)
            hit = self._body_cache.get(key)
            if hit is None:
                hit = (body_primitives(p, k, m0 + k * N_PERSON_MATS),
                       np.stack([m.row() for m in person_materials(p.body)]))
            cache[key] = hit
            pl.extend(hit[0])
            mats.append(hit[1])
        self._body_cache = cache
        pf_p, pi_p = pl.arrays()
        pf = np.ascontiguousarray(np.concatenate([self.static_f, pf_p]))
        pi = np.ascontiguousarray(np.concatenate([self.static_i, pi_p]))
        return pf, pi, np.concatenate(mats).reshape(-1, NM)

    def _cast(self, pf, t_wc):
        K = self.K
        n = pf.shape[0]
        r_wc = np.ascontiguousarray(t_wc[:3, :3])
        o = np.ascontiguousarray(t_wc[:3, 3])
        ol, mm = np.empty((n, 3)), np.empty((n, 3, 3))
        bb, zmin = np.empty((n, 4), np.int64), np.empty(n)
        rc.prepare(pf, r_wc, o, K.fx, K.fy, K.cx, K.cy, ol, mm, bb, zmin)
        order = np.argsort(zmin, kind="stable").astype(np.int64)
        order = order[np.isfinite(zmin[order])]
        zbuf = np.full((K.height, K.width), np.inf)
        ibuf = np.full((K.height, K.width), -1, np.int32)
        tmax = np.full(self._tile_shape, np.inf)
        tdirty = np.zeros(self._tile_shape, np.bool_)
        self.ntests = np.zeros(4, np.int64)
        rc.raycast(order, pf, ol, mm, bb, zmin, r_wc, o, K.fx, K.fy, K.cx, K.cy, self.xns, zbuf,
                   ibuf, tmax, tdirty, self.ntests)
        return zbuf, ibuf, ol, mm, bb, r_wc, o

    def _views(self, pf, pi, ol, mm, bb, zbuf, ibuf, n_people):
        K = self.K
        labels = np.empty(ibuf.shape, np.int16)
        stats = np.zeros((max(n_people, 1), 8))
        plabel = np.ascontiguousarray(pi[:, 1])
        rc.label_stats(ibuf, zbuf, plabel, n_people, K.fx, K.fy, K.cx, K.cy, labels, stats)
        views = []
        for k in range(n_people):
            ids = np.nonzero(plabel == k)[0].astype(np.int64)
            full = rc.coverage(ids, pf, ol, mm, bb, K.fx, K.fy, K.cx, K.cy, -K.width,
                               2 * K.width - 1, -K.height, 2 * K.height - 1, COVERAGE_MAX_PX)
            views.append(_person_view(stats[k], full))
        return labels, views

    # -- shading --------------------------------------------------------------------------
    def _light_arrays(self, light: LightState):
        w = self.world
        lights = np.asarray(light.lights, float).reshape(-1, 4)
        key = tuple(map(tuple, lights[:, :3]))
        rooms = self.light_rooms_cache.get(key)
        if rooms is None:
            rooms = np.array([w.room_at(x, y) for x, y, _ in key], np.int64)
            self.light_rooms_cache[key] = rooms
        ind = room_indirect(w, light.lights, light.ambient)
        # emissive materials follow "their" light (lamp shades), -2 / last = daylight
        nw = len(w.lights)
        gain = np.ones(nw + 1)
        if lights.shape[0] == nw:
            base = np.array([s.intensity for s in w.lights])
            gain[:nw] = lights[:, 3] / base
            win = [i for i, s in enumerate(w.lights) if s.kind == "window"]
            gain[nw] = float(np.mean(gain[win])) if win else 1.0
        return lights, rooms, ind, gain

    def render(self, robot_pose_world, people: list, light: LightState,
               rng: np.random.Generator) -> RenderedFrame:
        """Render one frame as seen from the robot at (x, y, yaw)."""
        K = self.K
        clock = _StageClock()
        pf, pi, mats = self._scene(people)
        t_wc = camera_pose_world(robot_pose_world, self.mount)
        zbuf, ibuf, ol, mm, bb, r_wc, o = self._cast(pf, t_wc)
        clock.lap("raycast")
        labels, views = self._views(pf, pi, ol, mm, bb, zbuf, ibuf, len(people))
        clock.lap("coverage")
        lights, lrooms, ind, gain = self._light_arrays(light)
        feet = np.array([[p.x, p.y] for p in people], float).reshape(-1, 2)
        rad = np.empty((K.height, K.width, 3), np.float32)
        cos_inc = np.empty((K.height, K.width), np.float32)
        matbuf = np.empty((K.height, K.width), np.int16)
        w = self.world
        shade(ibuf, zbuf, pf, pi, ol, mm, r_wc, o, self.xns, self.yns, self.inv_len, mats, gain,
              w.room_grid, w.grid_res, lights, lrooms, ind, feet, rad, cos_inc, matbuf)
        clock.lap("shading")
        depth_true = zbuf.astype(np.float32)
        albedo = mats[:, M_COL:M_COL + 3].mean(1)
        tab = self.depth_model.material_table(mats[:, M_IRDROP], albedo)
        depth_mm = self.depth_model(depth_true, cos_inc, matbuf, tab, rng,
                                    yaw=float(robot_pose_world[2]))
        clock.lap("kinect_depth")
        bgr = self.rgb_model(rad, light.exposure, rng)
        clock.lap("rgb")
        tm = clock.result()
        return RenderedFrame(bgr=bgr, depth_mm=depth_mm, depth_true=depth_true, labels=labels,
                             people=views, timings_ms=tm)


class _StageClock:
    """Wall and thread-CPU milliseconds per stage (CPU time stays meaningful when the
    machine is shared; wall time is what a single-core budget is about)."""

    def __init__(self) -> None:
        self.t0 = self.t = time.perf_counter()
        self.c0 = self.c = time.thread_time()
        self.ms: dict = {}

    def lap(self, name: str) -> None:
        t, c = time.perf_counter(), time.thread_time()
        self.ms[name] = (t - self.t) * 1e3
        self.ms["cpu_" + name] = (c - self.c) * 1e3
        self.t, self.c = t, c

    def result(self) -> dict:
        self.ms["total"] = (self.t - self.t0) * 1e3
        self.ms["cpu_total"] = (self.c - self.c0) * 1e3
        return self.ms


def _person_view(s: np.ndarray, full: float) -> PersonView:
    n = int(s[0])
    if n == 0:
        return PersonView(0.0, None, None, False, int(full), 0)
    bbox = (int(s[4]), int(s[6]), int(s[5] - s[4] + 1), int(s[7] - s[6] + 1))
    cen = (float(s[1] / n), float(s[2] / n), float(s[3] / n))
    frac = float(min(1.0, n / full)) if full > 0 else 0.0
    return PersonView(frac, bbox, cen, True, int(full), n)
