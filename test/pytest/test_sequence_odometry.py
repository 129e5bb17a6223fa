"""Wheel odometry drifts like wheel odometry: not the GT, and within its own error model."""

import numpy as np
import pytest
from pdt_synth import generate, odometry, scenarios


@pytest.fixture(scope="module")
def plan():
    # robot_following drives ~15 m with turns: a demanding trajectory for odometry
    return generate.make_plan(scenarios.get("robot_following", "eval"),
                              generate.Options(progress=False))


def _err(odom, ref):
    e = odom - ref
    e[:, 2] = np.angle(np.exp(1j * e[:, 2]))
    return e


def test_odometry_is_not_the_gt_but_stays_in_its_3_sigma_envelope(plan):
    ref = odometry.gt_in_odom(plan.odom_gt)
    e = _err(plan.odom, ref)
    sd = plan.odom_std
    dist = np.sum(np.hypot(*np.diff(plan.odom_gt[:, :2], axis=0).T))
    assert dist > 10.0
    assert np.hypot(e[-1, 0], e[-1, 1]) > 1e-3  # it drifts
    assert (np.abs(e) <= 3 * sd + 1e-6).mean() > 0.99
    # the envelope grows with distance driven
    assert sd[-1, 0] + sd[-1, 1] > 3 * (sd[len(sd) // 10, 0] + sd[len(sd) // 10, 1])


def test_drift_model_matches_monte_carlo(plan):
    """The first-order model predicts the spread of many odometry runs (within 30%)."""
    ref = odometry.gt_in_odom(plan.odom_gt)
    noise = odometry.OdomNoise()
    finals = np.array([_err(odometry.simulate(plan.odom_gt, noise, np.random.default_rng(s)),
                            ref)[-1] for s in range(120)])
    ratio = finals.std(axis=0) / plan.odom_std[-1]
    assert np.all((ratio > 0.7) & (ratio < 1.3)), ratio


def test_gt_increments_integrate_back_to_the_gt():
    rng = np.random.default_rng(0)
    gt = np.cumsum(rng.normal(0, [0.01, 0.01, 0.02], (500, 3)), axis=0)
    back = odometry.integrate(odometry.relative_increments(gt))
    assert np.allclose(back, odometry.gt_in_odom(gt), atol=1e-9)


def test_bag_odometry_is_the_planned_odometry(tmp_path):
    import rosbag
    from pdt_synth.bagio import TOPICS
    from seqgen import short_bag

    path, _, plan, _ = short_bag(tmp_path, "walk_by", "train", 2.0, 5.0)
    with rosbag.Bag(str(path)) as b:
        xy = np.array([(m.pose.pose.position.x, m.pose.pose.position.y)
                       for _, m, _ in b.read_messages([TOPICS.odom])])
    assert np.allclose(xy, plan.odom[:, :2])
