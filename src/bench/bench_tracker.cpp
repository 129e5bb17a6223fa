// Time per Tracker::step() with 5 people walking in view (5 tracks, 5 detections per frame),
// in both association modes, against a naive peer in the same run: one cv::Mat Kalman filter
// per track with cv::KalmanFilter's predict/correct algebra (dense cv::gemm + cv::invert;
// cv::KalmanFilter itself lives in opencv_video, which pdt_core does not link) and greedy
// nearest-neighbour matching, no lifecycle. Target: <= 0.1 ms per frame.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "pdt/core/tracker.h"

namespace {

constexpr int kPeople = 5;
constexpr int kSteps = 20000;
constexpr double kDt = 1.0 / 30.0;

// People bounce inside a box well inside the FOV; detections carry the sensor-model noise.
std::vector<std::vector<pdt::Detection>> makeWorkload() {
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector2d> p(kPeople), v(kPeople);
  for (int k = 0; k < kPeople; ++k) {
    p[k] = Eigen::Vector2d(2.0 + 0.9 * k, -1.0 + 0.5 * k);
    v[k] = Eigen::Vector2d(u(rng), u(rng)).normalized() * 0.8;
  }
  std::vector<std::vector<pdt::Detection>> frames(kSteps);
  for (auto& frame : frames) {
    for (int k = 0; k < kPeople; ++k) {
      p[k] += v[k] * kDt;
      if (p[k].x() < 2.0 || p[k].x() > 6.0) v[k].x() = -v[k].x();
      if (std::abs(p[k].y()) > 0.9) v[k].y() = -v[k].y();
      pdt::Detection d;
      d.position = p[k] + 0.05 * Eigen::Vector2d(n01(rng), n01(rng));
      d.width = 0.5;
      d.height = 1.7;
      frame.push_back(d);
    }
  }
  return frames;
}

struct Stats {
  double median_us, p90_us;
};

Stats summarise(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  return {us[us.size() / 2], us[us.size() * 9 / 10]};
}

template <typename StepFn>
Stats timeSteps(const std::vector<std::vector<pdt::Detection>>& frames, StepFn step) {
  std::vector<double> us;
  us.reserve(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    step(k * kDt, frames[k]);
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  return summarise(us);
}

// The naive peer: cv::KalmanFilter's equations on dense cv::Mat, greedy nearest matching.
struct NaiveTrack {
  cv::Mat x, P;
};

class NaiveTracker {
 public:
  NaiveTracker() {
    F_ = cv::Mat::eye(4, 4, CV_64F);
    F_.at<double>(0, 2) = F_.at<double>(1, 3) = kDt;
    H_ = cv::Mat::zeros(2, 4, CV_64F);
    H_.at<double>(0, 0) = H_.at<double>(1, 1) = 1.0;
    Q_ = cv::Mat::eye(4, 4, CV_64F) * 1e-3;
    R_ = cv::Mat::eye(2, 2, CV_64F) * 0.0025;
  }
  void step(const std::vector<pdt::Detection>& dets) {
    for (NaiveTrack& t : tracks_) {  // predict: x = F x, P = F P F^T + Q
      t.x = F_ * t.x;
      cv::gemm(F_ * t.P, F_, 1.0, Q_, 1.0, t.P, cv::GEMM_2_T);
    }
    std::vector<char> used(dets.size(), 0);
    for (NaiveTrack& t : tracks_) {
      int best = -1;
      double best_d = 0.5;
      for (size_t j = 0; j < dets.size(); ++j) {
        const double d = std::hypot(dets[j].position.x() - t.x.at<double>(0),
                                    dets[j].position.y() - t.x.at<double>(1));
        if (!used[j] && d < best_d) {
          best_d = d;
          best = static_cast<int>(j);
        }
      }
      if (best < 0) continue;
      used[best] = 1;
      const cv::Mat z = (cv::Mat_<double>(2, 1) << dets[best].position.x(), dets[best].position.y());
      cv::Mat S;  // S = H P H^T + R, K = P H^T S^-1
      cv::gemm(H_ * t.P, H_, 1.0, R_, 1.0, S, cv::GEMM_2_T);
      const cv::Mat K = t.P * H_.t() * S.inv(cv::DECOMP_SVD);
      t.x = t.x + K * (z - H_ * t.x);
      t.P = t.P - K * H_ * t.P;
    }
    for (size_t j = 0; j < dets.size(); ++j) {
      if (used[j]) continue;
      NaiveTrack t;
      t.x = (cv::Mat_<double>(4, 1) << dets[j].position.x(), dets[j].position.y(), 0, 0);
      t.P = cv::Mat::eye(4, 4, CV_64F);
      tracks_.push_back(t);
    }
  }
  size_t size() const { return tracks_.size(); }

 private:
  cv::Mat F_, H_, Q_, R_;
  std::vector<NaiveTrack> tracks_;
};

}  // namespace

int main() {
  const auto frames = makeWorkload();
  std::printf("bench_tracker: %d steps, %d people walking in view, 5 detections per frame\n",
              kSteps, kPeople);
  for (const pdt::AssociationMode mode :
       {pdt::AssociationMode::kGlobal, pdt::AssociationMode::kPaper}) {
    pdt::TrackerParams params;
    params.association.mode = mode;
    pdt::Tracker tracker(params);
    const pdt::OdometryInput odom{pdt::Pose2D{}, true};
    const Stats s = timeSteps(frames, [&](double t, const std::vector<pdt::Detection>& d) {
      tracker.step(t, odom, d);
    });
    int confirmed = 0;
    for (const pdt::Track& t : tracker.tracks()) confirmed += t.isConfirmed() ? 1 : 0;
    std::printf("  pdt::Tracker %-6s  median %7.2f us  p90 %7.2f us  (tracks at end: %zu, "
                "confirmed %d, ids used: %u)\n",
                mode == pdt::AssociationMode::kGlobal ? "global" : "paper", s.median_us, s.p90_us,
                tracker.tracks().size(), confirmed,
                tracker.tracks().empty() ? 0u : tracker.tracks().back().id);
  }
  NaiveTracker naive;
  const Stats s = timeSteps(frames, [&](double, const std::vector<pdt::Detection>& d) {
    naive.step(d);
  });
  std::printf("  peer: cv::Mat KF + greedy  median %7.2f us  p90 %7.2f us  (tracks at end: %zu)\n",
              s.median_us, s.p90_us, naive.size());
  std::printf("  target: <= 100 us per frame with 5 tracks\n");
  return 0;
}
