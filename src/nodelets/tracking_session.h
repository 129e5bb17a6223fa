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
#include "param_loading.h"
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

  // One detection message with the odometry pose at its stamp (invalid = none).
  FrameOutcome process(const DetectedPersonArray& msg, const OdometryInput& odom);

  // The previously reported track while it lasts (no flicker between people), else the
  // confirmed (or coasting, if allowed) track with the most hits; posePerson in base_frame.
  MBOTpersonGTDataPtr estimate(const std_msgs::Header& header);

  const Tracker& tracker() const { return *tracker_; }
  const TrackerNodeOptions& options() const { return options_; }

 private:
  std::unique_ptr<Tracker> tracker_;
  TrackerNodeOptions options_;
  Pose2D last_odom_;
  std::uint32_t last_estimate_id_ = 0;
};

}  // namespace pdt
