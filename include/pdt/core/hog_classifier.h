// HOG + linear SVM person classifier run on segmented blobs only (paper section 3.2). The
// blob's geometry says where a person would stand and how tall they would appear, so HOG
// is evaluated at one to three scales on a small region around that spot instead of a
// full-image multi-scale scan; that is what keeps it inside the per-frame budget.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace pdt {

enum class HogModel {
  kOpenCvDefault,  // cv::HOGDescriptor::getDefaultPeopleDetector (Dalal-Triggs, INRIA)
  kFile,           // our linear SVM (scripts/train_hog_svm.py), loaded from model_path
  kBoth,           // either fires: our model (synthetic-trained, partial bodies) or the
                   // default (real INRIA people); the score is the larger margin
};

struct HogParams {
  HogModel model = HogModel::kOpenCvDefault;
  std::string model_path;        // YAML from train_hog_svm.py (kFile, kBoth)
  double hit_threshold = 0.0;    // SVM margin above which a window is a person (default 0)
  // Body scales tried, as factors on the expected pixel height (default 0.9, 1.0, 1.1):
  // the height estimate from the blob's top and the floor is good to ~10%.
  // Tried in this order; with stop_at_first_hit the rest are skipped after a person hit.
  std::vector<float> scales{1.0f, 0.9f, 1.1f};
  bool stop_at_first_hit = true;  // (default true)
  // The other scales are tried only when the first scale's best window scored at least
  // this, SVM margin units (default -inf: always). A window far below every threshold at
  // the expected size is not brought above them by a 10 % size change.
  double other_scales_min_score = -std::numeric_limits<double>::infinity();
  // Window positions searched each side of the expected spot, in block strides (8 window
  // px). Default 0: measured on synthetic validation frames, +-2 strides let the window of
  // a background strip between two people slide onto one of them (FP 79 -> 8 at 0, same
  // recall); the blob already says where the body is.
  int search_strides = 0;
  // Seated people: a second linear SVM of ours on the same window and descriptor
  // (scripts/train_hog_svm.py --posture sit), scored only for blobs whose top is lower than
  // seated_max_top above a known floor; a window is a person when its margin passes
  // seated_hit_threshold. "" = none (default). Needs search_strides 0.
  std::string seated_model_path;
  double seated_hit_threshold = 0.0;  // SVM margin, no unit (default 0)
  float seated_max_top = 1.45f;       // m (default 1.45: a seated adult's head is 1.0-1.45 m)
  // Depth model: a linear SVM of ours on the same descriptor of the depth image coded as
  // disparity (scripts/train_hog_svm.py --cue depth; the model file carries the code's
  // constants). classifyDepth scores it on the expected window (the first of scales); a
  // window is a person when its margin passes depth_hit_threshold. "" = none (default).
  std::string depth_model_path;
  double depth_hit_threshold = 0.0;  // SVM margin, no unit (default 0)
  // Layout of a person in the window (both models): INRIA-style 16 px margins on 128 rows.
  float top_margin = 16.0f;      // window px above the head (default 16)
  float body_height = 96.0f;     // window px from head top to feet (default 96)
};

// Where a standing person would appear, full-resolution pixels. Feet or head may lie
// outside the image (cut bodies): the window is then filled by replicating the border,
// the same way the training crops were made.
struct PersonWindow {
  float u = 0.0f;         // column of the body axis
  float v_top = 0.0f;     // row of the head top
  float v_bottom = 0.0f;  // row of the ground point below the body
};

struct HogHit {
  double score = 0.0;  // best SVM margin over the searched windows (no unit)
  cv::Rect rect;       // the best window's body region, full-image pixels
  bool person = false; // score > hit_threshold
  bool seated = false;  // the seated model gave the score, and no person model passed
  // Our SVM (kFile, kBoth) passed hit_threshold and OpenCV's default model (trained on
  // photographs of real people) did not; one window scored (search_strides 0) only.
  bool own_model_only = false;
  bool by_depth = false;  // the depth model gave the score (classifyDepth)
};

