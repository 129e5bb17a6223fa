// Image conversions of src/nodelets/ros_conversions.h that the nodelets and the offline
// runner share: every supported colour encoding to BGR, depth views, and clear errors on
// anything else or on malformed messages.
#include <gtest/gtest.h>
#include <sensor_msgs/image_encodings.h>

#include <boost/make_shared.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pdt/ros/ros_conversions.h"

namespace {

namespace enc = sensor_msgs::image_encodings;

sensor_msgs::ImagePtr makeImage(const std::string& encoding, uint32_t w, uint32_t h,
                                uint32_t bytes_per_pixel,
                                const std::function<void(uint32_t x, uint32_t y, uint8_t* px)>&
                                    fill = nullptr) {
  auto m = boost::make_shared<sensor_msgs::Image>();
  m->header.frame_id = "cam";
  m->encoding = encoding;
  m->width = w;
  m->height = h;
  m->step = w * bytes_per_pixel;
  m->data.assign(static_cast<std::size_t>(m->step) * h, 0);
  if (fill) {
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x) fill(x, y, &m->data[y * m->step + x * bytes_per_pixel]);
  }
  return m;
}

void expectBgr(const cv::Mat& m, int b, int g, int r, int tol = 0) {
  ASSERT_EQ(m.type(), CV_8UC3);
  for (int y = 2; y < m.rows - 2; ++y) {
    for (int x = 2; x < m.cols - 2; ++x) {
      const cv::Vec3b p = m.at<cv::Vec3b>(y, x);
      ASSERT_NEAR(p[0], b, tol) << "at " << x << "," << y;
      ASSERT_NEAR(p[1], g, tol) << "at " << x << "," << y;
      ASSERT_NEAR(p[2], r, tol) << "at " << x << "," << y;
    }
  }
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ToBgr8, Bgr8IsSharedUnchanged) {
  const auto m = makeImage(enc::BGR8, 8, 6, 3, [](uint32_t x, uint32_t, uint8_t* p) {
    p[0] = 10;
    p[1] = 20;
    p[2] = static_cast<uint8_t>(30 + x);
  });
  const auto cv = pdt::toBgr8(m);
  EXPECT_EQ(cv->image.data, m->data.data());  // no copy
  EXPECT_EQ(cv->image.at<cv::Vec3b>(1, 5), cv::Vec3b(10, 20, 35));
  EXPECT_EQ(cv->header.frame_id, "cam");
}

TEST(ToBgr8, Rgb8IsSwapped) {
  const auto m = makeImage(enc::RGB8, 8, 6, 3, [](uint32_t, uint32_t, uint8_t* p) {
    p[0] = 200;  // r
    p[1] = 100;  // g
    p[2] = 50;   // b
  });
  expectBgr(pdt::toBgr8(m)->image, 50, 100, 200);
}

TEST(ToBgr8, Mono8IsGrey) {
  const auto m = makeImage(enc::MONO8, 8, 6, 1, [](uint32_t, uint32_t, uint8_t* p) { *p = 77; });
  expectBgr(pdt::toBgr8(m)->image, 77, 77, 77);
}

// A uniform colour (r 200, g 100, b 50) seen through each Bayer pattern; the 2x2 cell's
// letters name the colours at (0,0) (1,0) (0,1) (1,1).
class BayerTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BayerTest, UniformColourIsRecovered) {
  const std::string encoding = GetParam();
  const std::string cell = encoding.substr(6, 4);  // bayer_rggb8 -> rggb
  const auto m = makeImage(encoding, 16, 12, 1, [&](uint32_t x, uint32_t y, uint8_t* p) {
    const char c = cell[(y % 2) * 2 + (x % 2)];
    *p = c == 'r' ? 200 : c == 'g' ? 100 : 50;
  });
  expectBgr(pdt::toBgr8(m)->image, 50, 100, 200, 2);
}

INSTANTIATE_TEST_SUITE_P(AllPatterns, BayerTest,
                         ::testing::Values(enc::BAYER_RGGB8, enc::BAYER_BGGR8, enc::BAYER_GBRG8,
                                           enc::BAYER_GRBG8));

TEST(ToBgr8, RowPaddingIsHonoured) {
  auto m = makeImage(enc::RGB8, 5, 4, 3);
  m->step = 16;  // 15 bytes of pixels + 1 padding byte per row
  m->data.assign(16 * 4, 0);
  for (uint32_t y = 0; y < 4; ++y) {
    for (uint32_t x = 0; x < 5; ++x) {
      m->data[y * 16 + x * 3] = 9;  // r
    }
    m->data[y * 16 + 15] = 255;  // padding, must not leak
  }
  const cv::Mat bgr = pdt::toBgr8(m)->image;
  ASSERT_EQ(bgr.cols, 5);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) EXPECT_EQ(bgr.at<cv::Vec3b>(y, x), cv::Vec3b(0, 0, 9));
}

TEST(ToBgr8, UnsupportedEncodingsAreClearErrors) {
  for (const std::string& e :
       std::vector<std::string>{enc::TYPE_8UC4, enc::RGBA8, enc::BGR16, enc::TYPE_16UC1,
                                enc::TYPE_32FC1, enc::BAYER_RGGB16, "yuv422", "nonsense"}) {
    const auto m = makeImage(e, 4, 4, 4);
    const std::string err = errorOf([&] { pdt::toBgr8(m); });
    EXPECT_NE(err.find(std::string("'") + e + "' not supported"), std::string::npos)
        << e << ": " << err;
  }
  EXPECT_FALSE(pdt::isSupportedColourEncoding(enc::TYPE_8UC4));
  EXPECT_TRUE(pdt::isSupportedColourEncoding(enc::BAYER_GRBG8));
}

