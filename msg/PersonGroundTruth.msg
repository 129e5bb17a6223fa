# Exact ground truth of one simulated person in one frame (synthetic sequences only).

uint32 person_id              # stable identity over the whole sequence, no unit
geometry_msgs/Point position_world  # ground point (between the feet) in the world frame, metres, z = 0
float32 heading_world         # body heading in the world frame, radians (0 = +x, counter-clockwise)
geometry_msgs/Point position_robot  # the same ground point in the GT robot frame (base_link of the GT pose), metres
geometry_msgs/Point centroid_camera # body centroid in the camera optical frame, metres
float32 height                # standing body height of this person, metres
uint8 posture                 # 0 standing, 1 walking, 2 sitting, 3 bending, 4 crouching, 5 standing with arms raised
bool in_view                  # true if any pixel of the person is visible in the depth image
float32 visible_fraction      # visible pixels / pixels of the unoccluded body, 0..1 (image border crops count as hidden)
uint32 bbox_x                 # pixel bounding box of the visible pixels (0 when not in view), pixels
uint32 bbox_y
uint32 bbox_width
uint32 bbox_height
