#include "pdt/core/kalman_track.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace pdt {

namespace {

void clipSpeed(Eigen::Vector4d& x, double max_speed) {
  const double s = x.tail<2>().norm();
  if (max_speed > 0.0 && s > max_speed) x.tail<2>() *= max_speed / s;
}

}  // namespace

KalmanTrack::KalmanTrack(const Eigen::Vector2d& z, const Eigen::Matrix2d& R,
                         const MotionModel& model) {
  x << z, 0.0, 0.0;
  P.setZero();
  P.topLeftCorner<2, 2>() = R;
  P.bottomRightCorner<2, 2>() =
      model.initial_sigma_v * model.initial_sigma_v * Eigen::Matrix2d::Identity();
}

void KalmanTrack::predict(double dt, const MotionModel& model, double damping_tau) {
  if (!(dt > 0.0)) return;
  // Per axis, v' = a v and p' = p + b v: a = 1, b = dt without damping; a = exp(-dt/tau),
  // b = tau (1 - a) with it (the exact integral of the decaying velocity).
  double a = 1.0;
  double b = dt;
  if (damping_tau > 0.0) {
    a = std::exp(-dt / damping_tau);
    b = damping_tau * (1.0 - a);
  }
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = b;
  F(2, 2) = F(3, 3) = a;
  // Q of the continuous white-acceleration model, q = sigma_a^2:
  //   Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I].
  const double q = model.sigma_a * model.sigma_a;
  const double q_pp = q * dt * dt * dt / 3.0;
  const double q_pv = q * dt * dt / 2.0;
  const double q_vv = q * dt;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = Q(1, 1) = q_pp;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = q_pv;
  Q(2, 2) = Q(3, 3) = q_vv;
  x = F * x;
  P = F * P * F.transpose() + Q;
}

Eigen::Matrix2d KalmanTrack::innovationCovariance(const Eigen::Matrix2d& R) const {
  return P.topLeftCorner<2, 2>() + R;  // H P H^T + R with H = [I 0]
}

double KalmanTrack::mahalanobis2(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) const {
  const Eigen::Vector2d y = z - x.head<2>();  // z - Hx
  const Eigen::LDLT<Eigen::Matrix2d> S(innovationCovariance(R));
  if (S.info() != Eigen::Success || !S.isPositive()) return INFINITY;
  const double d2 = y.dot(S.solve(y));
  return std::isfinite(d2) ? d2 : INFINITY;
}

bool KalmanTrack::update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R,
                         const MotionModel& model) {
  if (!z.allFinite() || !R.allFinite()) return false;
  const Eigen::Matrix2d S = innovationCovariance(R);
  const Eigen::LLT<Eigen::Matrix2d> llt(S);
  if (llt.info() != Eigen::Success) return false;
  // K = P H^T S^-1, solved rather than inverted.
  const Eigen::Matrix<double, 4, 2> PHt = P.leftCols<2>();
  const Eigen::Matrix<double, 4, 2> K = llt.solve(PHt.transpose()).transpose();
  const Eigen::Vector2d y = z - x.head<2>();  // z - Hx
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H.leftCols<2>().setIdentity();
  // Joseph form (I - KH) P (I - KH)^T + K R K^T keeps P symmetric positive semi-definite.
  const Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity() - K * H;
  const Eigen::Vector4d x_new = x + K * y;
  const Eigen::Matrix4d P_new = IKH * P * IKH.transpose() + K * R * K.transpose();
  if (!x_new.allFinite() || !P_new.allFinite()) return false;
  x = x_new;
  P = 0.5 * (P_new + P_new.transpose());
  clipSpeed(x, model.max_speed);
  return true;
}

}  // namespace pdt
