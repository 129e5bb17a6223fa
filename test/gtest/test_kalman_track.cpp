#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "pdt/core/ego_motion.h"
#include "pdt/core/kalman_track.h"
#include "pdt/core/sensor_model.h"

namespace {

TEST(EgoMotion, IncrementIsInTheOldRobotFrame) {
  const pdt::OdometryIncrement u =
      pdt::odometryIncrement(pdt::Pose2D{1.0, 1.0, M_PI / 2}, pdt::Pose2D{1.0, 2.0, M_PI});
  EXPECT_NEAR(u.translation.x(), 1.0, 1e-12);  // moved 1 m "forward" of the old heading
  EXPECT_NEAR(u.translation.y(), 0.0, 1e-12);
  EXPECT_NEAR(u.dtheta, M_PI / 2, 1e-12);
  EXPECT_NEAR(pdt::odometryIncrement({0, 0, 3.0}, {0, 0, -3.0}).dtheta, 2 * M_PI - 6.0, 1e-12);
}

TEST(EgoMotion, CompensationMovesPositionVelocityAndCovariance) {
  pdt::OdometryIncrement u;
  u.translation = Eigen::Vector2d(1.0, 0.0);
  u.dtheta = M_PI / 2;
  Eigen::Vector4d x(2.0, 0.0, 1.0, 0.0);
  Eigen::Matrix4d P = Eigen::Vector4d(1.0, 4.0, 9.0, 16.0).asDiagonal();
  pdt::compensateEgoMotion(u, x, P);
  EXPECT_TRUE(x.isApprox(Eigen::Vector4d(0.0, -1.0, 0.0, -1.0), 1e-12)) << x.transpose();
  EXPECT_TRUE(Eigen::Vector4d(P.diagonal()).isApprox(Eigen::Vector4d(4, 1, 16, 9), 1e-12));
}

TEST(EgoMotion, OdometryNoiseGrowsWithMotionOnly) {
  const pdt::OdometryNoise noise;
  Eigen::Vector4d x(3.0, 0.0, 0.0, 0.0);
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity() * 0.01;
  pdt::compensateEgoMotion(pdt::OdometryIncrement{}, x, P, &noise);
  EXPECT_NEAR(P(1, 1), 0.01, 1e-15);
  pdt::OdometryIncrement turn;
  turn.dtheta = 0.5;
  pdt::compensateEgoMotion(turn, x, P, &noise);
  // Heading error sigma = 0.02 * 0.5 rad at 3 m range adds ~(0.03 m)^2 across the ray.
  const double trace = P.topLeftCorner<2, 2>().trace();
  EXPECT_NEAR(trace, 0.02 + std::pow(3.0 * 0.01, 2), 1e-9);
}

TEST(EgoMotion, FixedFrameRoundTrip) {
  const pdt::Pose2D robot{2.0, -1.0, 0.7};
  const Eigen::Vector2d p_world(4.0, 3.0);
  const Eigen::Vector2d p_base =
      Eigen::Rotation2Dd(-robot.yaw) * (p_world - Eigen::Vector2d(robot.x, robot.y));
  Eigen::Vector4d x;
  x << p_base, 0.5, 0.0;
  Eigen::Vector4d xo;
  Eigen::Matrix4d Po;
  pdt::robotToFixedFrame(robot, x, Eigen::Matrix4d::Identity(), xo, Po);
  EXPECT_TRUE(xo.head<2>().isApprox(p_world, 1e-12));
  EXPECT_NEAR(xo(2), 0.5 * std::cos(0.7), 1e-12);
  EXPECT_TRUE(Po.isApprox(Eigen::Matrix4d::Identity(), 1e-12));
}

TEST(KalmanTrack, ProcessNoiseIndependentOfFrameRate) {
  pdt::MotionModel model;
  model.sigma_a = 1.0;
  pdt::KalmanTrack once, twice;
  once.P.setZero();
  twice.P.setZero();
  once.predict(0.2, model);
  twice.predict(0.1, model);
  twice.predict(0.1, model);
  EXPECT_TRUE(once.P.isApprox(twice.P, 1e-12));
  EXPECT_NEAR(once.P(0, 0), 0.2 * 0.2 * 0.2 / 3.0, 1e-12);  // q dt^3 / 3 with q = 1
}

TEST(KalmanTrack, DampedVelocityDecays) {
  pdt::KalmanTrack kf;
  kf.x << 0.0, 0.0, 1.0, 0.0;
  kf.predict(1.0, pdt::MotionModel(), 1.0);
  EXPECT_NEAR(kf.x(2), std::exp(-1.0), 1e-12);
  EXPECT_NEAR(kf.x(0), 1.0 - std::exp(-1.0), 1e-12);  // integral of the decaying speed
}

TEST(KalmanTrack, RejectsNonFiniteMeasurement) {
  pdt::KalmanTrack kf(Eigen::Vector2d(2, 0), Eigen::Matrix2d::Identity() * 0.01, {});
  const Eigen::Vector4d before = kf.x;
  EXPECT_FALSE(kf.update(Eigen::Vector2d(NAN, 0), Eigen::Matrix2d::Identity() * 0.01, {}));
  EXPECT_FALSE(kf.update(Eigen::Vector2d(2, 0), Eigen::Matrix2d::Constant(NAN), {}));
  EXPECT_EQ(kf.x, before);
  EXPECT_TRUE(kf.P.allFinite());
}

TEST(KalmanTrack, VelocityConvergesForConstantVelocityWalker) {
  std::mt19937 rng(1234);
  std::normal_distribution<double> n01(0.0, 1.0);
  const pdt::MotionModel model;
  const pdt::CameraMount2D mount;
  const Eigen::Vector2d v(0.8, -0.6);
  Eigen::Vector2d p(2.0, 1.0);
  pdt::KalmanTrack kf;
  const double dt = 1.0 / 30.0;
  Eigen::Vector2d mean_error = Eigen::Vector2d::Zero();
  int n = 0;
  for (int k = 0; k <= 90; ++k) {  // 3 s; the last second is checked
    if (k > 0) {
      p += v * dt;
      kf.predict(dt, model);
    }
    const Eigen::Matrix2d R = pdt::measurementCovariance(p, mount, {});
    const Eigen::Vector2d z = p + Eigen::Matrix2d(R.llt().matrixL()) *
                                      Eigen::Vector2d(n01(rng), n01(rng));
    if (k == 0) {
      kf = pdt::KalmanTrack(z, R, model);
    } else {
      ASSERT_TRUE(kf.update(z, R, model));
    }
    if (k < 60) continue;
    mean_error += kf.velocity() - v;
    ++n;
    // The filter's own velocity std (both axes) has settled below 0.5 m/s (~0.41 at the
    // default sigma_a = 0.7).
    EXPECT_LT(std::sqrt(kf.P(2, 2) + kf.P(3, 3)), 0.5);
  }
  EXPECT_LT((mean_error / n).norm(), 0.1) << (mean_error / n).transpose();
}

TEST(SensorModel, DepthNoiseAlongTheRayQuadraticInDepth) {
  const pdt::MeasurementNoise n;
  pdt::CameraMount2D mount;
  mount.x = 0.0;
  const Eigen::Matrix2d R4 = pdt::measurementCovariance({4.0, 0.0}, mount, n);
  EXPECT_NEAR(R4(0, 0), std::pow(1.425e-3 * 16, 2) + 0.0025, 1e-12);
  EXPECT_NEAR(R4(1, 1), std::pow(0.03 + 0.04, 2) + 0.0025, 1e-12);
  const Eigen::Matrix2d R8 = pdt::measurementCovariance({8.0, 0.0}, mount, n);
  EXPECT_GT(R8(0, 0), 3.0 * R4(0, 0));
  // Off-axis at 45 deg the ray error lies along (1, 1).
  const Eigen::Matrix2d Rd = pdt::measurementCovariance({4.0, 4.0}, mount, n);
  EXPECT_NEAR(Rd(0, 0), Rd(1, 1), 1e-12);
  EXPECT_LT(Rd(0, 1), 0.0);  // lateral (across the ray) dominates at this depth
}

TEST(SensorModel, FieldOfView) {
  const pdt::FieldOfView fov;
  EXPECT_TRUE(fov.contains({2.0, 0.0}));
  EXPECT_FALSE(fov.contains({2.0, 2.0}));   // 45 deg
  EXPECT_FALSE(fov.contains({0.4, 0.0}));   // too near
  EXPECT_FALSE(fov.contains({9.0, 0.0}));   // too far
  EXPECT_FALSE(fov.contains({-2.0, 0.0}));  // behind
  EXPECT_FALSE(fov.contains({NAN, 0.0}));
  // 27 deg off the camera's axis: inside the raw FOV, outside it shrunk by the 3 deg margin.
  const Eigen::Vector2d edge =
      Eigen::Vector2d(0.1, 0.0) + 3.0 * Eigen::Vector2d(std::cos(0.4712), std::sin(0.4712));
  EXPECT_TRUE(fov.contains(edge, false));
  EXPECT_FALSE(fov.contains(edge, true));
}

}  // namespace
