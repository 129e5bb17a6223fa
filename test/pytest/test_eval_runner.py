"""The runner-output reader of pdt_eval on hand-written CSVs in the documented format."""

import json

import pytest
from pdt_eval import runner, tracking

FRAMES = ("frame,stamp_ns,odom_x,odom_y,odom_yaw,odom_valid,n_blobs,n_accepted,n_detections,"
          "n_tracks,haar_requested\n") + """0,1400000000000000000,0.0,0.0,0.0,1,3,1,1,0,0
1,1400000000066666667,0.01,0.0,0.0,1,2,1,2,1,1
2,1400000000133333333,,,,0,0,0,0,1,0
"""
DETECTIONS = ("frame,stamp_ns,det,layer,confidence,x,y,z,cam_x,cam_y,cam_z,bbox_x,bbox_y,bbox_w,"
              "bbox_h\n") + """0,1400000000000000000,0,hog,1.5,2.0,0.1,0,0.1,-0.2,2.0,300,100,80,240
1,1400000000066666667,0,HOG,0.9,2.0,0.1,0,,,,300,100,80,240
1,1400000000066666667,1,haar,4,3.0,-1.0,0,,,,100,90,60,60
"""
TRACKS = """frame,stamp_ns,track_id,state,x,y,vx,vy,var_x,var_y,age,hits,misses,matched
1,1400000000066666667,7,tentative,2.0,0.1,0,0,0.1,0.1,0.07,1,0,1
2,1400000000133333333,7,confirmed,2.0,0.1,0,0,0.1,0.1,0.13,2,0,true
2,1400000000133333333,8,coasting,3.0,-1.0,,,0.5,0.5,1.0,5,2,0
"""


def write(tmp_path, tracks=TRACKS, meta=None, detections=DETECTIONS):
    d = tmp_path / "some_folder"
    d.mkdir()
    (d / "frames.csv").write_text(FRAMES)
    (d / "detections.csv").write_text(detections)
    (d / "tracks.csv").write_text(tracks)
    if meta is not None:
        (d / "run.json").write_text(json.dumps(meta))
    return d


def test_reads_the_documented_format(tmp_path):
    d = write(tmp_path, meta={"bag": "x.bag", "variant": "seg_hog", "frames": 3})
    r = runner.read_run(d)
    assert r.variant == "seg_hog" and r.meta["frames"] == 3
    assert r.missing == ["timings.csv"] and len(r.timings) == 0
    assert list(r.frames["stamp_ns"]) == [1400000000000000000, 1400000000066666667,
                                          1400000000133333333]  # exact int64, no float loss
    assert list(r.detections["layer"]) == ["hog", "hog", "haar"]
    assert r.detections["cam_x"].isna().sum() == 2
    assert list(r.tracks["matched"]) == [True, True, False]
    out = tracking.output_tracks(r)  # no reported column (older runs): confirmed only
    assert list(out["track_id"]) == [7] and list(out["frame"]) == [2]
    both = tracking.output_tracks(r, ("confirmed", "coasting"))
    assert list(both["track_id"]) == [7, 8]


REPORTED = """frame,stamp_ns,track_id,state,x,y,vx,vy,var_x,var_y,age,hits,misses,matched,reported
1,1400000000066666667,7,tentative,2.0,0.1,0,0,0.1,0.1,0.07,1,0,1,0
2,1400000000133333333,7,confirmed,2.0,0.1,0,0,0.1,0.1,0.13,2,0,1,1
2,1400000000133333333,8,coasting,3.0,-1.0,,,0.5,0.5,1.0,5,2,0,1
2,1400000000133333333,9,coasting,4.0,-1.0,,,0.5,0.5,3.0,5,30,0,0
"""


def test_the_tracker_reported_flag_is_the_default_output(tmp_path):
    r = runner.read_run(write(tmp_path, tracks=REPORTED))
    assert list(r.tracks["reported"]) == [False, True, True, False]
    out = tracking.output_tracks(r)  # a coasting track within report_coast_time counts
    assert list(out["track_id"]) == [7, 8]
    assert list(tracking.output_tracks(r, ("confirmed",))["track_id"]) == [7]


def test_variant_falls_back_to_the_folder_name_and_tracks_may_be_missing(tmp_path):
    d = write(tmp_path)
    (d / "tracks.csv").unlink()
    r = runner.read_run(d)
    assert r.variant == "some_folder" and "tracks.csv" in r.missing and len(r.tracks) == 0


def test_rejects_unknown_state_and_missing_columns(tmp_path):
    d = write(tmp_path, tracks=TRACKS.replace("coasting", "lost"))
    with pytest.raises(runner.RunFormatError, match="unknown state"):
        runner.read_run(d)
    (d / "tracks.csv").write_text(TRACKS)
    (d / "detections.csv").write_text("frame,stamp_ns,layer\n0,1,hog\n")
    with pytest.raises(runner.RunFormatError, match="missing column"):
        runner.read_run(d)
    with pytest.raises(runner.RunFormatError, match="frames.csv"):
        runner.read_run(tmp_path)


def test_unverified_depth_blobs_are_candidates_not_detections(tmp_path):
    d = write(tmp_path, detections=DETECTIONS + "1,1400000000066666667,2,depth,-0.4,2.5,0.5,0,,,,"
                                                "400,100,50,200\n")
    r = runner.read_run(d)
    assert list(r.detections["layer"]) == ["hog", "hog", "haar"]
    assert list(r.candidates["layer"]) == ["depth"] and r.candidates["x"].iloc[0] == 2.5


def test_write_run_round_trips(tmp_path):
    r = runner.read_run(write(tmp_path))
    out = runner.write_run(tmp_path / "copy", r.frames, r.detections, r.tracks,
                           {"variant": "haar"})
    r2 = runner.read_run(out)
    assert r2.variant == "haar" and len(r2.detections) == 3 and len(r2.tracks) == 3
    assert list(r2.frames["stamp_ns"]) == list(r.frames["stamp_ns"])
