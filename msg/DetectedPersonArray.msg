# All person detections of one frame. header.stamp is the stamp of the image pair the
# detections came from; header.frame_id is the frame of every DetectedPerson.position
# (base_link by default).
Header header
string camera_frame_id        # frame of DetectedPerson.position_camera (the optical frame)
pdt/DetectedPerson[] detections
# The camera's view on base_link's ground plane for this frame, from the mounting and the
# camera_info the detector used and config/depth_metric.yaml's range. The tracker takes its
# field of view and sensor position from here, so it keeps no copy of the camera.
geometry_msgs/Pose2D camera_pose  # x, y (m) and heading of the optical axis (rad), base_link
float32 fov_half_angle            # horizontal half angle, rad; 0 = not given (another detector)
float32 fov_min_range             # m
float32 fov_max_range             # m
