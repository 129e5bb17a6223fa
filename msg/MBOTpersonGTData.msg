# The ISR dataset's ground-truth message, field for field as published by
# read_dsr_dataset (topic mbot_person_gt_data). Identical definition, so the md5 matches
# the real bags; our generator writes it under the type name
# read_dsr_dataset/MBOTpersonGTData as the real bags do.
# World frame = the fixed GT system frame. Valid only when foundperson / foundMBOT are true;
# a person at x > 8 and y < -4 is the GT system's failure value and must be discarded.
# On mbot_person_estimated_data the same type carries a tracker estimate, with posePerson
# in the ROBOT frame.
Header header
string LeftFilename
string RightFilename
bool foundperson
bool foundMBOT
geometry_msgs/PoseWithCovariance poseMBOT
geometry_msgs/PoseWithCovariance posePerson
uint32 rightcamactive
uint32 leftcamactive
