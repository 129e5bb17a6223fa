// The core's parameter structs from a ParamReader (parameter server or YAML files). Every
// key is documented in the stage's YAML under config/; a missing key keeps the default.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "pdt/config/param_reader.h"
#include "pdt/core/blob_filter.h"
#include "pdt/core/camera.h"
#include "pdt/core/depth_image.h"
#include "pdt/core/engaged_track.h"
#include "pdt/core/person_detector.h"
#include "pdt/core/segmentation.h"
#include "pdt/core/tracker.h"

namespace pdt {

// config/camera.yaml
struct CameraConfig {
  std::string base_frame = "base_link";
  std::string mounting_source = "tf";  // tf | params | none
  CameraIntrinsics fallback;           // for 640x480 until camera_info arrives
  double mount_x = 0.10, mount_y = 0.0, mount_height = 1.10, mount_tilt_deg = 10.0;
  Eigen::Isometry3f mounting() const;  // base_link <- optical frame from the values above
  // The fallback intrinsics for an image of this size (scaled from 640x480).
  CameraIntrinsics fallbackFor(uint32_t width, uint32_t height) const;
};

// The tracker nodelet's own keys of config/tracker.yaml (besides the TrackerParams).
struct TrackerNodeOptions {
  std::string base_frame = "base_link";
  std::string odom_frame = "odom";
  bool use_tf_odom = false;
  double tf_timeout = 0.03;           // s, use_tf_odom's wait for the stamped transform
  double odom_stale_time = 0.5;       // s
  double odom_extrapolate_time = 1.5; // s, at the newest odometry message's twist
  double reset_backwards_time = 1.0;  // s
  bool estimate_includes_coasting = true;
  // m; the estimate reports the engaged track only while sqrt(var_x + var_y) of its
  // position is at most this (default inf: no limit).
  double estimate_max_position_sd = std::numeric_limits<double>::infinity();
  EngagementParams engagement;  // whom the estimate follows (engage_* keys)
};

// Each throws std::invalid_argument on an unknown mode string or a mistyped key.
CameraConfig loadCameraConfig(const ParamReader& params);
SegmentationParams loadSegmentationParams(const ParamReader& params);
BlobFilterParams loadBlobFilterParams(const ParamReader& params);
TrackerParams loadTrackerParams(const ParamReader& params);
TrackerNodeOptions loadTrackerNodeOptions(const ParamReader& params);
// config/person_detector.yaml: the HOG, Haar and detector keys. `segmentation` and `filter`
// keep their defaults: they come from their own files (loadSegmentationParams, ...).
// hog/model_path is returned as written (the caller resolves a relative path).
PersonDetectorParams loadPersonDetectorParams(const ParamReader& params);

// config/depth_metric.yaml
DepthRange loadDepthRange(const ParamReader& params);

// Every stage's parameters from a config folder, each from the files launch/pdt.launch loads
// into that stage's namespace: what the offline runner and the tests run.
struct PipelineConfig {
  std::string config_dir;
  CameraConfig camera;
  DepthRange depth_range;
  PersonDetectorParams detector;
  TrackerParams tracker;
  TrackerNodeOptions node;
};

// Throws std::runtime_error / std::invalid_argument naming the file or key on bad config.
// A relative hog/model_path is resolved against the package (config_dir/..).
PipelineConfig loadPipelineConfig(const std::string& config_dir);

}  // namespace pdt
