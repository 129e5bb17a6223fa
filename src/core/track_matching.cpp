#include "pdt/core/track_matching.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace pdt {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Sizes gate both modes: a blob of clearly different size is another object (sec. 3.3).
bool sizeCompatible(const Track& t, const Detection& d, double gate, double* penalty) {
  double sum = 0.0;
  const BodySize& s = t.size(d.extent);
  for (const double diff : {relativeSizeDifference(s.width, d.width),
                            relativeSizeDifference(s.height, d.height)}) {
    if (std::isnan(diff)) continue;
    if (diff > gate) return false;
    sum += (diff / gate) * (diff / gate);
  }
  *penalty = sum;
  return true;
}

double paperCost(const Track& t, const Detection& d, double time, const AssociationParams& p) {
  const double dist = (d.position - t.kf.position()).norm();
  const double reach = p.paper_gate_base + p.paper_max_speed * std::max(time - t.last_hit, 0.0);
  double unused = 0.0;
  if (dist > std::min(reach, p.max_distance) ||
      !sizeCompatible(t, d, p.paper_size_gate, &unused)) {
    return kInf;
  }
  return dist;
}

double globalCost(const Track& t, const Detection& d, const Eigen::Matrix2d& R,
                  const AssociationParams& p) {
  if ((d.position - t.kf.position()).norm() > p.max_distance) return kInf;
  const Eigen::Matrix2d S = t.kf.innovationCovariance(R);
  const Eigen::LDLT<Eigen::Matrix2d> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return kInf;
  const Eigen::Vector2d y = d.position - t.kf.position();  // z - Hx
  const double d2 = y.dot(ldlt.solve(y));
  if (!(d2 <= p.chi2_gate)) return kInf;
  double size_penalty = 0.0;
  if (!sizeCompatible(t, d, p.size_gate, &size_penalty)) return kInf;
  double app = appearanceDistance(t.histogram, d.histogram);
  if (std::isnan(app)) app = 0.0;  // no cue on one side: weight 0
  if (app > p.appearance_gate) return kInf;
  return d2 + p.size_weight * size_penalty + p.appearance_weight * app;
}

}  // namespace

Eigen::MatrixXd associationCost(const std::vector<Track>& tracks,
                                const std::vector<Detection>& detections,
                                const std::vector<Eigen::Matrix2d>& R, double time,
                                const AssociationParams& params) {
  Eigen::MatrixXd cost(tracks.size(), detections.size());
  for (size_t i = 0; i < tracks.size(); ++i) {
    for (size_t j = 0; j < detections.size(); ++j) {
      cost(i, j) = params.mode == AssociationMode::kPaper
                       ? paperCost(tracks[i], detections[j], time, params)
                       : globalCost(tracks[i], detections[j], R[j], params);
    }
  }
  return cost;
}

double unassignedCost(const AssociationParams& p) {
  return 0.5 * (p.chi2_gate + 2.0 * p.size_weight + p.appearance_weight) + 1e-6;
}

double relativeSizeDifference(double a, double b) {
  if (!(std::isfinite(a) && std::isfinite(b) && a > 0.0 && b > 0.0)) return NAN;
  return std::abs(a - b) / std::max(a, b);
}

double appearanceDistance(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty() || a.size != b.size || a.type() != b.type() || a.type() != CV_32F) {
    return NAN;
  }
  const double d = cv::compareHist(a, b, cv::HISTCMP_BHATTACHARYYA);
  return std::isfinite(d) ? std::clamp(d, 0.0, 1.0) : NAN;
}

void blendHistogram(cv::Mat& model, const cv::Mat& sample, double rate) {
  if (sample.empty() || sample.type() != CV_32F) return;
  cv::Mat s;
  cv::normalize(sample, s, 1.0, 0.0, cv::NORM_L1);
  if (model.empty() || model.size != s.size || model.type() != s.type()) {
    model = s;
    return;
  }
  cv::addWeighted(model, 1.0 - rate, s, rate, 0.0, model);
  cv::normalize(model, model, 1.0, 0.0, cv::NORM_L1);
}

cv::Mat torsoHistogram(const cv::Mat& bgr, const cv::Rect& roi, const cv::Mat& mask,
                       int hue_bins, int sat_bins) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return cv::Mat();
  const cv::Rect r = roi & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (r.area() == 0) return cv::Mat();
  cv::Mat hsv;
  cv::cvtColor(bgr(r), hsv, cv::COLOR_BGR2HSV);
  cv::Mat m;
  if (!mask.empty() && mask.size() == bgr.size() && mask.type() == CV_8U) m = mask(r);
  const int channels[] = {0, 1};
  const int sizes[] = {hue_bins, sat_bins};
  const float hue_range[] = {0.f, 180.f};
  const float sat_range[] = {0.f, 256.f};
  const float* ranges[] = {hue_range, sat_range};
  cv::Mat hist;
  cv::calcHist(&hsv, 1, channels, m, hist, 2, sizes, ranges);
  if (cv::sum(hist)[0] <= 0.0) return cv::Mat();
  cv::normalize(hist, hist, 1.0, 0.0, cv::NORM_L1);
  return hist;
}

}  // namespace pdt
