// The tracker nodelet's per-frame logic without the ROS plumbing: a DetectedPersonArray
// plus the robot's odometry pose at its stamp -> Tracker::step, and the single-person
// estimate for the ISR evaluation. The pdt/Tracker nodelet and the offline runner
// (src/tools) both run frames through this class, so their tracks are the same.
#pragma once

#include <std_msgs/Header.h>

#include <cstdint>
#include <memory>
#include <string>

#include "pdt/DetectedPersonArray.h"
#include "pdt/MBOTpersonGTData.h"
#include "pdt/config/pipeline_config.h"
#include "pdt/core/engaged_track.h"
#include "pdt/core/tracker.h"

namespace pdt {

enum class FrameOutcome {
  kStepped,     // the tracker stepped
  kReset,       // time went back more than reset_backwards_time: reset, then stepped
  kOutOfOrder,  // stamp not after the previous one (by less than the reset limit): dropped
  kWrongFrame,  // detections not in base_frame: dropped
};

class TrackingSession {
 public:
  TrackingSession(const TrackerParams& params, const TrackerNodeOptions& options);

  // One detection message with the odometry pose at its stamp (invalid = none). The
  // message's camera view (camera_pose, fov_*) replaces the tracker's field of view.
  FrameOutcome process(const DetectedPersonArray& msg, const OdometryInput& odom);

  // The engaged person (pdt/core/engaged_track.h: the nearest confirmed track at start, then
  // kept while the track exists); posePerson in base_frame. foundperson is false while nobody is engaged
  // or the engaged track coasts and estimate_includes_coasting is off: another person is
  // not reported instead, since the robot is still engaged with the one it lost.
  MBOTpersonGTDataPtr estimate(const std_msgs::Header& header) const;

  // The engaged track's id, 0 = nobody (the runner writes it beside the estimate).
  std::uint32_t engagedId() const { return engagement_.id; }
  // The engaged person whose track was deleted and is waited for (engage_lost_wait), 0 = none.
  std::uint32_t lostEngagedId() const { return engagement_.lost_id; }

  // Whether any message so far carried the camera's view; until one does the tracker uses
  // the core's default field of view (a Kinect v1 at the default mount).
  bool cameraViewGiven() const { return camera_view_given_; }

  const Tracker& tracker() const { return *tracker_; }
  const TrackerNodeOptions& options() const { return options_; }

 private:
  std::unique_ptr<Tracker> tracker_;
  TrackerNodeOptions options_;
  Pose2D last_odom_;
  Engagement engagement_;
  bool camera_view_given_ = false;
};

}  // namespace pdt
