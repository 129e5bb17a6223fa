// The offline runner's bag input helpers (src/tools/bag_input.h), as pure functions: the
// depth/RGB stamp offset estimate, the pairing around it and the topic choice by type.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../../src/tools/bag_input.h"

namespace {

using pdt::BagTopicInfo;

constexpr double kTol = 0.02;
constexpr double kMaxOffset = 2.0;

// Irregular snapshot times (1.2-3 s apart), as a robot grabbing frames now and then.
std::vector<double> snapshots(std::size_t n, std::mt19937& rng, double t0 = 1556880098.0) {
  std::uniform_real_distribution<double> gap(1.2, 3.0);
  std::vector<double> t{t0};
  while (t.size() < n) t.push_back(t.back() + gap(rng));
  return t;
}

std::vector<double> shifted(const std::vector<double>& t, double offset, double jitter_sd,
                            std::mt19937& rng) {
  std::normal_distribution<double> jitter(0.0, jitter_sd);
  std::vector<double> out;
  for (double s : t) out.push_back(s + offset + (jitter_sd > 0 ? jitter(rng) : 0.0));
  return out;
}

std::vector<double> periodic(std::size_t n, double period, double t0 = 1000.0) {
  std::vector<double> t;
  for (std::size_t i = 0; i < n; ++i) t.push_back(t0 + period * static_cast<double>(i));
  return t;
}

TEST(StampOffset, ConstantHalfSecondWithJitter) {
  std::mt19937 rng(1);
  const auto depth = snapshots(200, rng);
  const auto rgb = shifted(depth, 0.5, 0.003, rng);
  const pdt::StampOffset o = pdt::estimateStampOffset(depth, rgb, kTol, kMaxOffset);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.offset, 0.5, 0.002);
  EXPECT_EQ(o.support, depth.size());
  EXPECT_EQ(o.depth_frames, depth.size());
  EXPECT_LT(o.runner_up_support, depth.size() / 4);  // nothing else lines up
  const pdt::StampPairing p = pdt::pairStamps(depth, rgb, o.offset, kTol);
  ASSERT_EQ(p.pairs.size(), depth.size());
  for (std::size_t k = 0; k < p.pairs.size(); ++k) {
    EXPECT_EQ(p.pairs[k].first, k);
    EXPECT_EQ(p.pairs[k].second, k);
  }
  // Without the offset nothing pairs: what the runner did before.
  EXPECT_TRUE(pdt::pairStamps(depth, rgb, 0.0, kTol).pairs.empty());
}

TEST(StampOffset, NegativeOffsetAndUnsortedInput) {
  std::mt19937 rng(2);
  auto depth = snapshots(50, rng);
  auto rgb = shifted(depth, -0.35, 0.002, rng);
  std::shuffle(rgb.begin(), rgb.end(), rng);
  const pdt::StampOffset o = pdt::estimateStampOffset(depth, rgb, kTol, kMaxOffset);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.offset, -0.35, 0.002);
  const pdt::StampPairing p = pdt::pairStamps(depth, rgb, o.offset, kTol);
  ASSERT_EQ(p.pairs.size(), depth.size());
  for (const auto& [i, j] : p.pairs) EXPECT_NEAR(rgb[j] - depth[i], -0.35, 0.012);
}

TEST(StampOffset, MissingFramesOnBothSides) {
  std::mt19937 rng(3);
  const auto all = snapshots(300, rng);
  const auto rgb_all = shifted(all, 0.5, 0.003, rng);
  std::vector<double> depth, rgb;
  std::size_t both = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const bool has_depth = i % 7 != 3, has_rgb = i % 4 != 1;  // ~14% and 25% dropped
    if (has_depth) depth.push_back(all[i]);
    if (has_rgb) rgb.push_back(rgb_all[i]);
    both += has_depth && has_rgb;
  }
  const pdt::StampOffset o = pdt::estimateStampOffset(depth, rgb, kTol, kMaxOffset);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.offset, 0.5, 0.002);
  const pdt::StampPairing p = pdt::pairStamps(depth, rgb, o.offset, kTol);
  EXPECT_EQ(p.pairs.size(), both);
  EXPECT_EQ(p.unpaired_depth, depth.size() - both);
  EXPECT_EQ(p.unpaired_rgb, rgb.size() - both);
}

TEST(StampOffset, NoOverlapIsInvalid) {
  const auto depth = periodic(100, 1.0 / 30, 1000.0);
  const auto rgb = periodic(100, 1.0 / 30, 1100.0);  // 100 s later
  const pdt::StampOffset o = pdt::estimateStampOffset(depth, rgb, kTol, kMaxOffset);
  EXPECT_FALSE(o.valid);
  EXPECT_EQ(o.support, 0u);
  EXPECT_TRUE(pdt::pairStamps(depth, rgb, 0.0, kTol).pairs.empty());
  EXPECT_FALSE(pdt::estimateStampOffset({}, rgb, kTol, kMaxOffset).valid);
  EXPECT_FALSE(pdt::estimateStampOffset(depth, {}, kTol, kMaxOffset).valid);
}

