"""pdt_import_real: the real frames become ISR-layout bags whose GT sits on the person.

Needs the shared real data (PDT_SHARED_DATA/real): fails without it under CI, else skips.
"""

import math
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import rosbag
from pdt_real import gtbuild, importer, paths, sources

REPO = Path(__file__).resolve().parents[2]
RUNNER = REPO / ".ws" / "devel" / "lib" / "pdt" / "pdt_offline"
RGB, DEPTH = "/mbot06/camera/rgb/image_raw", "/mbot06/camera/depth_registered/image_raw"
GT, INFO = "/pdt/gt/persons", "/mbot06/camera/depth_registered/camera_info"


@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    paths.require_real_data()
    out = tmp_path_factory.mktemp("real")
    assert importer.main(["--out", str(out), "--repeat", "2", "--quiet"]) == 0
    return out


def _read(bag):
    msgs = {}
    with rosbag.Bag(str(bag)) as b:
        topics = set(b.get_type_and_topic_info().topics)
        for t, m, _ in b.read_messages():
            msgs.setdefault(t, []).append(m)
    return topics, msgs


def test_every_source_frame_has_a_bag_in_isr_layout_without_tf_or_odometry(imported):
    bags = sorted(p.stem for p in imported.glob("*.bag"))
    assert "five_people" in bags and "no_people_desk" in bags and "office_no_people" in bags
    assert sum(b.startswith("uc3m_") for b in bags) == 12
    assert sum(b.startswith("tue_") for b in bags) == 5
    topics, msgs = _read(imported / "five_people.bag")
    assert topics == {RGB, DEPTH, GT, INFO, "/mbot06/camera/rgb/camera_info"}
    assert len(msgs[RGB]) == len(msgs[DEPTH]) == len(msgs[GT]) == 2
    assert msgs[RGB][0].encoding == "bgr8" and msgs[DEPTH][0].encoding == "16UC1"
    assert [m.header.stamp for m in msgs[RGB]] == [m.header.stamp for m in msgs[DEPTH]]
    g = msgs[GT][0]
    assert len(g.persons) == 5 and math.isnan(g.robot_pose_world.position.x)


def _depth_m(m):
    return np.frombuffer(m.data, "<u2").reshape(m.height, m.width).astype(float) / 1000.0


@pytest.mark.parametrize("stem", ["five_people", "uc3m_david_arnaud1", "uc3m_alberto1",
                                  "uc3m_inside1", "tue_2019-05-03-12-41-38",
                                  "tue_2019-05-03-12-42-30"])
def test_gt_centroid_projects_inside_its_box_and_agrees_with_the_depth_there(imported, stem):
    _, msgs = _read(imported / f"{stem}.bag")
    depth = _depth_m(msgs[DEPTH][0])
    K = msgs[INFO][0].K
    persons = msgs[GT][0].persons
    assert persons
    for p in persons:
        c = p.centroid_camera
        u = c.x * K[0] / c.z + K[2]
        v = c.y * K[4] / c.z + K[5]
        assert p.bbox_x <= u < p.bbox_x + p.bbox_width, (stem, p.person_id)
        assert p.bbox_y <= v < p.bbox_y + p.bbox_height, (stem, p.person_id)
        win = depth[int(v) - 4:int(v) + 5, int(u) - 4:int(u) + 5]
        win = win[win > 0]
        assert len(win) > 10, (stem, p.person_id)
        # the depth at the centroid is the person's (within 0.3 m), or, for a person marked
        # partly occluded, possibly the occluder in front of it
        dz = np.median(win) - c.z
        ok = abs(dz) < 0.3 or (p.visible_fraction < 0.95 and dz < 0)
        assert ok, (stem, p.person_id, np.median(win), c.z, p.visible_fraction)
        assert p.in_view and 0 < p.visible_fraction <= 1


def test_five_people_intrinsics_and_centroids_near_the_reference_centres():
    d = paths.require_real_data()
    f = sources.read_pcd(d / "five_people.pcd")
    assert f.K == (525.0, 525.0, 319.5, 239.5)
    assert f.notes["max_column_residual_px"] < 0.01
    ann = gtbuild.load_annotations()
    for p, a in zip(gtbuild.persons_five_people(f, ann), ann["five_people"]["persons"],
                    strict=True):
        # visible-surface median vs body centre: the surface is ~0.1 m nearer
        assert np.linalg.norm(np.subtract(p.centroid, a["seed"])) < 0.2


def test_uc3m_depth_decoding_is_plausible_and_zero_is_no_depth():
    d = paths.require_real_data() / "uc3m_lab"
    for name in sources.uc3m_names(d):
        f = sources.read_uc3m(d, name)
        z = f.depth_m[np.isfinite(f.depth_m)]
        assert 0.3 < np.percentile(z, 1) and np.percentile(z, 99) < 8.0, name
        assert 1.0 < np.median(z) < 6.0, name
    import cv2

    raw = cv2.imread(str(d / "empty_lab_depth.png"), cv2.IMREAD_UNCHANGED)
    f = sources.read_uc3m(d, "empty_lab")
    assert np.array_equal(np.isnan(f.depth_m), raw == 0)


def test_tue_bags_differ_and_carry_camera_info():
    d = paths.require_real_data() / "tue_hsr"
    frames = [sources.read_tue(b) for b in sorted(d.glob("*.bag"))]
    assert len(frames) == 5
    assert all(f.notes["camera_info"] and f.K[0] == pytest.approx(537.03, abs=0.01)
               for f in frames)
    assert not np.array_equal(frames[0].bgr, frames[1].bgr)


def test_imported_bag_reads_back_with_the_cpp_reader(imported, tmp_path):
    paths.require_real_data()
    if not RUNNER.is_file():
        if os.environ.get("CI"):
            pytest.fail(f"{RUNNER} not built")
        pytest.skip(f"{RUNNER} not built")
    bag = imported / "five_people.bag"
    r = subprocess.run([str(RUNNER), str(bag), "--out", str(tmp_path / "run"), "--quiet"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    lines = (tmp_path / "run" / "frames.csv").read_text().splitlines()
    assert len(lines) == 1 + 2
    shutil.rmtree(tmp_path / "run")
