"""The synthetic home: a ~10 x 8 m flat built from boxes, cylinders and ellipsoids.

Layout (world frame, metres, floor z = 0, walls 2.5 m high, 0.1 m thick):

    y=8 +-----------------+------+----------------------+
        |  bedroom        |hall_b|  study               |
        |  bed, wardrobe  |      D  desk, shelf, lamp   |
    5.6 +------D----------+-open-+----------------------+
        D  hall_a (front door at west end)     coat stand|
    4.6 +--D--------------------+---D--------------------+
        |  living room          |  kitchen / dining      |
        |  couch, TV, shelf,    D  counter, fridge,      |
        |  wardrobe, lamp, plant|  table + 4 chairs      |
    y=0 +---win-------win-------+------win---------------+
       x=0                     x=6                      x=10

The south side (living room, kitchen) has the windows and is the bright side; the north
rooms are lit only by dim lamps (see lighting.py). Person-shaped distractors the paper
names are present: wardrobes, plants, a coat stand, floor lamps, chairs, a fridge.

Waypoints (World.waypoints, (x, y) in world, metres). Free standing spots unless noted:
    living_center          open floor east of the couch
    living_couch_front     between the coffee table and the couch
    living_behind_couch    behind the couch back (torso_only from the TV side)
    living_behind_couch_w  behind the west end of the couch (torso_only)
    living_east            near the living room east wall, by the kitchen door
    living_window          in front of the east living room window (bright, saturating)
    wall_living_north      touching the living room north wall (against_wall)
    wall_living_west       touching the living room west wall (against_wall)
    wardrobe_front         touching the living room wardrobe front (against_wall)
    wall_kitchen_east      touching the kitchen east wall (against_wall)
    bedroom_wardrobe_front touching the bedroom wardrobe front (against_wall)
    kitchen_table          at the west end of the dining table
    kitchen_behind_table   north of the dining table (torso_only from the south)
    kitchen_counter        in front of the kitchen counter
    kitchen_center         open kitchen floor between counter and table
    door_living_kitchen    in the living/kitchen doorway
    door_living_hall       in the living/hall_a doorway
    door_kitchen_hall      in the kitchen/hall_a doorway
    door_bedroom           in the hall_a/bedroom doorway
    door_study             in the hall_b/study doorway
    hall_a, hall_a_west, hall_a_east   along hallway A
    hall_b                 in hallway B
    bedroom, study         open floor in those rooms
    coat_stand_front       beside the coat stand in hall_a
Sit spots (NOT free: they are on the furniture; heading in World.seat_headings, the
direction the seated person faces; the (x, y) is under the pelvis):
    couch_seat_0..2        the three couch seats (facing the TV, -y)
    armchair_seat          the living room armchair (facing +x)
    dining_seat_0..3       the four dining chairs (facing the table)
World.wall_headings gives, for every against_wall spot, the heading pointing away from
the wall/wardrobe into the room (a person touching it with the back faces that way).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .materials import Material, MaterialTable
from .primitives import PrimList, world_aabb

WALL_H = 2.5
WALL_T = 0.1
DOOR_H = 2.05


@dataclass(frozen=True)
class LightSpec:
    """A point light of the flat at its nominal ('normal' profile) intensity."""

    name: str
    x: float
    y: float
    z: float
    intensity: float
    kind: str  # 'window' (daylight through a window) | 'lamp' | 'ceiling'
    room: int


@dataclass
class World:
    prims_f: np.ndarray  # (N, 16) float64 primitive rows, see primitives.py
    prims_i: np.ndarray  # (N, 3) int32 [material, label, part]
    materials: MaterialTable
    lights: list[LightSpec]
    rooms: dict[str, tuple]  # name -> (xmin, ymin, xmax, ymax) interior rectangle
    room_grid: np.ndarray  # (nx, ny) int32 room index per 0.1 m cell, -1 outside/wall
    grid_res: float
    waypoints: dict[str, tuple]
    seat_headings: dict[str, float]
    wall_headings: dict[str, float]
    footprints: np.ndarray  # (K, 4) obstacle rectangles [xmin, ymin, xmax, ymax]
    seed: int = 0
    bounds: tuple = (0.0, 0.0, 10.0, 8.0)
    room_names: list[str] = field(default_factory=list)

    def is_free(self, x: float, y: float, radius: float) -> bool:
        """True if a disc of `radius` at (x, y) is inside the flat and clear of obstacles."""
        xmin, ymin, xmax, ymax = self.bounds
        if not (xmin + radius <= x <= xmax - radius and ymin + radius <= y <= ymax - radius):
            return False
        fp = self.footprints
        dx = np.maximum(np.maximum(fp[:, 0] - x, x - fp[:, 2]), 0.0)
        dy = np.maximum(np.maximum(fp[:, 1] - y, y - fp[:, 3]), 0.0)
        return bool(np.all(dx * dx + dy * dy > radius * radius))

    def room_at(self, x: float, y: float) -> int:
        ix, iy = int(x / self.grid_res), int(y / self.grid_res)
        if 0 <= ix < self.room_grid.shape[0] and 0 <= iy < self.room_grid.shape[1]:
            return int(self.room_grid[ix, iy])
        return -1


ROOMS = {
    "living": (0.0, 0.0, 6.0, 4.6),
    "kitchen": (6.0, 0.0, 10.0, 4.6),
    "hall_a": (0.0, 4.6, 10.0, 5.6),
    "bedroom": (0.0, 5.6, 5.0, 8.0),
    "hall_b": (5.0, 5.6, 6.2, 8.0),
    "study": (6.2, 5.6, 10.0, 8.0),
}


def _materials(rng: np.random.Generator) -> MaterialTable:
    """The flat's materials; rng only jitters wall paint so seeds give varied flats."""
    mt = MaterialTable()

    def wall(b, g, r):
        """Painted wall: seed-jittered colour, faint large-scale unevenness."""
        j = rng.integers(-8, 9, 3)
        c = tuple(int(np.clip(v + d, 0, 255)) for v, d in zip((b, g, r), j, strict=True))
        return Material(c, tuple(0.85 * v for v in c), texture="noise", scale=0.25)

    mt.add("wall_living", wall(200, 215, 225))
    mt.add("wall_kitchen", wall(215, 228, 230))
    mt.add("wall_hall", wall(185, 200, 205))
    mt.add("wall_bedroom", wall(200, 190, 170))
    mt.add("wall_study", wall(180, 205, 190))
    mt.add("ceiling", Material((235, 238, 240)))
    mt.add("parquet", Material((70, 115, 160), (45, 80, 120), "parquet", 0.12))
    mt.add("tiles", Material((190, 195, 195), (120, 125, 125), "tiles", 0.4))
    mt.add("carpet", Material((95, 90, 110), (70, 65, 85), "fabric", 0.01))
    mt.add("wood_light", Material((120, 170, 205), (85, 130, 170), "wood", 0.05))
    mt.add("wood_dark", Material((40, 65, 95), (25, 45, 70), "wood", 0.04))
    mt.add("couch_fabric", Material((90, 80, 60), (70, 62, 48), "fabric", 0.006))
    mt.add("cushion", Material((120, 110, 85), (95, 85, 65), "fabric", 0.006))
    mt.add("tv_black", Material((18, 18, 20), ir_dropout=0.55, ks=0.6, shininess=60))
    # light_index -2: follows the daylight (mean of the window lights)
    mt.add("glass_window", Material((250, 245, 240), texture="plain", ir_dropout=1.0,
                                    emission=2.2, light_index=-2))
    mt.add("door_panel", Material((215, 222, 225), (190, 195, 200), "wood", 0.2))
    mt.add("counter_front", Material((225, 225, 220), texture="plain", ks=0.15))
    mt.add("countertop", Material((60, 60, 62), (40, 40, 42), "noise", 0.02, ks=0.3,
                                  ir_dropout=0.05))
    mt.add("fridge", Material((228, 230, 232), ks=0.35, ir_dropout=0.04))
    mt.add("metal", Material((150, 150, 150), ks=0.5, ir_dropout=0.15))
    mt.add("books", Material((60, 90, 150), (40, 40, 40), "books", 0.035))
    mt.add("pot", Material((60, 90, 170), (40, 60, 120), "noise", 0.05))
    mt.add("leaves", Material((40, 120, 45), (20, 60, 20), "leaves", 0.06))
    mt.add("shade_living", Material((200, 235, 245), emission=0.9, light_index=2))
    mt.add("shade_study", Material((190, 225, 240), emission=0.9, light_index=9))
    mt.add("lamp_living", Material((240, 245, 245), emission=1.5, light_index=3))
    mt.add("lamp_kitchen", Material((240, 245, 245), emission=1.5, light_index=6))
    mt.add("coat_a", Material((60, 45, 40), (40, 30, 28), "fabric", 0.008))
    mt.add("coat_b", Material((50, 90, 130), (35, 65, 95), "fabric", 0.008))
    mt.add("bedding", Material((205, 200, 185), (175, 170, 155), "checks", 0.15))
    mt.add("pillow", Material((235, 235, 232)))
    mt.add("rug", Material((70, 60, 140), (110, 150, 190), "checks", 0.25))
    mt.add("chair_seat", Material((45, 70, 110), (30, 50, 80), "wood", 0.03))
    mt.add("black_plastic", Material((30, 30, 32), ks=0.3, ir_dropout=0.3))
    return mt


