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
  # Estimate the floor by RANSAC (refining the mounting when one is known) (default true).
  estimate: true
  # With a known mounting: max deviation of the refined floor normal, degrees (default 8),
  # and of the camera height, metres (default 0.15); larger deviations keep the mounting.
  prior_max_angle_deg: 8.0
  prior_max_offset: 0.15