TEST(StampOffset, MedianNearestDifferenceMeasuresWhatDoesNotPair) {
  const auto depth = periodic(10, 1.0, 1000.0);
  const auto rgb = periodic(10, 1.0, 1000.4);
  EXPECT_NEAR(pdt::medianNearestDifference(depth, rgb), 0.4, 1e-9);
  EXPECT_NEAR(pdt::medianNearestDifference(rgb, depth), -0.4, 1e-9);
  EXPECT_TRUE(std::isnan(pdt::medianNearestDifference({}, rgb)));
}

TEST(StampOffset, EqualStampsGiveZero) {  // the generated bags
  const auto t = periodic(600, 1.0 / 30);
  const pdt::StampOffset o = pdt::estimateStampOffset(t, t, kTol, kMaxOffset);
  ASSERT_TRUE(o.valid);
  EXPECT_DOUBLE_EQ(o.offset, 0.0);
  EXPECT_EQ(o.support, t.size());
  EXPECT_EQ(pdt::pairStamps(t, t, o.offset, kTol).pairs.size(), t.size());
  // tolerance 0 still pairs equal stamps
  EXPECT_EQ(pdt::pairStamps(t, t, 0.0, 0.0).pairs.size(), t.size());
}

TEST(StampOffset, SingleSnapshotLikeTheTueBags) {
  const std::vector<double> depth{1556880098.3132565}, rgb{1556880098.5224593};
  const pdt::StampOffset o = pdt::estimateStampOffset(depth, rgb, kTol, kMaxOffset);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.offset, 0.2092028, 1e-6);
  EXPECT_EQ(o.support, 1u);
  EXPECT_TRUE(std::isnan(o.runner_up));
  EXPECT_EQ(pdt::pairStamps(depth, rgb, o.offset, kTol).pairs.size(), 1u);
}

TEST(StampOffset, OneHertzStreamsOffsetBelowHalfPeriod) {
  std::mt19937 rng(4);
  const auto depth = periodic(60, 1.0);
  const auto rgb = shifted(depth, 0.3, 0.002, rng);
  const pdt::StampOffset o = pdt::estimateStampOffset(depth, rgb, kTol, kMaxOffset);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.offset, 0.3, 0.002);  // not -0.7 (the previous rgb): more pairs, smaller |offset|
  EXPECT_EQ(o.support, depth.size());
  EXPECT_NEAR(o.runner_up, -0.7, 0.002);
}

TEST(StampOffset, SameRateDenseStreamsAreFoundByTheirEdgesAndFlagged) {
  // 30 Hz both, rgb stamped 510 ms late, both recorded over the same capture span: every
  // offset 10 ms + k/30 s pairs all but |k| frames, so the true one wins by the streams'
  // edges only, and the runner-up 33 ms away pairs nearly as many (the runner warns).
  std::mt19937 rng(5);
  const auto depth = periodic(300, 1.0 / 30);
  const auto rgb = shifted(depth, 0.51, 0.001, rng);
  const pdt::StampOffset o = pdt::estimateStampOffset(depth, rgb, kTol, kMaxOffset);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.offset, 0.51, 0.002);
  EXPECT_EQ(o.support, depth.size());
  EXPECT_GE(o.runner_up_support * 10, o.support * 9);
}

TEST(StampOffset, SameRateDenseStreamsWithoutEdgesTakeTheSmallestOffset) {
  // The rgb stream runs 2 s longer on both sides: the stamps only know the offset modulo
  // the frame period, and the smallest |offset| (10 ms) is taken.
  const double period = 1.0 / 30;
  const auto depth = periodic(300, period, 1000.0);
  const auto rgb = periodic(420, period, 1000.0 - 60 * period + 0.51);
  const pdt::StampOffset o = pdt::estimateStampOffset(depth, rgb, kTol, kMaxOffset);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.offset, 0.51 - 15 * period, 1e-6);
  EXPECT_EQ(o.support, depth.size());
  EXPECT_EQ(o.runner_up_support, depth.size());
}

TEST(StampOffset, SubsamplesLongStreams) {
  std::mt19937 rng(6);
  const auto depth = snapshots(5000, rng);
  const auto rgb = shifted(depth, 0.25, 0.002, rng);
  const pdt::StampOffset o = pdt::estimateStampOffset(depth, rgb, kTol, kMaxOffset, 500);
  ASSERT_TRUE(o.valid);
  EXPECT_EQ(o.depth_frames, 500u);
  EXPECT_NEAR(o.offset, 0.25, 0.002);
}

