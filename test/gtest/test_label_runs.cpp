// runEnd (label_runs.h) against a label-by-label scan, on rows of runs of every length
// around the four-label step, from every start.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <vector>

#include "pdt/core/label_runs.h"

TEST(LabelRuns, RunEndIsTheFirstOtherLabel) {
  cv::RNG rng(11);
  for (int row = 0; row < 50; ++row) {
    std::vector<int> labels;
    while (labels.size() < 200) {
      const int label = rng.uniform(0, 4);
      labels.insert(labels.end(), rng.uniform(1, 12), label);
    }
    const int n = static_cast<int>(labels.size()) - rng.uniform(0, 4);
    for (int from = 0; from < n; ++from) {
      const int k = labels[from];
      int expected = from;
      while (expected < n && labels[expected] == k) ++expected;
      ASSERT_EQ(pdt::runEnd(labels.data(), from, n, k), expected) << "row " << row;
    }
    EXPECT_EQ(pdt::runEnd(labels.data(), n, n, labels[0]), n);
  }
}
