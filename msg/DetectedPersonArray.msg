# All person detections of one frame. header.stamp is the stamp of the image pair the
# detections came from; header.frame_id is the frame of every DetectedPerson.position
# (base_link by default).
Header header
string camera_frame_id        # frame of DetectedPerson.position_camera (the optical frame)
pdt/DetectedPerson[] detections
