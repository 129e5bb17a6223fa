// Odometry poses by time, and the robot pose at a detection's stamp: what the tracker
// nodelet and the offline runner both use, so that they give the tracker the same inputs.
#pragma once

#include <deque>
#include <limits>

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
};

class OdometryHistory {
 public:
  explicit OdometryHistory(const OdometryHistoryParams& params = {}) : params_(params) {}

  // Appends the pose of time t (s). Out-of-order or duplicate times are ignored (false);
  // a restart (see reset_backwards) clears the history first.
  bool add(double t, const Pose2D& pose);

  // Pose at t: interpolated between the neighbouring poses (yaw along the shorter arc),
  // the newest pose up to stale_time past it, otherwise invalid (also before the oldest).
  OdometryInput at(double t) const;

  bool empty() const { return poses_.empty(); }
  size_t size() const { return poses_.size(); }
  void clear() { poses_.clear(); }

 private:
  struct Stamped {
    double t;
    Pose2D pose;
  };
  OdometryHistoryParams params_;
  std::deque<Stamped> poses_;
};

}  // namespace pdt
