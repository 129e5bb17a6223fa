#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pdt/core/depth_image.h"

namespace {

TEST(DepthTraits, MillimetresRoundTrip) {
  EXPECT_FLOAT_EQ(pdt::DepthTraits<uint16_t>::toMeters(1234), 1.234f);
  EXPECT_EQ(pdt::DepthTraits<uint16_t>::fromMeters(1.234f), 1234);
  EXPECT_FALSE(pdt::DepthTraits<uint16_t>::valid(0));
  EXPECT_TRUE(pdt::DepthTraits<uint16_t>::valid(1));
}

TEST(DepthTraits, FloatInvalidValues) {
  EXPECT_FALSE(pdt::DepthTraits<float>::valid(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(pdt::DepthTraits<float>::valid(std::numeric_limits<float>::infinity()));
  EXPECT_FALSE(pdt::DepthTraits<float>::valid(0.0f));
  EXPECT_FALSE(pdt::DepthTraits<float>::valid(-1.0f));
  EXPECT_TRUE(pdt::DepthTraits<float>::valid(2.5f));
}

TEST(DepthEncoding, FromString) {
  EXPECT_EQ(pdt::depthEncodingFromString("16UC1"), pdt::DepthEncoding::kMillimeters16);
  EXPECT_EQ(pdt::depthEncodingFromString("mono16"), pdt::DepthEncoding::kMillimeters16);
  EXPECT_EQ(pdt::depthEncodingFromString("32FC1"), pdt::DepthEncoding::kMeters32);
  EXPECT_FALSE(pdt::depthEncodingFromString("bgr8").has_value());
  EXPECT_FALSE(pdt::depthEncodingFromString("64FC1").has_value());
}

TEST(ToMetricDepth, MillimetresMaskZeroAndRange) {
  cv::Mat raw = (cv::Mat_<uint16_t>(1, 5) << 0, 400, 500, 2500, 8001);
  cv::Mat out;
  const pdt::DepthStats stats =
      pdt::toMetricDepth(raw, pdt::DepthEncoding::kMillimeters16, pdt::DepthRange{}, out);
  ASSERT_EQ(out.type(), CV_32FC1);
  EXPECT_TRUE(std::isnan(out.at<float>(0, 0)));  // no reading
  EXPECT_TRUE(std::isnan(out.at<float>(0, 1)));  // nearer than 0.5 m
  EXPECT_FLOAT_EQ(out.at<float>(0, 2), 0.5f);
  EXPECT_FLOAT_EQ(out.at<float>(0, 3), 2.5f);
  EXPECT_TRUE(std::isnan(out.at<float>(0, 4)));  // beyond 8 m
  EXPECT_EQ(stats.valid_pixels, 2);
  EXPECT_EQ(stats.invalid_pixels, 3);
}

TEST(ToMetricDepth, FloatNaNInfNeverPropagate) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  cv::Mat raw = (cv::Mat_<float>(1, 4) << nan, inf, -inf, 3.0f);
  cv::Mat out;
  const pdt::DepthStats stats =
      pdt::toMetricDepth(raw, pdt::DepthEncoding::kMeters32, pdt::DepthRange{}, out);
  EXPECT_TRUE(std::isnan(out.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(out.at<float>(0, 1)));
  EXPECT_TRUE(std::isnan(out.at<float>(0, 2)));
  EXPECT_FLOAT_EQ(out.at<float>(0, 3), 3.0f);
  EXPECT_EQ(stats.valid_pixels, 1);
}

TEST(ToMetricDepth, TypeMismatchThrows) {
  cv::Mat raw(2, 2, CV_8UC1, cv::Scalar(1));
  cv::Mat out;
  EXPECT_THROW(pdt::toMetricDepth(raw, pdt::DepthEncoding::kMillimeters16, {}, out),
               std::invalid_argument);
}

TEST(ToMetricDepth, ReusesOutputBuffer) {
  cv::Mat raw(480, 640, CV_16UC1, cv::Scalar(1500));
  cv::Mat out;
  pdt::toMetricDepth(raw, pdt::DepthEncoding::kMillimeters16, {}, out);
  const uchar* data = out.data;
  pdt::toMetricDepth(raw, pdt::DepthEncoding::kMillimeters16, {}, out);
  EXPECT_EQ(out.data, data);
}

}  // namespace
