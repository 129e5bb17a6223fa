// rosbag deserialises an array by resizing it to the length the record states, then
// reading: a corrupt length makes it allocate and zero up to 32 GB before the read fails
// (found by pdt_fuzz_bag_input). These check every array length of the message types the
// runner reads against the bytes the record holds, before anything is allocated.
#pragma once

#include <rosbag/exceptions.h>
#include <rosbag/message_instance.h>
#include <ros/serialization.h>

#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pdt {

// The first array of a serialized `datatype` message whose stated length does not fit in
// the `size` bytes at `data`, or a field cut short, as text. Empty when everything fits, and
// for a type not listed here (sensor_msgs/Image, CompressedImage, CameraInfo,
// tf2_msgs/TFMessage): the others the runner reads have no arrays of variable length.
std::string arrayLengthProblem(const std::string& datatype, const uint8_t* data,
                               std::size_t size);

// One message whose arrays do not fit its record; the records around it are sound.
class CorruptMessage : public rosbag::BagFormatException {
 public:
  using rosbag::BagFormatException::BagFormatException;
};

// m.instantiate<T>() with that check first: null for another type (as instantiate), throws
// CorruptMessage naming the topic and the problem.
template <class T>
boost::shared_ptr<T> instantiateChecked(const rosbag::MessageInstance& m) {
  if (!m.isType<T>()) return nullptr;
  thread_local std::vector<uint8_t> bytes;
  bytes.resize(m.size());
  ros::serialization::OStream out(bytes.data(), static_cast<uint32_t>(bytes.size()));
  m.write(out);
  // T's own type, not the connection's string: isType<T>() compares md5sums only, so a
  // corrupt type string would otherwise skip the check (found by pdt_fuzz_bag_input).
  const std::string problem = arrayLengthProblem(ros::message_traits::datatype<T>(),
                                                 bytes.data(), bytes.size());
  if (!problem.empty()) {
    throw CorruptMessage("corrupt " + std::string(ros::message_traits::datatype<T>()) +
                         " message on " + m.getTopic() + ": " + problem);
  }
  auto msg = boost::make_shared<T>();
  ros::serialization::IStream in(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::deserialize(in, *msg);
  return msg;
}

}  // namespace pdt
