# One person track of the multi-person Kalman tracker at the time of the array's header.
# Positions and velocities are on the ground plane (z = 0) of the array's header frame
# (base_link or odom).

uint8 STATE_TENTATIVE = 0     # seen, not yet confirmed by enough hits
uint8 STATE_CONFIRMED = 1     # confirmed and matched recently
uint8 STATE_COASTING = 2      # confirmed, currently predicted without measurement (missed, occluded or out of view)

uint32 track_id               # unique, never reused within a run, no unit
uint8 state                   # one of STATE_* above
geometry_msgs/Point position  # x, y in metres (z = 0)
geometry_msgs/Vector3 velocity  # vx, vy in metres per second (z = 0)
# Covariance of (x, y, vx, vy), row-major 4x4; units m^2, m^2/s, m^2/s^2.
float64[16] covariance
float64 age                   # time since the track was created, seconds
uint32 hits                   # number of frames with an associated detection, no unit
uint32 misses                 # consecutive frames without an associated detection, no unit
bool matched                  # true if a detection updated this track in the current frame
# true if the tracker reports this track as a person now: confirmed, and matched within
# tracker.yaml's report_coast_time (a coasting track bridges a short occlusion or miss)
bool reported
