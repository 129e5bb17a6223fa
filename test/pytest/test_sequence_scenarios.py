"""The scenario library: every required name in both splits, disjoint seeds, sane
durations, paths in free space, and each scenario's promised condition visible in its
rendered images."""

import functools

import numpy as np
import pytest
from pdt_synth import body, generate, scenario_checks, scenarios
from pdt_synth.world import make_flat

WORLD = make_flat(0)


@functools.cache
def _plan(name, split):
    return generate.make_plan(scenarios.get(name, split, world=WORLD),
                              generate.Options(progress=False))


def test_required_names_exist_in_both_splits_with_disjoint_seeds():
    seeds = {s: set() for s in scenarios.SPLITS}
    for name in scenarios.REQUIRED + ("demo",):
        for split in scenarios.SPLITS:
            scn = scenarios.get(name, split, world=WORLD)
            assert (scn.name, scn.split) == (name, split)
            seeds[split].add(scn.seed)
    assert not seeds["train"] & seeds["eval"]
    assert all(len(v) == len(scenarios.REQUIRED) + 1 for v in seeds.values())


def test_durations_and_eval_total():
    d = {n: s.duration for n, s in scenarios.LIBRARY.items()}
    assert d["long_mixed"] >= 180
    assert 15 <= d["demo"] <= 25
    assert all(20 <= v <= 60 for n, v in d.items() if n not in ("long_mixed", "demo"))
    assert 8 * 60 <= sum(d.values()) <= 12 * 60  # one split, ~10 minutes


def test_train_and_eval_differ_in_paths_and_people(monkeypatch):
    splits = []
    real = body.sample_body
    monkeypatch.setattr(body, "sample_body",
                        lambda rng, split: (splits.append(split), real(rng, split))[1])
    a = scenarios.get("walk_by", "train", world=WORLD)
    b = scenarios.get("walk_by", "eval", world=WORLD)
    assert a.people[0].actions != b.people[0].actions
    generate.make_plan(b, generate.Options(progress=False))
    assert splits == ["eval"]


@pytest.mark.parametrize("split", scenarios.SPLITS)
def test_paths_stay_in_free_space_and_apart(split):
    for name in scenarios.LIBRARY:
        plan = _plan(name, split)
        assert scenario_checks.path_problems(WORLD, plan) == [], name
        for tr in plan.tracks:  # people move smoothly (no teleporting)
            assert np.hypot(np.diff(tr.x), np.diff(tr.y)).max() < 0.03


@pytest.mark.parametrize("split", scenarios.SPLITS)
def test_each_scenario_shows_what_its_name_says(split):
    failures = []
    for name in scenarios.LIBRARY:
        plan = _plan(name, split)
        assert plan.scenario.checks, name
        failures += scenario_checks.visual_failures(generate.Sequence(plan, generate.Options()))
    assert failures == []


def test_checks_can_fail():
    """A check that cannot hold (the walk_by person is never 'sitting') is reported."""
    scn = scenarios.get("walk_by", "train", world=WORLD)
    from dataclasses import replace

    bad = replace(scn, checks=(scenarios.Check("sitting", 2.0, 4.0),))
    plan = generate.make_plan(bad, generate.Options(progress=False))
    assert len(scenario_checks.visual_failures(generate.Sequence(plan, generate.Options()))) == 1
