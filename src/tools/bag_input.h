// What the offline runner reads from a bag, without a master: the odometry (all of it,
// up front, for interpolation at each frame's stamp), the static transforms (camera
// mounting) and the RGB-D frames, depth paired with the RGB image of the same stamp (or
// the nearest within a tolerance, for real bags whose streams are not synchronised).
#pragma once

#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2/buffer_core.h>

#include <Eigen/Geometry>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "pdt/core/odometry_history.h"

namespace pdt {

struct BagTopics {  // ISR defaults (scripts/pdt_synth/bagio.py, launch/pdt.launch)
  std::string rgb = "/mbot06/camera/rgb/image_raw";
  std::string depth = "/mbot06/camera/depth_registered/image_raw";
  std::string camera_info = "/mbot06/camera/depth_registered/camera_info";
  std::string odom = "/mbot06/odom";
  std::string tf_static = "/tf_static";
};

struct RgbdFrame {
  sensor_msgs::ImageConstPtr depth;
  sensor_msgs::ImageConstPtr rgb;
  sensor_msgs::CameraInfoConstPtr info;  // latest camera_info seen; null if none yet
};

struct InputCounts {
  std::size_t depth = 0;           // depth messages in the bag
  std::size_t rgb = 0;             // rgb messages in the bag
  std::size_t unpaired_depth = 0;  // no rgb within the tolerance
  std::size_t unpaired_rgb = 0;
  std::size_t odometry = 0;        // odometry messages loaded
  std::size_t static_transforms = 0;
};

class BagInput {
 public:
  // Throws std::runtime_error (with rosbag's reason) when the bag cannot be opened.
  BagInput(const std::string& path, const BagTopics& topics, double pair_tolerance);

  // Every odometry message, by header stamp, into `history` (its keep window must be large).
  void loadOdometry(OdometryHistory& history);
  // Loads /tf_static; then target <- source (e.g. base_link <- the image frame), if known.
  void loadStaticTransforms();
  std::optional<Eigen::Isometry3f> staticTransform(const std::string& target,
                                                   const std::string& source) const;

  // Paired frames in stamp order; `fn` returns false to stop early.
  void forEachFrame(const std::function<bool(const RgbdFrame&)>& fn);

  const InputCounts& counts() const { return counts_; }
  const BagTopics& topics() const { return topics_; }

 private:
  rosbag::Bag bag_;
  BagTopics topics_;
  double tolerance_;
  InputCounts counts_;
  tf2::BufferCore tf_;
};

}  // namespace pdt
