#include "pdt/core/reid_gallery.h"

#include <algorithm>
#include <vector>

#include "pdt/core/track_matching.h"

namespace pdt {

LostPerson lostPersonOf(const Track& t) {
  LostPerson p;
  p.id = t.id;
  p.last_hit = t.last_hit;
  p.x = t.kf.x;
  p.P = t.kf.P;
  p.histogram = t.histogram;
  return p;
}

void ReidGallery::remember(const Track& t) {
  if (!params_.enabled || !t.isConfirmed() || t.hits < params_.min_hits || t.histogram.empty()) {
    return;
  }
  LostPerson p = lostPersonOf(t);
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

std::optional<std::uint32_t> ReidGallery::claim(const Track& t, double time,
                                                const std::vector<LostPerson>& coasting) {
  if (!params_.enabled) return std::nullopt;
  struct Candidate {
    size_t index;  // into lost_, then coasting
    double appearance, reach_used;  // Bhattacharyya; distance / reach in [0, 1]
  };
  std::vector<Candidate> found;
  for (size_t i = 0; i < lost_.size() + coasting.size(); ++i) {
    const LostPerson& p = i < lost_.size() ? lost_[i] : coasting[i - lost_.size()];
    const double gap = std::max(time - p.last_hit, 0.0);
    const double reach = params_.reach_base + params_.max_speed * gap;
    const double distance = (t.kf.position() - p.x.head<2>()).norm();
    if (!(distance <= reach)) continue;
    const double d = appearanceDistance(p.histogram, t.histogram);
    if (d <= params_.max_appearance_distance) {  // NaN (no histogram) never claims
      found.push_back({i, d, distance / reach});
    }
  }
  if (found.empty()) return std::nullopt;
  const double best_appearance =
      std::min_element(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
        return a.appearance < b.appearance;
      })->appearance;
  const Candidate* best = nullptr;
  for (const Candidate& c : found) {
    if (c.appearance > best_appearance + params_.ambiguity_margin) continue;
    const bool better = best == nullptr ||
                        (params_.ambiguity_margin > 0.0 ? c.reach_used < best->reach_used
                                                        : c.appearance < best->appearance);
    if (better) best = &c;
  }
  if (best->index >= lost_.size()) return coasting[best->index - lost_.size()].id;
  const std::uint32_t id = lost_[best->index].id;
  lost_.erase(lost_.begin() + static_cast<std::ptrdiff_t>(best->index));
  return id;
}

}  // namespace pdt
