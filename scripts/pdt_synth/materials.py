"""Surface materials: albedo, procedural texture, IR behaviour, emission.

Colours are given as sRGB BGR 0..255 (OpenCV order, like the output image) and stored
linear so shading can multiply them by irradiance. The packed row layout is read by the
numba shader (render.py) and the Kinect model (kinect.py), so keep the column indices here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TEX = {
    "plain": 0, "stripes": 1, "checks": 2, "noise": 3, "wood": 4, "fabric": 5,
    "tiles": 6, "parquet": 7, "books": 8, "leaves": 9,
}
# column indices of the packed material table
M_COL, M_COL2, M_TEX, M_SCALE, M_IRDROP = 0, 3, 6, 7, 8
M_EMIT, M_KS, M_LIGHT, M_SHINE = 9, 10, 11, 12
NM = 13


def srgb_to_linear(bgr) -> np.ndarray:
    c = np.asarray(bgr, float) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


@dataclass(frozen=True)
class Material:
    """One surface type.

    ir_dropout: probability that the Kinect gets no depth here (dark/shiny/transparent
    surfaces scatter or absorb the projected IR pattern). emission: self-luminance in
    linear units (windows, lamp shades); light_index ties it to a world light so that a
    lamp switched off also goes dark (-1: constant).
    """

    bgr: tuple
    bgr2: tuple | None = None  # second texture colour (default: darker bgr)
    texture: str = "plain"
    scale: float = 0.1  # m, texture period
    ir_dropout: float = 0.0
    emission: float = 0.0
    ks: float = 0.0  # specular strength (glossy)
    light_index: int = -1
    shininess: float = 30.0

    def row(self) -> np.ndarray:
        r = np.zeros(NM)
        r[M_COL:M_COL + 3] = srgb_to_linear(self.bgr)
        c2 = self.bgr2 if self.bgr2 is not None else tuple(0.6 * np.asarray(self.bgr))
        r[M_COL2:M_COL2 + 3] = srgb_to_linear(c2)
        r[M_TEX] = TEX[self.texture]
        r[M_SCALE] = self.scale
        r[M_IRDROP] = self.ir_dropout
        r[M_EMIT] = self.emission
        r[M_KS] = self.ks
        r[M_LIGHT] = self.light_index
        r[M_SHINE] = self.shininess
        return r


class MaterialTable:
    """Name -> id registry that packs to the (N, NM) array the shader reads."""

    def __init__(self) -> None:
        self.names: list[str] = []
        self.mats: list[Material] = []

    def add(self, name: str, mat: Material) -> int:
        self.names.append(name)
        self.mats.append(mat)
        return len(self.mats) - 1

    def id(self, name: str) -> int:
        return self.names.index(name)

    def packed(self) -> np.ndarray:
        return np.stack([m.row() for m in self.mats]) if self.mats else np.zeros((0, NM))
