// Shared by the libFuzzer targets (issue 12): the shipped configuration, and the pieces of a
// frame drawn from the fuzzer's bytes. A violated invariant aborts (a finding), so does
// any sanitizer report; documented exceptions (std::invalid_argument on bad input) do not.
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <opencv2/core.hpp>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>

#include "pdt/config/pipeline_config.h"
#include "pdt/core/camera.h"

#ifndef PDT_CONFIG_DIR
#error "PDT_CONFIG_DIR must name the package's config folder"
#endif

namespace pdt {
namespace fuzz {

inline const PipelineConfig& shippedConfig() {
  static const PipelineConfig config = loadPipelineConfig(PDT_CONFIG_DIR);
  return config;
}

#define PDT_FUZZ_CHECK(cond)                                                        \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "invariant violated: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)

// Any value of T the bytes spell (float, double: NaN, inf and denormals included).
template <class T>
inline T anyValue(FuzzedDataProvider& in) {
  T v;
  const auto b = in.ConsumeBytes<uint8_t>(sizeof v);
  unsigned char raw[sizeof v] = {};
  for (size_t i = 0; i < b.size(); ++i) raw[i] = b[i];
  std::memcpy(&v, raw, sizeof v);
  return v;
}
inline float anyFloat(FuzzedDataProvider& in) { return anyValue<float>(in); }
inline double anyDouble(FuzzedDataProvider& in) { return anyValue<double>(in); }

// Intrinsics as the callers validate them (intrinsicsFromCameraInfo, pdt.Camera): finite
// focal lengths > 0, finite principal point; anything in those ranges.
inline CameraIntrinsics intrinsics(FuzzedDataProvider& in, int width, int height) {
  CameraIntrinsics k;
  k.fx = in.ConsumeFloatingPointInRange<float>(0.5f, 5000.0f);
  k.fy = in.ConsumeBool() ? k.fx : in.ConsumeFloatingPointInRange<float>(0.5f, 5000.0f);
  k.cx = in.ConsumeFloatingPointInRange<float>(-2.0f * width, 3.0f * width);
  k.cy = in.ConsumeFloatingPointInRange<float>(-2.0f * height, 3.0f * height);
  return k;
}

// No mounting, or any finite one (heights and tilts far outside a robot's included).
inline std::optional<Eigen::Isometry3f> mounting(FuzzedDataProvider& in) {
  if (in.ConsumeBool()) return std::nullopt;
  const float height = in.ConsumeFloatingPointInRange<float>(-5.0f, 10.0f);
  const float tilt = in.ConsumeFloatingPointInRange<float>(-3.2f, 3.2f);
  return mountingTransform(height, tilt);
}

// A raw image of `type` filled from the remaining bytes (then zeros).
inline cv::Mat image(FuzzedDataProvider& in, int width, int height, int type) {
  cv::Mat m(height, width, type, cv::Scalar::all(0));
  const size_t bytes = m.total() * m.elemSize();
  const auto b = in.ConsumeBytes<uint8_t>(bytes);
  if (!b.empty()) std::memcpy(m.data, b.data(), b.size());
  return m;
}

}  // namespace fuzz
}  // namespace pdt
