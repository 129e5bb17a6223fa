// pdt/Tracker: multi-person Kalman tracker (core: pdt/core/tracker.h). Detections arrive in
// base_link; the robot's ego-motion comes from nav_msgs/Odometry (interpolated at the
// detection stamp) or from tf odom->base_link. Publishes the tracks in base_link and odom,
// rviz markers, a PoseArray and the best track as pdt/MBOTpersonGTData for the evaluation.
#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>

#include "pdt/DetectedPersonArray.h"
#include "pdt/MBOTpersonGTData.h"
#include "pdt/TrackedPersonArray.h"
#include "pdt/config/pipeline_config.h"
#include "pdt/ros/param_reader.h"
#include "pdt/core/odometry_history.h"
#include "pdt/core/tracker.h"
#include "pdt/ros/markers.h"
#include "pdt/ros/stage_diagnostics.h"
#include "pdt/ros/tracker_msgs.h"
#include "pdt/ros/tracking_session.h"

namespace pdt {

using tracker_msgs::fillTrackedPerson;
using tracker_msgs::quaternionOfYaw;
using tracker_msgs::trackMarkers;
using tracker_msgs::yawOf;

class TrackerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    TrackerParams p;
    try {
      p = loadTrackerParams(NodeHandleParams(pnh));
    } catch (const std::exception& e) {
      NODELET_ERROR("%s; using the default tracker parameters", e.what());
      p = TrackerParams{};
    }
    TrackerNodeOptions o;
    try {
      o = loadTrackerNodeOptions(NodeHandleParams(pnh));
    } catch (const std::exception& e) {
      NODELET_ERROR("%s; using the default tracker node options", e.what());
    }
    session_ = std::make_unique<TrackingSession>(p, o);
    odom_ = OdometryHistory(OdometryHistoryParams{o.odom_stale_time, o.reset_backwards_time, 5.0,
                                                  o.odom_extrapolate_time});

