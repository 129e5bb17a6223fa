// Runs of one label along an image row, found four labels at a time: the blob statistics
// and the wall pieces' measures walk their label images by runs, and comparing label by
// label was a tenth of findWalls' own time (perf).
#pragma once

#include <opencv2/core/hal/intrin.hpp>

namespace pdt {

// The first index in [from, end) whose label is not k; end when there is none.
inline int runEnd(const int* labels, int from, int end, int k) {
  int j = from;
#if CV_SIMD128
  const cv::v_int32x4 vk = cv::v_setall_s32(k);
  while (j + 4 <= end && cv::v_check_all(cv::v_load(labels + j) == vk)) j += 4;
#endif
  while (j < end && labels[j] == k) ++j;
  return j;
}

}  // namespace pdt
