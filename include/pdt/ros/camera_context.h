// What a depth stage needs to know about the camera besides the image: intrinsics (from
// camera_info, else configured Kinect v1 defaults, as the real ISR bags have no camera_info)
// and the mounting on base_link (from tf, else the configured height and tilt), and the
// depth range the sensor is trusted over (config/depth_metric.yaml, which the launch file
// loads into every depth stage: one range for the whole graph).
#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "pdt/config/pipeline_config.h"
#include "pdt/core/camera.h"
#include "pdt/core/floor_tracker.h"
#include "pdt/ros/ros_conversions.h"

namespace pdt {

class CameraContext {
 public:
  // Reads the keys documented in config/camera.yaml and config/depth_metric.yaml from `pnh`
  // and subscribes `camera_info` on `nh`.
  void init(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& log_name);

  // Intrinsics for an image of this size: the latest camera_info, else the fallback.
  CameraIntrinsics intrinsics(uint32_t width, uint32_t height);

  // base_link <- camera optical frame at the image's stamp; nullopt when mounting_source is
  // "none" (the floor is then estimated from the depth image alone). `kind`, if given, is set
  // to kMeasured when the mounting came from tf, kConfigured when from camera.yaml.
  std::optional<Eigen::Isometry3f> mounting(const std_msgs::Header& header,
                                            PriorKind* kind = nullptr);

  const std::string& baseFrame() const { return config_.base_frame; }
  const DepthRange& depthRange() const { return range_; }

  // The frame's depth in metres (metricDepth in ros_conversions.h): without a second pass
  // when ~depth_is_metric says the depth topic is pdt/DepthMetric's output (pdt.launch sets
  // it for every stage it wires to /pdt/depth_metric; default false).
  cv::Mat metricDepth(const DepthView& view, cv::Mat& buffer) const {
    return pdt::metricDepth(view, range_, depth_is_metric_, buffer);
  }

  // Where the last frame's intrinsics and mounting came from ("camera_info", "fallback: no
  // camera_info on /topic", "tf", "camera.yaml: no tf base_link <- frame", ...), for the
  // stage's /diagnostics status; a fallback makes it WARN.
  void addStatus(diagnostic_updater::DiagnosticStatusWrapper& d);

 private:
  void onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info);

  std::string log_name_;
  CameraConfig config_;
  DepthRange range_;
  bool depth_is_metric_ = false;
  std::mutex mutex_;
  sensor_msgs::CameraInfoConstPtr info_;
  bool warned_fallback_ = false;
  std::string intrinsics_source_ = "no frame yet";  // guarded by mutex_
  std::string mounting_source_ = "no frame yet";
  bool intrinsics_fallback_ = false, mounting_fallback_ = false;
  ros::Subscriber info_sub_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
};

}  // namespace pdt
