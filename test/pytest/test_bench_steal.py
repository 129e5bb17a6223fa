"""The benchmarks' stolen-CPU figure (scripts/pdt_bench/steal.py) on hand-written /proc/stat
readings."""

import pytest
from pdt_bench.steal import UNRELIABLE_STEAL, cpu_times, parse_proc_stat, steal_fraction, steal_note

BEFORE = """cpu  1000 0 500 8000 100 0 0 400 0 0
cpu0 500 0 250 4000 50 0 0 200 0 0
intr 12345
"""
AFTER = """cpu  1300 0 600 8500 100 0 0 500 0 0
cpu0 650 0 300 4250 50 0 0 250 0 0
"""


def test_aggregate_line_is_read_and_guest_time_not_counted_twice():
    t = parse_proc_stat(BEFORE)
    assert t.steal == 400
    assert t.total == 1000 + 500 + 8000 + 100 + 400  # the guest columns (0 here) are left out


def test_fraction_is_stolen_ticks_over_all_ticks_between_readings():
    f = steal_fraction(parse_proc_stat(BEFORE), parse_proc_stat(AFTER))
    assert f == pytest.approx(100 / 1000)
    assert steal_fraction(parse_proc_stat(AFTER), parse_proc_stat(AFTER)) == 0.0


def test_note_warns_only_above_the_threshold():
    assert "compare only" in steal_note(UNRELIABLE_STEAL + 0.01)
    assert "compare only" not in steal_note(UNRELIABLE_STEAL)
    assert "2.0 %" in steal_note(0.02)


def test_old_kernel_without_steal_column_and_missing_line():
    assert parse_proc_stat("cpu 10 0 5 80 1 0 0\n").steal == 0
    with pytest.raises(ValueError, match="cpu"):
        parse_proc_stat("intr 1 2 3\n")


def test_this_machine_has_a_reading():
    t = cpu_times()
    assert t.total > 0 and 0 <= t.steal <= t.total
