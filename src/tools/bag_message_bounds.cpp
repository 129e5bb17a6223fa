#include "bag_message_bounds.h"

#include <cstring>

namespace pdt {

namespace {

// Walks a serialized message without allocating; the first failure is kept as text.
class Cursor {
 public:
  Cursor(const uint8_t* data, std::size_t size) : p_(data), left_(size) {}

  bool skip(std::size_t n, const char* field) {
    if (!problem_.empty()) return false;
    if (n > left_) {
      problem_ = std::string(field) + " needs " + std::to_string(n) + " bytes, " +
                 std::to_string(left_) + " left";
      return false;
    }
    p_ += n;
    left_ -= n;
    return true;
  }
  bool length(uint32_t& n, const char* field) {
    if (left_ < 4) return skip(4, field);
    std::memcpy(&n, p_, 4);  // ROS serialises little-endian, as every host ROS 1 runs on
    return skip(4, field);
  }
  bool string(const char* field) {
    uint32_t n = 0;
    return length(n, field) && skip(n, field);
  }
  bool header() { return skip(12, "header seq/stamp") && string("header frame_id"); }
  // An array of `n` elements of at least `element` bytes each.
  bool array(std::size_t element, const char* field, uint32_t* count = nullptr) {
    uint32_t n = 0;
    if (!length(n, field)) return false;
    if (count) *count = n;
    if (static_cast<uint64_t>(n) * element > left_) {
      problem_ = std::string(field) + " states " + std::to_string(n) + " elements of " +
                 std::to_string(element) + " bytes, the record holds " +
                 std::to_string(left_) + " bytes more";
      return false;
    }
    return count ? true : skip(n * element, field);
  }
  const std::string& problem() const { return problem_; }

 private:
  const uint8_t* p_;
  std::size_t left_;
  std::string problem_;
};

}  // namespace

std::string arrayLengthProblem(const std::string& datatype, const uint8_t* data,
                               std::size_t size) {
  Cursor c(data, size);
  if (datatype == "sensor_msgs/Image") {
    c.header() && c.skip(8, "height/width") && c.string("encoding") &&
        c.skip(5, "is_bigendian/step") && c.array(1, "data");
  } else if (datatype == "sensor_msgs/CompressedImage") {
    c.header() && c.string("format") && c.array(1, "data");
  } else if (datatype == "sensor_msgs/CameraInfo") {
    c.header() && c.skip(8, "height/width") && c.string("distortion_model") &&
        c.array(8, "D") && c.skip(8 * (9 + 9 + 12), "K/R/P") && c.skip(8, "binning") &&
        c.skip(17, "roi");
  } else if (datatype == "tf2_msgs/TFMessage") {
    // TransformStamped: header (>= 16 bytes), child_frame_id (>= 4), 7 float64.
    uint32_t n = 0;
    if (c.array(16 + 4 + 56, "transforms", &n)) {
      for (uint32_t i = 0; i < n; ++i) {
        if (!(c.header() && c.string("child_frame_id") && c.skip(56, "transform"))) break;
      }
    }
  }
  return c.problem();
}

}  // namespace pdt
