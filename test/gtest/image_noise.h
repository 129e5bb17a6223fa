// Camera noise for the reuse tests: zero-mean Gaussian per pixel and channel.
#pragma once

#include <opencv2/core.hpp>

namespace pdt_test {

inline cv::Mat noisy(const cv::Mat& bgr, double sigma, int seed) {
  cv::Mat noise(bgr.size(), CV_16SC3), out;
  cv::setRNGSeed(seed);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(sigma));
  cv::add(bgr, noise, out, cv::noArray(), CV_8UC3);
  return out;
}

}  // namespace pdt_test
