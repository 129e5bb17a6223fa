# pdt/Tracker: multi-person Kalman tracker (paper sec. 3.3 + re-identification).
# Inputs:  detections (pdt/DetectedPersonArray, positions in base_frame)
#          odom (nav_msgs/Odometry, base_frame in odom_frame), unless use_tf_odom is true.
# Outputs: tracks (pdt/TrackedPersonArray, base_frame), tracks_odom (same, odom_frame),
#          markers (visualization_msgs/MarkerArray), poses (geometry_msgs/PoseArray),
#          mbot_person_estimated_data (pdt/MBOTpersonGTData, posePerson in the robot frame).

# --- frames and odometry ---
# Frame of the detections and of `tracks` (default base_link; other frames are skipped).
base_frame: base_link
# Fixed odometry frame of `tracks_odom` and of the odometry pose (default odom, REP 105).
odom_frame: odom
# Read the robot pose from tf odom_frame->base_frame at the detection stamp instead of the
# odom topic (default false).
use_tf_odom: false
# With use_tf_odom: how long to wait for odom_frame->base_frame at the detection stamp,
# seconds (default 0.03: odometry tf is often published a few ms after the images; a longer
# wait delays every track). Past it the filter predicts without ego-motion.
tf_timeout: 0.03
# Odometry older than this at the detection stamp counts as missing: the filter predicts
# without ego-motion and a throttled warning is printed; seconds (default 0.5).
odom_stale_time: 0.5
# Past the newest odometry message, the robot's pose is extrapolated at that message's
# velocity (its twist) for up to this long before it counts as missing: slow odometry (a
# 1 Hz driver) still compensates a turning robot; seconds (default 1.5; 0 = hold the pose
# for odom_stale_time instead).
odom_extrapolate_time: 1.5
# A detection stamp this much earlier than the previous one means the bag restarted: the
# tracker is reset with a warning. Smaller backward steps (and duplicates) are dropped;
# seconds (default 1.0).
reset_backwards_time: 1.0
# Compensate the robot's ego-motion (default true; false only for experiments).
ego_motion: true
# Add the odometry increment's uncertainty (2 % of distance and angle) to P (default true).
odometry_noise: true
# An odometry increment faster than this (plus 0.1 m) since the last pose used is a jump of
# the odometry frame (relocalisation, driver restart, corrupt message), not motion: it is
# not applied. After an outage the late increment covers the outage, so the bound grows
# with it; m/s (default 5.0: over three times a home robot's top speed).
max_odometry_speed: 5.0
# A frame more than this after the previous one cannot be predicted across: the tracks go
# to the re-identification gallery and tracking starts afresh, ids counting on; s (default
# 10, twice reid_window).
max_time_gap: 10.0

# --- association ---
# paper: greedy nearest by distance, displacement + blob-size gate (the paper's matching);
# global: Hungarian on Mahalanobis + size cost with a chi-square gate (default global).
# Global mode also weighs the torso colour histograms that the detector sends (weight 4.0,
# gate 0.8 Bhattacharyya; core defaults, src/core/track_matching.h).
association_mode: global
# No pair farther apart than this, metres (default 2.5).
max_distance: 2.5
# Relative width/height change |a-b|/max(a,b) above which a blob is another object, no unit.
# Paper mode gates on paper_size_gate (default 0.5, the paper's blob-size gate). Global mode
# scales its size cost by size_gate and gates on it too: shipped 1.0 (no gate, the cost
# stays; core default 0.5). A person half hidden by another in a crossing shows half the
# width, which is not another object: measured on the SYNTHETIC eval split (integrated),
# 0.5 -> 1.0 gave ID switches 28 -> 12, MOTA 0.758 -> 0.764, IDF1 0.716 -> 0.733, two_crossing
# 7 -> 0 switches; on the training split's three_people and out_and_back the same direction
# (MOTA 0.700 -> 0.701, 0.909 -> 0.924).
size_gate: 1.0
paper_size_gate: 0.5
# Paper mode: allowed displacement = paper_gate_base + paper_max_speed * (time since the
# track's last hit); metres (default 0.3) and m/s (default 2.0).
paper_gate_base: 0.3
paper_max_speed: 2.0
# Global mode: gate on the squared Mahalanobis distance, no unit (default 9.21 = 99 %, 2 dof).
chi2_gate: 9.21
# Global mode: weight of the squared relative size difference in the cost (default 1.0).
size_weight: 1.0
# Running-average rate of a track's size model per matched frame, no unit (default 0.1).
model_rate: 0.1

