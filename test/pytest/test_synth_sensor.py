"""The calibrated sensor model reproduces what the real frames show (sensor_calibration.yaml):
noise law, correlated grain, dropout in patches plus a border band, few single holes."""

import numpy as np
import pytest
from pdt_synth import depthstats as ds
from pdt_synth.kinect import DEFAULT_KINECT, KinectDepthModel, load_calibration

H, W, FX = 480, 640, 525.0


@pytest.fixture(scope="module")
def model():
    return KinectDepthModel(FX, H, W)


def test_calibration_file_is_read():
    cal = load_calibration()
    assert cal, "scripts/pdt_synth/sensor_calibration.yaml missing or empty"
    for k, v in cal.items():
        assert getattr(DEFAULT_KINECT, k) == pytest.approx(v)


def _plane(model, z0, seed=0, albedo=1e6):
    yy, xx = np.mgrid[0:H, 0:W]
    z = (z0 / (1.0 - 0.47 * (xx - W / 2) / FX - 0.27 * (yy - H / 2) / FX)).astype(np.float32)
    tab = model.material_table(np.array([0.0]), np.array([albedo]))
    d = model(z, np.full((H, W), 0.85, np.float32), np.zeros((H, W), np.int16), tab,
              np.random.default_rng(seed))
    return ds.mm_to_m(d)


@pytest.mark.parametrize("z0", [2.5, 3.5, 4.5])
def test_planar_noise_follows_the_calibrated_law(model, z0):
    ns = ds.noise_stats([_plane(model, z0)])
    band = next(b for b in ds.BANDS if b[0] <= z0 < b[1])
    got = ns["bands"][band][0]
    law = model.p.sigma_a * z0 ** 2 + model.p.sigma_b
    step = z0 ** 2 / model.p.disparity_scale
    expect = np.sqrt(law ** 2 + step ** 2 / 12)  # noise plus quantisation
    assert expect * 0.6 < got < expect * 1.4, (got, expect)


def test_grain_is_correlated_like_the_real_frames(model):
    ns = ds.noise_stats([_plane(model, 2.5), _plane(model, 3.5, 1)])
    # real frames: lag-1 0.54-0.62, lag-3 0.15-0.22 (white noise: 0, 0)
    assert 0.4 < ns["lag1_h"] < 0.75 and 0.4 < ns["lag1_v"] < 0.75
    assert 0.05 < ns["lag3_h"] < 0.35 and 0.05 < ns["lag3_v"] < 0.35
    # anisotropy stays bounded by the fitted widths
    ratio = ns["lag1_v"] / ns["lag1_h"]
    sx, sy = model.p.coarse_sigma_x, model.p.coarse_sigma_y
    assert (ratio > 1.0) == (sy > sx) or abs(ratio - 1.0) < 0.1


def test_border_band_and_patchy_dropout(model):
    z = np.full((H, W), 3.0, np.float32)
    z[:, :320] = 6.0  # far half: weak return
    tab = model.material_table(np.array([0.0]), np.array([0.4]))
    d = model(z, np.full((H, W), 0.9, np.float32), np.zeros((H, W), np.int16), tab,
              np.random.default_rng(0))
    st = ds.invalid_stats(ds.mm_to_m(d))
    assert st["border"] > 0.85  # registration band
    p = model.p
    assert abs(st["widths"]["left"] - p.border_left) <= 3
    assert abs(st["widths"]["right"] - p.border_right) <= 3
    assert st["single"] < 0.01  # no scattered single-pixel holes
    assert st["big_blobs"] > 0.8  # holes come in patches
    inner = d[40:-40, 50:-50]
    far, near = inner[:, :270], inner[:, 270:]
    assert np.mean(far == 0) > 3 * np.mean(near == 0)
    assert 0.05 < st["invalid"] < 0.6


def test_dropout_patches_stay_put_for_a_still_camera(model):
    z = np.full((H, W), 5.5, np.float32)
    tab = model.material_table(np.array([0.0]), np.array([0.3]))
    args = (z, np.full((H, W), 0.9, np.float32), np.zeros((H, W), np.int16), tab)
    a = model(*args, np.random.default_rng(1), yaw=0.3) == 0
    b = model(*args, np.random.default_rng(2), yaw=0.3) == 0
    assert np.mean(a == b) > 0.97
