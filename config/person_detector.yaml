# pdt's integrated person detector (paper section 3.2): HOG on the blobs the filter accepted,
# Haar upper-body fallback when HOG found nobody. Segmentation and blob-filter keys live in
# segmentation.yaml and blob_filter.yaml; the camera model in camera.yaml.
# Read by the offline runner (src/tools) and by a detector nodelet.

hog:
  # opencv_default (Dalal-Triggs INRIA people detector), file (our SVM from
  # scripts/train_hog_svm.py at model_path) or both (either fires) (default opencv_default).
  model: both
  # Model file for file / both; a relative path is relative to the package (default "").
  model_path: models/hog_svm_pdt.yml
  # SVM margin above which a window is a person, no unit (default 0.0 in the core; 0.6
  # here: the smallest margin with per-instance precision >= 0.99 on the TRAINING split,
  # chosen by scripts/tune_hog_threshold.py, which prints the whole sweep, on the pipeline
  # of 41a7630. On today's pipeline the sweep gives 0.5 (precision 0.991 against 0.994);
  # 0.5 was measured and not taken: REAL no-person frames 0 -> 20 false positives in 30,
  # SYNTHETIC eval pooled FP 123 -> 187, MOTA 0.914 -> 0.895).
  hit_threshold: 0.6
  # Skip the remaining scales after a person hit (default true).
  stop_at_first_hit: true
  # The other scales (0.9 and 1.1 of the expected body height) are tried only when the
  # expected scale's window scored at least this, SVM margin units (default -.inf: always).
  # -1.0 here, 1.6 below the lowest margin any layer uses (head_shoulders'
  # min_hog_margin_uncut, 0.0): it skips 48 % of the HOG windows. Chosen on the TRAINING
  # split (14 bags, one run each): -1.0 / -1.5 / -2.0 / off gave the same TP (6684), FP
  # 87 / 89 / 89 / 89, and the same MOTA, IDF1 and ID switches.
  other_scales_min_score: -1.0
  # Window positions searched each side of the expected spot, in 8-px strides (default 0).
  search_strides: 0
  # Seated people: a second SVM of ours on the same window and descriptor, trained on the
  # seated people of the TRAINING split only (scripts/train_hog_svm.py --posture sit --prior
  # pdt --extra-seeds 3: four variants of every training scenario, 732 seated positives with
  # jitter and mirror), scored only for a blob whose top is lower than seated_max_top above
  # a known floor. A window it alone makes a person must also have a head of a person's
  # size (the head-breadth test of the upper-body layers, head_shoulders/max_head_width).
  # Relative to the package; "" = none (default "").
  seated_model_path: models/hog_svm_seated.yml
  # Its margin for a person, SVM margin units (default 0.0; 0.6 here: the margin at which it
  # raises as many false alarms as the person models at hit_threshold on 28008 seated-height
  # windows away from people in the TRAINING frames, floored at hit_threshold; that margin is
  # below it, so the floor holds. train_hog_svm.py --posture sit prints it).
  seated_hit_threshold: 0.6
  # Blob tops lower than this above the floor are scored by it, metres (default 1.45: a
  # seated adult's head is 1.0-1.45 m above the floor, a standing one's 1.5-1.9 m).
  seated_max_top: 1.45
  # Depth model: a third SVM of ours on the same window and descriptor of the depth image,
  # coded as 8-bit disparity (0.5 m -> 255, 8 m -> 0; the model file carries the code),
  # trained on the TRAINING split only (scripts/train_hog_svm.py --cue depth: no RGB prior,
  # hard negatives mined). When set, it scores the expected window of a blob that no colour
  # model made a person. Off: measured, it adds more false than true positives (README,
  # "Real frames", the depth model). Relative to the package; "" = none (default "").
  depth_model_path: ""
  # Its margin for a person when it is on, SVM margin units (default 0.0; 2.0 here: the
  # smallest margin at which the depth model alone reaches per-instance precision 0.99 on
  # the TRAINING split, as hit_threshold was chosen; tune_hog_threshold.py --model depth).
  depth_hit_threshold: 2.0
