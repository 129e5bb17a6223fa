"""Detection metrics of pdt_eval on hand-computed toy frames."""

import numpy as np
import pytest
from pdt_eval import detection as D


def four_frames():
    return [
        # 0: one visible person, a detection 0.1 m off: RI, TP
        D.frame(0, [[2.1, 0.0]], [[2.0, 0.0]], [0.8]),
        # 1: visible person, the only detection 2 m away: RI, FP, not TP
        D.frame(1, [[4.0, 0.0]], [[2.0, 0.0]], [0.8]),
        # 2: the person is fully hidden (vis 0): not RI; a detection there is an FP
        D.frame(2, [[2.0, 0.0]], [[2.0, 0.0]], [0.0]),
        # 3: a sliver of the person visible (still RI, as in the paper); one detection on
        #    it and one on nothing: TP and FP at once
        D.frame(3, [[2.0, 0.3], [5.0, 5.0]], [[2.0, 0.0]], [0.05]),
    ]


def test_frame_level_counts_on_a_four_frame_toy_case():
    r = D.frame_level(four_frames())
    assert (r["frames"], r["RI"], r["TP"], r["FP"], r["TP_and_FP"], r["FP_in_RI"]) == \
        (4, 3, 2, 3, 1, 2)
    assert r["precision"] == pytest.approx(2 / 5)
    assert r["recall"] == pytest.approx(2 / 3)


def test_frame_level_match_radius_is_inclusive_and_strict_beyond():
    near = D.frame(0, [[2.5, 0.0]], [[2.0, 0.0]], [1.0])
    far = D.frame(0, [[2.51, 0.0]], [[2.0, 0.0]], [1.0])
    assert D.frame_level([near])["TP"] == 1
    assert D.frame_level([far])["TP"] == 0 and D.frame_level([far])["FP"] == 1


def test_out_of_view_person_is_not_relevant():
    f = D.frame(0, [], [[2.0, 0.0]], [0.5], gt_in_view=np.array([False]))
    assert D.frame_level([f])["RI"] == 0


def test_known_false_positive_duplicate_detection_per_instance_but_not_per_frame():
    f = D.frame(0, [[1.1, 0.0], [0.9, 0.05]], [[1.0, 0.0]], [1.0])
    inst = D.instance_level([f])
    assert (inst["TP"], inst["FP"], inst["FN"]) == (1, 1, 0)
    assert inst["precision"] == 0.5 and inst["recall"] == 1.0
    assert D.frame_level([f])["FP"] == 0  # the person was detected: not a frame FP


def test_known_miss_and_dont_care_person():
    # person A (vis 0.9) detected, person B (vis 0.6) missed, person C (vis 0.05) detected
    f = D.frame(0, [[1.0, 0.1], [6.0, 0.0]], [[1.0, 0.0], [3.0, 1.0], [6.0, 0.2]],
                [0.9, 0.6, 0.05])
    inst = D.instance_level([f], min_vis=0.1)
    assert (inst["TP"], inst["FP"], inst["FN"], inst["ignored"]) == (1, 0, 1, 1)
    assert inst["recall"] == 0.5 and inst["precision"] == 1.0
    rb = inst["recall_by_visibility"]
    assert rb["full (>=0.8)"]["recall"] == 1.0
    assert rb["partial (0.4-0.8)"]["recall"] == 0.0
    assert rb["sliver (<0.1)"] == dict(n=1, detected=1, recall=1.0)


def test_one_to_one_assignment_is_optimal_not_greedy():
    # d0 is 0.4 m from both persons, d1 only near g0: a greedy d0->g0 would leave d1 as FP
    f = D.frame(0, [[0.4, 0.0], [0.1, 0.0]], [[0.0, 0.0], [0.8, 0.0]], [1.0, 1.0])
    inst = D.instance_level([f])
    assert (inst["TP"], inst["FP"], inst["FN"]) == (2, 0, 0)


def test_iou_view_and_by_layer():
    gt_box = np.array([[100, 100, 50, 150]], float)
    det_box = np.array([[105, 100, 50, 150], [300, 100, 50, 150]], float)  # IoU 0.818, 0
    f = D.frame(0, [[1.0, 0.0], [1.05, 0.0]], [[1.0, 0.0]], [1.0], det_box=det_box,
                gt_box=gt_box, det_layer=["hog", "haar"])
    iou = D.instance_level([f], mode="iou")
    assert (iou["TP"], iou["FP"]) == (1, 1)
    assert iou["by_layer"] == {"hog": dict(tp=1, fp=0, ignored=0),
                               "haar": dict(tp=0, fp=1, ignored=0)}
    assert D.iou_matrix(det_box[:1], gt_box)[0, 0] == pytest.approx(45 * 150 / (2 * 7500 - 6750))


def test_combine_pools_counts():
    a = D.frame_level(four_frames())
    res = [dict(frame_level=a, frames=dict(evaluated_frames=4),
                instance_dist=D.instance_level(four_frames()),
                instance_iou=D.instance_level([], mode="iou"))] * 2
    c = D.combine(res)
    assert c["frame_level"]["RI"] == 6 and c["frame_level"]["precision"] == pytest.approx(0.4)
