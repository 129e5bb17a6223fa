// Test helper: the robust segmentation's region growing done the plain way, pixel by pixel,
// to check the run-based one in segmentation.cpp against. It reads the kept pixels and the
// points a segmentDepth call left in its result, so both grow the same candidates.
#pragma once

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "pdt/core/segmentation.h"

namespace pdt_test {

// Labels 1..n by decreasing size (ties in scan order of their first pixel), regions of
// fewer than params.min_region_pixels dropped: the numbering segmentDepth documents.
inline cv::Mat growRegionsPixelByPixel(const pdt::SegmentationResult& seg,
                                       const pdt::SegmentationParams& params) {
  const cv::Mat& keep = seg.scratch.keep;
  const cv::Mat& pts = seg.points;
  const int rows = pts.rows, cols = pts.cols;
  const auto z = [&](int r, int c) { return pts.at<cv::Vec3f>(r, c)[2]; };
  const auto kept = [&](int r, int c) { return keep.at<uchar>(r, c) != 0; };
  const auto close = [&](float a, float b) {
    const float m = 0.5f * (a + b);
    return std::abs(a - b) <= params.robust.edge_k * pdt::depthSigma(m) + params.robust.edge_c;
  };
  std::vector<int> parent(static_cast<size_t>(rows) * cols);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int i) {
    while (parent[i] != i) i = parent[i];
    return i;
  };
  const auto join = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  const int gap = std::max(0, params.robust.bridge_invalid);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (!kept(r, c)) continue;
      // Left and up: the direct neighbour if kept, else the nearest kept pixel across at
      // most `gap` pixels without depth.
      for (const auto& [dr, dc] : {std::pair{0, -1}, std::pair{-1, 0}}) {
        for (int g = 1; g <= gap + 1; ++g) {
          const int rr = r + dr * g, cc = c + dc * g;
          if (rr < 0 || cc < 0) break;
          if (kept(rr, cc)) {
            if (close(z(r, c), z(rr, cc))) join(r * cols + c, rr * cols + cc);
            break;
          }
          if (z(rr, cc) > 0.0f) break;  // a pixel with depth that is not kept: no bridge
        }
      }
    }
  }
  std::vector<int> size(parent.size(), 0);
  for (int i = 0; i < rows * cols; ++i) {
    if (kept(i / cols, i % cols)) ++size[find(i)];
  }
  std::vector<int> roots;
  for (int i = 0; i < rows * cols; ++i) {
    if (kept(i / cols, i % cols) && find(i) == i && size[i] >= params.min_region_pixels) {
      roots.push_back(i);
    }
  }
  std::stable_sort(roots.begin(), roots.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::vector<int> label_of(parent.size(), 0);
  for (size_t k = 0; k < roots.size(); ++k) label_of[roots[k]] = static_cast<int>(k) + 1;
  cv::Mat labels(rows, cols, CV_32SC1, cv::Scalar(0));
  for (int i = 0; i < rows * cols; ++i) {
    if (kept(i / cols, i % cols)) labels.at<int>(i / cols, i % cols) = label_of[find(i)];
  }
  return labels;
}

}  // namespace pdt_test
