"""Evaluation of the offline runner's output (doc/runner_output.md) against a bag's GT.

Modules:
- runner: read (and, for tests, write) one runner output folder;
- gt: read /pdt/gt/persons and the ISR mbot_person_gt_data from a bag; stamp matching;
- detection: the paper's frame-level protocol (section 4.3) and per-instance P/R/F1;
- tracking: eq. 4 world-frame error, error statistics, CLEAR-MOT / IDF1 (py-motmetrics),
  HOTA (TrackEval, when installed);
- plots, report: figures, report.md, summary.json; the CLI is scripts/pdt_evaluate.
"""

VARIANTS = (
    "integrated", "seg_hog", "integrated_paperseg", "seg_hog_paperseg", "haar", "hog_full",
)
