"""The ISR GT message loses ~30% of frames in bursts and sometimes reports the stereo
system's failure value (x > 8, y < -4), like the real dataset."""

import numpy as np
import rosbag
from pdt_synth import gt
from pdt_synth.bagio import TOPICS
from seqgen import short_bag


def test_about_30_percent_unavailable_in_bursts_over_a_long_sequence():
    n, rate = 10 * 60 * 15, 15.0
    for seed in range(3):
        av = gt.availability(n, rate, gt.GtDropouts(), np.random.default_rng(seed))
        missing = ~(av.found_person & av.found_robot)
        assert 0.2 <= missing.mean() <= 0.4
        runs = gt.runs(missing)
        assert np.mean([b - a for a, b in runs]) > 4  # bursts, not salt-and-pepper
        fail = ~np.isnan(av.failure_xy[:, 0])
        assert fail.any() and not (fail & av.found_person).any()
        assert (av.failure_xy[fail, 0] > 8).all() and (av.failure_xy[fail, 1] < -4).all()


def test_isr_messages_in_a_bag(tmp_path):
    path, summary, plan, _ = short_bag(tmp_path, "walk_by", "eval", 4.0, 15.0, seed=77)
    with rosbag.Bag(str(path)) as b:
        msgs = [m for _, m, _ in b.read_messages([TOPICS.isr_gt])]
        truth = [m for _, m, _ in b.read_messages([TOPICS.persons_gt])]
    found = np.array([m.foundperson and m.foundMBOT for m in msgs])
    assert summary.gt_available == found.mean()
    for k, (m, t) in enumerate(zip(msgs, truth, strict=True)):
        assert m.LeftFilename == f"left_{k:06d}.png" and m.RightFilename == f"right_{k:06d}.png"
        p = m.posePerson.pose.position
        if m.foundperson:  # valid GT equals the exact GT of the target person (world frame)
            assert (p.x, p.y) == (t.persons[0].position_world.x, t.persons[0].position_world.y)
        if m.foundMBOT:
            a, b = m.poseMBOT.pose, t.robot_pose_world
            assert (a.position.x, a.position.y, a.orientation.z, a.orientation.w) == \
                (b.position.x, b.position.y, b.orientation.z, b.orientation.w)
        if not m.foundperson:
            assert (p.x > 8 and p.y < -4) or (p.x, p.y) == (0.0, 0.0)
