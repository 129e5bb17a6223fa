# pdt/BlobFilter: keeps blobs that fit a person, splits side-by-side groups (paper 3.2).
# Inputs:  depth (32FC1 m), labels (32SC1), blobs (pdt/DepthBlobArray), time-synchronised.
# Outputs: blobs_accepted, blobs_rejected (pdt/DepthBlobArray; rejected carry the reason).
# Visible height and width are the blob's 1st-99th percentile extents, metres.

# Farthest centroid depth, metres (default 8.0).
max_distance: 8.0
# Smallest visible surface, m^2 (default 0.06: a half-hidden torso).
min_area: 0.06
# Visible height limits, metres (defaults 0.4: torso only, legs occluded; 2.2).
min_height: 0.4
max_height: 2.2
# Width limits, metres (defaults 0.15: side-on and partly hidden; 1.9: arms spread, since an
# adult's arm span is about their stature, 1.9 m for a tall adult; min_aspect still bounds
# width by height). 0.9 turned away real people dancing or reaching sideways.
min_width: 0.15
max_width: 1.9
# Blobs wider than split_width (m, default 0.55) are split at head valleys; groups wider
# than max_group_width (m, default 4.0) are rejected unsplit.
split_width: 0.55
max_group_width: 4.0
# Top of the blob above the floor, metres (defaults 0.95: seated people ~1.0-1.45; 2.3).
min_top_height: 0.95
max_top_height: 2.3
# Minimum visible height / width (default 0.6).
min_aspect: 0.6
# Splitting: top-height profile bin (m, default 0.04); heads at least split_min_separation
# apart (m, default 0.3) rising split_min_prominence above the valley (m, default 0.12).
split_bin: 0.04
split_min_separation: 0.3
split_min_prominence: 0.12
# Shelf cut: beyond the outermost head, a part of a wide blob whose top is lower than
# min_top_height all the way to the blob's edge, and at least split_shelf_width wide, is cut
# off as furniture the person touches (a couch back they walk behind, a sideboard, a desk);
# alone it is rejected as "top too low". Nothing within split_shelf_reach of the head is cut.
# Width: metres (default 0 = off; 0.8 here: longer than the thighs and feet of a person
# seated side-on, buttock-knee length ~0.6 m for a tall adult, the one low part of a body
# that reaches that far). Reach: metres (default 0.35: half the shoulders'
# breadth, 0.50 m bideltoid for a broad adult, plus the upper arm's thickness, 0.10 m).
split_shelf_width: 0.8
split_shelf_reach: 0.35
# Graph only: subscribe the inputs even while nobody listens to this stage's outputs
# (default false: a stage nobody listens to costs nothing; the tracker always listens, so in
# the shipped graph every stage runs for every frame).
always_on: false
