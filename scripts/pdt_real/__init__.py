"""Real RGB-D frames as a validation set (issue 8): import public real data into ISR-layout
bags with per-person ground truth in the camera frame, and tabulate pdt_offline's results.

Modules:
- paths: where the shared real data lives (PDT_SHARED_DATA, else <repo>/../shared/data);
- sources: readers of the three sources (PCL .pcd clouds, UC3M PNG frames, TU/e HSR bags);
- gtbuild: GT boxes (hand-annotated or from the user masks) -> 3D centroids from depth;
- importer: one bag per source frame, same layout as scripts/pdt_synth/bagio.py;
- table: the per-source Markdown table of scripts/evaluate_real.sh.
Origin and format of the data: README.md beside this file.
"""
