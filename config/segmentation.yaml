# pdt/Segmentation: metric depth -> candidate regions (paper section 3.1).
# Inputs:  depth (sensor_msgs/Image; 32FC1 m from pdt/DepthMetric, 16UC1 mm accepted),
#          camera_info (optional; see camera.yaml).
# Outputs: blobs (pdt/DepthBlobArray, every region with its 3D statistics and the floor),
#          labels (sensor_msgs/Image 32SC1 at the working resolution, 0 = no region).

# Segmentation algorithm (default robust):
#   paper  - eqs. 1-3 as written: static threshold x (1 - local multi-level Otsu border map)
#            on the depth-as-gray image (see src/core/segmentation_paper.cpp for the reading)
#   robust - floor and wall removal, then region growing that stops at depth jumps larger
#            than the Kinect's noise (src/core/segmentation.cpp)
mode: robust
# Stride of the working image (default 2: 640x480 -> 320x240). 1 is exact but ~4x slower.
downsample: 2
# When > 0, the stride is chosen per image so the working image is about this many columns
# wide and `downsample` is ignored (default 0; 320 here: 640x480 -> stride 2 as above,
# 1280x960 -> 4, 320x240 -> 1). A working pixel then covers the same angle at any camera
# resolution, so the thresholds counted in working pixels keep their meaning and the cost
# follows what is in view, not the pixel count.
working_width: 320
# Regions with fewer working-resolution pixels are dropped (default 25).
min_region_pixels: 25
paper:
  # T_static of eq. 2, metres (default 4.5; the paper gives no value).
  static_threshold: 4.5
  # Local Otsu tiles across / down the working image (defaults 8 and 6).
  tiles_x: 8
  tiles_y: 6
  # Otsu thresholds per tile, i.e. levels + 1 depth classes (default 3).
  levels: 3
  # A class whose histogram entropy is below this (bits) is not split further (default 1.5).
  min_class_entropy: 1.5
robust:
  # Pixels farther than this are ignored, metres (default 8.0).
  max_depth: 8.0
  # Neighbours join one region if |z1 - z2| <= edge_k * sigma_z(z) + edge_c, with the
  # Kinect noise sigma_z(z) = 1.425e-3 z^2 m. edge_k: no unit (default 3); edge_c: metres
  # (default 0.03).
  edge_k: 3.0
  edge_c: 0.03
  # Pixels up to this many working pixels apart with only pixels without a depth reading
  # between them are neighbours too, by the same test (default 0 = off; 1 here). A sensor
  # that returns no reading says nothing about what is there: a line of dropout across a
  # chin, a dark belt or an IR-absorbing stripe must not cut a body in two. A shadow at a
  # depth edge still separates, since the depths on its two sides differ.
  bridge_invalid: 1
  # Points lower than floor_margin + floor_sigmas * sigma_z(d) above the floor are floor
  # (defaults 0.05 m and 2).
  floor_margin: 0.05
  floor_sigmas: 2.0
  walls:
    # Remove large vertical planes (walls, wardrobe fronts) before region growing (default true).
    enabled: true
    # Planes tried per frame (default 4).
    max_walls: 4
    # A connected plane piece is a wall if larger than a group of people could be: surface
    # in m^2 (default 1.5), or horizontal extent in m (default 2.0), or height in m (default 2.2).
    min_area: 1.5
    min_width: 2.0
    min_height: 2.2
floor:
  # Fit the floor in every depth image (a RANSAC plane on the lower 60 % of the rows) and
  # fuse it with the mounting prior (tf, else camera.yaml) over time (default true). With
  # false, the prior alone is the floor.
  estimate: true
  # Plausible floors: normal within max_tilt_deg of the camera's -y axis, degrees (default
  # 40), camera min_camera_height..max_camera_height above it, metres (defaults 0.2, 2.5;
  # 2.0 here: the tallest domestic robots carry their head camera at 1.6-1.8 m, so a plane
  # 2 m or more below the camera is a slant across objects, such as the 2.47 m / 22.7 deg
  # fit on a far sloped surface in SYNTHETIC robot_following), supported by at least
  # min_inliers sampled points (default 120).
  max_tilt_deg: 40.0
  min_camera_height: 0.2
  max_camera_height: 2.0
  min_inliers: 120
  # Nothing solid lies below a floor: a fit with more sampled points beneath it than this
  # fraction of its inliers is a table top, a seat or a slant across objects, and is
  # dropped (default 0.1). RANSAC hypotheses per frame (default 300; implausible ones cost
  # nothing, and the floor can be a small share of the lower image).
  max_below_fraction: 0.1
  ransac_iterations: 300
  # The filtered camera height, pitch and roll (src/core/floor_tracker.cpp: a Kalman filter
  # with a chi-square gate). When the prior and the fitted floor disagree beyond both noises,
  # the fit wins and a throttled warning gives the difference. Through frames without a fit,
  # such an estimate is held against a tf prior only once a second fit has agreed with it (a
  # stray fit must not replace the robot's own tf for hold_time); against camera.yaml's
  # mounting (no tf), one fit is held.
  tracking:
    # Trust in the prior, 1 sigma: metres (default 0.05) and degrees (default 3).
    prior_sigma_height: 0.05
    prior_sigma_angle_deg: 3.0
    # Noise of one frame's fit, 1 sigma: metres (default 0.02) and degrees (default 1.0).
    fit_sigma_height: 0.02
    fit_sigma_angle_deg: 1.0
    # Random-walk drift of the true mounting: m/sqrt(s) (default 0.01), deg/sqrt(s) (0.5).
    drift_height: 0.01
    drift_angle_deg: 0.5
    # Chi-square gate on the 3-dof innovation (default 11.34, i.e. 99 %).
    gate_chi2: 11.34
    # Consecutive gated-out fits that agree with each other and restart the estimate there
    # (default 3).
    reinit_after: 3
    # Without a floor in view the last estimate is kept this long, then the prior, seconds
    # (default 10).
    hold_time: 10.0
# Graph only: subscribe the inputs even while nobody listens to this stage's outputs
# (default false: a stage nobody listens to costs nothing; the tracker always listens, so in
# the shipped graph every stage runs for every frame).
always_on: false
