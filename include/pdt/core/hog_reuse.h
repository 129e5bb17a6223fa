// Reuse of HOG results for windows whose picture has not changed since an earlier frame.
// HOG is the detector's largest per-blob cost, and in a home most of what passes the blob
// filter stands still between frames: a person waiting or talking, a coat stand, a chair.
// The same picture gets the same descriptor, so the window keeps the result HOG gave it.
#pragma once

#include <opencv2/core.hpp>

#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include "pdt/core/hog_classifier.h"

namespace pdt {

struct HogReuseParams {
  // A blob's window gets the result HOG gave a window of the last frame when that window is
  // nearly the same (u, v_top and v_bottom each within max_window_shift of its body's pixel
  // height) and the picture there has not changed: no HOG cell's mean (8x8 window pixels,
  // HogClassifier::expectedThumbnail), in any colour channel, of the region HOG scored first
  // moved by more than this, in grey levels. 0 = HOG scores every window (default 0).
  double max_grey_step = 0.0;
  float max_window_shift = 0.04f;  // of the body's height in pixels (default 0.04)
  // A reused result is at most this old, by the images' stamps, seconds (default 1.0): HOG
  // looks again at every window at least this often.
  double max_age = 1.0;
  // Only a result whose score is at least this far from every threshold the layers compare
  // it with (HogReuse's `thresholds`) is reused, SVM margin units (default 1.0). A few
  // pixels' jitter of the blob's window moves HOG's score by several tenths between frames
  // (a close person's window: 0.0-0.8 over 40 frames), so a verdict near a threshold is a
  // sample of that noise: held, its error would repeat frame after frame, and repeated
  // hits are what confirm a track.
  double min_margin = 1.0;
};

struct HogReuseStats {
  uint64_t windows_scored = 0;  // HogClassifier::classify calls
  uint64_t windows_reused = 0;  // windows that got an unchanged window's result instead
};

class HogReuse {
 public:
  // `thresholds`: the scores at which the caller's decisions change (SVM margin units).
  HogReuse(const HogReuseParams& params, std::vector<double> thresholds);

  // Starts the frame at `stamp` (s): the windows looked at in the previous frame are the
  // ones this frame may reuse.
  void beginFrame(double stamp);
  // hog.classify(bgr, w, seated), or the result of the previous frame's matching window
  // when its picture is unchanged (see HogReuseParams).
  std::optional<HogHit> classify(const HogClassifier& hog, const cv::Mat& bgr,
                                 const PersonWindow& w, bool seated);
  // Safe to call from another thread (a diagnostics timer).
  HogReuseStats stats() const { return {scored_.load(), reused_.load()}; }

 private:
  struct Scored {
    PersonWindow window;
    bool seated = false;
    cv::Mat picture;  // HogClassifier::expectedThumbnail of `window` when HOG ran
    std::optional<HogHit> hit;
    double stamp = 0.0;  // of the frame HOG ran in
  };
  const Scored* unchanged(const HogClassifier& hog, const cv::Mat& bgr, const PersonWindow& w,
                          bool seated) const;

  bool clearVerdict(const std::optional<HogHit>& hit) const;

  HogReuseParams params_;
  std::vector<double> thresholds_;
  std::vector<Scored> before_, now_;
  double stamp_ = 0.0;
  std::atomic<uint64_t> scored_{0}, reused_{0};
};

}  // namespace pdt
