#include "pdt/core/sensor_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace pdt {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Position relative to the camera, in the camera's ground-plane axes (x along the optical axis).
Eigen::Vector2d inCamera(const Eigen::Vector2d& p_base, const CameraMount2D& mount) {
  return Eigen::Rotation2Dd(-mount.yaw) * (p_base - Eigen::Vector2d(mount.x, mount.y));
}

}  // namespace

bool FieldOfView::contains(const Eigen::Vector2d& p_base, bool with_margin) const {
  if (!p_base.allFinite()) return false;
  const Eigen::Vector2d c = inCamera(p_base, mount);
  const double range = c.norm();
  const double angle = std::atan2(c.y(), c.x());
  const double m_a = with_margin ? margin_deg : 0.0;
  const double m_r = with_margin ? margin_range : 0.0;
  return std::abs(angle) <= (half_angle_deg - m_a) * kDegToRad && range >= min_range + m_r &&
         range <= max_range - m_r;
}

FieldOfView cameraFieldOfView(const Eigen::Isometry3f& T_base_camera, const CameraIntrinsics& k,
                              int image_width, double min_range, double max_range,
                              const FieldOfView& margins) {
  FieldOfView f = margins;
  f.mount.x = T_base_camera.translation().x();
  f.mount.y = T_base_camera.translation().y();
  const Eigen::Vector3f axis = T_base_camera.linear().col(2);  // optical z in base_link
  f.mount.yaw = std::atan2(axis.y(), axis.x());
  // The wider of the two sides when the principal point is off centre.
  const double half_px = std::max<double>(k.cx, image_width - k.cx);
  f.half_angle_deg = std::atan2(half_px, k.fx) / kDegToRad;
  f.min_range = min_range;
  f.max_range = max_range;
  return f;
}

Eigen::Matrix2d measurementCovariance(const Eigen::Vector2d& p_base, const CameraMount2D& mount,
                                      const MeasurementNoise& noise) {
  const Eigen::Vector2d c = inCamera(p_base, mount);
  const double range = std::max(c.norm(), 1e-3);
  // Depth is measured along the optical axis; the ground range is a close stand-in for the
  // ray length at the distances a person is seen at (the height offset is under a metre).
  const double d = std::max(c.x(), 0.3);
  const double s_ray = noise.depth_coeff * d * d;
  const double s_lat = noise.lateral_base + noise.lateral_per_m * d;
  // Ray direction in base_link axes: the depth error lies along it, the lateral across it.
  const Eigen::Vector2d u = Eigen::Rotation2Dd(mount.yaw) * (c / range);
  const Eigen::Vector2d n(-u.y(), u.x());
  return s_ray * s_ray * u * u.transpose() + s_lat * s_lat * n * n.transpose() +
         noise.body * noise.body * Eigen::Matrix2d::Identity();
}

}  // namespace pdt
