"""Shared helpers of the sequence-side tests: short generated bags."""

import os
import tempfile

os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(tempfile.gettempdir(), "pdt_numba_cache"))

from pdt_synth import generate, scenarios  # noqa: E402


def short_bag(directory, name="demo", split="train", duration=3.0, rate=15.0, seed=None):
    """(bag path, Summary, plan, options) of a short sequence written into `directory`."""
    scn = scenarios.get(name, split, seed)
    opt = generate.Options(rate=rate, duration=duration, progress=False)
    path = directory / f"{name}_{split}_{seed}.bag"
    summary = generate.generate(scn, path, opt)
    return path, summary, generate.make_plan(scn, opt), opt
