// Robot ego-motion on the ground plane (SE(2)) and its effect on a person state
// x = (x, y, vx, vy) held in the robot frame base_link. The velocity is the person's velocity
// over the ground, expressed in base_link axes, so a standing person has v = 0 whatever the
// robot does; the robot's motion only moves and rotates the frame the state is written in.
#pragma once

#include <Eigen/Core>

namespace pdt {

// A planar pose (x, y in metres, yaw in radians), e.g. base_link in odom (REP 105).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// The robot's motion between two frames, written in the OLD base_link frame: the new
// base_link origin sits at `translation` and is rotated by `dtheta` against the old one.
struct OdometryIncrement {
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();  // metres, old base_link
  double dtheta = 0.0;                                     // radians, counter-clockwise
};

// Uncertainty of an odometry increment, growing with the distance and angle travelled
// (wheel slip scales with motion, so a standing robot adds nothing).
struct OdometryNoise {
  double sigma_trans_per_m = 0.02;    // m of translation error per m travelled (default 2 %)
  double sigma_rot_per_rad = 0.02;    // rad of heading error per rad turned (default 2 %)
  double sigma_rot_per_m = 0.01;      // rad of heading error per m travelled (default 0.01)
};

double wrapAngle(double a);

// Increment from pose `from` to pose `to` (both in the same fixed frame, e.g. odom).
OdometryIncrement odometryIncrement(const Pose2D& from, const Pose2D& to);

// Re-expresses the state in the new robot frame: p' = R(-dtheta) (p - t), v' = R(-dtheta) v,
// P' = J P J^T with J = blockdiag(R(-dtheta), R(-dtheta)). With `noise`, the increment's own
// uncertainty is propagated as well (P' += G Sigma_u G^T, G = d(x')/d(t, dtheta)).
void compensateEgoMotion(const OdometryIncrement& u, Eigen::Vector4d& x, Eigen::Matrix4d& P,
                         const OdometryNoise* noise = nullptr);

// Expresses a base_link state in the fixed frame in which `robot` is the base_link pose
// (e.g. odom): p_o = R(yaw) p + t, v_o = R(yaw) v, P_o = J P J^T.
void robotToFixedFrame(const Pose2D& robot, const Eigen::Vector4d& x, const Eigen::Matrix4d& P,
                       Eigen::Vector4d& x_fixed, Eigen::Matrix4d& P_fixed);

}  // namespace pdt
