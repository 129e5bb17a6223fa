// What a detection's metric size measures, shared by the detector and the tracker.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace pdt {

// Which part of the body a detection's size measures. A Haar upper body is 0.6 m tall, the
// same person's HOG body 1.7 m: sizes are only compared like with like.
// Values are msg/DetectedPerson.msg's EXTENT_*.
enum class BodyExtent : std::uint8_t { kFullBody = 0, kUpperBody = 1, kSeated = 2 };
constexpr int kBodyExtents = 3;

struct BodySize {
  double width = NAN;   // m; NaN = unknown
  double height = NAN;  // m; NaN = unknown
};

}  // namespace pdt
