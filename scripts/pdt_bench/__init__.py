"""Helpers shared by the benchmark scripts (scripts/bench_*.py)."""