class _Builder:
    """Holds the primitive list and material ids while the flat is assembled."""

    def __init__(self, mt: MaterialTable) -> None:
        self.p = PrimList()
        self.mt = mt

    def m(self, name: str) -> int:
        return self.mt.id(name)

    def wall(self, axis, c, a0, a1, mat, doors=(), windows=(), door_panels=()):
        """Axis-aligned wall on line (x = c if axis 'x' else y = c) from a0 to a1.

        doors: (s0, s1) openings up to DOOR_H; windows: (s0, s1, z0, z1) glazed gaps.
        door_panels: (s0, s1) closed doors drawn as slightly recessed panels.
        """
        cuts = sorted([(d[0], d[1], 0.0, DOOR_H, "door") for d in doors]
                      + [(w[0], w[1], w[2], w[3], "win") for w in windows]
                      + [(d[0], d[1], 0.0, DOOR_H, "panel") for d in door_panels])
        s = a0
        for s0, s1, z0, z1, kind in cuts:
            self._wall_box(axis, c, s, s0, 0.0, WALL_H, mat)
            self._wall_box(axis, c, s0, s1, z1, WALL_H, mat)
            if z0 > 0:
                self._wall_box(axis, c, s0, s1, 0.0, z0, mat)
            if kind == "win":
                self._wall_box(axis, c, s0, s1, z0, z1, self.m("glass_window"), 0.02)
            if kind == "panel":
                self._wall_box(axis, c, s0, s1, z0, z1, self.m("door_panel"), 0.04)
            s = s1
        self._wall_box(axis, c, s, a1, 0.0, WALL_H, mat)

    def _wall_box(self, axis, c, s0, s1, z0, z1, mat, half_t=WALL_T / 2):
        if s1 - s0 < 1e-6 or z1 - z0 < 1e-6:
            return
        if axis == "x":
            self.p.box((c - half_t, s0, z0), (c + half_t, s1, z1), mat)
        else:
            self.p.box((s0, c - half_t, z0), (s1, c + half_t, z1), mat)

    def table(self, x0, y0, x1, y1, h, mat, leg=0.05, top=0.04):
        self.p.box((x0, y0, h - top), (x1, y1, h), mat)
        for lx, ly in ((x0, y0), (x1 - leg, y0), (x0, y1 - leg), (x1 - leg, y1 - leg)):
            self.p.box((lx + 0.02, ly + 0.02, 0.0), (lx + leg + 0.02 - 0.04 * (lx > x0),
                       ly + leg + 0.02 - 0.04 * (ly > y0), h - top), mat)

    def chair(self, x, y, heading, mat):
        """Dining chair centred at (x, y) whose sitter faces `heading`."""
        c, s = math.cos(heading), math.sin(heading)
        self.p.obox((x, y, 0.44), (0.22, 0.22, 0.025), _yaw(heading), mat)
        bx, by = x - 0.2 * c, y - 0.2 * s
        self.p.obox((bx, by, 0.72), (0.02, 0.21, 0.25), _yaw(heading), mat)
        for dx, dy in ((0.18, 0.18), (0.18, -0.18), (-0.18, 0.18), (-0.18, -0.18)):
            lx, ly = x + dx * c - dy * s, y + dx * s + dy * c
            self.p.obox((lx, ly, 0.21), (0.02, 0.02, 0.21), _yaw(heading), mat)

    def plant(self, x, y, height):
        p, m = self.p, self.m
        p.cylinder(x, y, 0.0, 0.35, 0.17, m("pot"))
        fr = 0.5 * (height - 0.35)
        p.ellipsoid((x, y, 0.35 + fr), (0.33, 0.3, fr), m("leaves"))
        p.ellipsoid((x + 0.12, y - 0.08, 0.35 + 1.45 * fr), (0.2, 0.22, 0.35 * fr), m("leaves"))
        p.ellipsoid((x - 0.15, y + 0.1, 0.35 + 0.9 * fr), (0.22, 0.2, 0.5 * fr), m("leaves"))

    def floor_lamp(self, x, y, shade_mat):
        p, m = self.p, self.m
        p.cylinder(x, y, 0.0, 0.03, 0.16, m("metal"))
        p.cylinder(x, y, 0.03, 1.5, 0.015, m("metal"))
        p.cylinder(x, y, 1.45, 1.75, 0.21, m(shade_mat))

    def coat_stand(self, x, y):
        p, m = self.p, self.m
        p.cylinder(x, y, 0.0, 0.03, 0.2, m("wood_dark"))
        p.cylinder(x, y, 0.03, 1.8, 0.02, m("wood_dark"))
        for a in (0.3, 2.4, 4.5):
            p.capsule((x, y, 1.68), (x + 0.16 * math.cos(a), y + 0.16 * math.sin(a), 1.78),
                      0.012, m("wood_dark"))
        p.ellipsoid((x + 0.1, y, 1.3), (0.18, 0.2, 0.42), m("coat_a"))
        p.ellipsoid((x - 0.08, y + 0.08, 1.4), (0.16, 0.15, 0.33), m("coat_b"))

    def wardrobe(self, x0, y0, x1, y1, front_axis):
        p, m = self.p, self.m
        p.box((x0, y0, 0.0), (x1, y1, 1.92), m("wood_light"))
        # the door gap and handles give the front some structure
        if front_axis == "-y":
            xm = (x0 + x1) / 2
            p.box((xm - 0.006, y0 - 0.005, 0.05), (xm + 0.006, y0, 1.88), m("wood_dark"))
            for hx in (xm - 0.06, xm + 0.05):
                p.box((hx, y0 - 0.03, 0.9), (hx + 0.012, y0, 1.15), m("metal"))
        else:  # '-x'
            ym = (y0 + y1) / 2
            p.box((x0 - 0.005, ym - 0.006, 0.05), (x0, ym + 0.006, 1.88), m("wood_dark"))
            for hy in (ym - 0.06, ym + 0.05):
                p.box((x0 - 0.03, hy, 0.9), (x0, hy + 0.012, 1.15), m("metal"))

    def bookshelf(self, x0, y0, x1, y1, h, along):
        """Open shelf with book rows; `along` = 'y' if its front faces +x."""
        p, m = self.p, self.m
        wood, books = m("wood_dark"), m("books")
        if along == "y":
            p.box((x0, y0, 0.0), (x0 + 0.03, y1, h), wood)
            p.box((x0, y0, 0.0), (x1, y0 + 0.03, h), wood)
            p.box((x0, y1 - 0.03, 0.0), (x1, y1, h), wood)
            for k in range(5):
                z = k * (h - 0.03) / 4
                p.box((x0, y0, z), (x1, y1, z + 0.03), wood)
                if k < 4:
                    p.box((x0 + 0.03, y0 + 0.05, z + 0.03), (x1 - 0.06, y1 - 0.1, z + 0.3), books)
        else:  # front faces -y
            p.box((x0, y1 - 0.03, 0.0), (x1, y1, h), wood)
            p.box((x0, y0, 0.0), (x0 + 0.03, y1, h), wood)
            p.box((x1 - 0.03, y0, 0.0), (x1, y1, h), wood)
            for k in range(5):
                z = k * (h - 0.03) / 4
                p.box((x0, y0, z), (x1, y1, z + 0.03), wood)
                if k < 4:
                    p.box((x0 + 0.05, y0 + 0.06, z + 0.03), (x1 - 0.1, y1 - 0.03, z + 0.3), books)


