"""Renderer tests: geometry, visibility bookkeeping, determinism, splits."""

import math

import numpy as np
import pytest
from pdt_synth.body import sample_body
from pdt_synth.lighting import lighting_at
from pdt_synth.render import FrameRenderer, camera_pose_world
from pdt_synth.types import CameraMount, Intrinsics, PersonState
from pdt_synth.world import make_flat


@pytest.fixture(scope="module")
def world():
    return make_flat(0)


@pytest.fixture(scope="module")
def renderer(world):
    return FrameRenderer(world)


def _person(x, y, heading=math.pi, posture="stand", seed=0, split="train"):
    body = sample_body(np.random.default_rng(seed), split)
    return PersonState(0, body, x, y, heading, 0.0, 0.0, posture)


def _render(renderer, world, pose, people, seed=0, profile="normal"):
    light = lighting_at(world, 5.0, profile, pose[:2])
    return renderer.render(pose, people, light, np.random.default_rng(seed))


def _world_points(frame, pose, mask, mount=None):
    K = Intrinsics()
    mount = mount or CameraMount()
    v, u = np.nonzero(mask)
    z = frame.depth_true[v, u].astype(float)
    pc = np.stack([(u - K.cx) / K.fx * z, (v - K.cy) / K.fy * z, z, np.ones_like(z)])
    return (camera_pose_world(pose, mount) @ pc)[:3].T


def test_camera_pose_convention():
    t = camera_pose_world((1.0, 2.0, math.pi / 2), CameraMount(tilt_deg=0.0))
    np.testing.assert_allclose(t[:3, 3], [1.0, 2.1, 1.1], atol=1e-9)
    np.testing.assert_allclose(t[:3, 2], [0.0, 1.0, 0.0], atol=1e-9)  # optical z = heading
    np.testing.assert_allclose(t[:3, 1], [0.0, 0.0, -1.0], atol=1e-9)  # optical y = down
    tilted = camera_pose_world((0.0, 0.0, 0.0), CameraMount(tilt_deg=10.0))
    assert tilted[2, 2] == pytest.approx(-math.sin(math.radians(10.0)))


def test_person_points_at_ground_position(renderer, world):
    pose, px, py = (1.0, 1.8, 0.0), 4.6, 1.8
    f = _render(renderer, world, pose, [_person(px, py)])
    mask = f.labels == 0
    assert mask.sum() > 2000
    pts = _world_points(f, pose, mask)
    dist = np.hypot(pts[:, 0] - px, pts[:, 1] - py)
    assert np.percentile(dist, 99) < 0.3
    assert dist.max() < 0.4
    assert pts[:, 2].min() < 0.08 and 1.45 < pts[:, 2].max() < 2.0  # feet on floor, head up
    # depth/labels consistent: every label pixel has a finite true depth
    assert np.isfinite(f.depth_true[mask]).all()
    cen = np.array(f.people[0].centroid_camera)
    assert 3.0 < cen[2] < 3.6


def test_visible_fraction_full_vs_behind_couch(renderer, world):
    full = _render(renderer, world, (1.0, 1.8, 0.0), [_person(4.6, 1.8)]).people[0]
    assert full.in_view and full.visible_fraction > 0.97
    x, y = world.waypoints["living_behind_couch"]
    hidden = _render(renderer, world, (2.5, 0.6, math.pi / 2),
                     [_person(x, y, -math.pi / 2)]).people[0]
    assert hidden.in_view
    assert hidden.visible_fraction < 0.75
    # the couch hides the legs: the visible part is the upper body
    assert hidden.bbox[1] + hidden.bbox[3] < 330


def test_visible_fraction_counts_image_border(renderer, world):
    view = _render(renderer, world, (3.6, 1.8, 0.0), [_person(4.6, 1.8)]).people[0]
    assert view.in_view and view.visible_fraction < 0.8  # 1 m away: head and feet cut off
    out = _render(renderer, world, (1.0, 1.8, math.pi), [_person(4.6, 1.8)]).people[0]
    assert not out.in_view and out.visible_fraction == 0.0 and out.bbox is None


def test_labels_index_people_list(renderer, world):
    people = [_person(4.6, 1.2, seed=1), _person(4.8, 2.4, seed=2)]
    people[1].person_id = 17  # labels index the list, not person_id
    f = _render(renderer, world, (1.0, 1.8, 0.0), people)
    assert set(np.unique(f.labels)) == {-1, 0, 1}
    assert f.labels.dtype == np.int16 and f.depth_mm.dtype == np.uint16
    assert f.bgr.shape == (480, 640, 3) and f.bgr.dtype == np.uint8
    left, right = f.people[0].bbox, f.people[1].bbox
    assert left[0] > right[0]  # y = 1.2 is to the right of y = 2.4 when looking along +x


