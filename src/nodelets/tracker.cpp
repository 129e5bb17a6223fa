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
#include <deque>
#include <exception>
#include <memory>
#include <mutex>

#include "pdt/DetectedPersonArray.h"
#include "pdt/MBOTpersonGTData.h"
#include "pdt/TrackedPersonArray.h"
#include "pdt/core/tracker.h"
#include "param_loading.h"
#include "tracker_msgs.h"

namespace pdt {

using tracker_msgs::fillTrackedPerson;
using tracker_msgs::quaternionOfYaw;
using tracker_msgs::toDetection;
using tracker_msgs::trackMarkers;
using tracker_msgs::yawOf;

namespace {

struct StampedPose {
  double t;
  Pose2D pose;
};

}  // namespace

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
    tracker_ = std::make_unique<Tracker>(p);

    pnh.param("base_frame", base_frame_, std::string("base_link"));
    pnh.param("odom_frame", odom_frame_, std::string("odom"));
    pnh.param("use_tf_odom", use_tf_odom_, false);
    pnh.param("odom_stale_time", odom_stale_, 0.5);
    pnh.param("reset_backwards_time", reset_backwards_, 1.0);
    pnh.param("camera_fx", camera_fx_, 525.0);
    pnh.param("estimate_includes_coasting", estimate_coasting_, true);

