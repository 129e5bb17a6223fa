#include "pdt/core/odometry_history.h"

#include <algorithm>
#include <cmath>

namespace pdt {

bool OdometryHistory::add(double t, const Pose2D& pose) { return append(t, pose, std::nullopt); }

bool OdometryHistory::add(double t, const Pose2D& pose, const Twist2D& twist) {
  const bool finite = std::isfinite(twist.vx) && std::isfinite(twist.vy) &&
                      std::isfinite(twist.wz);
  return append(t, pose, finite ? std::optional<Twist2D>(twist) : std::nullopt);
}

bool OdometryHistory::append(double t, const Pose2D& pose, const std::optional<Twist2D>& twist) {
  // A NaN pose would spread through the ego-motion into every track: drop it instead.
  if (!std::isfinite(t) || !std::isfinite(pose.x) || !std::isfinite(pose.y) ||
      !std::isfinite(pose.yaw)) {
    return false;
  }
  if (!poses_.empty() && t < poses_.back().t - params_.reset_backwards) poses_.clear();
  if (!poses_.empty() && t <= poses_.back().t) return false;
  poses_.push_back({t, pose, twist});
  while (poses_.size() > 2 && poses_.front().t < t - params_.keep) poses_.pop_front();
  return true;
}

namespace {

// The pose after moving at a constant twist (base_link velocities) for dt: the exact arc.
Pose2D integrate(const Pose2D& p, const Twist2D& v, double dt) {
  const double dyaw = v.wz * dt;
  // Displacement in the start pose's frame: the chord of the arc (the limit for wz -> 0).
  const double a = std::abs(dyaw) > 1e-9 ? std::sin(dyaw) / v.wz : dt;
  const double b = std::abs(dyaw) > 1e-9 ? (1.0 - std::cos(dyaw)) / v.wz : 0.0;
  const double dx = a * v.vx - b * v.vy, dy = b * v.vx + a * v.vy;
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  return {p.x + c * dx - s * dy, p.y + s * dx + c * dy, wrapAngle(p.yaw + dyaw)};
}

}  // namespace

OdometryInput OdometryHistory::at(double t) const {
  OdometryInput out;
  if (poses_.empty() || t < poses_.front().t) return out;
  const Stamped& newest = poses_.back();
  if (t > newest.t) {
    const double ahead = t - newest.t;
    out.ahead = ahead;
    if (newest.twist && ahead <= params_.extrapolate_time) {
      out.pose = integrate(newest.pose, *newest.twist, ahead);
      out.valid = true;
    } else if (ahead <= params_.stale_time) {
      out.pose = newest.pose;
      out.valid = true;
    }
    return out;
  }
  out.valid = true;
  if (t == newest.t) {
    out.pose = newest.pose;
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
