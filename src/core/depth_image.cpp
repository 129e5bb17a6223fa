#include "pdt/core/depth_image.h"

#include <limits>
#include <stdexcept>

namespace pdt {

std::optional<DepthEncoding> depthEncodingFromString(const std::string& encoding) {
  if (encoding == "16UC1" || encoding == "mono16") return DepthEncoding::kMillimeters16;
  if (encoding == "32FC1") return DepthEncoding::kMeters32;
  return std::nullopt;
}

namespace {

// Branch-free so the compiler vectorises it: this pass touches every pixel of every frame.
// m > 0 is DepthTraits::valid (0 is "no reading"; NaN fails every comparison) and
// m < inf keeps +inf out when max_depth is not finite.
template <typename T>
DepthStats convert(const cv::Mat& raw, const DepthRange& range, cv::Mat& out) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float lo = range.min_depth, hi = range.max_depth;
  int valid = 0;
  for (int r = 0; r < raw.rows; ++r) {
    const T* in = raw.ptr<T>(r);
    float* dst = out.ptr<float>(r);
    for (int c = 0; c < raw.cols; ++c) {
      const float m = DepthTraits<T>::toMeters(in[c]);
      const bool ok = (m > 0.0f) & (m >= lo) & (m <= hi) & (m < inf);
      dst[c] = ok ? m : nan;
      valid += ok;
    }
  }
  DepthStats stats;
  stats.valid_pixels = valid;
  stats.invalid_pixels = raw.rows * raw.cols - valid;
  return stats;
}

}  // namespace

DepthStats toMetricDepth(const cv::Mat& raw, DepthEncoding encoding, const DepthRange& range,
                         cv::Mat& out) {
  const int expected = encoding == DepthEncoding::kMillimeters16 ? CV_16UC1 : CV_32FC1;
  if (raw.type() != expected) {
    throw std::invalid_argument("depth image type does not match its declared encoding");
  }
  out.create(raw.size(), CV_32FC1);
  if (encoding == DepthEncoding::kMillimeters16) return convert<uint16_t>(raw, range, out);
  return convert<float>(raw, range, out);
}

}  // namespace pdt
