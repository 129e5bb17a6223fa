// One person's Kalman filter: state x = (x, y, vx, vy) on the ground plane of base_link,
// constant-velocity motion driven by zero-mean white acceleration noise, and a position
// measurement z = H x + noise. Ego-motion is applied separately (ego_motion.h) before predict().
#pragma once

#include <Eigen/Core>

namespace pdt {

struct MotionModel {
  // Continuous white-acceleration noise: spectral density q = sigma_a^2 (m^2/s^3), so Q
  // depends on dt only and not on the frame rate: a dropped frame gives the same Q as the
  // two steps it replaces. The velocity std grows by sigma_a per sqrt(s). Default 0.7,
  // measured on simulated 30 Hz detections with the sensor-model noise: position RMSE on a
  // 1.2 m circle walked at 1 m/s is ~0.05 m for any value in 0.3..1.0; velocity noise is
  // ~0.1 m/s RMS at 0.3, ~0.2 at 0.7, ~0.36 at 1.0; but with 5 people reversing instantly
  // (bench_tracker) 0.3 lost tracks 410 times in 20000 frames, 0.5 160 times, 0.7 never.
  double sigma_a = 0.7;           // m/s^(3/2) (default 0.7)
  // m/s, velocity std of a new track (default 0.5); also sets how fast a new track's gate
  // grows, hence how easily clutter confirms it.
  double initial_sigma_v = 0.5;
  double max_speed = 3.0;         // m/s, estimates beyond it are clipped (default 3: a run)
};

class KalmanTrack {
 public:
  KalmanTrack() = default;
  // Starts at the measured position z with covariance R and zero velocity.
  KalmanTrack(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, const MotionModel& model);

  // Time update over dt > 0 seconds. With damping_tau > 0 the velocity decays as
  // exp(-t / tau) (used while a person is unobserved, so a lost walker's prediction settles
  // instead of running away).
  void predict(double dt, const MotionModel& model, double damping_tau = 0.0);

  // Innovation covariance S = H P H^T + R and squared Mahalanobis distance of z.
  Eigen::Matrix2d innovationCovariance(const Eigen::Matrix2d& R) const;
  double mahalanobis2(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) const;

  // Measurement update; false (state untouched) if z, R or S is not usable.
  bool update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R, const MotionModel& model);

  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();

  Eigen::Vector2d position() const { return x.head<2>(); }
  Eigen::Vector2d velocity() const { return x.tail<2>(); }
};

}  // namespace pdt
