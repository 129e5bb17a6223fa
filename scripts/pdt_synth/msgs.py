"""Message classes for writing the synthetic bags, without a catkin build.

Standard types come from Debian's python3-*-msgs packages. The project's own types and the
ISR dataset's ground-truth type are generated at runtime with genpy.dynamic from the .msg
texts in the package's msg/ folder, so generating bags needs no `catkin_make`.

The ISR type is generated under the name ``read_dsr_dataset/MBOTpersonGTData`` (the name the
real bags carry) from the same definition as ``pdt/MBOTpersonGTData``; the md5 is computed
from the definition only, so both names share one md5 and the real tools accept our bags.
"""

from __future__ import annotations

import functools
import importlib
import re
from pathlib import Path

import genpy.dynamic
from geometry_msgs.msg import (
    Point,
    Pose,
    PoseWithCovariance,
    Quaternion,
    Transform,
    TransformStamped,
    TwistWithCovariance,
    Vector3,
)
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image
from std_msgs.msg import Header
from tf2_msgs.msg import TFMessage

MSG_DIR = Path(__file__).resolve().parents[2] / "msg"
ISR_GT_TYPE = "read_dsr_dataset/MBOTpersonGTData"
PKG = "pdt"
_SEP = "\n" + "=" * 80 + "\n"
_BUILTINS = {
    "bool", "byte", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32",
    "int64", "uint64", "float32", "float64", "string", "time", "duration",
}

__all__ = [
    "CameraInfo", "Header", "Image", "Odometry", "Point", "Pose", "PoseWithCovariance",
    "Quaternion", "TFMessage", "Transform", "TransformStamped", "TwistWithCovariance",
    "Vector3", "isr_gt_class", "person_gt_classes", "msg_text", "MSG_DIR", "ISR_GT_TYPE",
]


def msg_text(name: str) -> str:
    """The .msg text of one of our own types (base name, e.g. 'PersonGroundTruth')."""
    return (MSG_DIR / f"{name}.msg").read_text()


def _field_types(text: str, pkg: str) -> list[str]:
    """Fully qualified non-builtin field types of a .msg text (comments and constants aside)."""
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line or "=" in line.split()[-1] or len(line.split()) < 2:
            continue
        base = re.sub(r"\[\d*\]$", "", line.split()[0])
        if base in _BUILTINS:
            continue
        if base == "Header":
            base = "std_msgs/Header"
        elif "/" not in base:
            base = f"{pkg}/{base}"
        out.append(base)
    return out


def _own_text(full_type: str) -> str:
    """Definition text of one type: ours from msg/, standard ones from the installed class."""
    pkg, name = full_type.split("/")
    if pkg == PKG:
        return msg_text(name)
    cls = getattr(importlib.import_module(f"{pkg}.msg"), name)
    return cls._full_text.split(_SEP)[0]


def _concatenated(core_type: str, core_text: str) -> str:
    """The `gendeps --cat` form genpy.dynamic wants: core text, then every dependency once."""
    seen: dict[str, str] = {}
    todo = _field_types(core_text, core_type.split("/")[0])
    while todo:
        dep = todo.pop(0)
        if dep not in seen:
            seen[dep] = _own_text(dep)
            todo += _field_types(seen[dep], dep.split("/")[0])
    parts = [core_text] + [f"MSG: {t}\n{txt}" for t, txt in seen.items()]
    return _SEP.join(parts)


@functools.cache
def _generated(core_type: str, msg_name: str) -> dict:
    return genpy.dynamic.generate_dynamic(core_type, _concatenated(core_type, msg_text(msg_name)))


def isr_gt_class(type_name: str = ISR_GT_TYPE):
    """The MBOTpersonGTData class, generated under `type_name` (default: the real bags' name)."""
    return _generated(type_name, "MBOTpersonGTData")[type_name]


def person_gt_classes():
    """(PersonGroundTruth, PersonGroundTruthArray) classes of package pdt."""
    gen = _generated(f"{PKG}/PersonGroundTruthArray", "PersonGroundTruthArray")
    return gen[f"{PKG}/PersonGroundTruth"], gen[f"{PKG}/PersonGroundTruthArray"]
