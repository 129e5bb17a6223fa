#include "pdt/core/box_average.h"

#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <vector>

namespace pdt {

namespace {

// One output row from the column sums of its n source rows (`acc`, 3 channels).
template <int N>
void blockMeans(const uint16_t* acc, int out_cols, int n, float scale, uchar* d) {
  const int step = (N > 0 ? N : n) * 3;
  for (int x = 0; x < out_cols; ++x) {
    const uint16_t* a = acc + x * step;
    int s0 = 0, s1 = 0, s2 = 0;
    for (int k = 0; k < step; k += 3) {
      s0 += a[k];
      s1 += a[k + 1];
      s2 += a[k + 2];
    }
    // float multiply and cvRound, as OpenCV's resizeAreaFast: the same bytes out
    d[3 * x] = cv::saturate_cast<uchar>(static_cast<float>(s0) * scale);
    d[3 * x + 1] = cv::saturate_cast<uchar>(static_cast<float>(s1) * scale);
    d[3 * x + 2] = cv::saturate_cast<uchar>(static_cast<float>(s2) * scale);
  }
}

void blockMeansAny(const uint16_t* acc, int out_cols, int n, float scale, uchar* d) {
  switch (n) {
    case 3: return blockMeans<3>(acc, out_cols, n, scale, d);
    case 4: return blockMeans<4>(acc, out_cols, n, scale, d);
    case 5: return blockMeans<5>(acc, out_cols, n, scale, d);
    case 6: return blockMeans<6>(acc, out_cols, n, scale, d);
    default: return blockMeans<0>(acc, out_cols, n, scale, d);
  }
}

}  // namespace

void boxAverage(const cv::Mat& src, int n, cv::Mat& dst) {
  const int out_cols = n > 0 ? src.cols / n : 0, out_rows = n > 0 ? src.rows / n : 0;
  // 16 rows of 255 still fit the uint16 column sums.
  if (src.type() != CV_8UC3 || n < 3 || n > 16 || out_cols == 0 || out_rows == 0) {
    if (n < 1 || out_cols == 0 || out_rows == 0) {
      dst.release();
      return;
    }
    cv::resize(src(cv::Rect(0, 0, out_cols * n, out_rows * n)), dst,
               cv::Size(out_cols, out_rows), 0, 0, cv::INTER_AREA);
    return;
  }
  dst.create(out_rows, out_cols, CV_8UC3);
  const int width = out_cols * n * 3;
  std::vector<uint16_t> acc(static_cast<size_t>(width));
  const float scale = 1.0f / static_cast<float>(n * n);
  for (int y = 0; y < out_rows; ++y) {
    const uchar* s = src.ptr<uchar>(y * n);
    for (int i = 0; i < width; ++i) acc[i] = s[i];
    for (int k = 1; k < n; ++k) {
      s = src.ptr<uchar>(y * n + k);
      for (int i = 0; i < width; ++i) acc[i] = static_cast<uint16_t>(acc[i] + s[i]);
    }
    blockMeansAny(acc.data(), out_cols, n, scale, dst.ptr<uchar>(y));
  }
}

}  // namespace pdt