def _yaw(heading: float) -> np.ndarray:
    from .primitives import rot_z

    return rot_z(heading)


def _shell(b: _Builder) -> None:
    """Floors, ceiling and walls with doors and windows."""
    p, m = b.p, b.m
    for name, floor in (("living", "parquet"), ("kitchen", "tiles"), ("hall_a", "parquet"),
                        ("bedroom", "carpet"), ("hall_b", "parquet"), ("study", "parquet")):
        x0, y0, x1, y1 = ROOMS[name]
        p.box((x0, y0, -0.05), (x1, y1, 0.0), m(floor))
    p.box((-0.1, -0.1, WALL_H), (10.1, 8.1, WALL_H + 0.05), m("ceiling"))
    win_z = (0.85, 2.2)
    b.wall("y", 0.0, -0.05, 6.0, m("wall_living"),
           windows=[(0.4, 1.5, *win_z), (3.6, 5.2, *win_z)])
    b.wall("y", 0.0, 6.0, 10.05, m("wall_kitchen"), windows=[(7.2, 8.8, 1.05, 2.1)])
    b.wall("x", 10.0, 0.0, 4.6, m("wall_kitchen"), windows=[(2.2, 3.6, 0.9, 2.1)])
    b.wall("x", 10.0, 4.6, 8.0, m("wall_hall"))
    b.wall("y", 8.0, -0.05, 5.0, m("wall_bedroom"), windows=[(1.5, 3.0, 0.9, 2.1)])
    b.wall("y", 8.0, 5.0, 10.05, m("wall_study"), windows=[(7.5, 9.0, 0.9, 2.1)])
    b.wall("x", 0.0, 0.0, 4.6, m("wall_living"))
    b.wall("x", 0.0, 4.6, 5.6, m("wall_hall"), door_panels=[(4.7, 5.5)])
    b.wall("x", 0.0, 5.6, 8.0, m("wall_bedroom"))
    b.wall("x", 6.0, 0.05, 4.6, m("wall_kitchen"), doors=[(2.6, 3.8)])
    b.wall("y", 4.6, 0.05, 9.95, m("wall_hall"), doors=[(0.5, 1.4), (6.5, 7.4)])
    b.wall("y", 5.6, 0.05, 9.95, m("wall_hall"), doors=[(3.8, 4.7), (5.1, 6.1)])
    b.wall("x", 5.0, 5.65, 7.95, m("wall_bedroom"))
    b.wall("x", 6.2, 5.65, 7.95, m("wall_study"), doors=[(6.4, 7.3)])


