"""Kinect v1 sensor model tests on synthetic true-depth images."""

import numpy as np
import pytest
from pdt_synth.kinect import KinectDepthModel, KinectParams, RgbSensorModel

H, W, FX = 480, 640, 525.0


@pytest.fixture(scope="module")
def model():
    return KinectDepthModel(FX, H, W)


def _run(model, depth, ir_dropout=0.0, cos=1.0, seed=0, albedo=1.0):
    depth = depth.astype(np.float32)
    cos_inc = np.full((H, W), cos, np.float32)
    mat = np.zeros((H, W), np.int16)
    tab = model.material_table(np.array([ir_dropout]), np.array([albedo]))
    return model(depth, cos_inc, mat, tab, np.random.default_rng(seed))


def _inner(d):
    """The image without the registration border bands."""
    return d[40:-40, 50:-50]


def test_range_limits(model):
    z = np.tile(np.linspace(0.2, 10.0, W), (H, 1))
    d = _run(model, z)
    assert d.dtype == np.uint16
    assert np.all(d[:, z[0] < 0.49] == 0)
    assert np.all(d[:, z[0] > 8.05] == 0)
    inside = (z[0] > 0.55) & (z[0] < 4.0)
    assert np.mean(_inner(d)[:, inside[50:-50]] > 0) > 0.97
    assert np.all(d[d > 0] >= 500) and np.all(d[d > 0] <= 8000)
    assert np.all(_run(model, np.full((H, W), np.inf)) == 0)


def _wall_error(model, z0, seed=0):
    d = _inner(_run(model, np.full((H, W), z0), seed=seed, albedo=1e6)).astype(float) / 1000.0
    valid = d > 0
    return d[valid] - z0, valid.mean()


def test_noise_grows_with_z_squared(model):
    e2, _ = _wall_error(model, 2.0)
    e4, _ = _wall_error(model, 4.0)
    s2, s4 = e2.std(), e4.std()
    ratio = s4 / s2
    assert 3.2 < ratio < 5.0, ratio  # ~ (4/2)^2
    # the calibrated law sigma_a z^2 + sigma_b (plus the disparity quantisation on top)
    a = model.p.sigma_a * 4 + model.p.sigma_b
    assert a * 0.9 < s2 < a * 1.6
    assert abs(e2.mean()) < 0.003 and abs(e4.mean()) < 0.012


def test_disparity_quantisation_step_grows(model):
    for z0 in (2.0, 5.0):
        vals = np.unique(_run(model, np.full((H, W), z0), albedo=1e6))
        vals = vals[vals > 0].astype(float) / 1000.0
        steps = np.diff(vals)
        expect = z0 ** 2 / model.p.disparity_scale  # one disparity index
        assert np.median(steps) == pytest.approx(expect, rel=0.25)


def test_projector_shadow_band_left_of_foreground(model):
    z = np.full((H, W), 4.0)
    z[:, 300:400] = 1.5  # a foreground slab
    d = _run(model, z, albedo=1e6)[40:-40]
    width = FX * 0.075 * (1 / 1.5 - 1 / 4.0)  # ~16.4 px
    band = d[:, 300 - int(width) + 1:300]
    assert np.mean(band == 0) > 0.97
    assert np.mean(d[:, 300 - int(width) - 6:300 - int(width) - 2] == 0) < 0.1
    assert np.mean(d[:, 402:420] == 0) < 0.1  # nothing on the far side
    flipped = KinectDepthModel(FX, H, W, KinectParams(projector_side=-1.0), bank=model.bank)
    d2 = _run(flipped, z, albedo=1e6)[40:-40]
    assert np.mean(d2[:, 401:400 + int(width)] == 0) > 0.97


def test_material_dropout_and_grazing(model):
    z = np.full((H, W), 2.0)
    frac = np.mean(_inner(_run(model, z, ir_dropout=0.5)) == 0)
    assert 0.35 < frac < 0.65
    assert np.mean(_run(model, z, ir_dropout=1.0) == 0) == 1.0
    assert np.mean(_inner(_run(model, z + 1.0, cos=0.02)) == 0) > 0.5  # grazing: weak return
    assert np.mean(_inner(_run(model, z, cos=0.9)) == 0) < 0.02
    # dark and far surfaces lose depth too (weak IR return), bright near ones do not
    assert np.mean(_inner(_run(model, z + 2.0, albedo=0.0)) == 0) > \
        np.mean(_inner(_run(model, z + 2.0, albedo=1.0)) == 0) + 0.05
    assert np.mean(_inner(_run(model, np.full((H, W), 7.0), albedo=0.3)) == 0) > 0.3


def test_rgb_saturation_noise_and_determinism():
    rgb = RgbSensorModel(H, W)
    rad = np.full((H, W, 3), 0.2, np.float32)
    a = rgb(rad, 1.0, np.random.default_rng(1))
    assert a.dtype == np.uint8 and a.shape == (H, W, 3)
    assert np.array_equal(a, rgb(rad, 1.0, np.random.default_rng(1)))
    assert np.mean(rgb(rad, 20.0, np.random.default_rng(1)) == 255) > 0.9  # clipping
    dark = np.full((H, W, 3), 0.02, np.float32)
    centre = (slice(200, 280), slice(280, 360))
    low_gain = rgb(dark * 10, 1.0, np.random.default_rng(2))[centre].astype(float)
    high_gain = rgb(dark, 10.0, np.random.default_rng(2))[centre].astype(float)
    assert abs(low_gain.mean() - high_gain.mean()) < 3
    assert high_gain.std() > 1.5 * low_gain.std()  # amplified sensor noise in the dark
