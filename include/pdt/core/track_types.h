// Plain data exchanged with the tracker: what a detector hands in, what a track holds.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <opencv2/core.hpp>

#include "pdt/core/body_extent.h"
#include "pdt/core/kalman_track.h"

namespace pdt {

struct Detection {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // ground point in base_link, m
  // Position covariance in base_link, m^2; without it R comes from the sensor model.
  std::optional<Eigen::Matrix2d> covariance;
  double width = NAN;   // metric body width, m; NaN = unknown (no size cue)
  double height = NAN;  // metric body height, m; NaN = unknown
  BodyExtent extent = BodyExtent::kFullBody;  // what width and height measure
  // Torso colour histogram (CV_32F, e.g. 8x8 hue-saturation); empty = no appearance cue.
  cv::Mat histogram;
  // false: a depth blob that no image classifier confirmed (DETECTOR_DEPTH). It never starts
  // a track and never changes a track's size or colour model; it only keeps a confirmed
  // track measured for a short while (LifecycleParams::unverified_support_time).
  bool verified = true;
};

enum class TrackState : std::uint8_t {
  kTentative = 0,  // not yet confirmed by enough hits
  kConfirmed = 1,  // confirmed and matched in this frame
  kCoasting = 2,   // confirmed, predicted without a measurement (missed, occluded, out of view)
};

struct Track {
  // Unique among live tracks, never given to another person: a re-identified person takes
  // back their own old id (reid_gallery.h).
  std::uint32_t id = 0;
  TrackState state = TrackState::kTentative;
  KalmanTrack kf;        // x = (x, y, vx, vy) in base_link at the current time
  double created = 0.0;        // s, time of the first detection
  double last_hit = 0.0;       // s, time of the last associated detection
  double last_verified = 0.0;  // s, time of the last associated classifier detection
  double unseen_in_view = 0.0; // s spent unmatched while predicted inside the FOV
  int hits = 0;                // frames with an associated detection
  int misses = 0;              // consecutive frames without one
  int frames = 0;              // frames since creation (for the N-of-M confirmation)
  std::uint32_t hit_history = 0;  // bit k set = hit k frames ago
  bool matched = false;        // updated by a detection in the current frame
  bool in_view = true;         // predicted position inside the camera FOV (with margin)
  // A person now: confirmed, and matched within LifecycleParams::report_coast_time.
  bool reported = false;
  // Its person came back as a new track, which took this id: deleted at the step's end.
  bool relinked = false;
  // Running averages of the matched detections' sizes, one per body extent (a track HOG
  // started keeps its full-body size while Haar updates it with upper bodies).
  std::array<BodySize, kBodyExtents> sizes;
  const BodySize& size(BodyExtent e) const { return sizes[static_cast<int>(e)]; }
  BodySize& size(BodyExtent e) { return sizes[static_cast<int>(e)]; }
  cv::Mat histogram;           // running average of the matched detections' histograms

  double age(double now) const { return now - created; }
  bool isConfirmed() const { return state != TrackState::kTentative; }
};

// Why a step did what it did; the nodelet reports it.
struct StepStatus {
  bool accepted = false;            // false: time did not advance, nothing changed
  bool ego_motion_applied = false;  // false on the first frame or without valid odometry
  bool odometry_missing = false;    // compensation wanted but odometry invalid
  bool odometry_jump = false;       // an increment beyond max_odometry_speed, not applied
  bool time_gap = false;            // more than max_time_gap since the last step: restarted
  double dt = 0.0;                  // s since the previous accepted step
  int detections_rejected = 0;      // non-finite position / covariance
  int matched = 0;
  int created = 0;
  int deleted = 0;
  int reidentified = 0;  // newly confirmed tracks that took back a lost person's id
};

}  // namespace pdt