# --- motion model ---
# Continuous white-acceleration noise, m/s^(3/2) (default 0.7): the velocity std grows by
# sigma_a per sqrt(second) without measurements. Lower = smoother velocity but tracks lost
# on sharp turns (0.3 and 0.5 lost people reversing direction in bench_tracker).
sigma_a: 0.7
# Velocity std of a new track, m/s (default 0.5).
initial_sigma_v: 0.5
# Speed estimates are clipped to this, m/s (default 3.0).
max_speed: 3.0

# --- measurement noise (used when a detection has no valid covariance) ---
# Use a detection's position_covariance when both variances are in (0, 9999) (default true).
use_detection_covariance: true
# sigma along the viewing ray = depth_noise_coeff * d^2, 1/m (default 1.425e-3, Kinect v1).
depth_noise_coeff: 1.425e-3
# sigma across the ray = lateral_noise_base + lateral_noise_per_m * d; m (default 0.03) and
# m per m (default 0.01).
lateral_noise_base: 0.03
lateral_noise_per_m: 0.01
# Isotropic body-centre ambiguity, metres (default 0.05).
body_noise: 0.05

# --- field of view on the ground plane of base_frame ---
# The camera's position, heading, half angle and depth range come with every detection
# message (pdt/DetectedPersonArray camera_pose and fov_*: the detector's mounting from tf,
# its camera_info and config/depth_metric.yaml), not from here.
# A track counts as in view only this far inside the FOV: degrees (default 3.0), metres
# (default 0.2).
fov_margin_deg: 3.0
fov_margin_range: 0.2

