#include "pdt/core/engaged_track.h"

namespace pdt {

const Track* findTrack(const std::vector<Track>& tracks, std::uint32_t id) {
  for (const Track& t : tracks) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

std::uint32_t engagedTrackId(const std::vector<Track>& tracks, std::uint32_t engaged_id) {
  if (engaged_id != 0 && findTrack(tracks, engaged_id) != nullptr) return engaged_id;
  const Track* nearest = nullptr;
  double best = 0.0;
  for (const Track& t : tracks) {
    if (t.state != TrackState::kConfirmed) continue;
    const double d2 = t.kf.position().squaredNorm();
    // Ties go to the older id, so the choice does not depend on the tracks' order.
    if (nearest == nullptr || d2 < best || (d2 == best && t.id < nearest->id)) {
      nearest = &t;
      best = d2;
    }
  }
  return nearest != nullptr ? nearest->id : 0;
}

}  // namespace pdt
