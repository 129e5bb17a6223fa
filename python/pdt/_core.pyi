# Type stub of the compiled part (src/python/*.cpp). The documented API is pdt/__init__.py.
from collections.abc import Sequence
from typing import Literal

import numpy as np
import numpy.typing as npt

SHIPPED_CONFIG_DIR: str

Layer = Literal["hog", "haar", "depth", "head_shoulders"]
Extent = Literal["full_body", "upper_body", "seated"]

class Camera:
    def __init__(self, fx: float, fy: float, cx: float, cy: float, width: int,
                 height: int) -> None: ...
    @property
    def fx(self) -> float: ...
    @property
    def fy(self) -> float: ...
    @property
    def cx(self) -> float: ...
    @property
    def cy(self) -> float: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...

class Mounting:
    def __init__(self, height: float, pitch_deg: float, x: float = 0.0, y: float = 0.0,
                 yaw_deg: float = 0.0) -> None: ...
    @staticmethod
    def from_matrix(matrix: npt.ArrayLike) -> Mounting: ...
    @property
    def height(self) -> float: ...
    @property
    def pitch_deg(self) -> float: ...
    def matrix(self) -> npt.NDArray[np.float32]: ...

class FieldOfView:
    def __init__(self) -> None: ...
    @property
    def x(self) -> float: ...
    @property
    def y(self) -> float: ...
    @property
    def yaw(self) -> float: ...
    @property
    def half_angle_deg(self) -> float: ...
    @property
    def min_range(self) -> float: ...
    @property
    def max_range(self) -> float: ...
    def contains(self, x: float, y: float) -> bool: ...

class Person:
    def __init__(self, position_base: npt.ArrayLike,
                 covariance: npt.ArrayLike | None = None, width: float = ...,
                 height: float = ..., extent: Extent = "full_body", layer: Layer = "hog",
                 confidence: float = 0.0) -> None: ...
    layer: Layer
    confidence: float
    position_base: npt.NDArray[np.float32]
    position_camera: npt.NDArray[np.float32]
    covariance: npt.NDArray[np.float64]
    bbox: tuple[int, int, int, int]
    extent: Extent
    width: float
    height: float
    @property
    def blob(self) -> int: ...
    appearance: npt.NDArray[np.float32] | None

class Blob:
    bbox: tuple[int, int, int, int]
    centroid: npt.NDArray[np.float64]
    width: float
    height: float
    top_height: float
    bottom_height: float
    area: float
    point_count: int
    accepted: bool
    rejection: str
    hog_score: float
    head_shoulders: dict[str, float | bool] | None

class FrameResult:
    persons: list[Person]
    blobs: list[Blob]
    timings: dict[str, float]
    floor: dict[str, object]
    T_base_camera: npt.NDArray[np.float32]
    field_of_view: FieldOfView
    n_blobs: int
    n_accepted: int
    haar_requested: bool
    frame: int
    stamp: float

class _PersonDetector:
    def __init__(self, config_dir: str, haar_async: bool = False) -> None: ...
    def detect(self, bgr: npt.NDArray[np.uint8],
               depth: npt.NDArray[np.uint16] | npt.NDArray[np.float32],
               camera: Camera | None = None, mounting: Mounting | str | None = "config",
               stamp: float | None = None, explain: bool = False) -> FrameResult: ...
    def _detect_loop_ms(self, bgr: npt.NDArray[np.uint8],
                        depth: npt.NDArray[np.uint16] | npt.NDArray[np.float32],
                        camera: Camera, repeats: int) -> float: ...
    @property
    def config_dir(self) -> str: ...

class Track:
    id: int
    state: Literal["tentative", "confirmed", "coasting"]
    position: npt.NDArray[np.float64]
    velocity: npt.NDArray[np.float64]
    covariance: npt.NDArray[np.float64]
    age: float
    hits: int
    misses: int
    matched: bool
    in_view: bool

class _Tracker:
    def __init__(self, config_dir: str) -> None: ...
    def step(self, stamp: float, odom: tuple[float, float, float] | None,
             persons: Sequence[Person], field_of_view: FieldOfView | None = None
             ) -> list[Track]: ...
    def reset(self) -> None: ...
    @property
    def engaged_id(self) -> int: ...
    @property
    def rejected(self) -> int: ...

def _bgr_view_address(bgr: npt.NDArray[np.uint8]) -> int: ...
