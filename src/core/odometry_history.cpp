#include "pdt/core/odometry_history.h"

#include <algorithm>
#include <cmath>

namespace pdt {

bool OdometryHistory::add(double t, const Pose2D& pose) {
  // A NaN pose would spread through the ego-motion into every track: drop it instead.
  if (!std::isfinite(t) || !std::isfinite(pose.x) || !std::isfinite(pose.y) ||
      !std::isfinite(pose.yaw)) {
    return false;
  }
  if (!poses_.empty() && t < poses_.back().t - params_.reset_backwards) poses_.clear();
  if (!poses_.empty() && t <= poses_.back().t) return false;
  poses_.push_back({t, pose});
  while (poses_.size() > 2 && poses_.front().t < t - params_.keep) poses_.pop_front();
  return true;
}

OdometryInput OdometryHistory::at(double t) const {
  OdometryInput out;
  if (poses_.empty() || t < poses_.front().t || t > poses_.back().t + params_.stale_time) {
    return out;
  }
  out.valid = true;
  if (t >= poses_.back().t) {
    out.pose = poses_.back().pose;
    return out;
  }
  // First pose not earlier than t; t >= front, so it has a predecessor unless it is front.
  const auto it = std::lower_bound(poses_.begin(), poses_.end(), t,
                                   [](const Stamped& s, double v) { return s.t < v; });
  if (it == poses_.begin()) {
    out.pose = it->pose;
    return out;
  }
  const Stamped& a = *(it - 1);
  const Stamped& b = *it;
  const double s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 1.0;
  out.pose.x = a.pose.x + s * (b.pose.x - a.pose.x);
  out.pose.y = a.pose.y + s * (b.pose.y - a.pose.y);
  out.pose.yaw = a.pose.yaw + s * wrapAngle(b.pose.yaw - a.pose.yaw);
  return out;
}

}  // namespace pdt
