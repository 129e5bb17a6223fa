// The detector's colour/depth pairing (include/pdt/ros/stamp_pairing.h): real drivers stamp
// colour and depth 10-40 ms apart and deliver them in either order; bags loop.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "pdt/ros/stamp_pairing.h"

namespace {

using Pairer = pdt::StampPairer<double, double>;  // each message is its stamp, seconds

struct Harness {
  Pairer pairer{[](const double& f) { return ros::Time(f); },
                [](const double& c) { return ros::Time(c); }, 0.05, 5};
  std::vector<std::pair<double, double>> pairs;
  std::vector<std::pair<double, Pairer::Drop>> drops;
  void frame(double t) {
    pairer.addFrame(t, [this](const double& f, const double& c) { pairs.emplace_back(f, c); },
                    [this](const double& f, Pairer::Drop d) { drops.emplace_back(f, d); });
  }
  void colour(double t) {
    pairer.addColour(t, [this](const double& f, const double& c) { pairs.emplace_back(f, c); },
                     [this](const double& f, Pairer::Drop d) { drops.emplace_back(f, d); });
  }
};

// 30 Hz streams whose colour stamps are `offset` after the depth's; colour arrives first
// for even frames. Each depth frame gets the colour image captured nearest to it.
std::vector<double> pairedOffsets(double offset) {
  Harness h;
  for (int i = 0; i < 10; ++i) {
    const double t = 100.0 + i / 30.0;
    if (i % 2 == 0) {
      h.colour(t + offset);
      h.frame(t);
    } else {
      h.frame(t);
      h.colour(t + offset);
    }
  }
  h.colour(200.0);  // decides the last frame
  EXPECT_TRUE(h.drops.empty());
  std::vector<double> out;
  for (const auto& [f, c] : h.pairs) out.push_back(c - f);
  return out;
}

TEST(StampPairing, NearestColourWithinTheOffsetEitherArrivalOrder) {
  const std::vector<double> d = pairedOffsets(0.012);
  ASSERT_EQ(d.size(), 10u);
  for (double x : d) EXPECT_NEAR(x, 0.012, 1e-6);
}

// 25 ms after depth is farther than the previous colour image, 8.3 ms before it: that one
// was captured nearer in time, so it is the better registered pair.
TEST(StampPairing, TheColourCapturedNearestWinsOverTheSameIndex) {
  const std::vector<double> d = pairedOffsets(0.025);
  ASSERT_EQ(d.size(), 10u);
  EXPECT_NEAR(d.front(), 0.025, 1e-6);  // the first frame has no earlier colour
  for (size_t i = 1; i < d.size(); ++i) EXPECT_NEAR(d[i], 0.025 - 1.0 / 30.0, 1e-6);
}

TEST(StampPairing, WaitsForANearerColourThenTakesIt) {
  Harness h;
  h.colour(10.000);
  h.frame(10.030);  // 30 ms after the only colour: a nearer one may still come
  EXPECT_TRUE(h.pairs.empty());
  h.colour(10.033);
  ASSERT_EQ(h.pairs.size(), 1u);
  EXPECT_DOUBLE_EQ(h.pairs[0].second, 10.033);
}

TEST(StampPairing, TooFarIsDroppedAndAMissingColourStreamOverflows) {
  Harness h;
  h.colour(20.0);
  h.frame(20.5);
  h.colour(21.0);  // 0.5 s either side: past the 50 ms offset
  ASSERT_EQ(h.drops.size(), 1u);
  EXPECT_EQ(h.drops[0].second, Pairer::Drop::kNoColourInTime);
  for (int i = 0; i < 7; ++i) h.frame(30.0 + i * 0.1);  // colour stopped at 21.0
  EXPECT_TRUE(h.pairs.empty());
  ASSERT_EQ(h.drops.size(), 3u);  // 7 frames, 5 kept waiting
  EXPECT_EQ(h.drops[1].second, Pairer::Drop::kColourLate);
}

// The colour of the frame after the jump may come before that frame's blobs do.
TEST(StampPairing, AfterAJumpTheNextColourIsKept) {
  Harness h;
  h.frame(60.0);
  h.colour(60.0);
  h.colour(55.0);    // the colour stream jumped first
  h.colour(55.066);  // and ran on one frame
  h.frame(55.0);
  h.frame(55.066);
  ASSERT_EQ(h.pairs.size(), 3u);
  EXPECT_DOUBLE_EQ(h.pairs[1].second, 55.0);
  EXPECT_DOUBLE_EQ(h.pairs[2].second, 55.066);
  EXPECT_TRUE(h.drops.empty());
}

TEST(StampPairing, ALoopingBagStartsOver) {
  Harness h;
  for (int i = 0; i < 5; ++i) {
    h.frame(50.0 + i * 0.1);
    h.colour(50.0 + i * 0.1 + 0.01);
  }
  h.colour(50.01);  // the bag starts again
  h.frame(50.0);
  ASSERT_EQ(h.pairs.size(), 6u);
  EXPECT_DOUBLE_EQ(h.pairs.back().second, 50.01);
  h.frame(50.1);
  h.colour(50.11);
  h.frame(50.4);
  h.colour(50.41);
  h.frame(50.0);  // again, the depth first this time
  h.colour(50.01);
  ASSERT_EQ(h.pairs.size(), 9u);
  EXPECT_DOUBLE_EQ(h.pairs.back().first, 50.0);
  EXPECT_DOUBLE_EQ(h.pairs.back().second, 50.01);
  EXPECT_TRUE(h.drops.empty());
}

}  // namespace
