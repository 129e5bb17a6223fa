// Re-identification of a person who was lost (left the view, hidden for long) and comes back
// as a new track: deleted confirmed tracks are remembered with their torso colours and last
// state, and a track that is newly confirmed takes back the id of the lost person it matches
// on appearance and on where that person could have walked since.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

#include "pdt/core/ego_motion.h"
#include "pdt/core/track_types.h"

namespace pdt {

struct ReidParams {
  bool enabled = true;  // (default true)
  // s after the last hit that a lost person is remembered (default 15: out of view for 10 s
  // after the tracker's own 5 s reid_window).
  double memory = 15.0;
  // Bhattacharyya distance of the torso histograms at or below which two tracks can be one
  // person (default 0.4).
  double max_appearance_distance = 0.4;
  // The returning track must be within reach_base + max_speed * (time since the last hit) of
  // the lost person's last position (defaults 1.0 m, 1.5 m/s: a brisk walk).
  double reach_base = 1.0;
  double max_speed = 1.5;
  // A lost track with fewer hits has no trustworthy appearance model (default 15).
  int min_hits = 15;
  // Lost persons whose appearance distances to the returning track are within this of the
  // best one are told apart by where they were lost instead (distance over reach), since
  // colours that close are the same person's frame-to-frame spread, not evidence (default 0
  // = appearance alone decides).
  double ambiguity_margin = 0.0;
  // A newly confirmed track may also be a person whose old track is still alive, coasting on
  // a prediction that drifted away from them (Tracker: the new track takes that id and the
  // old one is retired; default false).
  bool relink_coasting = false;
};

struct LostPerson {
  std::uint32_t id = 0;
  double last_hit = 0.0;                       // s
  Eigen::Vector4d x = Eigen::Vector4d::Zero();  // at the last hit, kept in the current base_link
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  cv::Mat histogram;
};

// What the gallery keeps of a confirmed track.
LostPerson lostPersonOf(const Track& t);

class ReidGallery {
 public:
  explicit ReidGallery(const ReidParams& params = ReidParams()) : params_(params) {}

  // A confirmed track being deleted: kept if it has an appearance model.
  void remember(const Track& t);
  // The robot moved: lost persons' positions stay in the current base_link.
  void compensate(const OdometryIncrement& u);
  // Forgets persons lost longer than `memory` before `time`.
  void expire(double time);
  // The id of the lost person that `t` (just confirmed) is, if any; that entry is removed.
  // `coasting` are live tracks that may be the same person too (the tracker's unmatched
  // confirmed tracks, as lostPersonOf gives them); they compete with the gallery by the
  // same rules, and the caller retires the one whose id is returned.
  std::optional<std::uint32_t> claim(const Track& t, double time,
                                     const std::vector<LostPerson>& coasting = {});

  const std::vector<LostPerson>& lost() const { return lost_; }
  void clear() { lost_.clear(); }

 private:
  ReidParams params_;
  std::vector<LostPerson> lost_;
};

}  // namespace pdt
