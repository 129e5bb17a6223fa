#include "camera_context.h"

#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <exception>

#include "ros_conversions.h"

namespace pdt {

void CameraContext::init(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& log_name) {
  log_name_ = log_name;
  pnh.param("base_frame", base_frame_, base_frame_);
  pnh.param("mounting_source", mounting_source_, mounting_source_);
  double fx = fallback_.fx, fy = fallback_.fy, cx = fallback_.cx, cy = fallback_.cy;
  pnh.param("fallback_fx", fx, fx);
  pnh.param("fallback_fy", fy, fy);
  pnh.param("fallback_cx", cx, cx);
  pnh.param("fallback_cy", cy, cy);
  fallback_.fx = static_cast<float>(fx);
  fallback_.fy = static_cast<float>(fy);
  fallback_.cx = static_cast<float>(cx);
  fallback_.cy = static_cast<float>(cy);
  pnh.param("mount_x", mount_x_, mount_x_);
  pnh.param("mount_y", mount_y_, mount_y_);
  pnh.param("mount_height", mount_height_, mount_height_);
  pnh.param("mount_tilt_deg", mount_tilt_deg_, mount_tilt_deg_);
  if (mounting_source_ != "tf" && mounting_source_ != "params" && mounting_source_ != "none") {
    ROS_ERROR("[%s] mounting_source '%s' is not tf, params or none; using params",
              log_name_.c_str(), mounting_source_.c_str());
    mounting_source_ = "params";
  }
  info_sub_ = nh.subscribe("camera_info", 1, &CameraContext::onCameraInfo, this);
  if (mounting_source_ == "tf") {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
  }
}

void CameraContext::onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  info_ = info;
}

CameraIntrinsics CameraContext::intrinsics(uint32_t width, uint32_t height) {
  sensor_msgs::CameraInfoConstPtr info;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    info = info_;
  }
  if (info) {
    try {
      return intrinsicsFromCameraInfo(*info, width, height);
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(10.0, "[%s] camera_info on %s unusable (%s); using fallback intrinsics",
                         log_name_.c_str(), info_sub_.getTopic().c_str(), e.what());
    }
  } else if (!warned_fallback_) {
    ROS_WARN("[%s] no camera_info on %s yet; using fallback intrinsics fx=%.1f fy=%.1f "
             "cx=%.1f cy=%.1f", log_name_.c_str(), info_sub_.getTopic().c_str(), fallback_.fx,
             fallback_.fy, fallback_.cx, fallback_.cy);
    warned_fallback_ = true;
  }
  CameraIntrinsics k = fallback_;
  if (width != 640 || height != 480) {  // the fallback is for 640x480; scale it
    k.fx *= width / 640.0f;
    k.cx = (k.cx + 0.5f) * width / 640.0f - 0.5f;
    k.fy *= height / 480.0f;
    k.cy = (k.cy + 0.5f) * height / 480.0f - 0.5f;
  }
  return k;
}

Eigen::Isometry3f CameraContext::configuredMounting() const {
  Eigen::Isometry3f T = mountingTransform(static_cast<float>(mount_height_),
                                          static_cast<float>(mount_tilt_deg_ * M_PI / 180.0));
  T.translation().x() = static_cast<float>(mount_x_);
  T.translation().y() = static_cast<float>(mount_y_);
  return T;
}

std::optional<Eigen::Isometry3f> CameraContext::mounting(const std_msgs::Header& header) {
  if (mounting_source_ == "none") return std::nullopt;
  if (mounting_source_ == "tf" && tf_buffer_) {
    try {
      // The camera is rigidly mounted: the latest transform is as good as the stamped one
      // and does not fail when tf_static arrived after the first image.
      const auto tf = tf_buffer_->lookupTransform(base_frame_, header.frame_id, ros::Time(0));
      return tf2::transformToEigen(tf).cast<float>();
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(10.0, "[%s] no tf %s <- %s (%s); using the configured mounting",
                        log_name_.c_str(), base_frame_.c_str(), header.frame_id.c_str(),
                        e.what());
    }
  }
  return configuredMounting();
}

}  // namespace pdt
