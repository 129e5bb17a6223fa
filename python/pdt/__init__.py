"""pdt for Python: the person detector and tracker of the ROS package, on numpy arrays.

    import pdt
    detector = pdt.PersonDetector.from_config()        # the shipped config/*.yaml
    persons = detector.detect(bgr, depth_mm)           # HxWx3 uint8, HxW uint16 (or float32 m)
    tracker = pdt.Tracker.from_config()
    tracks = tracker.step(stamp_s, (x, y, yaw), persons, persons.field_of_view)

No ROS is needed: the module links pdt's C++ core only. Arrays are read in place (no copy)
when their rows are packed; anything else raises ValueError saying what was expected.
"""

from __future__ import annotations

import os

from . import _core
from ._core import Camera, FieldOfView, Mounting, Person, Track

__all__ = ["Camera", "Detections", "FieldOfView", "Mounting", "Person", "PersonDetector",
           "SHIPPED_CONFIG_DIR", "Track", "Tracker"]

SHIPPED_CONFIG_DIR: str = _core.SHIPPED_CONFIG_DIR


def _config_dir(config_dir) -> str:
    d = SHIPPED_CONFIG_DIR if config_dir is None else os.fspath(config_dir)
    if not os.path.isdir(d):
        raise FileNotFoundError(f"config folder {d!r} does not exist")
    return d


class Detections(list):
    """The persons of one frame (a list of Person), with what the detector saw."""

    def __init__(self, frame: _core.FrameResult):
        super().__init__(frame.persons)
        self.timings: dict = frame.timings
        self.floor: dict = frame.floor
        self.field_of_view: FieldOfView = frame.field_of_view
        self.T_base_camera = frame.T_base_camera
        self.n_blobs: int = frame.n_blobs
        self.n_accepted: int = frame.n_accepted
        # Every blob (accepted first, then rejected with the filter's reason, HOG score on
        # the accepted ones): what to look at when a person was missed. Their
        # head_shoulders profile is measured with detect(..., explain=True), else None.
        self.blobs: list = frame.blobs
        self.haar_requested: bool = frame.haar_requested
        self.frame: int = frame.frame
        self.stamp: float = frame.stamp


class PersonDetector:
    """Depth segmentation, blob filter, HOG, Haar fallback and head-and-shoulders, as the
    launch file and pdt_offline run them. Not for concurrent use from several threads (calls
    are serialised); it releases the GIL while it works."""

    def __init__(self, config_dir=None, *, haar_async: bool = False):
        self._impl = _core._PersonDetector(_config_dir(config_dir), haar_async)

    @classmethod
    def from_config(cls, config_dir=None, *, haar_async: bool = False) -> PersonDetector:
        """Reads camera, depth_metric, segmentation, blob_filter and person_detector.yaml from
        `config_dir` (None: the shipped config/). haar_async=False runs the Haar fallback in
        the calling thread, as pdt_offline does (deterministic)."""
        return cls(config_dir, haar_async=haar_async)

    @property
    def config_dir(self) -> str:
        return self._impl.config_dir

    def detect(self, bgr, depth, camera: Camera | None = None, mounting="config",
               stamp: float | None = None, *, explain: bool = False) -> Detections:
        """Persons in one registered RGB-D frame.

        bgr: HxWx3 uint8 (BGR order). depth: HxW uint16 millimetres or float32 metres
        (0 / NaN = no reading). camera: None = camera.yaml's fallback intrinsics scaled to the
        image. mounting: "config" = camera.yaml's mounting (what pdt_offline uses on a bag
        without tf), a Mounting (the robot's measured mounting, as tf gives it: one stray
        floor fit that disagrees with it is not held through frames without a fit), or None
        for no prior (the floor from the depth image alone).
        stamp: seconds, increasing (None: 1/30 s after the previous frame); it paces the
        floor tracker. explain: also measure each blob's head-and-shoulders profile
        (Detections.blobs[i].head_shoulders; about 10 % more time per call)."""
        return Detections(self._impl.detect(bgr, depth, camera, mounting, stamp, explain))


class Tracker:
    """The multi-person Kalman tracker in base_link with odometry ego-motion compensation."""

    def __init__(self, config_dir=None):
        self._impl = _core._Tracker(_config_dir(config_dir))

    @classmethod
    def from_config(cls, config_dir=None) -> Tracker:
        """Reads tracker.yaml from `config_dir` (None: the shipped config/)."""
        return cls(config_dir)

    def step(self, stamp_s: float, odom_xy_yaw, persons, field_of_view: FieldOfView | None =
             None) -> list[Track]:
        """One frame: every track after it (tentative, confirmed and coasting).

        stamp_s: seconds, strictly increasing (else ValueError, tracks unchanged).
        odom_xy_yaw: the robot's odometry pose (x m, y m, yaw rad) or None (no ego-motion).
        persons: Person objects (a Detections from detect(), or your own).
        field_of_view: the camera's view (Detections.field_of_view); None keeps the last one
        (at first: tracker.yaml's)."""
        if field_of_view is None:
            field_of_view = getattr(persons, "field_of_view", None)
        return self._impl.step(stamp_s, odom_xy_yaw, list(persons), field_of_view)

    def reset(self) -> None:
        """Drops every track; ids keep counting."""
        self._impl.reset()

    @property
    def engaged_id(self) -> int:
        """The person the robot follows (/mbot_person_estimated_data's rule; 0 = nobody)."""
        return self._impl.engaged_id

    @property
    def rejected(self) -> int:
        """Persons of the last step skipped for a non-finite position or covariance."""
        return self._impl.rejected