def _living(b: _Builder) -> None:
    p, m = b.p, b.m
    # couch facing the TV (-y); its back at y 2.8..3.0 hides a sitter's lower body from behind
    fab, cush = m("couch_fabric"), m("cushion")
    p.box((1.55, 2.1, 0.0), (3.45, 2.85, 0.42), fab)
    p.box((1.4, 2.8, 0.0), (3.6, 3.0, 0.88), fab)
    p.box((1.4, 2.08, 0.0), (1.58, 2.85, 0.62), fab)
    p.box((3.42, 2.08, 0.0), (3.6, 2.85, 0.62), fab)
    for k in range(3):
        x0 = 1.6 + k * 0.61
        p.box((x0, 2.62, 0.42), (x0 + 0.6, 2.8, 0.8), cush)
    p.box((1.5, 0.7, 0.0), (3.5, 2.0, 0.008), m("rug"))
    b.table(2.0, 0.95, 3.0, 1.45, 0.42, m("wood_light"))
    p.box((1.8, 0.05, 0.0), (3.2, 0.45, 0.5), m("wood_dark"))
    p.box((1.85, 0.2, 0.55), (3.15, 0.26, 1.28), m("tv_black"))
    p.box((2.4, 0.18, 0.5), (2.6, 0.3, 0.55), m("black_plastic"))
    b.bookshelf(0.05, 1.7, 0.4, 2.9, 1.9, "y")
    # armchair by the west window, sitter faces +x
    p.box((0.55, 0.65, 0.0), (1.3, 1.45, 0.42), fab)
    p.box((0.4, 0.6, 0.0), (0.58, 1.5, 0.9), fab)
    p.box((0.55, 0.5, 0.0), (1.3, 0.65, 0.6), fab)
    p.box((0.55, 1.45, 0.0), (1.3, 1.6, 0.6), fab)
    b.floor_lamp(1.1, 3.35, "shade_living")
    b.plant(5.55, 0.5, 1.55)
    b.plant(5.55, 4.15, 1.3)
    b.wardrobe(4.2, 3.95, 5.2, 4.55, "-y")
    p.sphere((3.0, 2.3, 2.46), 0.16, m("lamp_living"))