    diag_.init(nh, pnh, getName(), "tracker",
               [this](diagnostic_updater::DiagnosticStatusWrapper& d) { addStatus(d); });
    pub_tracks_ = nh.advertise<TrackedPersonArray>("tracks", 5);
    pub_tracks_odom_ = nh.advertise<TrackedPersonArray>("tracks_odom", 5);
    pub_markers_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 5);
    pub_poses_ = nh.advertise<geometry_msgs::PoseArray>("poses", 5);
    pub_estimate_ = nh.advertise<MBOTpersonGTData>("mbot_person_estimated_data", 5);
    // Always subscribed: a tracker must see every frame, or its time steps and ids break.
    if (session_->options().use_tf_odom) {
      tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    } else {
      sub_odom_ = nh.subscribe("odom", 50, &TrackerNodelet::onOdom, this);
    }
    sub_dets_ = nh.subscribe("detections", 10, &TrackerNodelet::onDetections, this);
  }

  void onOdom(const nav_msgs::OdometryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(odom_mutex_);
    const auto& q = msg->pose.pose;
    const Pose2D pose{q.position.x, q.position.y, yawOf(q.orientation)};
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) {
      NODELET_WARN_THROTTLE(5.0, "odometry on %s at %.3f has a non-finite pose; ignored",
                            sub_odom_.getTopic().c_str(), msg->header.stamp.toSec());
      return;
    }
    const auto& v = msg->twist.twist;
    odom_.add(msg->header.stamp.toSec(), pose, Twist2D{v.linear.x, v.linear.y, v.angular.z});
  }

  // Robot pose at `stamp`: tf, or the odometry history (interpolated; past the newest
  // message extrapolated with its twist for odom_extrapolate_time, else held for
  // odom_stale_time; otherwise invalid).
  OdometryInput odometryAt(const ros::Time& stamp) {
    OdometryInput out;
    const TrackerNodeOptions& o = session_->options();
    if (o.use_tf_odom) {
      try {
        const auto tf = tf_buffer_->lookupTransform(o.odom_frame, o.base_frame, stamp,
                                                    ros::Duration(o.tf_timeout));
        out.pose = Pose2D{tf.transform.translation.x, tf.transform.translation.y,
                          yawOf(tf.transform.rotation)};
        out.valid = true;
      } catch (const std::exception& e) {
        NODELET_WARN_THROTTLE(5.0, "no tf %s->%s at the detection stamp (%s); predicting "
                              "without ego-motion", o.odom_frame.c_str(), o.base_frame.c_str(),
                              e.what());
      }
      return out;
    }
    std::lock_guard<std::mutex> lock(odom_mutex_);
    return odom_.at(stamp.toSec());
  }

  void onDetections(const DetectedPersonArrayConstPtr& msg) {
    try {
      diag_.frame("unusable detections", [&] { process(*msg); });
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "detections on %s skipped: %s", sub_dets_.getTopic().c_str(),
                             e.what());
    }
  }

  void process(const DetectedPersonArray& msg) {
    const Tracker& tracker = session_->tracker();
    const double t = msg.header.stamp.toSec();
    const double last = tracker.lastTime();
    const OdometryInput odom = odometryAt(msg.header.stamp);
    const TrackerNodeOptions& o = session_->options();
    switch (session_->process(msg, odom)) {
      case FrameOutcome::kOutOfOrder:
        NODELET_WARN_THROTTLE(5.0, "out-of-order or duplicate stamp %.3f on %s dropped", t,
                              sub_dets_.getTopic().c_str());
        diag_.skipped("out-of-order stamp");
        return;
      case FrameOutcome::kWrongFrame:
        NODELET_ERROR_THROTTLE(5.0, "detections in frame '%s', expected '%s'; frame skipped",
                               msg.header.frame_id.c_str(), o.base_frame.c_str());
        diag_.skipped("detections in another frame");
        return;
      case FrameOutcome::kReset:
        NODELET_WARN("time went back %.2f s on %s (bag restarted?): tracker reset", last - t,
                     sub_dets_.getTopic().c_str());
        ++resets_;
        break;
      case FrameOutcome::kStepped:
        break;
    }
    const StepStatus& s = tracker.status();
    {
      std::lock_guard<std::mutex> lock(status_mutex_);
      confirmed_ = tentative_ = coasting_ = 0;
      for (const Track& tr : tracker.tracks()) {
        if (tr.state == TrackState::kConfirmed) {
          ++confirmed_;
        } else if (tr.state == TrackState::kCoasting) {
          ++coasting_;
        } else {
          ++tentative_;
        }
      }
      odometry_missing_ += s.odometry_missing ? 1 : 0;
      camera_view_given_ = session_->cameraViewGiven();
      engaged_ = session_->engagedId();
      lost_engaged_ = session_->lostEngagedId();
    }
    if (s.odometry_missing) {
      NODELET_WARN_THROTTLE(5.0, "odometry missing or older than %.2f s at %.3f; predicting "
                            "without ego-motion", o.odom_stale_time, t);
    }
    if (s.detections_rejected > 0) {
      NODELET_WARN_THROTTLE(5.0, "%d non-finite detection(s) skipped on %s", s.detections_rejected,
                            sub_dets_.getTopic().c_str());
    }
    publish(msg.header.stamp, odom);
  }

  // This stage's own keys on /diagnostics (the updater's thread).
  void addStatus(diagnostic_updater::DiagnosticStatusWrapper& d) {
    std::lock_guard<std::mutex> lock(status_mutex_);
    d.add("tracks_confirmed", confirmed_);
    d.add("tracks_tentative", tentative_);
    d.add("tracks_coasting", coasting_);
    d.add("engaged_track_id", engaged_);
    // Nonzero while the engaged person is lost and waited for (engage_lost_wait).
    d.add("lost_engaged_track_id", lost_engaged_);
    d.add("frames_without_odometry", odometry_missing_);
    d.add("resets_time_went_back", resets_);
    d.add("camera_view", camera_view_given_ ? "from the detections"
                                             : "none in the detections: core default");
    if (!camera_view_given_ && confirmed_ + tentative_ + coasting_ > 0) {
      d.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN,
                     "detections carry no camera view: default field of view in use");
    }
  }

  void publish(const ros::Time& stamp, const OdometryInput& odom) {
    const std::vector<Track>& tracks = session_->tracker().tracks();
    const double now = stamp.toSec();
    auto base = boost::make_shared<TrackedPersonArray>();
    base->header.stamp = stamp;
    base->header.frame_id = session_->options().base_frame;
    auto in_odom = boost::make_shared<TrackedPersonArray>();
    in_odom->header.stamp = stamp;
    in_odom->header.frame_id = session_->options().odom_frame;
    auto poses = boost::make_shared<geometry_msgs::PoseArray>();
    poses->header = base->header;
    for (const Track& t : tracks) {
      base->tracks.emplace_back();
      fillTrackedPerson(base->tracks.back(), t, t.kf.x, t.kf.P, now);
      if (odom.valid) {
        const TrackInFrame o = toFixedFrame(t, odom.pose);
        in_odom->tracks.emplace_back();
        fillTrackedPerson(in_odom->tracks.back(), t, o.x, o.P, now);
      }
      geometry_msgs::Pose pose;
      pose.position.x = t.kf.x(0);
      pose.position.y = t.kf.x(1);
      pose.orientation = quaternionOfYaw(std::atan2(t.kf.x(3), t.kf.x(2)));
      poses->poses.push_back(pose);
    }
    pub_tracks_.publish(base);
    if (odom.valid) pub_tracks_odom_.publish(in_odom);
    pub_poses_.publish(poses);
    pub_markers_.publish(trackMarkers(base->header, tracks));
    pub_estimate_.publish(session_->estimate(base->header));
  }

  std::unique_ptr<TrackingSession> session_;
  StageDiagnostics diag_;
  std::mutex status_mutex_;
  int confirmed_ = 0, tentative_ = 0, coasting_ = 0;
  uint64_t odometry_missing_ = 0, resets_ = 0;
  std::uint32_t engaged_ = 0;
  std::uint32_t lost_engaged_ = 0;
  bool camera_view_given_ = false;
  std::mutex odom_mutex_;
  OdometryHistory odom_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber sub_dets_, sub_odom_;
  ros::Publisher pub_tracks_, pub_tracks_odom_, pub_markers_, pub_poses_, pub_estimate_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::TrackerNodelet, nodelet::Nodelet)
