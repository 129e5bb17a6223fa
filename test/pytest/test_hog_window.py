"""The trainer's window crop must match src/core/hog_classifier.cpp (same cases as
test/gtest/test_hog_classifier.cpp), or the shipped SVM sees other crops than it learnt."""

from pathlib import Path

import cv2
import numpy as np
from pdt_hog.window import (
    DEPTH_CODE,
    PersonWindow,
    depth_code,
    extract_window,
    make_hog,
    train_linear_svm,
)

ROOT = Path(__file__).resolve().parents[2]


def test_body_spans_the_window_body_rows():
    img = np.zeros((480, 640, 3), np.uint8)
    img[100:340, 300:340] = 255
    win = extract_window(img, PersonWindow(320.0, 100.0, 340.0))
    assert win.shape == (128, 64, 3)
    gray = cv2.cvtColor(win, cv2.COLOR_BGR2GRAY)
    assert gray[12, 32] < 30 and gray[116, 32] < 30 and gray[64, 20] < 30
    assert gray[20, 32] > 220 and gray[108, 32] > 220


def test_cut_body_is_border_replicated():
    img = np.zeros((480, 640, 3), np.uint8)
    img[400:] = 200
    win = extract_window(img, PersonWindow(320.0, 200.0, 680.0), search_px=8)
    assert win.shape == (144, 80, 3)
    assert win[143, 40, 0] == 200


def test_hog_parameters_are_the_default_people_detectors():
    hog, ref = make_hog(), cv2.HOGDescriptor()
    assert hog.getDescriptorSize() == ref.getDescriptorSize() == 3780
    assert hog.gammaCorrection == ref.gammaCorrection
    assert hog.L2HysThreshold == ref.L2HysThreshold and hog.nbins == ref.nbins


def test_linear_svm_separates_and_is_deterministic():
    rng = np.random.default_rng(0)
    x = np.vstack([rng.normal(1, 1, (200, 5)), rng.normal(-1, 1, (300, 5))])
    y = np.concatenate([np.ones(200), -np.ones(300)])
    w, b = train_linear_svm(x, y, 1e-3)
    assert np.mean(np.sign(x @ w + b) == y) > 0.9
    w2, b2 = train_linear_svm(x, y, 1e-3)
    assert np.array_equal(w, w2) and b == b2


def test_extra_training_variants_are_new_seeds_of_the_training_split(tmp_path):
    import argparse
    import re

    import pytest
    import train_hog_svm
    from pdt_synth import scenarios

    names = ["sitting", "demo"]
    for n in names:
        (tmp_path / f"{n}_train.bag").touch()
        for k in (1, 2):
            (tmp_path / f"{n}_s{scenarios.seed_of(n, 'train') + k}.bag").touch()
    args = argparse.Namespace(bags=str(tmp_path), generate=False, rate=2.0)
    paths = train_hog_svm.ensure_bags(args, names, extra_seeds=2)
    assert [p.name for p in paths[:3]] == [
        "sitting_train.bag", f"sitting_s{scenarios.seed_of('sitting', 'train') + 1}.bag",
        f"sitting_s{scenarios.seed_of('sitting', 'train') + 2}.bag"]
    seeds = {int(m.group(1)) for p in paths if (m := re.search(r"_s(\d+)$", p.stem))}
    library = {scenarios.seed_of(n, s) for n in scenarios.LIBRARY for s in ("train", "eval")}
    assert len(seeds) == 4 and not seeds & library
    assert max(seeds) < scenarios.SEED_BASE["eval"]
    (tmp_path / "walk_by_train.bag").touch()
    with pytest.raises(SystemExit, match=r"walk_by_s\d+\.bag"):  # a missing variant fails
        train_hog_svm.ensure_bags(args, ["walk_by"], extra_seeds=1)


def test_depth_code_is_the_cpp_one():
    """Same cases as test_hog_classifier.cpp's HogDepthCode.DisparityBetweenNearAndFar."""
    z = np.array([[0.4, 0.5, 2.0, 8.0, 10.0, 0.2, np.nan]], np.float32)
    assert depth_code(z, 0.5, 8.0, 0.3).tolist() == [[255, 255, 51, 0, 0, 0, 0]]
    assert depth_code(np.zeros((2, 3), np.float32)).dtype == np.uint8


def test_depth_model_file_carries_the_trainers_code():
    fs = cv2.FileStorage(str(ROOT / "models" / "hog_svm_depth.yml"), cv2.FILE_STORAGE_READ)
    assert fs.getNode("cue").string() == "depth"
    for key, value in DEPTH_CODE.items():
        assert abs(fs.getNode(f"depth_code_{key}").real() - value) < 1e-6, key
    assert fs.getNode("detector").mat().size == make_hog().getDescriptorSize() + 1
    fs.release()