# HOG results kept for windows whose picture has not changed (src/core/hog_reuse.cpp): in a
# home most of what passes the blob filter stands still between frames (a person waiting or
# talking, a coat stand, a chair), HOG gives the same picture the same descriptor, and it is
# the detector's largest per-blob cost. A blob's window gets the result HOG gave a window of
# the previous frame when the two windows nearly coincide, the picture HOG scored there has
# not changed, and its verdict was clear.
hog_reuse:
  # Largest change of a HOG cell's mean (8x8 window pixels of the region HOG scored first,
  # each sampled at its nearest image pixel), in any colour channel, grey levels (default 0:
  # HOG scores every window; 4 here, as haar/reuse_max_grey_step: camera noise moves a
  # cell's mean by well under one level, a hand or an arm by tens).
  max_grey_step: 4.0
  # The windows' u, v_top and v_bottom each differ by at most this fraction of the body's
  # pixel height (default 0.04: under half a HOG cell, 8 of the window's 96 body pixels).
  max_window_shift: 0.04
  # A reused result is at most this old, by the images' stamps, seconds (default 1.0): HOG
  # looks again at every window at least this often.
  max_age: 1.0
  # Only a result at least this far from every score at which a decision changes
  # (hog/hit_threshold, the retries' raised bars head_dropout_margin and
  # unverified_floor_margin above it, head_shoulders/min_hog_margin_uncut) is reused, SVM
  # margin units (default 1.0). A few pixels' jitter of the blob's window moves HOG's
  # score by several tenths between frames (a close person's: 0.0-0.8 over 40 frames in
  # SYNTHETIC close_upper_body): a verdict near a threshold is a sample of that noise, and
  # held it would repeat its error frame after frame, which is what confirms a track.
  min_margin: 1.0
haar:
  # Upper-body cascade from Debian's opencv-data
  # (default /usr/share/opencv4/haarcascades/haarcascade_upperbody.xml).
  cascade_path: /usr/share/opencv4/haarcascades/haarcascade_upperbody.xml
  # Run the cascade in a worker thread (default true; the offline runner forces false
  # unless --haar-async, for deterministic results).
  asynchronous: true
  # Run that worker thread at SCHED_IDLE (default true): on a core shared with the frame's
  # stages the cascade (20-30 ms when it runs) only gets the time they leave, so it never
  # stretches a frame's latency. With false it competes with them at equal priority: use
  # that when the core is kept full on purpose (a bag played faster than real time), where
  # an idle-priority cascade would hardly run.
  idle_priority: true
  # A result is used while its frame is at most this much older than the current frame, by
  # the images' stamps, seconds (default 0.1: one frame at 15 Hz plus jitter; in time, not
  # frames, so a 30 Hz camera or dropped frames keep the same staleness bound).
  max_latency: 0.1
  # Cascade pyramid step, no unit (default 1.1).
  scale_factor: 1.1
  # Merged raw hits needed for a detection, no unit (default 3).
  min_neighbors: 3
  # Regions larger than this are downscaled to it first, pixels (default 200).
  max_region_side: 200
  # Smallest window tried in the (downscaled) region, pixels (default 24).
  min_size: 24
  # A region whose picture has not changed since the cascade last ran on it gets that run's
  # detections again instead of a new 20-30 ms run (a robot standing in a room without
  # people would otherwise run it on the same furniture at the camera's rate). Unchanged:
  # nearly the same box (90 % overlap: depth noise moves a blob's box by a pixel or two) and
  # no 8x8-pixel block's mean grey level moved by more than this, grey levels (default 0:
  # always run; 4 here: camera noise moves a block mean by well under 1 level, a moving arm
  # or a person stepping in by tens).
  reuse_max_grey_step: 4.0
  # A reused result is at most this old, by the images' stamps, seconds (default 1.0): every
  # region is scanned afresh at least this often.
  reuse_max_age: 1.0