TEST(PairStamps, OneToOneClosestFirstInDepthOrder) {
  // Two depth frames want rgb 10.005: the closer (10.000) gets it; the other takes 10.030.
  const std::vector<double> depth{10.020, 10.000, 12.0};
  const std::vector<double> rgb{10.030, 10.005, 20.0};
  const pdt::StampPairing p = pdt::pairStamps(depth, rgb, 0.0, kTol);
  ASSERT_EQ(p.pairs.size(), 2u);
  EXPECT_EQ(p.pairs[0], std::make_pair(std::size_t{1}, std::size_t{1}));  // 10.000 <-> 10.005
  EXPECT_EQ(p.pairs[1], std::make_pair(std::size_t{0}, std::size_t{0}));  // 10.020 <-> 10.030
  EXPECT_EQ(p.unpaired_depth, 1u);
  EXPECT_EQ(p.unpaired_rgb, 1u);
}

// ---- selectTopics ------------------------------------------------------------------------

BagTopicInfo image(const std::string& name, const std::string& enc, const std::string& frame,
                   uint32_t w = 640, uint32_t h = 480, std::size_t n = 10) {
  return {name, "sensor_msgs/Image", n, enc, frame, w, h};
}
BagTopicInfo info(const std::string& name, const std::string& frame, uint32_t w = 640,
                  uint32_t h = 480) {
  return {name, "sensor_msgs/CameraInfo", 10, "", frame, w, h};
}
BagTopicInfo other(const std::string& name, const std::string& type) {
  return {name, type, 10, "", "", 0, 0};
}

TEST(SelectTopics, TueHsrBagByTypeWithoutArguments) {
  const std::vector<BagTopicInfo> bag{
      image("/hero/head_rgbd_sensor/depth_registered/image", "32FC1",
            "head_rgbd_sensor_rgb_frame", 640, 480, 1),
      info("/hero/head_rgbd_sensor/rgb/camera_info", "head_rgbd_sensor_rgb_frame"),
      image("/hero/head_rgbd_sensor/rgb/image_raw", "rgb8", "head_rgbd_sensor_rgb_frame", 640,
            480, 1)};
  const pdt::TopicSelection s = pdt::selectTopics(bag, pdt::BagTopics{}, pdt::TopicGiven{});
  EXPECT_TRUE(s.errors.empty());
  EXPECT_EQ(s.depth.name, "/hero/head_rgbd_sensor/depth_registered/image");
  EXPECT_NE(s.depth.how.find("32FC1"), std::string::npos) << s.depth.how;
  EXPECT_EQ(s.rgb.name, "/hero/head_rgbd_sensor/rgb/image_raw");
  EXPECT_NE(s.rgb.how.find("rgb8"), std::string::npos) << s.rgb.how;
  EXPECT_EQ(s.camera_info.name, "/hero/head_rgbd_sensor/rgb/camera_info");
  EXPECT_NE(s.camera_info.how.find("rgb topic's"), std::string::npos) << s.camera_info.how;
  EXPECT_TRUE(s.odom.name.empty());
  EXPECT_NE(s.odom.how.find("nav_msgs/Odometry"), std::string::npos) << s.odom.how;
}

TEST(SelectTopics, IsrNamesAreUsedAsConfigured) {
  const pdt::BagTopics isr;
  const std::vector<BagTopicInfo> bag{
      image(isr.rgb, "bgr8", "camera_rgb_optical_frame"),
      image(isr.depth, "16UC1", "camera_rgb_optical_frame"),
      image("/other/depth", "16UC1", "x"),  // would win by name if types decided
      info(isr.camera_info, "camera_rgb_optical_frame"), other(isr.odom, "nav_msgs/Odometry"),
      other("/tf_static", "tf2_msgs/TFMessage")};
  const pdt::TopicSelection s = pdt::selectTopics(bag, isr, pdt::TopicGiven{});
  EXPECT_EQ(s.rgb.name, isr.rgb);
  EXPECT_EQ(s.depth.name, isr.depth);
  EXPECT_EQ(s.camera_info.name, isr.camera_info);
  EXPECT_EQ(s.odom.name, isr.odom);
  for (const auto* t : {&s.rgb, &s.depth, &s.camera_info, &s.odom}) EXPECT_EQ(t->how, "configured");
}

