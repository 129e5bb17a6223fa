#include "pdt/core/reid_gallery.h"

#include <algorithm>

#include "pdt/core/track_matching.h"

namespace pdt {

void ReidGallery::remember(const Track& t) {
  if (!params_.enabled || !t.isConfirmed() || t.hits < params_.min_hits || t.histogram.empty()) {
    return;
  }
  LostPerson p;
  p.id = t.id;
  p.last_hit = t.last_hit;
  p.x = t.kf.x;
  p.P = t.kf.P;
  p.histogram = t.histogram.clone();
  lost_.push_back(std::move(p));
}

void ReidGallery::compensate(const OdometryIncrement& u) {
  for (LostPerson& p : lost_) compensateEgoMotion(u, p.x, p.P);
}

void ReidGallery::expire(double time) {
  lost_.erase(std::remove_if(lost_.begin(), lost_.end(),
                             [&](const LostPerson& p) {
                               return !(time - p.last_hit <= params_.memory);
                             }),
              lost_.end());
}

std::optional<std::uint32_t> ReidGallery::claim(const Track& t, double time) {
  if (!params_.enabled) return std::nullopt;
  int best = -1;
  double best_distance = params_.max_appearance_distance;
  for (size_t i = 0; i < lost_.size(); ++i) {
    const LostPerson& p = lost_[i];
    const double gap = std::max(time - p.last_hit, 0.0);
    const double reach = params_.reach_base + params_.max_speed * gap;
    if ((t.kf.position() - p.x.head<2>()).norm() > reach) continue;
    const double d = appearanceDistance(p.histogram, t.histogram);
    if (d <= best_distance) {  // NaN (no histogram) never claims
      best_distance = d;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) return std::nullopt;
  const std::uint32_t id = lost_[best].id;
  lost_.erase(lost_.begin() + best);
  return id;
}

}  // namespace pdt