def _kitchen(b: _Builder) -> None:
    p, m = b.p, b.m
    p.box((6.05, 0.05, 0.0), (9.2, 0.62, 0.88), m("counter_front"))
    p.box((6.05, 0.05, 0.88), (9.2, 0.66, 0.92), m("countertop"))
    p.box((6.05, 0.05, 1.45), (7.05, 0.4, 2.2), m("counter_front"))
    p.box((9.25, 0.05, 0.0), (9.95, 0.75, 1.85), m("fridge"))
    p.box((9.3, 0.75, 1.0), (9.32, 0.78, 1.5), m("metal"))
    b.table(7.2, 2.35, 8.8, 3.25, 0.76, m("wood_light"))
    for k, (x, y, hd) in enumerate(DINING_SEATS):
        del k
        b.chair(x, y, hd, m("chair_seat"))
    p.sphere((8.0, 2.3, 2.46), 0.16, m("lamp_kitchen"))


DINING_SEATS = ((7.6, 1.95, math.pi / 2), (8.4, 1.95, math.pi / 2),
                (7.6, 3.65, -math.pi / 2), (8.4, 3.65, -math.pi / 2))


def _north(b: _Builder) -> None:
    """Hallways, bedroom and study (the dim side)."""
    p, m = b.p, b.m
    b.coat_stand(9.6, 5.3)
    b.plant(5.65, 7.6, 1.7)
    # bedroom
    p.box((0.05, 6.2, 0.0), (0.12, 7.8, 1.0), m("wood_dark"))
    p.box((0.12, 6.2, 0.0), (2.1, 7.8, 0.28), m("wood_dark"))
    p.box((0.12, 6.22, 0.28), (2.08, 7.78, 0.55), m("bedding"))
    p.ellipsoid((0.4, 6.6, 0.6), (0.2, 0.3, 0.08), m("pillow"))
    p.ellipsoid((0.4, 7.4, 0.6), (0.2, 0.3, 0.08), m("pillow"))
    p.box((0.08, 5.7, 0.0), (0.5, 6.12, 0.5), m("wood_light"))
    b.wardrobe(4.35, 6.6, 4.95, 7.6, "-x")
    # study
    p.box((9.3, 6.2, 0.72), (9.95, 7.6, 0.76), m("wood_light"))
    p.box((9.32, 6.22, 0.0), (9.36, 7.58, 0.72), m("wood_light"))
    p.box((9.89, 6.22, 0.0), (9.93, 7.58, 0.72), m("wood_light"))
    p.box((9.6, 6.7, 0.76), (9.65, 7.2, 1.15), m("black_plastic"))
    b.chair(8.95, 6.9, 0.0, m("chair_seat"))
    b.bookshelf(6.8, 7.6, 8.0, 7.95, 1.9, "x")
    b.floor_lamp(6.6, 5.95, "shade_study")


