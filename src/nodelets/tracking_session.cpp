#include "tracking_session.h"

#include <vector>

#include "tracker_msgs.h"

namespace pdt {

TrackingSession::TrackingSession(const TrackerParams& params, const TrackerNodeOptions& options)
    : tracker_(std::make_unique<Tracker>(params)), options_(options) {}

FrameOutcome TrackingSession::process(const DetectedPersonArray& msg, const OdometryInput& odom) {
  const double t = msg.header.stamp.toSec();
  FrameOutcome outcome = FrameOutcome::kStepped;
  if (tracker_->hasTime() && t <= tracker_->lastTime()) {
    if (tracker_->lastTime() - t <= options_.reset_backwards_time) return FrameOutcome::kOutOfOrder;
    tracker_->reset();
    last_estimate_id_ = 0;
    outcome = FrameOutcome::kReset;
  }
  if (!msg.header.frame_id.empty() && msg.header.frame_id != options_.base_frame) {
    return FrameOutcome::kWrongFrame;
  }
  std::vector<Detection> dets;
  dets.reserve(msg.detections.size());
  for (const DetectedPerson& d : msg.detections) {
    dets.push_back(tracker_msgs::toDetection(d, options_.camera_fx));
  }
  tracker_->step(t, odom, dets);
  if (odom.valid) last_odom_ = odom.pose;
  return outcome;
}

MBOTpersonGTDataPtr TrackingSession::estimate(const std_msgs::Header& header) {
  const Track* best = nullptr;
  for (const Track& t : tracker_->tracks()) {
    const bool usable = t.state == TrackState::kConfirmed ||
                        (options_.estimate_includes_coasting && t.state == TrackState::kCoasting);
    if (!usable) continue;
    if (t.id == last_estimate_id_) {
      best = &t;
      break;
    }
    if (best == nullptr || t.hits > best->hits) best = &t;
  }
  auto out = boost::make_shared<MBOTpersonGTData>();
  out->header = header;
  out->foundMBOT = true;
  out->poseMBOT.pose.position.x = last_odom_.x;
  out->poseMBOT.pose.position.y = last_odom_.y;
  out->poseMBOT.pose.orientation = tracker_msgs::quaternionOfYaw(last_odom_.yaw);
  out->foundperson = best != nullptr;
  out->posePerson.pose.orientation.w = 1.0;
  if (best != nullptr) {
    last_estimate_id_ = best->id;
    out->posePerson.pose.position.x = best->kf.x(0);
    out->posePerson.pose.position.y = best->kf.x(1);
    out->posePerson.covariance[0] = best->kf.P(0, 0);
    out->posePerson.covariance[1] = out->posePerson.covariance[6] = best->kf.P(0, 1);
    out->posePerson.covariance[7] = best->kf.P(1, 1);
  }
  return out;
}

}  // namespace pdt
