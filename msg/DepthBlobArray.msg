# Blobs of one depth frame. header.stamp and header.frame_id are those of the depth image
# the blobs came from (a camera optical frame).

uint8 FLOOR_NONE = 0              # no floor known: top/bottom heights are NaN
uint8 FLOOR_MOUNTING = 1          # floor from the configured / tf camera mounting
uint8 FLOOR_ESTIMATED = 2         # floor estimated from the depth image (RANSAC)
uint8 FLOOR_MOUNTING_REFINED = 3  # mounting refined by RANSAC on the depth image

Header header
uint32 downsample         # stride of the working-resolution labels image published with this array
uint8 floor_source        # FLOOR_* above
# Floor plane in the camera optical frame: height above floor = n . p + d with
# (n_x, n_y, n_z, d); n unit, d in metres (the camera's height above the floor).
float32[4] floor_plane
pdt/DepthBlob[] blobs
