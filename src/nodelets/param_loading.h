// The core's parameter structs from a ParamReader (parameter server or YAML files). Every
// key is documented in the stage's YAML under config/; a missing key keeps the default.
#pragma once

#include <string>

#include "param_reader.h"
#include "pdt/core/blob_filter.h"
#include "pdt/core/camera.h"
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
};

// Each throws std::invalid_argument on an unknown mode string or a mistyped key.
CameraConfig loadCameraConfig(const ParamReader& params);
SegmentationParams loadSegmentationParams(const ParamReader& params);
BlobFilterParams loadBlobFilterParams(const ParamReader& params);
TrackerParams loadTrackerParams(const ParamReader& params);

}  // namespace pdt
