#include "pdt/core/engaged_track.h"

#include <cmath>

namespace pdt {

namespace {

// The confirmed track nearest the base_link origin; ties go to the older id, so the choice
// does not depend on the tracks' order.
const Track* nearestConfirmed(const std::vector<Track>& tracks) {
  const Track* nearest = nullptr;
  double best = 0.0;
  for (const Track& t : tracks) {
    if (t.state != TrackState::kConfirmed) continue;
    const double d2 = t.kf.position().squaredNorm();
    if (nearest == nullptr || d2 < best || (d2 == best && t.id < nearest->id)) {
      nearest = &t;
      best = d2;
    }
  }
  return nearest;
}

}  // namespace

const Track* findTrack(const std::vector<Track>& tracks, std::uint32_t id) {
  for (const Track& t : tracks) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

Engagement updateEngagement(const std::vector<Track>& tracks, const Engagement& current,
                            double now, const EngagementParams& params) {
  const Track* engaged = current.id != 0 ? findTrack(tracks, current.id) : nullptr;
  const Track* nearest = nearestConfirmed(tracks);
  if (engaged != nullptr) {
    const bool starting = now - current.since < params.settle_time;
    if (!starting || nearest == nullptr || nearest == engaged) return current;
    const double d_engaged = engaged->kf.position().norm();
    const double d_nearest = nearest->kf.position().norm();
    // The switch keeps the start time: the window is the engagement's, so two people at
    // similar distances cannot hand it back and forth past it.
    if (d_nearest < d_engaged - params.switch_margin) return {nearest->id, current.since};
    return current;
  }
  Engagement lost = current;
  if (current.id != 0) lost = {0, 0.0, current.id, now};  // deleted this frame
  if (lost.lost_id != 0) {
    // Came back: the engagement resumes, settled (its start window is long past).
    if (findTrack(tracks, lost.lost_id) != nullptr) {
      return {lost.lost_id, now - params.settle_time};
    }
    if (now - lost.lost_since < params.lost_wait) return lost;
  }
  if (nearest == nullptr) return {};
  return {nearest->id, now};
}

std::uint32_t engagedTrackId(const std::vector<Track>& tracks, std::uint32_t engaged_id) {
  return updateEngagement(tracks, {engaged_id, 0.0}, 0.0, EngagementParams{}).id;
}

}  // namespace pdt
