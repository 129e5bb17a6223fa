# Ground truth of every person in the scene at the stamp of one RGB-D frame (synthetic
# sequences only; topic /pdt/gt/persons). header.frame_id is the world frame ("world").
Header header
geometry_msgs/Pose robot_pose_world   # exact robot (base_link) pose in the world frame
pdt/PersonGroundTruth[] persons
