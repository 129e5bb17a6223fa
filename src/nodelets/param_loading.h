// Reading the core's parameter structs from a nodelet's private namespace. Every key is
// documented in the stage's YAML under config/; a missing key keeps the struct's default.
#pragma once

#include <ros/node_handle.h>

#include "pdt/core/blob_filter.h"
#include "pdt/core/segmentation.h"

namespace pdt {

// Throws std::invalid_argument on an unknown `mode` string.
SegmentationParams loadSegmentationParams(const ros::NodeHandle& pnh);
BlobFilterParams loadBlobFilterParams(const ros::NodeHandle& pnh);

}  // namespace pdt
