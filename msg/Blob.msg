# One connected depth region (candidate person) found by the segmentation stage.
# Pixel quantities refer to the registered depth/RGB image (640x480 on a Kinect v1).
# Metric quantities are in the camera optical frame of the header (x right, y down,
# z forward, metres) unless the field says otherwise.

uint32 id                 # index of the blob within its BlobArray (0-based), no unit
uint32 bbox_x             # left column of the pixel bounding box, pixels
uint32 bbox_y             # top row of the pixel bounding box, pixels
uint32 bbox_width         # bounding-box width, pixels
uint32 bbox_height        # bounding-box height, pixels
geometry_msgs/Point centroid  # mean 3D point of the blob, metres, camera optical frame
float32 width             # metric horizontal extent (robust, 5th-95th percentile), metres
float32 height            # metric vertical extent (robust, 5th-95th percentile), metres
float32 top_height        # height of the blob's top above the floor, metres (NaN if the floor is unknown)
float32 depth_min         # nearest depth of the blob's pixels, metres along the optical axis
float32 depth_max         # farthest depth of the blob's pixels, metres along the optical axis
uint32 point_count        # number of valid depth pixels in the blob, no unit
