#include "pdt/core/floor_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pdt {

const char* floorSourceName(FloorTrackSource s) {
  switch (s) {
    case FloorTrackSource::kPrior: return "prior";
    case FloorTrackSource::kFitted: return "fitted";
    case FloorTrackSource::kHeld: return "held";
    default: return "none";
  }
}

namespace {

constexpr float kDegToRad = 3.14159265f / 180.0f;

Eigen::Vector3f toVec(const FloorPose& p) { return {p.height, p.pitch, p.roll}; }
FloorPose toPose(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

Eigen::Matrix3f diag(float height, float angle) {
  return Eigen::Vector3f(height * height, angle * angle, angle * angle).asDiagonal();
}

float chi2(const Eigen::Vector3f& d, const Eigen::Matrix3f& S) {
  return d.dot(S.ldlt().solve(d));
}

}  // namespace

FloorPose floorPoseFromPlane(const FloorPlane& plane) {
  const Eigen::Vector3f n = plane.normal.normalized();
  // n = (cos p sin r, -cos p cos r, -sin p)
  return {plane.offset, std::asin(std::clamp(-n.z(), -1.0f, 1.0f)), std::atan2(n.x(), -n.y())};
}

FloorPlane planeFromFloorPose(const FloorPose& pose) {
  FloorPlane pl;
  const float cp = std::cos(pose.pitch);
  pl.normal = Eigen::Vector3f(cp * std::sin(pose.roll), -cp * std::cos(pose.roll),
                              -std::sin(pose.pitch));
  pl.offset = pose.height;
  return pl;
}

FloorTracker::FloorTracker(const FloorTrackerParams& params) : params_(params) {
  R_ = diag(params_.fit_sigma_height, params_.fit_sigma_angle_deg * kDegToRad);
  P0_ = diag(params_.prior_sigma_height, params_.prior_sigma_angle_deg * kDegToRad);
}

void FloorTracker::reset() {
  initialised_ = false;
  from_fits_ = false;
  rejected_in_row_ = 0;
  status_ = FloorTrackStatus{};
}

void FloorTracker::startFrom(const Vec3& x, const Mat3& P, FloorTrackSource source,
                             double stamp) {
  x_ = x;
  P_ = P;
  initialised_ = true;
  from_fits_ = source == FloorTrackSource::kFitted;
  lone_fit_ = false;
  rejected_in_row_ = 0;
  if (from_fits_) last_fit_stamp_ = stamp;
}

void FloorTracker::comparePrior() {
  status_.has_prior = prior_.has_value();
  if (!prior_) return;
  status_.prior = toPose(*prior_);
  const Vec3 d = x_ - *prior_;
  status_.prior_error = toPose(d);
  status_.prior_disagrees = from_fits_ && chi2(d, P_ + P0_) > params_.gate_chi2;
}

const FloorTrackStatus& FloorTracker::update(double stamp, const std::optional<FloorPlane>& prior,
                                             const std::optional<FloorPlane>& fit,
                                             PriorKind kind) {
  const int fits = status_.fits;
  status_ = FloorTrackStatus{};
  status_.fits = fits;
  prior_.reset();
  if (prior) prior_ = toVec(floorPoseFromPlane(*prior));
  if (initialised_ && stamp < last_stamp_) reset();  // time ran backwards: a new run
  if (!initialised_) {
    if (prior_) {
      startFrom(*prior_, P0_, FloorTrackSource::kPrior, stamp);
    } else if (!fit) {
      return status_;  // kNone
    }
  } else {
    P_ += diag(params_.drift_height, params_.drift_angle_deg * kDegToRad) *
          static_cast<float>(std::max(0.0, stamp - last_stamp_));
  }
  last_stamp_ = stamp;
  if (!from_fits_ && prior_) {  // the prior alone (it may have changed: a moving head)
    x_ = *prior_;
    P_ = P0_;
  }

  if (fit) {
    const Vec3 z = toVec(floorPoseFromPlane(*fit));
    if (!initialised_ || (!from_fits_ && !prior_)) {
      startFrom(z, R_, FloorTrackSource::kFitted, stamp);
      status_.fit_used = true;
    } else if (!from_fits_) {
      // First fit against the prior: when they disagree beyond both noises, the fit wins
      // outright rather than being averaged with a wrong prior.
      if (chi2(z - x_, P_ + R_) > params_.gate_chi2) {
        startFrom(z, R_, FloorTrackSource::kFitted, stamp);
        // Against tf one fit is not enough to hold; against camera.yaml's guess it is.
        lone_fit_ = kind == PriorKind::kMeasured;
      } else {
        const Mat3 K = P_ * (P_ + R_).inverse();
        x_ += K * (z - x_);
        P_ = (Mat3::Identity() - K) * P_;
        from_fits_ = true;
      }
      status_.fit_used = true;
    } else if (chi2(z - x_, P_ + R_) <= params_.gate_chi2) {
      const Mat3 S = P_ + R_;            // innovation covariance
      const Mat3 K = P_ * S.inverse();   // gain
      x_ += K * (z - x_);
      P_ = (Mat3::Identity() - K) * P_;
      rejected_in_row_ = 0;
      lone_fit_ = false;
      status_.fit_used = true;
    } else {
      const bool agrees = rejected_in_row_ > 0 &&
                          chi2(z - last_rejected_, 2.0f * R_) <= params_.gate_chi2;
      rejected_in_row_ = agrees ? rejected_in_row_ + 1 : 1;
      last_rejected_ = z;
      if (rejected_in_row_ >= params_.reinit_after) {
        startFrom(z, R_, FloorTrackSource::kFitted, stamp);
        status_.fit_used = true;
      } else {
        status_.fit_rejected = true;
      }
    }
    if (status_.fit_used) {
      last_fit_stamp_ = stamp;
      ++status_.fits;
    }
  }
  // A lone fit that overruled a tf prior is not held: the prior is back on the next frame
  // without a fit. (One taken against camera.yaml stays when a tf arrives later: dropping it
  // then moves every track's ground point at once, measured in rostest graph_faults.)
  if (from_fits_ && !status_.fit_used && prior_ &&
      (lone_fit_ || stamp - last_fit_stamp_ > params_.hold_time)) {
    startFrom(*prior_, P0_, FloorTrackSource::kPrior, stamp);
  }
  status_.source = status_.fit_used ? FloorTrackSource::kFitted
                   : from_fits_     ? FloorTrackSource::kHeld
                                    : FloorTrackSource::kPrior;
  status_.pose = toPose(x_);
  status_.sigma = P_.diagonal().cwiseSqrt();
  comparePrior();
  return status_;
}

std::string describeFloorVsPrior(const FloorTrackStatus& st) {
  constexpr float kRadToDeg = 180.0f / 3.14159265f;
  const FloorPose& e = st.pose;
  const FloorPose& p = st.prior;
  const FloorPose& d = st.prior_error;
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "camera height %.2f m (prior %.2f, %+.2f), pitch %.1f deg (prior %.1f, %+.1f), "
                "roll %.1f deg (prior %.1f, %+.1f)",
                e.height, p.height, d.height, e.pitch * kRadToDeg, p.pitch * kRadToDeg,
                d.pitch * kRadToDeg, e.roll * kRadToDeg, p.roll * kRadToDeg, d.roll * kRadToDeg);
  return buf;
}

