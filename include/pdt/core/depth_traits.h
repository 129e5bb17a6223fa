// Depth encodings a Kinect-style driver or a bag can deliver, and their conversion to
// metres. One traits type per storage type, as depth_image_proc does, so every stage
// handles 16UC1/MONO16 (millimetres) and 32FC1 (metres) through the same code path.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace pdt {

template <typename T>
struct DepthTraits;

template <>
struct DepthTraits<uint16_t> {
  // 0 is the driver's "no reading"; millimetres otherwise.
  static bool valid(uint16_t raw) { return raw != 0; }
  static float toMeters(uint16_t raw) { return static_cast<float>(raw) * 0.001f; }
  static uint16_t fromMeters(float m) { return static_cast<uint16_t>(std::lround(m * 1000.0f)); }
};

template <>
struct DepthTraits<float> {
  // NaN, +-inf and 0 all mean "no reading" in 32FC1 depth (drivers disagree on which).
  static bool valid(float raw) { return std::isfinite(raw) && raw > 0.0f; }
  static float toMeters(float raw) { return raw; }
  static float fromMeters(float m) { return m; }
};

enum class DepthEncoding { kMillimeters16, kMeters32 };

// Maps a sensor_msgs/image_encodings string to a DepthEncoding; nullopt for anything else
// (bgr8, 8UC1, 64FC1, ...), which callers must reject with an error naming the encoding.
std::optional<DepthEncoding> depthEncodingFromString(const std::string& encoding);

}  // namespace pdt
