#include "pdt/ros/tracking_session.h"

#include <boost/make_shared.hpp>

#include <cmath>
#include <vector>

#include "pdt/core/engaged_track.h"
#include "pdt/ros/ros_conversions.h"
#include "pdt/ros/tracker_msgs.h"

namespace pdt {

TrackingSession::TrackingSession(const TrackerParams& params, const TrackerNodeOptions& options)
    : tracker_(std::make_unique<Tracker>(params)), options_(options) {}

FrameOutcome TrackingSession::process(const DetectedPersonArray& msg, const OdometryInput& odom) {
  const double t = msg.header.stamp.toSec();
  FrameOutcome outcome = FrameOutcome::kStepped;
  if (tracker_->hasTime() && t <= tracker_->lastTime()) {
    if (tracker_->lastTime() - t <= options_.reset_backwards_time) return FrameOutcome::kOutOfOrder;
    tracker_->reset();
    engagement_ = {};
    outcome = FrameOutcome::kReset;
  }
  if (!msg.header.frame_id.empty() && msg.header.frame_id != options_.base_frame) {
    return FrameOutcome::kWrongFrame;
  }
  if (const auto fov = fieldOfViewFromMsg(msg, tracker_->params().fov)) {
    tracker_->setFieldOfView(*fov);
    camera_view_given_ = true;
  }
  std::vector<Detection> dets;
  dets.reserve(msg.detections.size());
  for (const DetectedPerson& d : msg.detections) {
    dets.push_back(tracker_msgs::toDetection(d));
  }
  tracker_->step(t, odom, dets);
  // Here rather than in estimate(): engagement must follow every step, published or not.
  engagement_ = updateEngagement(tracker_->tracks(), engagement_, t, options_.engagement);
  if (odom.valid) last_odom_ = odom.pose;
  return outcome;
}

MBOTpersonGTDataPtr TrackingSession::estimate(const std_msgs::Header& header) const {
  const Track* engaged = findTrack(tracker_->tracks(), engagement_.id);
  const bool coasting_ok = options_.estimate_includes_coasting;
  // A coasting track only while the tracker still reports it (report_coast_time): past it
  // the prediction is a guess, not where the person is.
  // And only while the filter knows the position to within estimate_max_position_sd: a
  // coasting prediction's error grows as its covariance does, and a robot told "not found"
  // searches, where one given a stale position drives to it.
  const bool report = engaged != nullptr &&
                      (engaged->state == TrackState::kConfirmed ||
                       (coasting_ok && engaged->state == TrackState::kCoasting &&
                        engaged->reported)) &&
                      std::sqrt(engaged->kf.P(0, 0) + engaged->kf.P(1, 1)) <=
                          options_.estimate_max_position_sd;
  auto out = boost::make_shared<MBOTpersonGTData>();
  out->header = header;
  out->foundMBOT = true;
  out->poseMBOT.pose.position.x = last_odom_.x;
  out->poseMBOT.pose.position.y = last_odom_.y;
  out->poseMBOT.pose.orientation = tracker_msgs::quaternionOfYaw(last_odom_.yaw);
  out->foundperson = report;
  out->posePerson.pose.orientation.w = 1.0;
  if (report) {
    out->posePerson.pose.position.x = engaged->kf.x(0);
    out->posePerson.pose.position.y = engaged->kf.x(1);
    out->posePerson.covariance[0] = engaged->kf.P(0, 0);
    out->posePerson.covariance[1] = out->posePerson.covariance[6] = engaged->kf.P(0, 1);
    out->posePerson.covariance[7] = engaged->kf.P(1, 1);
  }
  return out;
}

}  // namespace pdt