TEST(ToBgr8, MalformedMessagesAreClearErrors) {
  auto small_step = makeImage(enc::BGR8, 8, 6, 3);
  small_step->step = 20;  // < 24
  small_step->data.resize(20 * 6);
  EXPECT_NE(errorOf([&] { pdt::toBgr8(small_step); }).find("step < width"), std::string::npos);

  auto short_data = makeImage(enc::RGB8, 8, 6, 3);
  short_data->data.resize(100);
  EXPECT_NE(errorOf([&] { pdt::toBgr8(short_data); }).find("step * height != data size"),
            std::string::npos);

  auto empty = makeImage(enc::MONO8, 0, 6, 1);
  EXPECT_NE(errorOf([&] { pdt::toBgr8(empty); }).find("empty"), std::string::npos);
}

TEST(DepthView, MillimetresAndMetres) {
  const auto mm = makeImage(enc::TYPE_16UC1, 6, 4, 2, [](uint32_t, uint32_t, uint8_t* p) {
    const uint16_t v = 1500;
    std::memcpy(p, &v, 2);
  });
  const pdt::DepthView a = pdt::depthView(mm);
  EXPECT_EQ(a.encoding, pdt::DepthEncoding::kMillimeters16);
  EXPECT_EQ(a.image->image.type(), CV_16UC1);
  EXPECT_EQ(a.image->image.at<uint16_t>(2, 3), 1500);
  cv::Mat metric;
  pdt::toMetricDepth(a.image->image, a.encoding, pdt::DepthRange{}, metric);
  EXPECT_FLOAT_EQ(metric.at<float>(2, 3), 1.5f);

  const auto m = makeImage(enc::TYPE_32FC1, 6, 4, 4, [](uint32_t, uint32_t, uint8_t* p) {
    const float v = 2.25f;
    std::memcpy(p, &v, 4);
  });
  const pdt::DepthView b = pdt::depthView(m);
  EXPECT_EQ(b.encoding, pdt::DepthEncoding::kMeters32);
  EXPECT_FLOAT_EQ(b.image->image.at<float>(1, 1), 2.25f);

  const auto mono16 = makeImage(enc::MONO16, 6, 4, 2);
  EXPECT_EQ(pdt::depthView(mono16).encoding, pdt::DepthEncoding::kMillimeters16);
}

TEST(DepthView, OtherEncodingsAndMalformedAreClearErrors) {
  for (const std::string& e :
       std::vector<std::string>{enc::BGR8, enc::TYPE_8UC4, enc::TYPE_32FC3, enc::TYPE_64FC1}) {
    const auto m = makeImage(e, 4, 4, 4);
    const std::string err = errorOf([&] { pdt::depthView(m); });
    EXPECT_NE(err.find(std::string("depth image encoding '") + e + "' not supported"),
              std::string::npos)
        << err;
  }
  auto truncated = makeImage(enc::TYPE_16UC1, 640, 480, 2);
  truncated->data.resize(100);
  EXPECT_NE(errorOf([&] { pdt::depthView(truncated); }).find("step * height != data size"),
            std::string::npos);
  auto big_endian = makeImage(enc::TYPE_16UC1, 4, 4, 2);
  big_endian->is_bigendian = 1;
  EXPECT_NE(errorOf([&] { pdt::depthView(big_endian); }).find("byte order"), std::string::npos);
}

TEST(MetricDepth, DepthMetricOutputIsUsedAsItIsOtherInputIsConverted) {
  // 0 (a driver's "no reading") at (0, 0), 2.25 m elsewhere.
  const auto m = makeImage(enc::TYPE_32FC1, 6, 4, 4, [](uint32_t x, uint32_t y, uint8_t* p) {
    const float v = x == 0 && y == 0 ? 0.0f : 2.25f;
    std::memcpy(p, &v, 4);
  });
  const pdt::DepthView view = pdt::depthView(m);
  cv::Mat buffer;
  const cv::Mat shared = pdt::metricDepth(view, pdt::DepthRange{}, true, buffer);
  EXPECT_EQ(static_cast<const void*>(shared.data), static_cast<const void*>(m->data.data()));
  EXPECT_TRUE(buffer.empty());

  // Not declared as DepthMetric's output: the range check runs, 0 becomes NaN, in a copy.
  const cv::Mat converted = pdt::metricDepth(view, pdt::DepthRange{}, false, buffer);
  EXPECT_EQ(converted.data, buffer.data);
  EXPECT_NE(static_cast<const void*>(converted.data), static_cast<const void*>(m->data.data()));
  EXPECT_TRUE(std::isnan(converted.at<float>(0, 0)));
  EXPECT_FLOAT_EQ(converted.at<float>(3, 5), 2.25f);
  EXPECT_FLOAT_EQ(m->data[0], 0);  // the message is not touched

  // Millimetres are never metric, whatever the flag says.
  const auto mm = makeImage(enc::TYPE_16UC1, 6, 4, 2, [](uint32_t, uint32_t, uint8_t* p) {
    const uint16_t v = 1500;
    std::memcpy(p, &v, 2);
  });
  cv::Mat mm_buffer;
  const cv::Mat from_mm = pdt::metricDepth(pdt::depthView(mm), pdt::DepthRange{}, true, mm_buffer);
  ASSERT_EQ(from_mm.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(from_mm.at<float>(2, 3), 1.5f);
}

}  // namespace
