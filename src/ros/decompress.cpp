#include "pdt/ros/decompress.h"

#include <boost/make_shared.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace pdt {

namespace {

namespace enc = sensor_msgs::image_encodings;

// compressed_depth_image_transport's ConfigHeader: int32 format, float depthParam[2].
constexpr size_t kDepthHeaderBytes = 12;

sensor_msgs::ImagePtr toImage(const std_msgs::Header& header, const cv::Mat& m,
                              const std::string& encoding) {
  auto out = boost::make_shared<sensor_msgs::Image>();
  out->header = header;
  out->encoding = encoding;
  out->height = static_cast<uint32_t>(m.rows);
  out->width = static_cast<uint32_t>(m.cols);
  out->is_bigendian = 0;
  out->step = static_cast<uint32_t>(m.cols * m.elemSize());
  out->data.resize(static_cast<size_t>(out->step) * out->height);
  cv::Mat view(m.rows, m.cols, m.type(), out->data.data(), out->step);
  m.copyTo(view);
  return out;
}

std::string encodingOf(const std::string& format) {
  const size_t semi = format.find(';');
  return semi == std::string::npos ? "" : format.substr(0, semi);
}

}  // namespace

bool isCompressedDepth(const sensor_msgs::CompressedImage& msg) {
  return msg.format.find("compressedDepth") != std::string::npos;
}

sensor_msgs::ImagePtr decompressColour(const sensor_msgs::CompressedImage& msg) {
  if (msg.data.empty()) throw std::invalid_argument("empty compressed colour image");
  const cv::Mat raw(1, static_cast<int>(msg.data.size()), CV_8UC1,
                    const_cast<uint8_t*>(msg.data.data()));
  const cv::Mat bgr = cv::imdecode(raw, cv::IMREAD_COLOR);
  if (bgr.empty()) {
    throw std::invalid_argument("compressed colour image (format '" + msg.format +
                                "') does not decode");
  }
  return toImage(msg.header, bgr, enc::BGR8);
}

sensor_msgs::ImagePtr decompressDepth(const sensor_msgs::CompressedImage& msg) {
  const std::string encoding = encodingOf(msg.format);
  if (encoding != enc::TYPE_16UC1 && encoding != enc::TYPE_32FC1 && encoding != enc::MONO16) {
    throw std::invalid_argument("compressedDepth of encoding '" + encoding +
                                "': only 16UC1 / mono16 and 32FC1 are depth");
  }
  if (msg.data.size() <= kDepthHeaderBytes) {
    throw std::invalid_argument("compressedDepth payload of " + std::to_string(msg.data.size()) +
                                " bytes: shorter than its 12-byte header");
  }
  float quant[2];
  std::memcpy(quant, msg.data.data() + 4, sizeof(quant));
  const cv::Mat png(1, static_cast<int>(msg.data.size() - kDepthHeaderBytes), CV_8UC1,
                    const_cast<uint8_t*>(msg.data.data() + kDepthHeaderBytes));
  const cv::Mat d16 = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  if (d16.empty() || d16.type() != CV_16UC1) {
    throw std::invalid_argument("compressedDepth payload is not a 16-bit single-channel PNG");
  }
  if (encoding != enc::TYPE_32FC1) return toImage(msg.header, d16, encoding);
  if (!std::isfinite(quant[0]) || !std::isfinite(quant[1])) {
    throw std::invalid_argument("compressedDepth 32FC1 with non-finite quantisation");
  }
  cv::Mat metres(d16.size(), CV_32FC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < d16.rows; ++r) {
    const uint16_t* in = d16.ptr<uint16_t>(r);
    float* out = metres.ptr<float>(r);
    for (int c = 0; c < d16.cols; ++c) {
      out[c] = in[c] != 0 ? quant[0] / (static_cast<float>(in[c]) - quant[1]) : nan;
    }
  }
  return toImage(msg.header, metres, enc::TYPE_32FC1);
}

sensor_msgs::ImagePtr decompress(const sensor_msgs::CompressedImage& msg) {
  return isCompressedDepth(msg) ? decompressDepth(msg) : decompressColour(msg);
}

}  // namespace pdt
