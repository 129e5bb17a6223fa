// Cost of pairing each track with each detection, in the paper's mode (nearest by distance
// with a displacement and size gate) or ours (Mahalanobis + size + appearance), and the
// appearance cue itself (torso hue-saturation histogram, Bhattacharyya distance).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "pdt/core/track_types.h"

namespace pdt {

enum class AssociationMode {
  kPaper,   // greedy nearest by Euclidean distance, displacement + blob-size gates (sec. 3.3)
  // Hungarian on a Mahalanobis + size + appearance cost with chi-square gate, run as a
  // cascade: confirmed tracks matched in the previous frame first, then coasting confirmed
  // tracks, then tentative ones, so a vague coasting or clutter track never takes a
  // detection from a person tracked in the frame before.
  kGlobal,
};

struct AssociationParams {
  AssociationMode mode = AssociationMode::kGlobal;
  // Both modes: no pair farther apart than this, m (default 2.5: bounds a coasting gate).
  double max_distance = 2.5;
  // Relative size change |a - b| / max(a, b) of width or height above which the blob is "not
  // the same size" (defaults 0.5: cropped bodies at the image border vary a lot). Paper mode
  // gates on it (sec. 3.3); global mode scales its size cost by size_gate and gates on it
  // too, so 1.0 there keeps the cost and drops the gate.
  double size_gate = 0.5;        // global mode
  double paper_size_gate = 0.5;  // paper mode
  // Paper mode: a person moves at most paper_gate_base + paper_max_speed * (time since the
  // track's last hit) between two matches, m and m/s (defaults 0.3 m, 2.0 m/s).
  double paper_gate_base = 0.3;
  double paper_max_speed = 2.0;
  // Global mode: chi-square gate on the squared Mahalanobis distance (default 9.21 = 99 %
  // for 2 degrees of freedom).
  double chi2_gate = 9.21;
  // Global mode: cost weights of the relative size difference (squared, over size_gate) and
  // of the Bhattacharyya distance (0..1); a cue missing on either side weighs 0.
  double size_weight = 1.0;
  double appearance_weight = 4.0;
  // Global mode: Bhattacharyya distance above which a pair is gated out (default 0.8;
  // 1.0 disables the appearance gate).
  double appearance_gate = 0.8;
  // Running-average rate of a track's histogram and size per matched frame (default 0.1).
  double model_rate = 0.1;
};

// rows = tracks, cols = detections; +inf where gated. `R[j]` is detection j's covariance.
// Global cost: d^2 + size_weight * sum((size diff / size_gate)^2) + appearance_weight * B.
Eigen::MatrixXd associationCost(const std::vector<Track>& tracks,
                                const std::vector<Detection>& detections,
                                const std::vector<Eigen::Matrix2d>& R, double time,
                                const AssociationParams& params);

// |a - b| / max(a, b); NaN when either is unknown (not finite or not positive).
double relativeSizeDifference(double a, double b);

// Global mode: the cost at which a track or detection stays unassigned; every pair that
// passed the gates is cheaper than leaving both of its ends free.
double unassignedCost(const AssociationParams& params);

// Bhattacharyya distance in [0, 1] (cv::compareHist); NaN when either histogram is empty or
// they differ in size or type.
double appearanceDistance(const cv::Mat& a, const cv::Mat& b);

// model <- (1 - rate) model + rate sample, both L1-normalised; an empty model takes sample.
void blendHistogram(cv::Mat& model, const cv::Mat& sample, double rate);

// Hue-saturation histogram (hue_bins x sat_bins, CV_32F, L1-normalised) of the BGR pixels
// in `roi` (clipped to the image), skipping pixels where `mask` (optional, CV_8U) is 0.
// Empty when nothing is left.
cv::Mat torsoHistogram(const cv::Mat& bgr, const cv::Rect& roi, const cv::Mat& mask = cv::Mat(),
                       int hue_bins = 8, int sat_bins = 8);

}  // namespace pdt
