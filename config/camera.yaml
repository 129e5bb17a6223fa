# Camera model shared by the depth stages (segmentation, blob filter, detector). Loaded into
# each of those nodelets' private namespaces by launch/pdt.launch.

# Frame the detections are reported in and the mounting is looked up to (default base_link).
base_frame: base_link
# Where the camera mounting (base_link <- optical frame) comes from (default tf):
#   tf     - tf2 lookup base_frame <- image frame_id, falling back to the values below
#   params - always the values below
#   none   - no mounting: the floor is estimated from each depth image alone
mounting_source: tf
# Configured mounting: camera position on base_link, metres (defaults 0.10, 0.0, 1.10) and
# downward tilt of the optical axis, degrees (default 10).
mount_x: 0.10
mount_y: 0.0
mount_height: 1.10
mount_tilt_deg: 10.0
# Intrinsics used until (or unless) camera_info arrives, pixels, for 640x480 (defaults:
# Kinect v1, fx = fy = 525, cx = 319.5, cy = 239.5; the ISR bags carry no camera_info).
fallback_fx: 525.0
fallback_fy: 525.0
fallback_cx: 319.5
fallback_cy: 239.5