    pub_tracks_ = nh.advertise<TrackedPersonArray>("tracks", 5);
    pub_tracks_odom_ = nh.advertise<TrackedPersonArray>("tracks_odom", 5);
    pub_markers_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 5);
    pub_poses_ = nh.advertise<geometry_msgs::PoseArray>("poses", 5);
    pub_estimate_ = nh.advertise<MBOTpersonGTData>("mbot_person_estimated_data", 5);
    // Always subscribed: a tracker must see every frame, or its time steps and ids break.
    if (use_tf_odom_) {
      tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    } else {
      sub_odom_ = nh.subscribe("odom", 50, &TrackerNodelet::onOdom, this);
    }
    sub_dets_ = nh.subscribe("detections", 10, &TrackerNodelet::onDetections, this);
  }

  void onOdom(const nav_msgs::OdometryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(odom_mutex_);
    const double t = msg->header.stamp.toSec();
    const auto& q = msg->pose.pose;
    if (!odom_.empty() && t < odom_.back().t - reset_backwards_) odom_.clear();  // bag restart
    if (!odom_.empty() && t <= odom_.back().t) return;
    odom_.push_back({t, Pose2D{q.position.x, q.position.y, yawOf(q.orientation)}});
    while (odom_.size() > 2 && odom_.front().t < t - 5.0) odom_.pop_front();
  }

  // Robot pose at `stamp`: interpolated between odometry messages, held for odom_stale_
  // seconds past the newest one, otherwise invalid.
  OdometryInput odometryAt(const ros::Time& stamp) {
    OdometryInput out;
    if (use_tf_odom_) {
      try {
        const auto tf = tf_buffer_->lookupTransform(odom_frame_, base_frame_, stamp);
        out.pose = Pose2D{tf.transform.translation.x, tf.transform.translation.y,
                          yawOf(tf.transform.rotation)};
        out.valid = true;
      } catch (const std::exception& e) {
        NODELET_WARN_THROTTLE(5.0, "no tf %s->%s at the detection stamp (%s); predicting "
                              "without ego-motion", odom_frame_.c_str(), base_frame_.c_str(), e.what());
      }
      return out;
    }
    std::lock_guard<std::mutex> lock(odom_mutex_);
    const double t = stamp.toSec();
    if (odom_.empty() || t < odom_.front().t || t > odom_.back().t + odom_stale_) return out;
    out.valid = true;
    if (t >= odom_.back().t) {
      out.pose = odom_.back().pose;
      return out;
    }
    size_t k = 1;
    while (odom_[k].t < t) ++k;
    const StampedPose& a = odom_[k - 1];
    const StampedPose& b = odom_[k];
    const double s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 1.0;
    out.pose.x = a.pose.x + s * (b.pose.x - a.pose.x);
    out.pose.y = a.pose.y + s * (b.pose.y - a.pose.y);
    out.pose.yaw = a.pose.yaw + s * wrapAngle(b.pose.yaw - a.pose.yaw);
    return out;
  }

  void onDetections(const DetectedPersonArrayConstPtr& msg) {
    try {
      process(*msg);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "detections on %s skipped: %s", sub_dets_.getTopic().c_str(),
                             e.what());
    }
  }

  void process(const DetectedPersonArray& msg) {
    const double t = msg.header.stamp.toSec();
    if (tracker_->hasTime() && t <= tracker_->lastTime()) {
      if (tracker_->lastTime() - t > reset_backwards_) {
        NODELET_WARN("time went back %.2f s on %s (bag restarted?): tracker reset",
                     tracker_->lastTime() - t, sub_dets_.getTopic().c_str());
        tracker_->reset();
        last_estimate_id_ = 0;
      } else {
        NODELET_WARN_THROTTLE(5.0, "out-of-order or duplicate stamp %.3f on %s dropped", t,
                              sub_dets_.getTopic().c_str());
        return;
      }
    }
    if (!msg.header.frame_id.empty() && msg.header.frame_id != base_frame_) {
      NODELET_ERROR_THROTTLE(5.0, "detections in frame '%s', expected '%s'; frame skipped",
                             msg.header.frame_id.c_str(), base_frame_.c_str());
      return;
    }
    std::vector<Detection> dets;
    dets.reserve(msg.detections.size());
    for (const DetectedPerson& d : msg.detections) dets.push_back(toDetection(d, camera_fx_));
    const OdometryInput odom = odometryAt(msg.header.stamp);
    tracker_->step(t, odom, dets);
    const StepStatus& s = tracker_->status();
    if (s.odometry_missing) {
      NODELET_WARN_THROTTLE(5.0, "odometry missing or older than %.2f s at %.3f; predicting "
                            "without ego-motion", odom_stale_, t);
    }
    if (s.detections_rejected > 0) {
      NODELET_WARN_THROTTLE(5.0, "%d non-finite detection(s) skipped on %s", s.detections_rejected,
                            sub_dets_.getTopic().c_str());
    }
    if (odom.valid) last_odom_ = odom.pose;
    publish(msg.header.stamp, odom);
  }

  void publish(const ros::Time& stamp, const OdometryInput& odom) {
    const std::vector<Track>& tracks = tracker_->tracks();
    const double now = stamp.toSec();
    auto base = boost::make_shared<TrackedPersonArray>();
    base->header.stamp = stamp;
    base->header.frame_id = base_frame_;
    auto in_odom = boost::make_shared<TrackedPersonArray>();
    in_odom->header.stamp = stamp;
    in_odom->header.frame_id = odom_frame_;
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
    pub_estimate_.publish(estimate(base->header, tracks));
  }

  // The single-person estimate for the ISR evaluation: the previously published track while
  // it lasts (no flicker between people), else the confirmed track with the most hits.
  MBOTpersonGTDataPtr estimate(const std_msgs::Header& header, const std::vector<Track>& tracks) {
    const Track* best = nullptr;
    for (const Track& t : tracks) {
      const bool usable = t.state == TrackState::kConfirmed ||
                          (estimate_coasting_ && t.state == TrackState::kCoasting);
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
    out->poseMBOT.pose.orientation = quaternionOfYaw(last_odom_.yaw);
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

  std::unique_ptr<Tracker> tracker_;
  std::string base_frame_, odom_frame_;
  bool use_tf_odom_ = false;
  bool estimate_coasting_ = true;
  double odom_stale_ = 0.5;
  double reset_backwards_ = 1.0;
  double camera_fx_ = 525.0;
  std::mutex odom_mutex_;
  std::deque<StampedPose> odom_;
  Pose2D last_odom_;
  std::uint32_t last_estimate_id_ = 0;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber sub_dets_, sub_odom_;
  ros::Publisher pub_tracks_, pub_tracks_odom_, pub_markers_, pub_poses_, pub_estimate_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::TrackerNodelet, nodelet::Nodelet)
