// What a depth stage needs to know about the camera besides the image: intrinsics (from
// camera_info, else configured Kinect v1 defaults, as the real ISR bags have no camera_info)
// and the mounting on base_link (from tf, else the configured height and tilt).
#pragma once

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

#include "pdt/core/camera.h"

namespace pdt {

class CameraContext {
 public:
  // Reads the keys documented in config/camera.yaml from `pnh` and subscribes
  // `camera_info` on `nh`.
  void init(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& log_name);

  // Intrinsics for an image of this size: the latest camera_info, else the fallback.
  CameraIntrinsics intrinsics(uint32_t width, uint32_t height);

  // base_link <- camera optical frame at the image's stamp; nullopt when mounting_source is
  // "none" (the floor is then estimated from the depth image alone).
  std::optional<Eigen::Isometry3f> mounting(const std_msgs::Header& header);

  const std::string& baseFrame() const { return base_frame_; }

 private:
  void onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info);
  Eigen::Isometry3f configuredMounting() const;

  std::string log_name_;
  std::string base_frame_ = "base_link";
  std::string mounting_source_ = "tf";  // tf | params | none
  CameraIntrinsics fallback_;
  double mount_x_ = 0.10, mount_y_ = 0.0, mount_height_ = 1.10, mount_tilt_deg_ = 10.0;
  std::mutex mutex_;
  sensor_msgs::CameraInfoConstPtr info_;
  bool warned_fallback_ = false;
  ros::Subscriber info_sub_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
};

}  // namespace pdt
