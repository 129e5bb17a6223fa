# One person detection in one frame.

uint8 DETECTOR_HOG = 0        # HOG + linear SVM on a segmented blob
uint8 DETECTOR_HAAR = 1       # Haar upper-body cascade (fallback when HOG finds nobody)
uint8 DETECTOR_DEPTH = 2      # UNVERIFIED depth blob (no classifier confirmed it; person_detector.yaml emit_depth_only): not a detected person, sent after the people for the tracker's support of confirmed tracks (tracker.yaml unverified_support_time)
uint8 DETECTOR_HEAD_SHOULDERS = 3  # depth head-and-shoulders profile (close person, legs out of view; or a whole body HOG scored above 0 but under its threshold)

uint32 detection_id           # index of the detection within its frame (0-based), no unit
float32 confidence            # classifier score, no unit; higher is more certain (HOG: SVM margin, Haar: neighbour count, head-shoulders: shoulder/head width ratio)
uint8 detector                # which layer fired: one of DETECTOR_* above
# Position of the person's ground point (on the floor below the body centre) with its
# covariance (row-major 3x3, m^2), in the frame of the array's header (base_link).
# An unset dimension has a variance > 9999.
geometry_msgs/Point position
float64[9] position_covariance
geometry_msgs/Point position_camera  # visible surface centroid in the camera optical frame, metres (position is body_half_depth behind it)
uint32 bbox_x                 # left column of the pixel bounding box, pixels
uint32 bbox_y                 # top row, pixels
uint32 bbox_width             # width, pixels
uint32 bbox_height            # height, pixels
# Metric body size and which part of the body it measures; the tracker compares a track's
# size only with detections of the same extent (a Haar upper body updates a HOG track).
uint8 EXTENT_FULL_BODY = 0    # standing body: width, stature (head top above the floor)
uint8 EXTENT_UPPER_BODY = 1   # head and shoulders / upper body (Haar, close person)
uint8 EXTENT_SEATED = 2       # seated body: width, head top above the floor
uint8 extent
float32 body_width            # metres; NaN = unknown
float32 body_height           # metres; NaN = unknown
# Torso appearance for the tracker's association: hue-saturation histogram, 8 hue x 8
# saturation bins, row-major, L1-normalised, no unit. Empty when not computed.
float32[] appearance
