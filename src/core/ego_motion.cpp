#include "pdt/core/ego_motion.h"

#include <Eigen/Geometry>
#include <cmath>

namespace pdt {

namespace {

Eigen::Matrix2d rot(double a) { return Eigen::Rotation2Dd(a).toRotationMatrix(); }

Eigen::Matrix4d blockRot(double a) {
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
  J.topLeftCorner<2, 2>() = rot(a);
  J.bottomRightCorner<2, 2>() = rot(a);
  return J;
}

}  // namespace

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

OdometryIncrement odometryIncrement(const Pose2D& from, const Pose2D& to) {
  OdometryIncrement u;
  u.translation = rot(-from.yaw) * Eigen::Vector2d(to.x - from.x, to.y - from.y);
  u.dtheta = wrapAngle(to.yaw - from.yaw);
  return u;
}

void compensateEgoMotion(const OdometryIncrement& u, Eigen::Vector4d& x, Eigen::Matrix4d& P,
                         const OdometryNoise* noise) {
  const Eigen::Matrix2d Rt = rot(-u.dtheta);
  const Eigen::Vector2d d = x.head<2>() - u.translation;
  const Eigen::Vector2d v = x.tail<2>();
  const Eigen::Matrix4d J = blockRot(-u.dtheta);
  x.head<2>() = Rt * d;
  x.tail<2>() = Rt * v;
  P = J * P * J.transpose();
  if (noise == nullptr) return;
  // G = d x' / d (t, dtheta): dp'/dt = -R(-dtheta); dR(-a)/da = -R(-a) S with S = [0 -1; 1 0].
  Eigen::Matrix2d S;
  S << 0.0, -1.0, 1.0, 0.0;
  Eigen::Matrix<double, 4, 3> G = Eigen::Matrix<double, 4, 3>::Zero();
  G.topLeftCorner<2, 2>() = -Rt;
  G.block<2, 1>(0, 2) = -Rt * S * d;
  G.block<2, 1>(2, 2) = -Rt * S * v;
  const double dist = u.translation.norm();
  const double s_t = noise->sigma_trans_per_m * dist;
  const double s_r = noise->sigma_rot_per_rad * std::abs(u.dtheta) + noise->sigma_rot_per_m * dist;
  const Eigen::Vector3d sigma2(s_t * s_t, s_t * s_t, s_r * s_r);
  P += G * sigma2.asDiagonal() * G.transpose();
}

void robotToFixedFrame(const Pose2D& robot, const Eigen::Vector4d& x, const Eigen::Matrix4d& P,
                       Eigen::Vector4d& x_fixed, Eigen::Matrix4d& P_fixed) {
  const Eigen::Matrix4d J = blockRot(robot.yaw);
  x_fixed = J * x;
  x_fixed.head<2>() += Eigen::Vector2d(robot.x, robot.y);
  P_fixed = J * P * J.transpose();
}

}  // namespace pdt
