// selectRanks (tail_ranks.h) against one std::nth_element per rank over a copy of the data:
// sizes around the sampling cut, data in scan order of a surface, sorted either way, with
// ties, and laid out so that the sample misjudges the tails.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "pdt/core/tail_ranks.h"

namespace {

void expectSameAsNthElement(const std::vector<float>& data, const std::vector<float>& qs,
                            const std::string& what) {
  std::vector<size_t> ranks;
  for (const float q : qs) ranks.push_back(pdt::quantileRank(data.size(), q));
  std::vector<float> v = data, lo, hi, out(ranks.size());
  pdt::selectRanks(v, ranks.data(), ranks.size(), out.data(), lo, hi);
  for (size_t i = 0; i < ranks.size(); ++i) {
    std::vector<float> ref = data;
    std::nth_element(ref.begin(), ref.begin() + static_cast<long>(ranks[i]), ref.end());
    ASSERT_EQ(out[i], ref[ranks[i]]) << what << ", n " << data.size() << ", rank " << ranks[i];
  }
}

std::vector<std::vector<float>> dataSets(size_t n, cv::RNG& rng) {
  std::vector<float> uniform(n), scan(n), ties(n), misjudged(n);
  const size_t cols = 1 + n / 97;
  for (size_t i = 0; i < n; ++i) {
    uniform[i] = rng.uniform(-2.0f, 2.0f);
    // A tilted surface read row by row: values fall with the row, rise along it.
    scan[i] = 1.8f - 0.01f * static_cast<float>(i / cols) +
              0.002f * static_cast<float>(i % cols) + rng.gaussian(0.003);
    ties[i] = static_cast<float>(rng.uniform(0, 5));
    // Every 16th value in the middle (the sample reads every 32nd), the rest at both ends.
    misjudged[i] = i % 16 == 0 ? 0.0f : (i % 2 ? -1.0f : 1.0f) * rng.uniform(1.0f, 2.0f);
  }
  std::vector<float> ascending = uniform, descending = uniform;
  std::sort(ascending.begin(), ascending.end());
  std::sort(descending.rbegin(), descending.rend());
  return {uniform, scan, ties, misjudged, ascending, descending, std::vector<float>(n, 0.5f)};
}

}  // namespace

TEST(TailRanks, SameValuesAsNthElement) {
  cv::RNG rng(5);
  const char* names[] = {"uniform", "scan", "ties", "misjudged", "ascending", "descending",
                         "constant"};
  for (const size_t n : {1u, 2u, 17u, 2047u, 2048u, 2049u, 5000u, 20011u, 60000u}) {
    const std::vector<std::vector<float>> sets = dataSets(n, rng);
    for (size_t s = 0; s < sets.size(); ++s) {
      // The blob statistics' ranks, one tail only, and a rank in the middle.
      expectSameAsNthElement(sets[s], {0.01f, 0.99f, 0.998f}, names[s]);
      expectSameAsNthElement(sets[s], {0.01f, 0.99f}, names[s]);
      expectSameAsNthElement(sets[s], {0.0f, 0.05f}, names[s]);
      expectSameAsNthElement(sets[s], {0.95f, 1.0f}, names[s]);
      expectSameAsNthElement(sets[s], {0.01f, 0.5f, 0.99f}, names[s]);
    }
  }
}

TEST(TailRanks, ScratchBuffersCanBeReused) {
  cv::RNG rng(9);
  std::vector<float> lo, hi;
  for (int i = 0; i < 20; ++i) {
    std::vector<float> v(static_cast<size_t>(rng.uniform(2048, 30000)));
    for (float& x : v) x = rng.uniform(0.0f, 3.0f);
    std::vector<float> ref = v;
    const size_t ranks[] = {pdt::quantileRank(v.size(), 0.01f),
                            pdt::quantileRank(v.size(), 0.99f)};
    float out[2];
    pdt::selectRanks(v, ranks, 2, out, lo, hi);
    std::sort(ref.begin(), ref.end());
    EXPECT_EQ(out[0], ref[ranks[0]]);
    EXPECT_EQ(out[1], ref[ranks[1]]);
  }
}
