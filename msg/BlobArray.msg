# All blobs of one depth frame. header.stamp and header.frame_id are those of the depth
# image the blobs came from (a camera optical frame).
Header header
pdt/Blob[] blobs