# Depth head-and-shoulders profile (src/core/head_shoulders.cpp) for a close person whose
# legs are below the image, where no whole-body HOG window fits; needs no floor. It looks at
# every blob HOG did not confirm whose bottom leaves the image and whose top does not.
# Limits are adult human measurements (head breadth 0.14-0.17 m, 0.2 m with hair; shoulder
# breadth 0.40-0.50 m), not fitted to data.
head_shoulders:
  # (default true)
  enabled: true
  # Farthest centroid it applies to, metres (default 1.6; 2.5 here: with the vertical field
  # of view of a Kinect (+-24.6 deg) and a camera at 0.9-1.5 m pitched 0-20 deg, a standing
  # adult nearer than ~2.5 m has the head or the feet cut by the image edge, and the
  # whole-body HOG window does not fit).
  max_depth: 2.5
  # Bands below the blob's top, metres: head 0..head_band (default 0.20), shoulders
  # shoulder_begin..shoulder_end (defaults 0.28, 0.45).
  head_band: 0.20
  shoulder_begin: 0.28
  shoulder_end: 0.45
  # Width limits, metres: head (defaults 0.10, 0.28), shoulders (defaults 0.30, 0.80).
  min_head_width: 0.10
  max_head_width: 0.28
  min_shoulder_width: 0.30
  max_shoulder_width: 0.80
  # Shoulder width / head width at least (default 1.5), and the head's centre at most this
  # far across from the shoulders' centre, metres (default 0.12).
  min_ratio: 1.5
  max_head_offset: 0.12
  # With a floor known, the head's top at least this high, metres (default 1.0: a seated
  # adult's is 1.1-1.3 m; chair backrests and couch backs are lower).
  min_top_height: 1.0
  # A blob whose legs are in view (not cut by the image bottom) also counts by its profile
  # when HOG scored it above this margin, short of hog/hit_threshold: two independent cues,
  # image appearance and depth shape, agreeing. A floor prior that is off (no floor in view)
  # or an unusual pose costs HOG its margin, not the profile. 0.0 is the linear SVM's own
  # decision boundary, not a fitted value; .nan = off (default .nan).
  min_hog_margin_uncut: 0.0
  # A person merged with what they sit on or lean against (a couch, a table) makes one wide
  # blob whose top profile is the furniture's in the shoulder band. The profile is also
  # measured around each peak of the blob's top contour, on the points within peak_window
  # across of it, metres (default 0 = off; 0.40 here: half of max_shoulder_width). A peak
  # must rise min_head_rise above the rest of its window outside the head, metres (default
  # 0.15: an adult's shoulders are 0.25-0.30 m below the top of the head); contour bins
  # peak_bin wide, metres (default 0.04, must be > 0); at most max_peaks per blob (default
  # 3). A peak at the image's top edge is the edge, not a head. It needs no HOG margin: a
  # head-sized object 0.15 m above furniture at the same depth would pass. The detection
  # sits at the upper body's points and carries the measured shoulder width.
  peak_window: 0.40
  min_head_rise: 0.15
  peak_bin: 0.04
  max_peaks: 3
