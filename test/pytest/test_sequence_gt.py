"""The GT in the bag describes what the images show: each person's GT projects onto that
person's pixels (label image) at the distance the depth image measures."""

import numpy as np
import pytest
import rosbag
from pdt_synth import generate, render
from pdt_synth.bagio import TOPICS
from pdt_synth.types import CameraMount, Intrinsics
from seqgen import short_bag

INTR = Intrinsics()
MOUNT = [CameraMount()]  # the sequence's true mounting (set by the fixture)


@pytest.fixture(scope="module")
def frames(tmp_path_factory):
    """Bag messages of a two-person sequence plus the label images re-rendered for it."""
    path, _, plan, opt = short_bag(tmp_path_factory.mktemp("gt"), "two_crossing", "train",
                                   4.0, 5.0)
    with rosbag.Bag(str(path)) as b:
        depth = [np.frombuffer(m.data, "<u2").reshape(480, 640).copy()
                 for _, m, _ in b.read_messages([TOPICS.depth])]
        gts = [m for _, m, _ in b.read_messages([TOPICS.persons_gt])]
    seq = generate.Sequence(plan, opt)
    MOUNT[0] = plan.mount
    labels = []
    for k in range(len(gts)):
        f = seq.render(k, sequential=True)[3]
        assert np.array_equal(f.depth_mm, depth[k])  # same frames as in the bag
        labels.append(f.labels)
    return depth, gts, labels


def _project(p_cam):
    return (INTR.fx * p_cam[0] / p_cam[2] + INTR.cx, INTR.fy * p_cam[1] / p_cam[2] + INTR.cy)


def _pose(gt_msg):
    p = gt_msg.robot_pose_world
    return (p.position.x, p.position.y, 2 * np.arctan2(p.orientation.z, p.orientation.w))


def _kinect_tol(z):
    return 0.15 + 3 * 2.85e-3 * z * z  # body curvature + 3 sigma of Kinect v1 depth noise


def test_centroid_projects_onto_the_person_at_the_measured_depth(frames):
    depth, gts, labels = frames
    checked = 0
    for d, g, lab in zip(depth, gts, labels, strict=True):
        for i, p in enumerate(g.persons):
            if not p.in_view or p.visible_fraction < 0.25:
                continue
            c = (p.centroid_camera.x, p.centroid_camera.y, p.centroid_camera.z)
            u, v = (int(round(a)) for a in _project(c))
            win = (slice(max(v - 3, 0), v + 4), slice(max(u - 3, 0), u + 4))
            assert (lab[win] == i).mean() > 0.5, (i, u, v)
            z = d[win][(lab[win] == i) & (d[win] > 0)] / 1000.0
            assert abs(np.median(z) - c[2]) < _kinect_tol(c[2])
            checked += 1
    assert checked >= 10


def test_ground_point_and_distance_agree_with_depth_and_labels(frames):
    depth, gts, labels = frames
    checked = 0
    for d, g, lab in zip(depth, gts, labels, strict=True):
        t_cw = np.linalg.inv(render.camera_pose_world(_pose(g), MOUNT[0]))
        for i, p in enumerate(g.persons):
            mask = lab == i
            if not p.in_view:
                assert not mask.any()
                continue
            # the GT box is exactly the box of the person's labelled pixels
            ys, xs = np.nonzero(mask)
            assert (p.bbox_x, p.bbox_y) == (xs.min(), ys.min())
            assert (p.bbox_width, p.bbox_height) == (xs.max() - xs.min() + 1,
                                                     ys.max() - ys.min() + 1)
            # robot-frame position is the world position seen from the GT robot pose
            x, y, yaw = _pose(g)
            dx, dy = p.position_world.x - x, p.position_world.y - y
            assert np.cos(yaw) * dx + np.sin(yaw) * dy == pytest.approx(p.position_robot.x)
            assert -np.sin(yaw) * dx + np.cos(yaw) * dy == pytest.approx(p.position_robot.y)
            if p.visible_fraction < 0.25:
                continue
            g_cam = t_cw @ np.array([p.position_world.x, p.position_world.y, 0.0, 1.0])
            u_g, _ = _project(g_cam[:3])
            margin = 0.15 * p.bbox_width + 3
            assert p.bbox_x - margin <= u_g <= p.bbox_x + p.bbox_width + margin
            z = d[mask & (d > 0)] / 1000.0
            assert abs(np.median(z) - g_cam[2]) < 0.35 + 3 * 2.85e-3 * g_cam[2] ** 2
            checked += 1
    assert checked >= 10