def test_deterministic(renderer, world):
    people = [_person(4.6, 1.8), _person(4.0, 1.0, 0.5, "walk", seed=3)]
    people[1].speed, people[1].gait_phase = 1.0, 1.3
    a = _render(renderer, world, (1.0, 1.8, 0.1), people, seed=42, profile="change")
    b = _render(renderer, world, (1.0, 1.8, 0.1), people, seed=42, profile="change")
    for name in ("bgr", "depth_mm", "depth_true", "labels"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    c = _render(renderer, world, (1.0, 1.8, 0.1), people, seed=43, profile="change")
    assert not np.array_equal(a.bgr, c.bgr)  # the rng does drive the sensor noise


def test_projector_shadow_left_of_person(renderer, world):
    f = _render(renderer, world, (1.0, 1.8, 0.0), [_person(3.0, 1.8)])
    mask = f.labels == 0
    rows = np.nonzero(mask.sum(axis=1) > 20)[0]
    rows = rows[(rows > 150) & (rows < 300)]  # torso rows, wall behind
    left_zero, right_zero = [], []
    for v in rows:
        us = np.nonzero(mask[v])[0]
        left_zero.append(np.mean(f.depth_mm[v, us.min() - 9:us.min() - 2] == 0))
        right_zero.append(np.mean(f.depth_mm[v, us.max() + 3:us.max() + 10] == 0))
    assert np.mean(left_zero) > 0.8
    # the far wall also has (calibrated) signal dropout patches, on both sides alike
    assert np.mean(right_zero) < np.mean(left_zero) - 0.4


def test_train_eval_palettes_disjoint():
    rng = np.random.default_rng(0)
    tr = [sample_body(rng, "train") for _ in range(400)]
    ev = [sample_body(rng, "eval") for _ in range(400)]
    for attr in ("shirt_bgr", "pants_bgr", "shirt_texture"):
        assert not ({getattr(b, attr) for b in tr} & {getattr(b, attr) for b in ev}), attr
    for b in tr + ev:
        assert 1.50 <= b.height <= 1.95
    with pytest.raises(ValueError):
        sample_body(rng, "test")


def test_sitting_person_hip_height(renderer, world):
    x, y = world.waypoints["couch_seat_1"]
    hd = world.seat_headings["couch_seat_1"]
    pose = (x, 0.5, math.pi / 2)
    f = _render(renderer, world, pose, [_person(x, y, hd, "sit")])
    pts = _world_points(f, pose, f.labels == 0)
    assert 1.0 < pts[:, 2].max() < 1.45  # seated head height
    thighs = pts[(pts[:, 2] > 0.45) & (pts[:, 2] < 0.62)]
    assert len(thighs) > 200
    assert thighs[:, 1].min() < y - 0.25  # horizontal thighs reach forward (-y) of the seat


def test_waypoints_documented_and_free(world):
    import pdt_synth.world as wmod

    for name, (x, y) in world.waypoints.items():
        assert name.split("_")[0] in wmod.__doc__ or name in wmod.__doc__, name
        if name in world.seat_headings:
            continue
        assert world.is_free(x, y, 0.15), name
    assert not world.is_free(2.5, 2.5, 0.2)  # the couch
    assert not world.is_free(6.0, 1.0, 0.1)  # the living/kitchen wall
    assert world.bounds == (0.0, 0.0, 10.0, 8.0)


def test_lighting_profiles(renderer, world):
    pose = (4.5, 0.9, 2.3)
    normal = _render(renderer, world, pose, [], profile="normal").bgr.mean()
    dim = _render(renderer, world, pose, [], profile="dim").bgr.mean()
    assert dim < 0.85 * normal  # auto-exposure cannot fully compensate the evening
    # bright side vs dim side of the flat under the same profile
    from pdt_synth.lighting import illumination_at

    assert illumination_at(world, 5.0, "normal", 4.4, 2.2) > 3 * illumination_at(
        world, 5.0, "normal", 3.0, 6.8)
    # 'change' really changes within a sequence
    totals = [sum(li[3] for li in lighting_at(world, t, "change", pose[:2]).lights)
              for t in np.arange(0.0, 60.0, 2.0)]
    assert max(totals) > 1.5 * min(totals)


def test_auto_exposure_lags_about_one_second(world):
    from pdt_synth.lighting import ExposureState

    # walking from the bright living room into the dim hall: the target jumps at t = 0
    st = ExposureState()
    for t in np.arange(-3.0, -0.01, 1 / 30):
        lighting_at(world, t, "normal", (4.4, 2.2), st)
    start = st.exposure
    target = lighting_at(world, 0.0, "normal", (3.0, 5.1)).exposure
    assert target > 1.5 * start
    exps = [lighting_at(world, t, "normal", (3.0, 5.1), st).exposure
            for t in np.arange(0.0, 5.01, 1 / 30)]
    frac = (np.array(exps) - start) / (target - start)
    assert frac[15] < 0.5  # after 0.5 s not there yet
    assert 0.5 < frac[30] < 0.8  # ~63 % after 1 s
    assert frac[-1] > 0.98
