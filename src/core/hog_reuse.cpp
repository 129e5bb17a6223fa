#include "pdt/core/hog_reuse.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace pdt {

namespace {

// The largest change of a block mean over blocks and channels, grey levels.
double largestStep(const cv::Mat& before, const cv::Mat& now) {
  if (before.empty() || before.size() != now.size() || before.type() != now.type()) {
    return std::numeric_limits<double>::infinity();
  }
  return cv::norm(before, now, cv::NORM_INF);
}

bool sameWindow(const PersonWindow& a, const PersonWindow& b, float max_shift) {
  const float tol = max_shift * std::abs(a.v_bottom - a.v_top);
  return std::abs(a.u - b.u) <= tol && std::abs(a.v_top - b.v_top) <= tol &&
         std::abs(a.v_bottom - b.v_bottom) <= tol;
}

}  // namespace

HogReuse::HogReuse(const HogReuseParams& params, std::vector<double> thresholds)
    : params_(params), thresholds_(std::move(thresholds)) {
  if (!(params_.max_grey_step >= 0.0) || !(params_.max_window_shift >= 0.0f) ||
      !(params_.max_age >= 0.0) || !(params_.min_margin >= 0.0)) {
    throw std::invalid_argument("hog_reuse: max_grey_step, max_window_shift, max_age and "
                                "min_margin must be >= 0");
  }
}

bool HogReuse::clearVerdict(const std::optional<HogHit>& hit) const {
  if (!hit) return false;
  for (const double t : thresholds_) {
    if (std::isfinite(t) && !(std::abs(hit->score - t) >= params_.min_margin)) return false;
  }
  return true;
}

void HogReuse::beginFrame(double stamp) {
  before_ = std::move(now_);
  now_.clear();
  stamp_ = stamp;
}

const HogReuse::Scored* HogReuse::unchanged(const HogClassifier& hog, const cv::Mat& bgr,
                                            const PersonWindow& w, bool seated) const {
  for (const Scored& s : before_) {
    const double age = stamp_ - s.stamp;  // negative: the stream went back (a looped bag)
    if (!(age >= 0.0 && age <= params_.max_age) || s.seated != seated ||
        !sameWindow(s.window, w, params_.max_window_shift)) {
      continue;
    }
    // The picture where HOG looked then, so that a slow drift adds up against it.
    if (largestStep(s.picture, hog.expectedThumbnail(bgr, s.window)) <= params_.max_grey_step) {
      return &s;
    }
  }
  return nullptr;
}

std::optional<HogHit> HogReuse::classify(const HogClassifier& hog, const cv::Mat& bgr,
                                         const PersonWindow& w, bool seated) {
  if (params_.max_grey_step > 0.0) {
    if (const Scored* s = unchanged(hog, bgr, w, seated)) {
      ++reused_;
      now_.push_back(*s);
      return s->hit;
    }
  }
  ++scored_;
  if (!(params_.max_grey_step > 0.0)) return hog.classify(bgr, w, seated);
  Scored s;
  s.hit = hog.classify(bgr, w, seated);
  if (!clearVerdict(s.hit)) return s.hit;
  s.picture = hog.expectedThumbnail(bgr, w);
  s.window = w;
  s.seated = seated;
  s.stamp = stamp_;
  return now_.emplace_back(std::move(s)).hit;
}

}  // namespace pdt
