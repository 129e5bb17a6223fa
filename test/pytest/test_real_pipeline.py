"""The shipped pipeline over every real bag (scripts/evaluate_real.sh): the numbers are
reported. The recall target is not asserted here."""

import os
import re
import subprocess
from pathlib import Path

import pytest
from pdt_real import paths

REPO = Path(__file__).resolve().parents[2]
RUNNER = REPO / ".ws" / "devel" / "lib" / "pdt" / "pdt_offline"


def test_evaluate_real_reports_every_source(tmp_path):
    paths.require_real_data()
    if not RUNNER.is_file():
        if os.environ.get("CI"):
            pytest.fail(f"{RUNNER} not built")
        pytest.skip(f"{RUNNER} not built")
    r = subprocess.run(["bash", str(REPO / "scripts" / "evaluate_real.sh"), "--out",
                        str(tmp_path)], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    table = (tmp_path / "results_table.md").read_text()
    assert "REAL frames" in table and table.strip() in r.stdout
    num = r"(\d+\.\d{3}|–)"
    for src, persons in (("five_people", 50), ("uc3m", None), ("tue", 50),
                         ("no-person", 0)):
        row = re.search(rf"^\| {re.escape(src)} \| (\d+) \| (\d+) \| (\d+) \| (\d+) \| (\d+) \| "
                        rf"(\d+) \| {num} \| {num} \| {num} \|$", table, re.M)
        assert row, (src, table)
        tp, fn = int(row.group(4)), int(row.group(6))
        assert tp + fn == int(row.group(3))
        if persons is not None:
            assert int(row.group(3)) == persons
    assert (tmp_path / "results_table.json").is_file()
