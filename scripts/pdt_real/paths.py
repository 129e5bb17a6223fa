"""Where the shared real data lives: $PDT_SHARED_DATA/real, else <repo>/../shared/data/real
(the same rule as test/gtest/pcd_frame.h and CMakeLists' PDT_SHARED_DATA_DIR)."""

from __future__ import annotations

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def shared_data_dir() -> Path:
    env = os.environ.get("PDT_SHARED_DATA")
    return Path(env) if env else REPO.parent / "shared" / "data"


def real_dir() -> Path:
    return shared_data_dir() / "real"


def require_real_data() -> Path:
    """For tests: the real data folder; without it, FAIL when $CI is set, else skip."""
    import pytest

    d = real_dir()
    if not (d / "five_people.pcd").is_file():
        msg = f"real data not found at {d} (set PDT_SHARED_DATA)"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    return d
