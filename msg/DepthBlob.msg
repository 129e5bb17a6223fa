# One connected depth region (candidate person) found by the segmentation stage.
# Pixel quantities refer to the full-resolution registered depth/RGB image (640x480 on a
# Kinect v1). Metric quantities are in the camera optical frame of the array's header
# (x right, y down, z forward, metres) unless the field says otherwise.

uint8 REJECTION_NONE = 0        # accepted by the blob filter (or not filtered yet)
uint8 REJECTION_TOO_FAR = 1     # centroid farther than the filter's max_distance
uint8 REJECTION_TOO_SMALL = 2   # visible surface too small for a person
uint8 REJECTION_TOO_SHORT = 3   # visible height below the filter's min_height
uint8 REJECTION_TOO_NARROW = 4  # narrower than a person seen side-on
uint8 REJECTION_TOP_TOO_LOW = 5 # top below a seated head: table, couch, clutter
uint8 REJECTION_TOP_TOO_HIGH = 6  # top above any head: wall, door, shelf
uint8 REJECTION_TOO_TALL = 7    # visible height above any person
uint8 REJECTION_TOO_WIDE = 8    # wider than one person and not splittable into people
uint8 REJECTION_TOO_FLAT = 9    # height / width below a person's aspect ratio

uint32 id                 # index of the blob within its BlobArray (0-based), no unit
int32 label               # region label in the accompanying labels image (1..n), no unit
uint8 rejection           # REJECTION_* above: why the blob filter dropped it
uint32 bbox_x             # left column of the pixel bounding box, pixels
uint32 bbox_y             # top row of the pixel bounding box, pixels
uint32 bbox_width         # bounding-box width, pixels
uint32 bbox_height        # bounding-box height, pixels
geometry_msgs/Point centroid  # mean 3D point of the blob, metres, camera optical frame
float32 width             # metric horizontal extent (1st-99th percentile), metres
float32 height            # metric vertical extent (1st-99th percentile), metres
float32 top_height        # height of the blob's top above the floor, metres (NaN if the floor is unknown)
float32 bottom_height     # height of the blob's bottom above the floor, metres (NaN if unknown)
float32 depth_min         # nearest depth of the blob's pixels, metres along the optical axis
float32 depth_max         # farthest depth of the blob's pixels, metres along the optical axis
uint32 point_count        # valid depth pixels in the blob (full-resolution equivalent), no unit
float32 area              # visible surface, square metres
