"""Camera mounting: randomised per scenario (seeded), fixable, and a /tf_static error that
moves the tf but not the images or the GT."""

import numpy as np
import pytest
import rosbag
from pdt_synth import generate, scenarios
from pdt_synth.bagio import TOPICS
from pdt_synth.types import CameraMount
from seqgen import short_bag


def _plan(name, split="train", **kw):
    return generate.make_plan(scenarios.get(name, split),
                              generate.Options(progress=False, **kw))


def test_mounting_random_in_range_and_reproducible():
    mounts = []
    for name in scenarios.LIBRARY:
        for split in scenarios.SPLITS:
            m = _plan(name, split).mount
            assert m == _plan(name, split).mount
            if name == "demo":
                assert m == CameraMount()
                continue
            assert 0.9 <= m.z <= 1.5 and 0.0 <= m.tilt_deg <= 20.0
            mounts.append((m.z, m.tilt_deg))
    z, p = np.array(mounts).T
    assert z.std() > 0.1 and p.std() > 2.0  # really randomised
    assert _plan("walk_by", mount=CameraMount(z=1.3, tilt_deg=5.0)).mount.z == 1.3


def _tf_mount(path):
    with rosbag.Bag(str(path)) as b:
        msg = next(m for _, m, _ in b.read_messages([TOPICS.tf_static]))
    t = msg.transforms[0].transform
    return t.translation.z, 2 * np.degrees(np.arcsin(t.rotation.y))


def _gt(path):
    with rosbag.Bag(str(path)) as b:
        return [[(p.position_robot.x, p.position_robot.y, p.centroid_camera.x,
                  p.centroid_camera.y, p.centroid_camera.z) for p in m.persons]
                for _, m, _ in b.read_messages([TOPICS.persons_gt])]


def test_tf_error_shifts_tf_not_gt(tmp_path):
    scn = scenarios.get("walk_by", "train")
    bags = {}
    for tag, eh, ep in (("ok", 0.0, 0.0), ("off", 0.25, 10.0)):
        opt = generate.Options(rate=3.0, duration=3.0, progress=False,
                               mount_error_height=eh, mount_error_pitch=ep)
        bags[tag] = tmp_path / f"{tag}.bag"
        generate.generate(scn, bags[tag], opt)
    true = _plan("walk_by").mount
    z0, p0 = _tf_mount(bags["ok"])
    z1, p1 = _tf_mount(bags["off"])
    assert z0 == pytest.approx(true.z) and p0 == pytest.approx(true.tilt_deg, abs=1e-6)
    assert z1 - z0 == pytest.approx(0.25) and p1 - p0 == pytest.approx(10.0, abs=1e-6)
    assert _gt(bags["ok"]) == _gt(bags["off"])
    with rosbag.Bag(str(bags["ok"])) as a, rosbag.Bag(str(bags["off"])) as b:
        da = [m.data for _, m, _ in a.read_messages([TOPICS.depth])]
        db = [m.data for _, m, _ in b.read_messages([TOPICS.depth])]
    assert da == db


@pytest.mark.parametrize("split", scenarios.SPLITS)
def test_close_upper_body_distance_range(tmp_path, split):
    _, _, plan, opt = short_bag(tmp_path, "close_upper_body", split, 9.0, 2.0)
    seq = generate.Sequence(plan, opt)
    close = 0
    for k in range(len(plan.cam_times)):
        _, _, people, f = seq.render(k)
        v = f.people[0]
        if v.in_view and v.centroid_camera and v.centroid_camera[2] < 1.2:
            assert v.centroid_camera[2] > 0.5
            close += 1
    assert close >= 4
