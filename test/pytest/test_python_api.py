"""The Python module (issue 13): `import pdt` from the venv, the shipped config, the same
detections as the C++ runner on the same frames, the tracker's ids through a crossing, and
every error path. Needs the built workspace (scripts/test.sh builds it first)."""

import csv
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from pdt_real import importer, paths, sources
from seqgen import short_bag

REPO = Path(__file__).resolve().parents[2]
RUNNER = REPO / ".ws" / "devel" / "lib" / "pdt" / "pdt_offline"

try:
    import pdt
except ImportError as e:  # not built: a failure under CI, a skip by hand
    if os.environ.get("CI"):
        raise
    pytest.skip(f"pdt module not built: {e}", allow_module_level=True)


@pytest.fixture(scope="module")
def detector():
    return pdt.PersonDetector.from_config()


@pytest.fixture(scope="module")
def five_people():
    return sources.read_pcd(paths.require_real_data() / "five_people.pcd")


def camera_of(frame):
    h, w = frame.depth_m.shape
    return pdt.Camera(*frame.K, w, h)


def run_runner(bag: Path, out: Path) -> list[dict]:
    if not RUNNER.is_file():
        pytest.fail(f"{RUNNER} not built")
    r = subprocess.run([str(RUNNER), str(bag), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    with open(out / "detections.csv") as f:
        return list(csv.DictReader(f))


def assert_same(rows: list[dict], frame_index: int, persons) -> None:
    mine = [r for r in rows if int(r["frame"]) == frame_index and r["layer"] != "depth"]
    assert len(mine) == len(persons), (frame_index, mine, persons)
    for row, p in zip(mine, persons, strict=False):
        assert row["layer"] == p.layer
        assert float(row["confidence"]) == pytest.approx(p.confidence, abs=1e-3)
        np.testing.assert_allclose([float(row[k]) for k in ("x", "y", "z")],
                                   p.position_base, atol=1e-3)
        np.testing.assert_allclose([float(row[k]) for k in ("cam_x", "cam_y", "cam_z")],
                                   p.position_camera, atol=1e-3)
        assert tuple(int(row[k]) for k in ("bbox_x", "bbox_y", "bbox_w", "bbox_h")) == p.bbox


# ------------------------------------------------------------------ same as the runner

@pytest.mark.parametrize("stem", ["five_people", "uc3m_david_arnaud3", "uc3m_empty_lab"])
def test_same_detections_as_the_runner_on_real_frames(stem, detector, tmp_path):
    data = paths.require_real_data()
    loaders = {s: load for s, _, load in importer.samples(data)}
    frame = loaders[stem]()
    bag = tmp_path / f"{stem}.bag"
    importer.write_bag(bag, frame, [], repeat=3)
    rows = run_runner(bag, tmp_path / "run")
    det = pdt.PersonDetector.from_config()  # a fresh floor tracker, as the runner's
    t0 = frame.stamp_ns if frame.stamp_ns else importer.T0_NS
    found = 0
    for i in range(3):
        stamp_ns = t0 + int(round(i * 1e9 / importer.RATE_HZ))
        persons = det.detect(frame.bgr, importer.depth_mm(frame.depth_m), camera_of(frame),
                             stamp=stamp_ns * 1e-9)
        assert_same(rows, i, persons)
        found += len(persons)
    if stem != "uc3m_empty_lab":
        assert found > 0, "the comparison must cover detections"


@pytest.mark.parametrize("stem", ["no_people_desk", "office_no_people", "uc3m_empty_lab"])
def test_nobody_on_the_real_no_person_frames(stem):
    """Issue 8's no-person target, shipped config: no detection on the REAL frames without
    people (uc3m_empty_lab holds a humanoid robot, 1.3 m tall: a seated height, with a head
    on shoulders), over 3 frames of one floor tracker."""
    data = paths.require_real_data()
    frame = {s: load for s, _, load in importer.samples(data)}[stem]()
    det = pdt.PersonDetector.from_config()
    t0 = frame.stamp_ns if frame.stamp_ns else importer.T0_NS
    for i in range(3):
        persons = det.detect(frame.bgr, importer.depth_mm(frame.depth_m), camera_of(frame),
                             stamp=(t0 + int(round(i * 1e9 / importer.RATE_HZ))) * 1e-9)
        assert persons == [], f"{stem} frame {i}: {persons}"


def _tf_matrix(tr):
    q, v = tr.transform.rotation, tr.transform.translation
    x, y, z, w = q.x, q.y, q.z, q.w
    t = np.eye(4)
    t[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    t[:3, 3] = (v.x, v.y, v.z)
    return t


def _bag_frames(bag: Path):
    """(bgr, depth uint16, Camera, stamp s) per synthetic frame, and the mounting from
    /tf_static (base_link <- the depth image's frame), as the runner looks it up."""
    import rosbag
    from pdt_eval.gt import decode_image
    from pdt_synth.bagio import TOPICS

    rgb, depth, info, parent = {}, {}, {}, {}
    with rosbag.Bag(str(bag)) as b:
        for topic, m, _ in b.read_messages(topics=[TOPICS.rgb, TOPICS.depth, TOPICS.depth_info,
                                                   TOPICS.tf_static]):
            if topic == TOPICS.tf_static:
                for tr in m.transforms:
                    parent[tr.child_frame_id] = (tr.header.frame_id, _tf_matrix(tr))
                continue
            ns = m.header.stamp.to_nsec()
            if topic == TOPICS.rgb:
                rgb[ns] = decode_image(m)
            elif topic == TOPICS.depth_info:
                info[ns] = pdt.Camera(m.K[0], m.K[4], m.K[2], m.K[5], m.width, m.height)
            else:
                assert m.encoding == "16UC1"
                depth[ns] = np.frombuffer(m.data, np.uint16).reshape(m.height, m.width)
                frame_id = m.header.frame_id
    T, f = np.eye(4), frame_id
    while f != "base_link":
        f, T_parent = parent[f]
        T = T_parent @ T
    frames = [(rgb[ns], depth[ns], info[ns], ns * 1e-9) for ns in sorted(depth)]
    return frames, pdt.Mounting.from_matrix(T)


def test_same_detections_as_the_runner_on_a_generated_sequence(tmp_path):
    bag, *_ = short_bag(tmp_path, "three_people", "eval", duration=2.0, rate=15.0, seed=3)
    rows = run_runner(bag, tmp_path / "run")
    frames, mounting = _bag_frames(bag)
    det = pdt.PersonDetector.from_config()
    n = 0
    for i, (bgr, depth, camera, stamp) in enumerate(frames):
        persons = det.detect(bgr, depth, camera, mounting, stamp=stamp)
        assert_same(rows, i, persons)
        n += len(persons)
    assert len(frames) == 30 and n >= 10, (len(frames), n)


def test_float_metres_give_the_same_persons_as_millimetres(detector, five_people):
    cam = camera_of(five_people)
    mm = importer.depth_mm(five_people.depth_m)
    a = pdt.PersonDetector.from_config().detect(five_people.bgr, mm, cam, stamp=1.0)
    metres = np.where(mm > 0, mm.astype(np.float32) / 1000.0, np.nan).astype(np.float32)
    b = pdt.PersonDetector.from_config().detect(five_people.bgr, metres, cam, stamp=1.0)
    assert len(a) == len(b) == 5
    for p, q in zip(a, b, strict=False):
        np.testing.assert_allclose(p.position_camera, q.position_camera, atol=1e-4)
        assert p.bbox == q.bbox


def test_frame_information(five_people):
    det = pdt.PersonDetector.from_config()
    r = det.detect(five_people.bgr, five_people.depth_m, camera_of(five_people), stamp=5.0)
    assert isinstance(r, list) and all(isinstance(p, pdt.Person) for p in r)
    assert r.floor["source"] == "fitted"
    # PCL's floor plane for this frame: about 1.27 m, 4.4 deg (issue 8); the prior disagrees.
    assert r.floor["camera_height"] == pytest.approx(1.27, abs=0.05)
    assert r.floor["prior_disagrees"]
    assert r.timings["detector"] > 0 and r.timings["call"] >= r.timings["detector"]
    assert r.n_accepted >= len(r) and r.frame == 0 and r.stamp == 5.0
    assert r.T_base_camera.shape == (4, 4)
    p = r[0]
    assert p.covariance.shape == (3, 3) and p.covariance[0, 0] > 0
    assert p.appearance.shape == (8, 8) and p.appearance.sum() == pytest.approx(1.0, abs=1e-4)
    assert p.extent == "full_body" and 1.4 < p.height < 2.0


def test_blobs_say_what_became_of_each(five_people):
    det = pdt.PersonDetector.from_config()
    plain = det.detect(five_people.bgr, five_people.depth_m, camera_of(five_people), stamp=1.0)
    assert all(b.head_shoulders is None for b in plain.blobs)
    r = det.detect(five_people.bgr, five_people.depth_m, camera_of(five_people), stamp=2.0,
                   explain=True)
    assert len(r.blobs) == r.n_blobs
    accepted = [b for b in r.blobs if b.accepted]
    assert len(accepted) == r.n_accepted
    assert all(b.rejection == "none" and math.isfinite(b.hog_score) for b in accepted)
    rejected = [b for b in r.blobs if not b.accepted]
    assert rejected and all(b.rejection != "none" and math.isnan(b.hog_score) for b in rejected)
    # Every person HOG found is an accepted blob scoring above the shipped threshold, and the
    # five standing people all show a head-and-shoulders profile in depth.
    for p in r:
        assert p.layer == "hog" and accepted[p.blob].hog_score > 0.6
        assert accepted[p.blob].head_shoulders["person"]
        assert tuple(p.bbox) == accepted[p.blob].bbox


def test_explain_draws_every_blob(tmp_path):
    r = subprocess.run([str(REPO / ".venv" / "bin" / "python"), "-m", "pdt_real.explain",
                        "--only", "five_people", "no_people_desk", "--out", str(tmp_path)],
                       cwd=REPO / "scripts", capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "five_people: 5 GT, 5 detected" in r.stdout
    assert "no_people_desk: 0 GT, 0 detected" in r.stdout
    assert (tmp_path / "five_people.png").stat().st_size > 50_000


def test_arrays_are_read_in_place(five_people):
    bgr = five_people.bgr
    assert pdt._core._bgr_view_address(bgr) == bgr.ctypes.data
    rows = bgr[::2]  # every other row: still packed pixels, a row stride of two rows
    assert pdt._core._bgr_view_address(rows) == rows.ctypes.data


def test_no_depth_at_all_gives_no_persons(five_people):
    det = pdt.PersonDetector.from_config()
    zeros = np.zeros((480, 640), np.uint16)
    nans = np.full((480, 640), np.nan, np.float32)
    assert len(det.detect(five_people.bgr, zeros, camera_of(five_people), stamp=1.0)) == 0
    assert len(det.detect(five_people.bgr, nans, camera_of(five_people), stamp=2.0)) == 0


# ------------------------------------------------------------------ tracker

def _walker(t, start, end, duration=4.0):
    a = min(max(t / duration, 0.0), 1.0)
    return np.asarray(start) + a * (np.asarray(end) - np.asarray(start))


def test_tracker_keeps_ids_through_a_crossing():
    tracker = pdt.Tracker.from_config()
    rng = np.random.default_rng(0)
    ids_before = ids_after = None
    for k in range(61):  # 4 s at 15 Hz: two people cross in an X at (3, 0) at t = 2 s
        t = k / 15.0
        a = _walker(t, (2.0, -1.2), (4.0, 1.2))
        b = _walker(t, (4.0, -1.2), (2.0, 1.2))
        persons = [pdt.Person(np.array([*p + rng.normal(0, 0.03, 2), 0.0], np.float32),
                              width=0.5, height=1.75) for p in (a, b)]
        tracks = [tr for tr in tracker.step(10.0 + t, (0.0, 0.0, 0.0), persons)
                  if tr.state != "tentative"]
        if k == 20:
            ids_before = _ids_by_side(tracks)
        if k == 60:
            ids_after = _ids_by_side(tracks)
    assert ids_before is not None and len(set(ids_before.values())) == 2
    # after the X, person a (started at x = 2) is at x = 4, person b at x = 2
    assert ids_after == {"near": ids_before["far"], "far": ids_before["near"]}, \
        (ids_before, ids_after)


def _ids_by_side(tracks):
    assert len(tracks) == 2, tracks
    s = sorted(tracks, key=lambda tr: tr.position[0])
    return {"near": s[0].id, "far": s[1].id}


def test_tracker_compensates_the_robot_turning():
    """A person standing still in the world, the robot turning on the spot: the track stays
    on the person in base_link as odometry turns, one id throughout."""
    tracker = pdt.Tracker.from_config()
    world = np.array([3.0, 0.5])
    ids = set()
    for k in range(45):
        yaw = 0.02 * k
        c, s = math.cos(yaw), math.sin(yaw)
        base = np.array([c * world[0] + s * world[1], -s * world[0] + c * world[1]])
        persons = [pdt.Person(np.array([*base, 0.0], np.float32), width=0.5, height=1.7)]
        tracks = [tr for tr in tracker.step(k / 15.0, (0.0, 0.0, yaw), persons)
                  if tr.state == "confirmed"]
        ids.update(tr.id for tr in tracks)
    assert len(ids) == 1 and len(tracks) == 1
    np.testing.assert_allclose(tracks[0].position, base, atol=0.05)
    assert tracker.engaged_id == tracks[0].id


def test_tracker_on_the_detector_output(five_people):
    det, tracker = pdt.PersonDetector.from_config(), pdt.Tracker.from_config()
    for k in range(6):
        persons = det.detect(five_people.bgr, five_people.depth_m, camera_of(five_people),
                             stamp=1.0 + k / 15.0)
        tracks = tracker.step(1.0 + k / 15.0, None, persons)  # field of view from `persons`
    assert sorted(tr.id for tr in tracks if tr.state == "confirmed") == [1, 2, 3, 4, 5]


# ------------------------------------------------------------------ error paths

@pytest.mark.parametrize("bgr, depth, match", [
    (np.zeros((480, 640, 3), np.float32), np.zeros((480, 640), np.uint16), "bgr: expected"),
    (np.zeros((480, 640), np.uint8), np.zeros((480, 640), np.uint16), "HxWx3 uint8"),
    (np.zeros((480, 640, 4), np.uint8), np.zeros((480, 640), np.uint16), "HxWx3 uint8"),
    (np.zeros((480, 1280, 3), np.uint8)[:, ::2], np.zeros((480, 640), np.uint16),
     "packed rows"),
    (np.zeros((480, 640, 3), np.uint8)[..., ::-1], np.zeros((480, 640), np.uint16),
     "packed rows"),
    (np.zeros((0, 640, 3), np.uint8), np.zeros((0, 640), np.uint16), "non-zero size"),
    (np.zeros((480, 640, 3), np.uint8), np.zeros((480, 640), np.int32), "depth: expected"),
    (np.zeros((480, 640, 3), np.uint8), np.zeros((480, 640), np.float64), "float32"),
    (np.zeros((480, 640, 3), np.uint8), np.zeros((480, 640, 1), np.uint16), "HxW uint16"),
    (np.zeros((480, 640, 3), np.uint8), np.zeros((240, 320), np.uint16),
     "bgr is 640x480 but depth is 320x240"),
    (np.zeros((640, 480, 3), np.uint8).transpose(1, 0, 2), np.zeros((480, 640), np.uint16),
     "packed rows"),
])
def test_bad_arrays_raise_value_error_saying_what_was_expected(bgr, depth, match):
    det = pdt.PersonDetector.from_config()
    with pytest.raises(ValueError, match=match):
        det.detect(bgr, depth)


def test_bad_detector_arguments(five_people):
    det = pdt.PersonDetector.from_config()
    bgr, depth = five_people.bgr, five_people.depth_m
    with pytest.raises(ValueError, match="camera is 320x240 but the images are 640x480"):
        det.detect(bgr, depth, pdt.Camera(262.5, 262.5, 159.5, 119.5, 320, 240))
    with pytest.raises(ValueError, match="mounting: expected a pdt.Mounting"):
        det.detect(bgr, depth, mounting=1.1)
    det.detect(bgr, depth, stamp=2.0)
    with pytest.raises(ValueError, match="not after the previous frame's 2.0"):
        det.detect(bgr, depth, stamp=2.0)
    assert det.detect(bgr, depth, stamp=2.1).frame == 1  # the refused frame changed nothing
    with pytest.raises(ValueError, match="fx must be finite and > 0"):
        pdt.Camera(0.0, 525.0, 319.5, 239.5, 640, 480)
    with pytest.raises(ValueError, match="width and height must be > 0"):
        pdt.Camera(525.0, 525.0, 319.5, 239.5, 0, 480)
    with pytest.raises(ValueError, match="pitch_deg must be in"):
        pdt.Mounting(1.1, 95.0)
    with pytest.raises(ValueError, match="height must be finite and > 0"):
        pdt.Mounting(-1.0, 10.0)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        pdt.PersonDetector.from_config("/nonexistent/config")


def test_bad_config_names_the_key(tmp_path):
    for f in Path(pdt.SHIPPED_CONFIG_DIR).glob("*.yaml"):
        (tmp_path / f.name).write_text(f.read_text())
    (tmp_path / "tracker.yaml").write_text("confirm_hits: many\n")
    with pytest.raises(ValueError, match="confirm_hits has the wrong type"):
        pdt.Tracker.from_config(tmp_path)
    (tmp_path / "person_detector.yaml").write_text("hog: [unclosed\n")
    with pytest.raises(RuntimeError, match="cannot read parameter file .*person_detector.yaml"):
        pdt.PersonDetector.from_config(tmp_path)


def test_bad_tracker_input_leaves_the_tracks_unchanged():
    tracker = pdt.Tracker.from_config()
    person = pdt.Person(np.array([2.0, 0.0, 0.0], np.float32), width=0.5, height=1.7)
    for k in range(5):
        tracker.step(1.0 + k * 0.1, None, [person])
    before = [(t.id, t.state, tuple(t.position)) for t in tracker.step(1.5, None, [person])]
    with pytest.raises(ValueError, match="not after the previous step's 1.5"):
        tracker.step(1.4, None, [person])
    with pytest.raises(ValueError, match="odometry .* must be finite"):
        tracker.step(1.6, (0.0, math.nan, 0.0), [person])
    with pytest.raises(ValueError, match="stamp must be finite"):
        tracker.step(math.inf, None, [person])
    with pytest.raises(TypeError):
        tracker.step(1.6, None, [(2.0, 0.0)])  # not Person objects
    with pytest.raises(ValueError, match="position_base not finite"):
        pdt.Person(np.array([math.nan, 0.0, 0.0], np.float32))
    bad = pdt.Person(np.array([2.0, 0.0, 0.0], np.float32))
    bad.position_base = np.array([math.nan, 0.0, 0.0], np.float32)
    tracks = tracker.step(1.6, None, [person, bad])
    assert tracker.rejected == 1
    assert [(t.id, t.state) for t in tracks] == [(i, s) for i, s, _ in before]
    with pytest.raises(ValueError, match="layer 'lidar' is not one of hog, haar"):
        pdt.Person(np.zeros(3, np.float32), layer="lidar")
    with pytest.raises(ValueError, match="8x8 float32"):
        person.appearance = np.ones(64, np.float32)
    tracker.reset()
    assert tracker.step(1.0, None, []) == [] and tracker.engaged_id == 0


# ------------------------------------------------------------------ no ROS

def test_import_needs_no_ros(tmp_path):
    """The venv's python, no ROS environment at all: import, detect and track work, and
    neither the module nor what it loads is a ROS library."""
    venv_python = REPO / ".venv" / "bin" / "python"
    code = ("import sys, numpy as np, pdt\n"
            "d = pdt.PersonDetector.from_config()\n"
            "r = d.detect(np.zeros((48, 64, 3), np.uint8), np.zeros((48, 64), np.uint16))\n"
            "pdt.Tracker.from_config().step(0.0, None, r)\n"
            "ros = [m for m in sys.modules if m.split('.')[0] in "
            "('rospy', 'rosbag', 'roslib', 'genpy', 'rospkg')]\n"
            "assert not ros, ros\n"
            "print(pdt._core.__file__)\n")
    r = subprocess.run([str(venv_python), "-c", code], capture_output=True, text=True,
                       env={"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}, cwd=tmp_path,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    libs = subprocess.run(["ldd", r.stdout.strip()], capture_output=True, text=True).stdout
    assert "libpdt_core" in libs and "libpdt_config" in libs
    for ros_lib in ("libroscpp", "librosbag", "libcv_bridge", "libpdt_ros", "libnodelet"):
        assert ros_lib not in libs, ros_lib


def test_the_example_draws_the_real_frame(tmp_path):
    out = tmp_path / "five_people.png"
    r = subprocess.run([str(REPO / ".venv" / "bin" / "python"),
                        str(REPO / "examples" / "detect_real_frame.py"), "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "5 persons in" in r.stdout and out.stat().st_size > 50_000
