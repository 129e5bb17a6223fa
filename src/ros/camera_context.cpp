#include "pdt/ros/camera_context.h"

#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <exception>

#include "pdt/ros/param_reader.h"
#include "pdt/ros/ros_conversions.h"

namespace pdt {

void CameraContext::init(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& log_name) {
  log_name_ = log_name;
  try {
    config_ = loadCameraConfig(NodeHandleParams(pnh));
  } catch (const std::exception& e) {
    ROS_ERROR("[%s] %s; using the default camera configuration", log_name_.c_str(), e.what());
    config_ = CameraConfig{};
  }
  try {
    range_ = loadDepthRange(NodeHandleParams(pnh));
  } catch (const std::exception& e) {
    ROS_ERROR("[%s] %s; using the default depth range", log_name_.c_str(), e.what());
    range_ = DepthRange{};
  }
  if (!(range_.min_depth > 0.0f && range_.max_depth > range_.min_depth)) {
    ROS_ERROR("[%s] invalid depth range [%f, %f] m; using [%f, %f]", log_name_.c_str(),
              range_.min_depth, range_.max_depth, DepthRange{}.min_depth, DepthRange{}.max_depth);
    range_ = DepthRange{};
  }
  pnh.param("depth_is_metric", depth_is_metric_, depth_is_metric_);
  info_sub_ = nh.subscribe("camera_info", 1, &CameraContext::onCameraInfo, this);
  if (config_.mounting_source == "tf") {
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
  std::string why = "fallback (camera.yaml): no camera_info on " + info_sub_.getTopic();
  if (info) {
    try {
      const CameraIntrinsics k = intrinsicsFromCameraInfo(*info, width, height);
      std::lock_guard<std::mutex> lock(mutex_);
      intrinsics_source_ = "camera_info";
      intrinsics_fallback_ = false;
      return k;
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(10.0, "[%s] camera_info on %s unusable (%s); using fallback intrinsics",
                         log_name_.c_str(), info_sub_.getTopic().c_str(), e.what());
      why = "fallback (camera.yaml): camera_info unusable: " + std::string(e.what());
    }
  } else if (!warned_fallback_) {
    ROS_WARN("[%s] no camera_info on %s yet; using fallback intrinsics fx=%.1f fy=%.1f "
             "cx=%.1f cy=%.1f", log_name_.c_str(), info_sub_.getTopic().c_str(), config_.fallback.fx,
             config_.fallback.fy, config_.fallback.cx, config_.fallback.cy);
    warned_fallback_ = true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  intrinsics_source_ = why;
  intrinsics_fallback_ = true;
  return config_.fallbackFor(width, height);
}

void CameraContext::addStatus(diagnostic_updater::DiagnosticStatusWrapper& d) {
  std::lock_guard<std::mutex> lock(mutex_);
  d.add("intrinsics", intrinsics_source_);
  d.add("mounting_source", mounting_source_);
  if (intrinsics_fallback_) {
    d.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN, "no usable camera_info");
  }
  if (mounting_fallback_) {
    d.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN, "no tf for the camera mounting");
  }
}

std::optional<Eigen::Isometry3f> CameraContext::mounting(const std_msgs::Header& header,
                                                        PriorKind* kind) {
  if (kind) *kind = PriorKind::kConfigured;
  const auto note = [this](const std::string& source, bool fallback) {
    std::lock_guard<std::mutex> lock(mutex_);
    mounting_source_ = source;
    mounting_fallback_ = fallback;
  };
  if (config_.mounting_source == "none") {
    note("none (mounting_source: none): floor from the depth image", false);
    return std::nullopt;
  }
  if (config_.mounting_source == "tf" && tf_buffer_) {
    // The camera is rigidly mounted: the latest transform is as good as the stamped one
    // and does not fail when tf_static arrived after the first image. canTransform first:
    // a robot or bag without that tf would otherwise throw and catch in every frame.
    std::string why;
    if (tf_buffer_->canTransform(config_.base_frame, header.frame_id, ros::Time(0), &why)) {
      try {
        const auto tf =
            tf_buffer_->lookupTransform(config_.base_frame, header.frame_id, ros::Time(0));
        note("tf", false);
        if (kind) *kind = PriorKind::kMeasured;
        return tf2::transformToEigen(tf).cast<float>();
      } catch (const std::exception& e) {
        why = e.what();  // the tree changed between the two calls
      }
    }
    ROS_WARN_THROTTLE(10.0, "[%s] no tf %s <- %s (%s); using the configured mounting",
                      log_name_.c_str(), config_.base_frame.c_str(), header.frame_id.c_str(),
                      why.c_str());
    note("camera.yaml: no tf " + config_.base_frame + " <- " + header.frame_id, true);
    return config_.mounting();
  }
  note("camera.yaml (mounting_source: " + config_.mounting_source + ")", false);
  return config_.mounting();
}

}  // namespace pdt
