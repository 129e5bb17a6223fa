#include "pdt/core/mask_components.h"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <stdexcept>

#include "pdt/core/union_find.h"

namespace pdt {

namespace {

// The first index in [from, end) whose byte is (nonzero == want_nonzero); end if none.
int scanTo(const uchar* p, int from, int end, bool want_nonzero) {
  int j = from;
#if CV_SIMD128
  const cv::v_uint8x16 zero = cv::v_setzero_u8();
  if (want_nonzero) {
    while (j + 16 <= end && cv::v_check_all(cv::v_load(p + j) == zero)) j += 16;
  } else {
    while (j + 16 <= end && !cv::v_check_any(cv::v_load(p + j) == zero)) j += 16;
  }
#endif
  while (j < end && (p[j] != 0) != want_nonzero) ++j;
  return j;
}

}  // namespace

int maskComponents(const cv::Mat& mask, cv::Mat& labels, MaskComponentsScratch& scratch) {
  if (mask.type() != CV_8UC1) throw std::invalid_argument("maskComponents: mask not CV_8UC1");
  labels.create(mask.size(), CV_32SC1);
  std::vector<MaskComponentsScratch::Run>& runs = scratch.runs;
  std::vector<int>& parent = scratch.parent;
  runs.clear();
  parent.clear();
  int prev_begin = 0, prev_end = 0;  // the previous row's runs
  for (int r = 0; r < mask.rows; ++r) {
    const uchar* m = mask.ptr<uchar>(r);
    const int row_begin = static_cast<int>(runs.size());
    int p = prev_begin;
    for (int c = scanTo(m, 0, mask.cols, true); c < mask.cols;
         c = scanTo(m, c, mask.cols, true)) {
      const int e = scanTo(m, c + 1, mask.cols, false);
      const int self = static_cast<int>(runs.size());
      runs.push_back({r, c, e});
      parent.push_back(self);
      // 8-connected to a run above that spans a column of [c - 1, e]. Runs above that end
      // before c - 1 cannot touch this run or any later one.
      while (p < prev_end && runs[p].end < c) ++p;
      for (int k = p; k < prev_end && runs[k].begin <= e; ++k) unite(parent, k, self);
      c = e;
    }
    prev_begin = row_begin;
    prev_end = static_cast<int>(runs.size());
  }
  std::vector<int>& label = scratch.label;
  label.assign(runs.size(), 0);
  int n = 1;
  for (size_t i = 0; i < runs.size(); ++i) {
    const int root = findRoot(parent, static_cast<int>(i));
    if (label[root] == 0) label[root] = n++;
    label[i] = label[root];
  }
  size_t i = 0;
  for (int r = 0; r < mask.rows; ++r) {
    int* l = labels.ptr<int>(r);
    int c = 0;
    for (; i < runs.size() && runs[i].row == r; ++i) {
      std::fill(l + c, l + runs[i].begin, 0);
      std::fill(l + runs[i].begin, l + runs[i].end, label[i]);
      c = runs[i].end;
    }
    std::fill(l + c, l + mask.cols, 0);
  }
  return n;
}

}  // namespace pdt
