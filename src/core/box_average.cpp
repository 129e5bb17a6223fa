#include "pdt/core/box_average.h"

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <vector>

namespace pdt {

namespace {

// acc[i] = the sum of rows[0..n)[i], for i < width (bytes): the column sums of a block row.
void columnSums(const uchar* const* rows, int n, int width, uint16_t* acc) {
  int i = 0;
#if CV_SIMD128
  for (; i + 16 <= width; i += 16) {
    cv::v_uint16x8 lo, hi, b_lo, b_hi;
    cv::v_expand(cv::v_load(rows[0] + i), lo, hi);
    for (int k = 1; k < n; ++k) {
      cv::v_expand(cv::v_load(rows[k] + i), b_lo, b_hi);
      lo += b_lo;
      hi += b_hi;
    }
    cv::v_store(acc + i, lo);
    cv::v_store(acc + i + 8, hi);
  }
#endif
  for (; i < width; ++i) {
    int s = 0;
    for (int k = 0; k < n; ++k) s += rows[k][i];
    acc[i] = static_cast<uint16_t>(s);
  }
}

// sums[3x + c] = the sum of channel c over block x's n pixels of acc (3 channels
// interleaved). Vectors of 8 read and write 5 values past the last block: the buffers have
// kPad more.
constexpr int kPad = 8;
void blockSums(const uint16_t* acc, int count, int n, uint16_t* sums) {
  int x = 0;
#if CV_SIMD128
  for (; x < count; ++x) {
    const uint16_t* a = acc + 3 * x * n;
    cv::v_uint16x8 s = cv::v_load(a);
    for (int k = 1; k < n; ++k) s += cv::v_load(a + 3 * k);
    cv::v_store(sums + 3 * x, s);  // lanes 0-2; the next block overwrites the rest
  }
#endif
  for (; x < count; ++x) {
    for (int c = 0; c < 3; ++c) {
      int s = 0;
      for (int k = 0; k < n; ++k) s += acc[3 * (x * n + k) + c];
      sums[3 * x + c] = static_cast<uint16_t>(s);
    }
  }
}

// d[i] = sums[i] * scale, rounded as OpenCV's resizeAreaFast (float multiply, cvRound).
void writeMeans(const uint16_t* sums, int values, float scale, uchar* d) {
  int i = 0;
#if CV_SIMD128
  const cv::v_float32x4 vscale = cv::v_setall_f32(scale);
  for (; i + 8 <= values; i += 8) {
    cv::v_uint32x4 lo, hi;
    cv::v_expand(cv::v_load(sums + i), lo, hi);
    const cv::v_int32x4 a = cv::v_round(cv::v_cvt_f32(cv::v_reinterpret_as_s32(lo)) * vscale);
    const cv::v_int32x4 b = cv::v_round(cv::v_cvt_f32(cv::v_reinterpret_as_s32(hi)) * vscale);
    cv::v_pack_store(d + i, cv::v_pack_u(a, b));
  }
#endif
  for (; i < values; ++i) d[i] = cv::saturate_cast<uchar>(static_cast<float>(sums[i]) * scale);
}

}  // namespace

void boxAverage(const cv::Mat& src, int n, cv::Mat& dst) {
  const int out_cols = n > 0 ? src.cols / n : 0, out_rows = n > 0 ? src.rows / n : 0;
  // 16 x 16 bytes of 255 still fit the uint16 block sums.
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
  std::vector<uint16_t> acc(static_cast<size_t>(width) + kPad);
  std::vector<uint16_t> sums(3 * static_cast<size_t>(out_cols) + kPad);
  const float scale = 1.0f / static_cast<float>(n * n);
  const uchar* rows[16];
  for (int y = 0; y < out_rows; ++y) {
    for (int k = 0; k < n; ++k) rows[k] = src.ptr<uchar>(y * n + k);
    columnSums(rows, n, width, acc.data());
    blockSums(acc.data(), out_cols, n, sums.data());
    writeMeans(sums.data(), 3 * out_cols, scale, dst.ptr<uchar>(y));
  }
}

}  // namespace pdt