# Graph only (the runner pairs by its --pair-tolerance): pdt's own topics (depth_metric,
# blobs_accepted, blobs_rejected) share the depth image's stamp and are paired exactly; the
# driver's colour image is the one captured nearest in time, at most rgb_max_offset from
# the depth's stamp, seconds (default 0.05: openni2 / freenect run the two streams
# unsynchronised, so stamps are up to half a frame apart, 17 ms at 30 Hz, 33 ms at 15 Hz).
# A depth frame without such a colour image is dropped and counted on /diagnostics.
rgb_max_offset: 0.05
# Graph only: image_transport of the colour subscription (default raw; see depth_metric.yaml).
image_transport: raw
# Graph only: subscribe the inputs even while nobody listens to this stage's outputs
# (default false: a stage nobody listens to costs nothing; the tracker always listens, so in
# the shipped graph every stage runs for every frame).
always_on: false
# OpenCV threads for the whole manager process, cv::setNumThreads (default -1: leave
# OpenCV's setting alone). It is process-wide, so it changes every nodelet in the manager,
# a camera driver's included; 1 removes the thread pool's multi-ms spikes on small per-blob
# calls when the manager runs nothing else that uses OpenCV.
opencv_threads: -1
# Run the Haar fallback layer (default true).
use_haar: true
# Also send the accepted blobs that no classifier confirmed, and the blobs rejected only as
# too narrow where the image's left or right edge cuts them (a person partly out of view:
# the measured width is a lower bound; every other limit of blob_filter.yaml holds), as
# unverified depth-only detections (detector DETECTOR_DEPTH, after the people; default
# false). They are no detections: the tracker uses them only to keep a confirmed track
# measured for tracker.yaml's unverified_support_time, and the evaluation leaves them out
# of every detection figure. Shipped true for that tracker support.
emit_depth_only: true
# Person height assumed when the blob's top is cut or unknown, metres (default 1.7), and
# the clamp on a blob's top height, metres (default 2.1).
default_person_height: 1.7
max_person_height: 2.1
# A blob whose top is between head_dropout_min_top and head_dropout_height (metres above the
# floor, defaults 1.25 and 1.55: a standing adult's shoulders are 1.3-1.6 m high) is also
# tried with a HOG window whose head is at the assumed person height: dark hair often
# returns no depth, so a standing person's blob can end at the forehead or the neck.
head_dropout_height: 1.55
head_dropout_min_top: 1.25
# That second window is a second chance to fire, so it must beat hit_threshold by this
# margin, SVM margin units (default 0.5; set a priori, not tuned).
head_dropout_margin: 0.5
# On a floor the depth confirmed (fitted or held; not the mounting prior alone, whose error
# moves every blob's top), a HOG hit on a blob whose top is in view is a person only if that
# top, the head, is at least this high above the floor, metres (default 0 = no limit; 1.0 here,
# as head_shoulders/min_top_height: a seated adult's head is 1.1-1.3 m high, a standing
# one's 1.5-1.9 m; the backs of dining chairs, 0.8-1.0 m, fool HOG). Such a blob still
# passes blob_filter.yaml (min_top_height 0.95) and goes on as a depth-only detection.
min_head_top: 1.0
# When the floor in use is the mounting prior alone (no floor fit has confirmed it: a shiny
# floor without depth, a camera looking over the floor, no tf), its ground row can be far
# off. A blob HOG turned down is then also tried with the floor-free window (the blob's top
# plus default_person_height, as with mounting_source none), which must beat hit_threshold
# by unverified_floor_margin, SVM margin units (defaults true and 0.5: a second chance, as
# above; measured on synthetic sequences with the floor fit off and a wrong prior).
unverified_floor_retry: true
unverified_floor_margin: 0.5
# When the Haar fallback runs: frame (default, the paper's reading of "only when HOG finds
# nothing": only in frames where HOG found nobody) or blob (in every frame, on the regions
# below: the blobs HOG turned down and the rejected blobs that may hide a person, so that a
# second person HOG misses is looked at while HOG finds a first one). Measured (README,
# "Haar gate"): blob finds no person more, on the SYNTHETIC eval split or on the REAL
# frames, and adds false positives and cascade time, so frame is shipped.
haar_gate: frame
# Haar regions: bbox padding per side, fraction of the bbox (default 0.2); farthest region,
# metres (default 4.5); at most this many regions, nearest first (default 4).
haar_region_pad: 0.2
haar_max_depth: 4.5
haar_max_regions: 4
# Metric width limits of a Haar upper body, metres (defaults 0.25 and 1.1).
haar_min_width_m: 0.25
haar_max_width_m: 1.1
# A body whose top is lower than this above the floor is seated, metres (core default 1.45:
# a standing adult's head is 1.5-1.9 m high, a seated one's 1.0-1.45 m; 0 = never). It sets
# the detection's body extent, so that the tracker compares a track's size only with
# detections of the same extent. Shipped 0: with 1.45 a standing person whose hair returns
# no depth (blob top 1.3-1.5 m) flips between extents and the track keeps two size models;
# the pipeline rostest then had 85 instead of 88 of 95 people under a confirmed track.
# Haar and head-and-shoulders detections are upper bodies either way.
seated_max_top: 0.0
# The camera sees the front of the body: the reported ground point is below the body's
# centre, this far behind the visible surface's centroid along the viewing ray, metres
# (default 0.10: half an adult's chest depth of 0.20-0.25 m; set from anthropometry, not
# tuned). The message's position_camera stays the measured centroid.
body_half_depth: 0.10
# A Haar upper body must look like one in depth too (src/core/person_detector.cpp,
# upperBodySilhouette): at the box's top centre a head at the body's depth (at least
# haar_min_head_fraction of that patch within haar_silhouette_band of it; dark hair returns
# no depth, so not all of it), and beside the head, in the box's top corners, the room
# behind (on average at least haar_min_background_fraction of their pixels farther than the
# band, or without depth). A cabinet, a picture or a lamp that fools the cascade is solid
# there. Defaults true, 0.3 m (as appearance_depth_band), 0.2, 0.5; set from the shape of an
# upper body, not tuned.
haar_silhouette: true
haar_silhouette_band: 0.3
haar_min_head_fraction: 0.2
haar_min_background_fraction: 0.5
# The upper-body layers (Haar, head-and-shoulders) also need a head of a head's size: its
# breadth in depth (src/core/head_shoulders.cpp, headBreadth: the widest rows of the head,
# within haar_silhouette_band of the body's depth) at most head_shoulders/max_head_width
# (0.28 m: adult head breadth 0.14-0.17 m, 0.2 m with hair, plus the depth edge). A humanoid
# robot's or a mannequin's head-and-shoulders outline fools the cascade and the profile; its
# head is broader than any person's (default false).
upper_body_head_breadth: true
# A HOG hit that only our SVM makes (OpenCV's default model, trained on photographs of real
# people, stays below hit_threshold) on a blob whose top is in view at a standing adult's
# head height (at least hog/seated_max_top, 1.45 m, above the floor) needs that head of a
# head's size too, in depth, atop the window. Our SVM learned people from our renders, where
# a person is a smooth shaded surface of a person's size, and so is a smooth object without
# a head: an egg-shaped plant. The head's run of pixels ends at a depth step as region
# growing draws it (segmentation.yaml robust/edge_k, edge_c), so a wall close behind the head
# is not part of it; a top with mostly no readings in the 5 cm above it counts as a head
# (dark hair returns no depth). A lower top is a seated or bending person's, whose head need
# not be the top, so it is not asked (default false). Chosen on the TRAINING split (14
# scenarios, one run each, pdt_evaluate frame protocol): TP 6685 -> 6681, FP 72 -> 36; asked
# of every hit instead of standing-height tops only, bending lost 47 of its 431 TP.
own_model_head_breadth: true
# Two detections closer than this on the floor are one person, metres (default 0.35).
nms_ground_distance: 0.35
# Measurement noise of the reported ground point (as in tracker.yaml): sigma along the ray
# = depth_noise_coeff * d^2, 1/m (default 1.425e-3); across it lateral_noise_base, m (0.03)
# + lateral_noise_per_m * d, m per m (0.01); body-centre ambiguity, m (default 0.05).
depth_noise_coeff: 1.425e-3
lateral_noise_base: 0.03
lateral_noise_per_m: 0.01
body_noise: 0.05
# Torso colour histogram sent with each detection for the tracker's appearance cue
# (default true); only pixels within appearance_depth_band of the person's depth count,
# metres (default 0.3).
appearance: true
appearance_depth_band: 0.3
