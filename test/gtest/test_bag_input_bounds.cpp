// Array lengths of serialized messages checked before rosbag allocates them
// (src/tools/bag_message_bounds.h): a corrupt length is an error naming the field, not a
// multi-gigabyte allocation; a valid message reads back unchanged.
#include <gtest/gtest.h>

#include <geometry_msgs/TransformStamped.h>
#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include "../../src/tools/bag_message_bounds.h"

namespace {

template <class T>
std::vector<uint8_t> serialized(const T& msg) {
  std::vector<uint8_t> b(ros::serialization::serializationLength(msg));
  ros::serialization::OStream s(b.data(), static_cast<uint32_t>(b.size()));
  ros::serialization::serialize(s, msg);
  return b;
}

void putLength(std::vector<uint8_t>& b, std::size_t at, uint32_t n) {
  std::memcpy(b.data() + at, &n, 4);
}

sensor_msgs::CameraInfo cameraInfo() {
  sensor_msgs::CameraInfo ci;
  ci.header.frame_id = "camera";
  ci.width = 640;
  ci.height = 480;
  ci.distortion_model = "plumb_bob";
  ci.D = {0.1, -0.2, 0.0, 0.0, 0.05};
  ci.K = {525, 0, 319.5, 0, 525, 239.5, 0, 0, 1};
  return ci;
}

// Offset of CameraInfo.D's length: header (12 + 4 + "camera"), height, width, "plumb_bob".
constexpr std::size_t kDLength = 12 + 4 + 6 + 8 + 4 + 9;

TEST(ArrayLengths, ValidMessagesFit) {
  EXPECT_EQ(pdt::arrayLengthProblem("sensor_msgs/CameraInfo", serialized(cameraInfo()).data(),
                                    serialized(cameraInfo()).size()), "");
  sensor_msgs::Image img;
  img.encoding = "16UC1";
  img.width = 4;
  img.height = 2;
  img.step = 8;
  img.data.assign(16, 7);
  const auto bi = serialized(img);
  EXPECT_EQ(pdt::arrayLengthProblem("sensor_msgs/Image", bi.data(), bi.size()), "");
  sensor_msgs::CompressedImage c;
  c.format = "png";
  c.data.assign(10, 1);
  const auto bc = serialized(c);
  EXPECT_EQ(pdt::arrayLengthProblem("sensor_msgs/CompressedImage", bc.data(), bc.size()), "");
  tf2_msgs::TFMessage tf;
  tf.transforms.resize(3);
  tf.transforms[1].child_frame_id = "camera_link";
  const auto bt = serialized(tf);
  EXPECT_EQ(pdt::arrayLengthProblem("tf2_msgs/TFMessage", bt.data(), bt.size()), "");
}

TEST(ArrayLengths, CorruptLengthsAreNamed) {
  auto b = serialized(cameraInfo());
  putLength(b, kDLength, 0x7fffffffu);  // 16 GB of float64
  const std::string why = pdt::arrayLengthProblem("sensor_msgs/CameraInfo", b.data(), b.size());
  EXPECT_NE(why.find("D states 2147483647 elements"), std::string::npos) << why;

  sensor_msgs::Image img;
  img.data.assign(16, 0);
  auto bi = serialized(img);
  putLength(bi, bi.size() - 16 - 4, 0xffffffffu);
  EXPECT_NE(pdt::arrayLengthProblem("sensor_msgs/Image", bi.data(), bi.size()).find("data"),
            std::string::npos);

  tf2_msgs::TFMessage tf;
  tf.transforms.resize(1);
  auto bt = serialized(tf);
  putLength(bt, 0, 100000000u);
  EXPECT_NE(pdt::arrayLengthProblem("tf2_msgs/TFMessage", bt.data(), bt.size())
                .find("transforms"),
            std::string::npos);
  // Cut short inside the fixed part.
  const auto full = serialized(cameraInfo());
  EXPECT_NE(pdt::arrayLengthProblem("sensor_msgs/CameraInfo", full.data(), full.size() - 20),
            "");
}

// Through a real bag: the checked instantiate returns the message a valid record holds and
// throws a rosbag exception (what BagInput reports as a read error) for a corrupt length.
TEST(ArrayLengths, InstantiateCheckedOnABag) {
  char name[] = "/tmp/pdt_test_bounds_XXXXXX";
  const int fd = mkstemp(name);
  ASSERT_GE(fd, 0);
  close(fd);
  const std::string path = std::string(name) + ".bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/camera_info", ros::Time(1), cameraInfo());
  }
  {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
      const auto ci = pdt::instantiateChecked<sensor_msgs::CameraInfo>(m);
      ASSERT_TRUE(ci);
      EXPECT_EQ(ci->D, cameraInfo().D);
      EXPECT_EQ(ci->K, cameraInfo().K);
      EXPECT_FALSE(pdt::instantiateChecked<sensor_msgs::Image>(m));  // another type
    }
  }
  // Patch D's length in the file: the record's data is the serialized message verbatim.
  std::vector<uint8_t> file;
  {
    FILE* f = std::fopen(path.c_str(), "rb");
    ASSERT_TRUE(f);
    uint8_t buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) file.insert(file.end(), buf, buf + n);
    std::fclose(f);
  }
  // The serialized field, not the message definition's comments: length 9, "plumb_bob",
  // then D's length 5.
  const std::string field("\x09\0\0\0plumb_bob\x05\0\0\0", 17);
  std::size_t at = std::string::npos;
  for (std::size_t i = 0; i + field.size() <= file.size(); ++i) {
    if (std::memcmp(file.data() + i, field.data(), field.size()) == 0) at = i + 13;
  }
  ASSERT_NE(at, std::string::npos);
  putLength(file, at, 0x7fffffffu);
  {
    FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_TRUE(f);
    std::fwrite(file.data(), 1, file.size(), f);
    std::fclose(f);
  }
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    try {
      pdt::instantiateChecked<sensor_msgs::CameraInfo>(m);
      ADD_FAILURE() << "a corrupt D length was read";
    } catch (const rosbag::BagException& e) {
      EXPECT_NE(std::string(e.what()).find("/camera_info: D states"), std::string::npos)
          << e.what();
    }
  }
  std::remove(path.c_str());
  std::remove(name);
}

}  // namespace
