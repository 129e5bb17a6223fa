// Odometry poses by time, and the robot pose at a detection's stamp: what the tracker
// nodelet and the offline runner both use, so that they give the tracker the same inputs.
#pragma once

#include <deque>
#include <limits>
#include <optional>

#include "pdt/core/ego_motion.h"
#include "pdt/core/tracker.h"

namespace pdt {

struct OdometryHistoryParams {
  // A pose wanted later than the newest one is held for this long, then invalid (s, 0.5).
  double stale_time = 0.5;
  // A message this much older than the newest means the bag restarted: history cleared (s, 1.0).
  double reset_backwards = 1.0;
  // Poses older than the newest by more than this are dropped (s; default 5, the nodelet;
  // the offline runner pre-loads a whole bag and keeps everything).
  double keep = 5.0;
  // Past the newest pose, when it came with the robot's velocity (nav_msgs/Odometry's
  // twist), the pose is extrapolated at that constant velocity for up to this long instead
  // of held: slow odometry (1 Hz) still compensates a turning robot (s, default 0 = hold).
  double extrapolate_time = 0.0;
};

// The robot's velocity in base_link (REP 105: the twist of nav_msgs/Odometry).
struct Twist2D {
  double vx = 0.0, vy = 0.0, wz = 0.0;  // m/s, m/s, rad/s
};

class OdometryHistory {
 public:
  explicit OdometryHistory(const OdometryHistoryParams& params = {}) : params_(params) {}

  // Appends the pose of time t (s). Out-of-order or duplicate times are ignored (false);
  // a restart (see reset_backwards) clears the history first.
  bool add(double t, const Pose2D& pose);
  bool add(double t, const Pose2D& pose, const Twist2D& twist);

  // Pose at t: interpolated between the neighbouring poses (yaw along the shorter arc);
  // past the newest, extrapolated with its twist up to extrapolate_time, else the newest
  // pose held up to stale_time; otherwise invalid (also before the oldest).
  OdometryInput at(double t) const;

  bool empty() const { return poses_.empty(); }
  size_t size() const { return poses_.size(); }
  void clear() { poses_.clear(); }

 private:
  struct Stamped {
    double t;
    Pose2D pose;
    std::optional<Twist2D> twist;
  };
  bool append(double t, const Pose2D& pose, const std::optional<Twist2D>& twist);
  OdometryHistoryParams params_;
  std::deque<Stamped> poses_;
};

}  // namespace pdt
