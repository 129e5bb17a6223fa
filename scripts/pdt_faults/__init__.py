"""Fault cases for pdt's inputs (issue 12): malformed bags for the runner."""