// Depth as the depth model's CV_8UC1 image: disparity, `near` m -> 255, `far` m -> 0, no
// reading (NaN, or not farther than min_valid m) -> 0. pdt_hog.window.depth_code mirrors
// this; the constants come from the model file.
struct DepthCode {
  float near = 0.5f;       // m
  float far = 8.0f;        // m
  float min_valid = 0.3f;  // m
};
void codeDepth(const cv::Mat& depth_m, const DepthCode& code, cv::Mat& out);

// Where the window region for a PersonWindow at `scale` lies in the image (see
// extractWindowRegion); nullopt for a degenerate window.
struct WindowGeometry {
  cv::Point2f origin;  // full-image position of the region's top-left corner
  float k = 1.0f;      // window pixels per full-image pixel
  cv::Size size;       // the region, window pixels
};
std::optional<WindowGeometry> windowGeometry(const cv::Mat& image, const PersonWindow& w,
                                             float scale, const cv::Size& win_size,
                                             float top_margin, float body_height,
                                             int search_px);

// The means of `block` x `block` window-pixel blocks of that region (CV_32FC3), each window
// pixel sampled at its nearest image pixel: a cheap picture of what HOG sees there, for
// telling whether it changed (no anti-aliasing, unlike extractWindowRegion; empty when
// `bgr` is not CV_8UC3).
cv::Mat windowThumbnail(const cv::Mat& bgr, const WindowGeometry& g, int block);

// The window extracted for a PersonWindow at `scale`, with `search_px` extra window
// pixels on every side (anti-aliased resize, border replicated). scripts/train_hog_svm.py
// mirrors this function; change both together.
cv::Mat extractWindowRegion(const cv::Mat& image, const PersonWindow& w, float scale,
                            const cv::Size& win_size, float top_margin, float body_height,
                            int search_px, cv::Point2f* origin = nullptr,
                            float* px_per_window_px = nullptr);

class HogClassifier {
 public:
  // Throws std::runtime_error when the model file is missing or malformed.
  explicit HogClassifier(const HogParams& params);

  // Best window around `w` over all scales; nullopt if no window fits the image at all.
  // `seated`: the blob's top is at a seated height, so the seated model scores it too.
  std::optional<HogHit> classify(const cv::Mat& bgr, const PersonWindow& w,
                                 bool seated = false) const;
  // windowThumbnail of the region classify scores first (the first of params().scales), in
  // blocks of one HOG cell; empty when it does not fit.
  cv::Mat expectedThumbnail(const cv::Mat& bgr, const PersonWindow& w) const;
  bool hasSeatedModel() const { return !seated_.empty(); }

  // The depth model's hit for `w` on the CV_32FC1 depth image (m), at the first of
  // params().scales, its margin shifted so that depth_hit_threshold lands on hit_threshold;
  // nullopt without a depth model or when the window misses the image.
  std::optional<HogHit> classifyDepth(const cv::Mat& depth_m, const PersonWindow& w) const;
  bool hasDepthModel() const { return !depth_svm_.empty(); }

  const cv::HOGDescriptor& descriptor() const { return hogs_.front(); }
  const HogParams& params() const { return params_; }

 private:
  // The best SVM margin over the models for a crop of exactly one window; the seated
  // model's margin is shifted so that its own threshold lands on hit_threshold.
  double scoreOneWindow(const cv::Mat& window, bool seated, bool* by_seated,
                        bool* own_model_only) const;

  HogParams params_;
  std::vector<cv::HOGDescriptor> hogs_;  // same window size; all scored on one crop
  std::vector<float> seated_;            // seated SVM: weights, then the bias; empty = none
  std::vector<float> depth_svm_;         // depth SVM: weights, then the bias; empty = none
  DepthCode depth_code_;
};

// Loads a detector saved by train_hog_svm.py into `hog` (window size, detector vector).
// The file's cue must be the colour image, or with `depth_code` the depth code, whose
// constants are then read into it.
void loadHogModel(const std::string& path, cv::HOGDescriptor& hog,
                  DepthCode* depth_code = nullptr);

}  // namespace pdt
