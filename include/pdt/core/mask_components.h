// 8-connected components of a mask, found by runs: the wall planes' inlier masks are mostly
// long runs, and cv::connectedComponents, which labels pixel by pixel, was a quarter of
// findWalls' instructions on the real five-person frame (callgrind; by runs, 2.3x fewer).
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace pdt {

// Reused between calls so that labelling does not allocate.
struct MaskComponentsScratch {
  struct Run {
    int row, begin, end;  // columns [begin, end) of row
  };
  std::vector<Run> runs;
  std::vector<int> parent, label;
};

// As cv::connectedComponents(mask, labels, 8, CV_32S): `labels` (CV_32SC1, created with the
// mask's size; a view of the right size and type is written in place) holds 0 for zero
// pixels and 1..n-1 for the components of nonzero pixels, numbered in the raster order of
// their first pixels; returns n. `mask` is CV_8UC1.
int maskComponents(const cv::Mat& mask, cv::Mat& labels, MaskComponentsScratch& scratch);

}  // namespace pdt