TEST(SelectTopics, GivenTopicIsNeverReplaced) {
  const std::vector<BagTopicInfo> bag{image("/cam/depth_registered/image_raw", "16UC1", "f"),
                                      image("/cam/rgb/image_raw", "bgr8", "f")};
  pdt::BagTopics want;
  want.depth = "/typo/depth";
  pdt::TopicGiven given;
  given.depth = true;
  const pdt::TopicSelection s = pdt::selectTopics(bag, want, given);
  EXPECT_TRUE(s.depth.name.empty());
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_NE(s.errors[0].find("/typo/depth is not in the bag"), std::string::npos) << s.errors[0];
  EXPECT_EQ(s.rgb.name, "/cam/rgb/image_raw");  // not given: found by type

  pdt::BagTopics want2;
  want2.rgb = "/cam/rgb/compressed";
  pdt::TopicGiven given2;
  given2.rgb = true;
  const pdt::TopicSelection s2 = pdt::selectTopics(
      {other("/cam/rgb/compressed", "sensor_msgs/CompressedImage"),
       image("/cam/rgb/image_raw", "bgr8", "f")},
      want2, given2);
  EXPECT_TRUE(s2.rgb.name.empty());  // not replaced by /cam/rgb/image_raw
  ASSERT_FALSE(s2.errors.empty());
  EXPECT_NE(s2.errors[0].find("sensor_msgs/CompressedImage, not sensor_msgs/Image"),
            std::string::npos)
      << s2.errors[0];
}

TEST(SelectTopics, PrefersRegisteredDepthColourRgbAndDepthsCameraInfo) {
  const std::vector<BagTopicInfo> bag{
      image("/camera/depth/image_raw", "16UC1", "camera_depth_optical_frame"),
      image("/camera/ir/image", "mono16", "camera_depth_optical_frame"),
      image("/camera/depth_registered/image_raw", "16UC1", "camera_rgb_optical_frame"),
      image("/camera/rgb/image_mono", "mono8", "camera_rgb_optical_frame"),
      image("/camera/rgb/image_color", "bgr8", "camera_rgb_optical_frame"),
      image("/camera/rgb/image_small", "bgr8", "camera_rgb_optical_frame", 320, 240),
      image("/camera/rgb/image_rgba", "rgba8", "camera_rgb_optical_frame"),
      info("/camera/depth/camera_info", "camera_depth_optical_frame"),
      info("/camera/rgb/camera_info", "camera_rgb_optical_frame"),
      info("/camera/depth_registered/camera_info", "camera_rgb_optical_frame"),
      other("/base/odom", "nav_msgs/Odometry")};
  const pdt::TopicSelection s = pdt::selectTopics(bag, pdt::BagTopics{}, pdt::TopicGiven{});
  EXPECT_EQ(s.depth.name, "/camera/depth_registered/image_raw");
  EXPECT_NE(s.depth.how.find("also: "), std::string::npos) << s.depth.how;
  EXPECT_EQ(s.rgb.name, "/camera/rgb/image_color");
  EXPECT_EQ(s.camera_info.name, "/camera/depth_registered/camera_info");
  EXPECT_NE(s.camera_info.how.find("depth topic's"), std::string::npos) << s.camera_info.how;
  EXPECT_EQ(s.odom.name, "/base/odom");
}

TEST(SelectTopics, CameraInfoMustMatchTheDepthImage) {
  const std::vector<BagTopicInfo> bag{
      image("/a/depth/image", "32FC1", "a_rgb_frame"), image("/a/rgb/image", "rgb8", "a_rgb_frame"),
      info("/b/other_camera/camera_info", "b_frame"),       // other frame, not a sibling
      info("/a/rgb/camera_info_small", "a_rgb_frame", 320, 240)};  // same frame, half size: ok
  const pdt::TopicSelection s = pdt::selectTopics(bag, pdt::BagTopics{}, pdt::TopicGiven{});
  EXPECT_EQ(s.camera_info.name, "/a/rgb/camera_info_small");

  const std::vector<BagTopicInfo> none{image("/a/depth/image", "32FC1", "a_rgb_frame"),
                                       image("/a/rgb/image", "rgb8", "a_rgb_frame"),
                                       info("/b/camera_info", "b_frame"),
                                       info("/a/rgb/camera_info", "a_rgb_frame", 640, 360)};
  const pdt::TopicSelection s2 = pdt::selectTopics(none, pdt::BagTopics{}, pdt::TopicGiven{});
  EXPECT_TRUE(s2.camera_info.name.empty()) << s2.camera_info.name;
  EXPECT_TRUE(s2.errors.empty());
}

TEST(SelectTopics, NothingUsable) {
  const std::vector<BagTopicInfo> bag{image("/cam/image", "8UC4", "f"),
                                      other("/cam/points", "sensor_msgs/PointCloud2")};
  const pdt::TopicSelection s = pdt::selectTopics(bag, pdt::BagTopics{}, pdt::TopicGiven{});
  EXPECT_TRUE(s.depth.name.empty());
  EXPECT_TRUE(s.rgb.name.empty());
  EXPECT_NE(s.depth.how.find("16UC1"), std::string::npos) << s.depth.how;
  EXPECT_TRUE(s.errors.empty());  // nothing was given: the runner reports what is missing
}

}  // namespace
