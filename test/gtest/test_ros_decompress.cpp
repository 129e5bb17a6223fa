// pdt's own decoding of image_transport's compressed and compressedDepth formats (Debian 12
// packages neither plugin): what the plugins write decodes back, and broken payloads are
// clear errors.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "pdt/ros/decompress.h"

namespace {

sensor_msgs::CompressedImage compressed(const std::string& format, const std::vector<uchar>& data) {
  sensor_msgs::CompressedImage m;
  m.header.frame_id = "cam";
  m.header.stamp.fromSec(12.5);
  m.format = format;
  m.data = data;
  return m;
}

std::vector<uchar> withDepthHeader(const std::vector<uchar>& png, float a, float b) {
  std::vector<uchar> data(12 + png.size());
  const int32_t format = 0;
  std::memcpy(data.data(), &format, 4);
  std::memcpy(data.data() + 4, &a, 4);
  std::memcpy(data.data() + 8, &b, 4);
  std::memcpy(data.data() + 12, png.data(), png.size());
  return data;
}

// As compressed_depth_image_transport writes it: 12-byte header, then a 16-bit PNG.
sensor_msgs::CompressedImage compressedDepth(const std::string& encoding, const cv::Mat& d16,
                                             float a = 0.0f, float b = 0.0f) {
  std::vector<uchar> png;
  cv::imencode(".png", d16, png);
  return compressed(encoding + "; compressedDepth png", withDepthHeader(png, a, b));
}

TEST(Decompress, ColourPngIsExactAndKeepsTheHeader) {
  cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar(10, 120, 230));
  bgr(cv::Rect(5, 5, 10, 10)).setTo(cv::Scalar(200, 0, 50));
  std::vector<uchar> png;
  cv::imencode(".png", bgr, png);
  const auto msg = compressed("bgr8; png compressed bgr8", png);
  EXPECT_FALSE(pdt::isCompressedDepth(msg));
  const sensor_msgs::ImagePtr out = pdt::decompress(msg);
  EXPECT_EQ(out->encoding, "bgr8");
  EXPECT_EQ(out->header.frame_id, "cam");
  EXPECT_DOUBLE_EQ(out->header.stamp.toSec(), 12.5);
  ASSERT_EQ(out->width, 64u);
  ASSERT_EQ(out->height, 48u);
  const cv::Mat back(48, 64, CV_8UC3, out->data.data(), out->step);
  EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0.0);
}

TEST(Decompress, Depth16IsExact) {
  cv::Mat d(30, 40, CV_16UC1, cv::Scalar(2500));
  d.at<uint16_t>(3, 4) = 0;
  const auto msg = compressedDepth("16UC1", d);
  EXPECT_TRUE(pdt::isCompressedDepth(msg));
  const sensor_msgs::ImagePtr out = pdt::decompress(msg);
  EXPECT_EQ(out->encoding, "16UC1");
  const cv::Mat back(30, 40, CV_16UC1, out->data.data(), out->step);
  EXPECT_EQ(cv::norm(back, d, cv::NORM_INF), 0.0);
}

// 32FC1 is stored as inverse depth: inv = A / depth + B with A = q (q + 1), B = 1 - A / max
// (the plugin's defaults q = 100, max = 10 m); 0 means no depth.
TEST(Decompress, Depth32FromInverseDepth) {
  const float a = 100.0f * 101.0f, b = 1.0f - a / 10.0f;
  cv::Mat inv(10, 10, CV_16UC1, cv::Scalar(static_cast<uint16_t>(std::lround(a / 2.0f + b))));
  inv.at<uint16_t>(0, 0) = 0;
  const sensor_msgs::ImagePtr out = pdt::decompressDepth(compressedDepth("32FC1", inv, a, b));
  EXPECT_EQ(out->encoding, "32FC1");
  const cv::Mat m(10, 10, CV_32FC1, out->data.data(), out->step);
  EXPECT_NEAR(m.at<float>(5, 5), 2.0f, 1e-3f);
  EXPECT_TRUE(std::isnan(m.at<float>(0, 0)));
}

TEST(Decompress, BrokenPayloadsAreClearErrors) {
  EXPECT_THROW(pdt::decompress(compressed("bgr8; jpeg compressed bgr8", {})),
               std::invalid_argument);
  EXPECT_THROW(pdt::decompress(compressed("bgr8; jpeg compressed bgr8", {1, 2, 3, 4})),
               std::invalid_argument);
  EXPECT_THROW(pdt::decompress(compressed("16UC1; compressedDepth png", {0, 0, 0})),
               std::invalid_argument);
  std::vector<uchar> not_png(40, 7);
  EXPECT_THROW(pdt::decompress(compressed("16UC1; compressedDepth png", not_png)),
               std::invalid_argument);
  EXPECT_THROW(pdt::decompressDepth(compressedDepth("rgb8", cv::Mat(4, 4, CV_16UC1))),
               std::invalid_argument);
  cv::Mat grey(4, 4, CV_8UC1, cv::Scalar(9));  // an 8-bit PNG is no depth
  std::vector<uchar> png;
  cv::imencode(".png", grey, png);
  EXPECT_THROW(pdt::decompress(compressed("16UC1; compressedDepth png",
                                          withDepthHeader(png, 0.0f, 0.0f))),
               std::invalid_argument);
}

}  // namespace