FloorEstimate floorEstimateFrom(const FloorTrackStatus& status, int inliers) {
  FloorEstimate est;
  switch (status.source) {
    case FloorTrackSource::kNone: return est;
    case FloorTrackSource::kPrior: est.source = FloorSource::kMounting; break;
    default:
      est.source = status.has_prior && !status.prior_disagrees ? FloorSource::kMountingRefined
                                                               : FloorSource::kEstimated;
      est.inliers = status.fit_used ? inliers : 0;
  }
  est.plane = planeFromFloorPose(status.pose);
  return est;
}

Eigen::Isometry3f mountingOnFloor(const std::optional<Eigen::Isometry3f>& prior,
                                  const FloorPlane& floor) {
  const Eigen::Isometry3f T0 = prior ? *prior : mountingTransform(0.0f, 0.0f);
  const Eigen::Vector3f n0 = floorFromMounting(T0).normal;
  const Eigen::Quaternionf Q = Eigen::Quaternionf::FromTwoVectors(n0, floor.normal.normalized());
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  // R^T e_z = Q R0^T e_z = Q n0 = the floor normal.
  T.linear() = T0.linear() * Q.toRotationMatrix().transpose();
  T.translation() = Eigen::Vector3f(T0.translation().x(), T0.translation().y(), floor.offset);
  return T;
}

}  // namespace pdt
