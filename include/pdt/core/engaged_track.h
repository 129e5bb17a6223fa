// Which person /mbot_person_estimated_data follows: the one the robot is engaged with, not
// whichever track is strongest this frame. The rule is core (tracks only); TrackingSession
// (src/nodelets) keeps the engaged id between frames.
#pragma once

#include <cstdint>
#include <vector>

#include "pdt/core/track_types.h"

namespace pdt {

// The engaged track's id after this frame's step (0 = nobody). `engaged_id` is kept while
// its track exists, coasting included, so two people crossing do not swap the target; ids
// are never reused, so a deleted track (or a tracker reset) shows as the id's absence and
// the confirmed track nearest the base_link origin is engaged instead. Only tracks matched
// in this frame (kConfirmed) are engaged: a coasting prediction may be a person who left.
std::uint32_t engagedTrackId(const std::vector<Track>& tracks, std::uint32_t engaged_id);

// The track with this id, or nullptr.
const Track* findTrack(const std::vector<Track>& tracks, std::uint32_t id);

}  // namespace pdt