def _lights() -> list[LightSpec]:
    r = list(ROOMS)
    return [
        LightSpec("living_window_w", 1.0, 0.45, 1.6, 3.0, "window", r.index("living")),
        LightSpec("living_window_e", 4.4, 0.45, 1.6, 3.5, "window", r.index("living")),
        LightSpec("living_floor_lamp", 1.1, 3.35, 1.6, 0.7, "lamp", r.index("living")),
        LightSpec("living_ceiling", 3.0, 2.3, 2.3, 1.2, "ceiling", r.index("living")),
        LightSpec("kitchen_window_s", 8.0, 0.8, 1.7, 2.8, "window", r.index("kitchen")),
        LightSpec("kitchen_window_e", 9.6, 2.9, 1.6, 2.0, "window", r.index("kitchen")),
        LightSpec("kitchen_ceiling", 8.0, 2.3, 2.3, 1.0, "ceiling", r.index("kitchen")),
        LightSpec("hall_ceiling", 5.0, 5.1, 2.3, 0.25, "ceiling", r.index("hall_a")),
        LightSpec("bedroom_lamp", 0.3, 5.9, 0.9, 0.2, "lamp", r.index("bedroom")),
        LightSpec("study_floor_lamp", 6.6, 5.95, 1.6, 0.35, "lamp", r.index("study")),
        LightSpec("hall_b_ceiling", 5.6, 6.8, 2.3, 0.15, "ceiling", r.index("hall_b")),
    ]


