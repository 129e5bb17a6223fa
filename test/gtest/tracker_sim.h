// Small closed-loop simulator for the tracker gtests: people and the robot move in a world
// (= odom) frame, detections are the people's true base_link positions with noise drawn
// from the tracker's own sensor model, odometry is exact unless a test corrupts it.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <functional>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "pdt/core/tracker.h"

namespace pdt_test {

using PositionFn = std::function<Eigen::Vector2d(double)>;  // world position at time t
using PoseFn = std::function<pdt::Pose2D(double)>;          // robot pose in world at t

struct SimPerson {
  PositionFn position;
  cv::Mat histogram;  // carried by every detection of this person (may be empty)
  double width = 0.5, height = 1.7;
};

inline SimPerson person(PositionFn f, double width = 0.5, double height = 1.7) {
  SimPerson p;
  p.position = std::move(f);
  p.width = width;
  p.height = height;
  return p;
}

inline Eigen::Vector2d toRobot(const pdt::Pose2D& r, const Eigen::Vector2d& p_world) {
  return Eigen::Rotation2Dd(-r.yaw) * (p_world - Eigen::Vector2d(r.x, r.y));
}

inline PositionFn standing(double x, double y) {
  return [x, y](double) { return Eigen::Vector2d(x, y); };
}
inline PositionFn walking(Eigen::Vector2d p0, Eigen::Vector2d v, double t0 = 0.0) {
  return [p0, v, t0](double t) -> Eigen::Vector2d { return p0 + v * (t - t0); };
}
inline PoseFn still() { return [](double) { return pdt::Pose2D{}; }; }

// A colour histogram concentrated on one hue bin (8x8 hue-saturation).
inline cv::Mat hueHistogram(int hue_bin) {
  cv::Mat h = cv::Mat::zeros(8, 8, CV_32F);
  h.at<float>(hue_bin, 6) = 0.8f;
  h.at<float>(hue_bin, 7) = 0.2f;
  return h;
}

struct FrameRecord {
  double time = 0.0;
  std::vector<std::uint32_t> id_of_person;  // nearest confirmed track within 0.5 m, 0 = none
  std::vector<double> error_of_person;      // its position error, m (inf when none)
  int confirmed = 0;
};

struct Sim {
  pdt::TrackerParams params;
  std::vector<SimPerson> people;
  PoseFn robot = still();
  double noise_scale = 1.0;  // multiplies the sensor-model noise of the detections
  std::mt19937 rng{42};

  std::vector<pdt::Detection> detect(double t) {
    std::normal_distribution<double> n01(0.0, 1.0);
    std::vector<pdt::Detection> out;
    const pdt::Pose2D r = robot(t);
    for (const SimPerson& p : people) {
      const Eigen::Vector2d pw = p.position(t);  // NaN while the person is absent
      if (!pw.allFinite()) continue;
      const Eigen::Vector2d pb = toRobot(r, pw);
      if (!params.fov.contains(pb, false)) continue;
      const Eigen::Matrix2d R = pdt::measurementCovariance(pb, params.fov.mount, params.measurement);
      const Eigen::Matrix2d L = R.llt().matrixL();
      pdt::Detection d;
      d.position = pb + noise_scale * L * Eigen::Vector2d(n01(rng), n01(rng));
      d.width = p.width;
      d.height = p.height;
      d.histogram = p.histogram;
      out.push_back(d);
    }
    return out;
  }

  FrameRecord record(const pdt::Tracker& tracker, double t) const {
    FrameRecord rec;
    rec.time = t;
    const pdt::Pose2D r = robot(t);
    for (const SimPerson& p : people) {
      const Eigen::Vector2d pb = toRobot(r, p.position(t));
      std::uint32_t best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (const pdt::Track& tr : tracker.tracks()) {
        const double d = (tr.kf.position() - pb).norm();
        if (tr.isConfirmed() && d < 0.5 && d < best_d) {
          best = tr.id;
          best_d = d;
        }
      }
      rec.id_of_person.push_back(best);
      rec.error_of_person.push_back(best_d);
    }
    for (const pdt::Track& tr : tracker.tracks()) rec.confirmed += tr.isConfirmed() ? 1 : 0;
    return rec;
  }

  // Runs frames at t0, t0 + dt, ... < t1 (dt jittered by +-jitter), returns one record each.
  std::vector<FrameRecord> run(pdt::Tracker& tracker, double t0, double t1, double dt,
                               double jitter = 0.0) {
    std::uniform_real_distribution<double> u(-jitter, jitter);
    std::vector<FrameRecord> out;
    for (double t = t0; t < t1; t += dt + u(rng)) {
      tracker.step(t, pdt::OdometryInput{robot(t), true}, detect(t));
      out.push_back(record(tracker, t));
    }
    return out;
  }
};

}  // namespace pdt_test
