// Conversion of raw depth images (any supported encoding) to metres with invalid pixels
// masked. Downstream stages only ever see this float image: a pixel is either a depth in
// [min_depth, max_depth] metres or NaN, never 0 or a value outside the sensor's range.
#pragma once

#include <opencv2/core.hpp>

#include "pdt/core/depth_traits.h"

namespace pdt {

struct DepthRange {
  float min_depth = 0.5f;  // metres; Kinect v1 returns nothing reliable nearer
  float max_depth = 8.0f;  // metres; beyond this the disparity step exceeds ~0.3 m
};

struct DepthStats {
  int valid_pixels = 0;
  int invalid_pixels = 0;  // 0 / NaN / inf / out of range, all set to NaN in the output
};

// Converts `raw` (CV_16UC1 millimetres or CV_32FC1 metres, as `encoding` says) into a
// CV_32FC1 image in metres, writing NaN wherever the reading is invalid or out of range.
// `out` is reallocated only when its size or type differs, so a caller reusing it per
// frame does not allocate. Throws std::invalid_argument when the Mat type does not match
// the encoding (the caller's message and encoding disagree).
DepthStats toMetricDepth(const cv::Mat& raw, DepthEncoding encoding, const DepthRange& range,
                         cv::Mat& out);

}  // namespace pdt