# --- track lifecycle ---
# Confirmed after confirm_hits hits within the first confirm_window frames (default 4 of 5;
# 3 of 5 let ~6 clutter tracks per 1000 frames through at 2 clutter detections per frame).
confirm_hits: 4
confirm_window: 5
# A tentative track unmatched this long is dropped, seconds (default 0.5).
tentative_timeout: 0.5
# A confirmed track unmatched this long while predicted inside the FOV is deleted, seconds
# (default 2.0).
confirmed_timeout: 2.0
# A confirmed track unmatched this long in total (out of view included) is deleted; within
# it a returning person keeps the id, seconds (default 5.0).
reid_window: 5.0
# Re-identification of a person lost for longer (src/core/reid_gallery.cpp): a deleted
# confirmed track with at least reid_min_hits hits (default 15: enough frames for a stable
# colour model) is remembered for reid_memory seconds after its last hit. Core default 15
# (10 s out of view beyond reid_window); shipped 60, so that someone who steps into the
# next room for up to a minute comes back as the same person (SYNTHETIC training split,
# long_mixed, whose people are away 19-40 s: IDF1 0.469 -> 0.899, ID switches 4 -> 1, MOTA
# 0.823 -> 0.824). A newly confirmed track takes back its id when the torso hue-saturation
# histograms are within reid_max_appearance_distance (Bhattacharyya, no unit, default 0.4;
# SYNTHETIC training split, three_people + out_and_back: a person's model at loss against
# the same person's first 10 frames 0.01-0.15, against another person 0.52-0.98) and it is
# within reid_reach_base + reid_max_speed * (time since the last hit) of where the person
# was lost (defaults 1.0 m, 1.5 m/s: a brisk walk). After ten seconds that reach spans a
# home, so for the longer absences the colours alone decide.
reid_gallery: true
reid_memory: 60.0
reid_max_appearance_distance: 0.4
reid_reach_base: 1.0
reid_max_speed: 1.5
reid_min_hits: 15
# Lost persons whose colours are within this of the best match's are told apart by where
# they were lost (distance over reach) instead: two people in similar clothes, both lost,
# must not swap ids on colour noise. Bhattacharyya, no unit (default 0 = colours alone
# decide; 0.15 here, the spread of a person's own distances measured above, 0.01-0.15).
reid_ambiguity_margin: 0.15
# A newly confirmed track may also be a person whose old track is still alive, coasting on a
# prediction that drifted away from them: if that track has not been matched since the new
# one began (one person cannot be two tracks at once), has reid_min_hits hits, and passes
# the same colour, reach and ambiguity rules, the new track takes its id and the old track
# is retired. Not while the robot's motion since the new track began is unmeasured (no
# odometry, or a pose extrapolated more than 0.1 s past the newest message): the next
# message may bring the old track back onto its person (default false).
reid_relink_coasting: true
# Velocity decay time constant of an unmatched confirmed track, seconds (default 0.5): a
# lost walker's prediction stops ~tau * speed beyond the point where he was lost.
coast_velocity_tau: 0.5
# An unmatched detection this close to a track updated in the same frame is a duplicate,
# not a new person, metres (default 0.3).
duplicate_distance: 0.3
# A confirmed track with at least reid_min_hits hits (a colour model the gallery would
# trust) whose last classifier-confirmed update is at most this old may be
# updated by an unverified depth blob (person_detector.yaml emit_depth_only) in its gate,
# once the classifier detections are assigned, and only when its colours would re-identify
# the person (Bhattacharyya distance to the track's histogram at most
# reid_max_appearance_distance; a blob without colours gives no support). Such a blob never
# starts a track and never changes a track's size or colour model. A person half out of
# the image, turned away or bending stays a blob of the right size where the track predicts
# it while HOG and Haar miss them. Seconds (default 0 = off; 1.0 here, set before measuring
# as half of confirmed_timeout: long enough to bridge the classifier's typical gaps, short
# enough that a track does not live on an object the person left).
unverified_support_time: 1.0
# A confirmed track is reported as a person (pdt/TrackedPerson reported; the evaluation's
# tracker output) while matched, and while coasting until its last hit is this old: a
# person hidden for a moment behind another or missed by the classifiers is still where the
# track predicts. Seconds (default 0 = only tracks matched in this frame; 1.5 here, the
# best MOTA of 0 / 0.5 / 1.0 / 1.5 / 2.0 on the SYNTHETIC training split, integrated:
# 0.871 / 0.895 / 0.899 / 0.900 / 0.898, ID switches 19 / 11 / 7 / 7 / 7).
report_coast_time: 1.5
# mbot_person_estimated_data may report a coasting (unmatched, predicted) confirmed track
# while the tracker reports it (report_coast_time) (default true); false: only tracks
# matched in this frame.
estimate_includes_coasting: true
# The estimate reports the engaged track only while the filter knows its position to within
# this, sqrt(var_x + var_y), metres (default .inf = no limit; 0.25 here: half a body's
# width, beyond which the estimate may point beside the person). A coasting prediction's
# error grows with its covariance: a walker lost in the dark or through a door walks on
# while his prediction slows down (coast_velocity_tau). A robot told "not found" searches;
# one given a stale position drives to it. On the SYNTHETIC training split (integrated,
# estimate RMSE / coverage): lighting_change 0.267 / 0.62 with no limit, 0.102 / 0.54 at
# 0.25; out_and_back 0.201 / 0.57 -> 0.045 / 0.52; sitting 0.143 / 0.78 -> 0.106 / 0.73;
# pooled coverage 0.749 -> 0.700.
estimate_max_position_sd: 0.25
# Whom the estimate follows: the nearest confirmed person at start, then kept while the
# track lives (through crossings). "At start" lasts engage_settle_time after an engagement
# begins, seconds (default 0 = the first confirmed person is kept): within it a confirmed
# track nearer than the engaged one by more than engage_switch_margin, metres (default 0.5),
# takes over. People are confirmed some frames apart (N-of-M hits, a partly hidden first
# view), so the first one confirmed is often not the nearest.
# When the engaged person's track is deleted, nobody is engaged (the estimate says "not
# found") for up to engage_lost_wait seconds unless that person comes back (re-identified,
# reid_gallery: the old id returns, and the engagement with it); then the nearest
# confirmed person is engaged. A robot that lost its person searches instead of following
# whoever else is in view (default 0 = the nearest at once). Shipped: 2.0 s, 0.5 m, and
# reid_memory (60 s: past it the same id cannot come back). SYNTHETIC training split, the
# five multi-person scenarios (pdt_generate --split train; pdt_offline, pdt_evaluate),
# estimate RMSE / coverage at settle 0 / lost 0 (before) -> 2 / 60: pooled 1.392 m / 0.66
# -> 0.242 m / 0.62; bending 1.143 / 0.96 -> 0.495 / 0.99, demo 1.768 / 0.91 -> 0.521 /
# 0.62, long_mixed 1.629 / 0.57 -> 0.057 / 0.49, three_people 0.977 / 0.51 -> 0.117 /
# 0.62, two_crossing 0.043 / 1.00 unchanged. Lost 10 / 20 / 30 s gave long_mixed 1.716 /
# 0.700 / 0.057 (its person is away for 20-30 s); settle 2 with lost 0: three_people 1.351.
engage_settle_time: 2.0
engage_switch_margin: 0.5
engage_lost_wait: 60.0