def _room_grid(res: float) -> np.ndarray:
    nx, ny = int(round(10.0 / res)), int(round(8.0 / res))
    g = -np.ones((nx, ny), np.int32)
    xs = (np.arange(nx) + 0.5) * res
    ys = (np.arange(ny) + 0.5) * res
    for k, (x0, y0, x1, y1) in enumerate(ROOMS.values()):
        g[np.ix_((xs >= x0) & (xs < x1), (ys >= y0) & (ys < y1))] = k
    return g


def _waypoints() -> tuple[dict, dict, dict]:
    # ground point to wall when a person touches it (half body depth + clothes); wardrobes
    # get 3 cm more for their handles
    hw = 0.17
    wp = {
        "living_center": (4.4, 2.2), "living_couch_front": (2.5, 1.78),
        "living_behind_couch": (2.5, 3.45), "living_behind_couch_w": (1.9, 3.4),
        "living_east": (5.4, 2.2), "living_window": (4.4, 0.45),
        "wall_living_north": (3.1, 4.55 - hw), "wall_living_west": (0.05 + hw, 3.9),
        "wardrobe_front": (4.7, 3.95 - hw - 0.03), "wall_kitchen_east": (9.95 - hw, 4.0),
        "bedroom_wardrobe_front": (4.35 - hw - 0.03, 7.1),
        "kitchen_table": (6.75, 2.8), "kitchen_behind_table": (8.0, 4.2),
        "kitchen_counter": (7.6, 1.05), "kitchen_center": (8.0, 1.35),
        "door_living_kitchen": (6.0, 3.2), "door_living_hall": (0.95, 4.6),
        "door_kitchen_hall": (6.95, 4.6), "door_bedroom": (4.25, 5.6),
        "door_study": (6.2, 6.85), "hall_a": (3.0, 5.1), "hall_a_west": (0.6, 5.1),
        "hall_a_east": (8.5, 5.1), "hall_b": (5.6, 6.8), "bedroom": (3.0, 6.8),
        "study": (7.6, 6.8), "coat_stand_front": (9.1, 5.1),
    }
    seats = {f"couch_seat_{k}": (1.95 + 0.55 * k, 2.45) for k in range(3)}
    heads = {f"couch_seat_{k}": -math.pi / 2 for k in range(3)}
    seats["armchair_seat"] = (0.9, 1.05)
    heads["armchair_seat"] = 0.0
    for k, (x, y, hd) in enumerate(DINING_SEATS):
        seats[f"dining_seat_{k}"] = (x + 0.03 * math.cos(hd), y + 0.03 * math.sin(hd))
        heads[f"dining_seat_{k}"] = hd
    wp.update(seats)
    walls = {"wall_living_north": -math.pi / 2, "wall_living_west": 0.0,
             "wardrobe_front": -math.pi / 2, "wall_kitchen_east": math.pi,
             "bedroom_wardrobe_front": math.pi}
    return wp, heads, walls


def make_flat(seed: int = 0) -> World:
    """Build the flat. Deterministic in `seed` (it only jitters paint colours)."""
    rng = np.random.default_rng(seed)
    mt = _materials(rng)
    b = _Builder(mt)
    _shell(b)
    _living(b)
    _kitchen(b)
    _north(b)
    pf, pi = b.p.arrays()
    aabb = world_aabb(pf)
    # obstacles for path planning: anything between ankle and head height on the floor
    obst = (aabb[:, 2] < 1.5) & (aabb[:, 5] > 0.05) & (aabb[:, 5] < WALL_H + 0.01)
    fp = aabb[obst][:, [0, 1, 3, 4]]
    wp, heads, walls = _waypoints()
    res = 0.05
    return World(prims_f=pf, prims_i=pi, materials=mt, lights=_lights(), rooms=dict(ROOMS),
                 room_grid=_room_grid(res), grid_res=res, waypoints=wp, seat_headings=heads,
                 wall_headings=walls, footprints=fp, seed=seed, room_names=list(ROOMS))
