"""person_detector.yaml own_model_head_breadth, on the SYNTHETIC evaluation frames where it
matters: in distractors_only (no person in 600 frames) our SVM alone called an egg-shaped
plant a person at frame 262 (margin 0.67, OpenCV's default model below hit_threshold; the
plant's top is 1.51 m high, and its top 0.20 m is 0.57-0.61 m wide, as the README says).
With the shipped config that hit needs a head of a head's size and is gone; with the key off
it is back, so the rule is what removes it. The frames are rendered in order from frame 0,
as pdt_generate writes them, so they are the bag's frames. Needs the built workspace
(scripts/test.sh builds it first)."""

import os
import shutil
from pathlib import Path

import pytest
import yaml
from pdt_synth import generate, scenarios

REPO = Path(__file__).resolve().parents[2]

try:
    import pdt
except ImportError as e:  # not built: a failure under CI, a skip by hand
    if os.environ.get("CI"):
        raise
    pytest.skip(f"pdt module not built: {e}", allow_module_level=True)

PLANT_FRAME = 262


def config_without_rule(tmp: Path) -> Path:
    """The shipped config with own_model_head_breadth false (model paths made absolute)."""
    d = tmp / "config"
    shutil.copytree(REPO / "config", d)
    p = d / "person_detector.yaml"
    text = p.read_text()
    assert "\nown_model_head_breadth: true\n" in text, "the shipped config turns the rule on"
    text = text.replace("\nown_model_head_breadth: true\n", "\nown_model_head_breadth: false\n")
    for key in ("model_path", "seated_model_path"):
        rel = yaml.safe_load(text)["hog"][key]
        text = text.replace(f"  {key}: {rel}\n", f"  {key}: {REPO / rel}\n")
    p.write_text(text)
    return d


@pytest.fixture(scope="module")
def persons_per_frame(tmp_path_factory):
    """{frame: [(layer, confidence)]} over frames 0..PLANT_FRAME, shipped and without."""
    off_dir = config_without_rule(tmp_path_factory.mktemp("own_model_head"))
    detectors = {"shipped": pdt.PersonDetector.from_config(),
                 "off": pdt.PersonDetector.from_config(off_dir)}
    opt = generate.Options(progress=False)
    plan = generate.make_plan(scenarios.get("distractors_only", "eval", None), opt)
    seq = generate.Sequence(plan, opt)
    mounting = pdt.Mounting(plan.mount_tf.z, plan.mount_tf.tilt_deg)  # what /tf_static says
    found = {name: {} for name in detectors}
    for k in range(PLANT_FRAME + 1):
        t, _, _, frame = seq.render(k, sequential=True)
        for name, det in detectors.items():
            r = det.detect(frame.bgr, frame.depth_mm, mounting=mounting, stamp=t)
            if len(r):
                found[name][k] = [(p.layer, round(p.confidence, 2)) for p in r]
    return found


def test_without_the_rule_our_svm_calls_the_plant_a_person(persons_per_frame):
    hits = persons_per_frame["off"].get(PLANT_FRAME, [])
    assert any(layer == "hog" for layer, _ in hits), persons_per_frame["off"]


def test_the_shipped_config_finds_nobody_in_those_frames(persons_per_frame):
    assert persons_per_frame["shipped"] == {}, persons_per_frame["shipped"]
