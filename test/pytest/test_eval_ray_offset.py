"""The body-centre bias metric: a track's signed offset along the robot-to-person ray."""
import numpy as np
import pytest
from pdt_eval import tracking


def frame(robot, gt, trk):
    return dict(frame=0, stamp_ns=0, gt_ids=np.array([7]), gt_xy=np.array([gt], float),
                trk_ids=np.array([3]), trk_xy=np.array([trk], float), dont_care=0,
                robot_xy=np.array(robot, float))


def test_a_track_nearer_the_robot_is_negative_and_lateral_error_does_not_count():
    f = frame(robot=(1.0, 1.0), gt=(4.0, 1.0), trk=(3.9, 1.3))
    assert tracking.ray_offset(f, 7, 3) == pytest.approx(-0.1)


def test_farther_along_an_oblique_ray_is_positive():
    f = frame(robot=(0.0, 0.0), gt=(3.0, 4.0), trk=(3.06, 4.08))  # 0.1 m beyond, on the ray
    assert tracking.ray_offset(f, 7, 3) == pytest.approx(0.1)


def test_matched_errors_carry_the_offset():
    f = frame(robot=(0.0, 0.0), gt=(2.0, 0.0), trk=(1.9, 0.0))
    acc = tracking.accumulate([f])
    errs = tracking.matched_errors(acc, [f])
    assert errs["ray_offset"].tolist() == pytest.approx([-0.1])
    assert errs["err"].tolist() == pytest.approx([0.1])
