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

template <typename T>
DepthStats convert(const cv::Mat& raw, const DepthRange& range, cv::Mat& out) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  DepthStats stats;
  for (int r = 0; r < raw.rows; ++r) {
    const T* in = raw.ptr<T>(r);
    float* dst = out.ptr<float>(r);
    for (int c = 0; c < raw.cols; ++c) {
      const bool ok = DepthTraits<T>::valid(in[c]);
      const float m = ok ? DepthTraits<T>::toMeters(in[c]) : nan;
      // Written so that NaN fails the comparison and lands in the invalid branch.
      if (m >= range.min_depth && m <= range.max_depth) {
        dst[c] = m;
        ++stats.valid_pixels;
      } else {
        dst[c] = nan;
        ++stats.invalid_pixels;
      }
    }
  }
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
