// Which person /mbot_person_estimated_data follows: the one the robot is engaged with, not
// whichever track is strongest this frame. The rule is core (tracks only); TrackingSession
// (src/ros) keeps the engagement between frames.
#pragma once

#include <cstdint>
#include <vector>

#include "pdt/core/track_types.h"

namespace pdt {

struct EngagementParams {
  // For this long after an engagement starts, seconds, it is still "the start": a confirmed
  // track nearer than the engaged one by more than switch_margin takes over. People are
  // confirmed some frames apart (N-of-M hits, a partly hidden first view), so the nearest
  // person at start is often not the first one confirmed (default 0 = never switch).
  double settle_time = 0.0;
  double switch_margin = 0.5;  // m, nearer by at least this to take over (default 0.5)
  // When the engaged person's track is deleted (out of view, lost), nobody is engaged for
  // up to this long, seconds, unless that person comes back: re-identification gives the
  // new track the old id, and the engagement resumes with it. After it, the nearest
  // confirmed person is engaged. A robot that lost its person searches; it does not follow
  // whoever else is in view (default 0 = engage the nearest at once).
  double lost_wait = 0.0;
};

struct Engagement {
  std::uint32_t id = 0;  // engaged track id, 0 = nobody
  double since = 0.0;    // s, time the engagement with `id` started
  std::uint32_t lost_id = 0;  // the engaged person whose track was deleted, 0 = none
  double lost_since = 0.0;    // s, when it was deleted
};

// The engagement after this frame's step at time `now`. The engaged id is kept while its
// track exists, coasting included, so two people crossing do not swap the target once it
// has settled; ids are never given to another person, so a deleted track shows as the id's
// absence: after lost_wait (or at once when the id comes back) the confirmed track nearest
// the base_link origin is engaged instead. Only tracks matched in this frame (kConfirmed)
// are newly engaged: a coasting prediction may be a person who left.
Engagement updateEngagement(const std::vector<Track>& tracks, const Engagement& current,
                            double now, const EngagementParams& params);

// updateEngagement without the start-up window (settle_time 0): the engaged id only.
std::uint32_t engagedTrackId(const std::vector<Track>& tracks, std::uint32_t engaged_id);

// The track with this id, or nullptr.
const Track* findTrack(const std::vector<Track>& tracks, std::uint32_t id);

}  // namespace pdt
