#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <random>

#include "pdt/core/association.h"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::MatrixXd mat(int r, int c, std::initializer_list<double> v) {
  Eigen::MatrixXd m(r, c);
  auto it = v.begin();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = *it++;
  return m;
}

TEST(Hungarian, Square3x3HandComputed) {
  // Optimum 0->1, 1->0, 2->2 (1 + 2 + 2 = 5); greedy takes the 0 first and ends at 6.
  const Eigen::MatrixXd c = mat(3, 3, {4, 1, 3, 2, 0, 5, 3, 2, 2});
  EXPECT_EQ(pdt::solveAssignment(c), (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(pdt::assignmentCost(c, pdt::solveAssignment(c)), 5.0);
  EXPECT_EQ(pdt::greedyAssignment(c), (std::vector<int>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(pdt::assignmentCost(c, pdt::greedyAssignment(c)), 6.0);
}

TEST(Hungarian, RectangularBothWays) {
  // More detections than tracks: 0->1, 1->0 (2 + 1) beats 0->0, 1->1 (1 + 4).
  EXPECT_EQ(pdt::solveAssignment(mat(2, 3, {1, 2, 3, 1, 4, 6})), (std::vector<int>{1, 0}));
  // More tracks than detections: the third track stays unassigned.
  EXPECT_EQ(pdt::solveAssignment(mat(3, 2, {1, 1, 2, 4, 3, 6})), (std::vector<int>{1, 0, -1}));
}

TEST(Hungarian, GatedEntriesNeverAssigned) {
  EXPECT_EQ(pdt::solveAssignment(mat(2, 2, {1, kInf, kInf, kInf})), (std::vector<int>{0, -1}));
  EXPECT_EQ(pdt::solveAssignment(mat(2, 2, {kInf, kInf, kInf, kInf})),
            (std::vector<int>{-1, -1}));
  EXPECT_EQ(pdt::solveAssignment(mat(2, 2, {1, NAN, 2, 3})), (std::vector<int>{0, 1}));
  // Cardinality first: pairing both (2 + 100) is preferred to the single cheapest pair (1).
  EXPECT_EQ(pdt::solveAssignment(mat(2, 2, {1, 2, 100, kInf})), (std::vector<int>{1, 0}));
  EXPECT_EQ(pdt::greedyAssignment(mat(2, 2, {1, 2, 100, kInf})), (std::vector<int>{0, -1}));
}

TEST(Hungarian, NegativeAndEmpty) {
  EXPECT_EQ(pdt::solveAssignment(mat(2, 2, {-5, -1, -2, -3})), (std::vector<int>{0, 1}));
  EXPECT_TRUE(pdt::solveAssignment(Eigen::MatrixXd(0, 3)).empty());
  EXPECT_EQ(pdt::solveAssignment(Eigen::MatrixXd(2, 0)), (std::vector<int>{-1, -1}));
}

// Brute force: most finite pairs, then least cost, over every partial injection.
double bruteForce(const Eigen::MatrixXd& c, int* best_pairs) {
  std::vector<char> used(c.cols(), 0);
  double best = kInf;
  *best_pairs = -1;
  std::function<void(int, int, double)> rec = [&](int r, int pairs, double sum) {
    if (r == c.rows()) {
      if (pairs > *best_pairs || (pairs == *best_pairs && sum < best - 1e-12)) {
        *best_pairs = pairs;
        best = sum;
      }
      return;
    }
    rec(r + 1, pairs, sum);
    for (int j = 0; j < c.cols(); ++j) {
      if (used[j] || !std::isfinite(c(r, j))) continue;
      used[j] = 1;
      rec(r + 1, pairs + 1, sum + c(r, j));
      used[j] = 0;
    }
  };
  rec(0, 0, 0.0);
  return best;
}

TEST(Hungarian, MatchesBruteForceOnRandomGatedMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 10.0);
  std::uniform_int_distribution<int> size(1, 6);
  std::bernoulli_distribution gated(0.3);
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::MatrixXd c(size(rng), size(rng));
    for (int i = 0; i < c.rows(); ++i)
      for (int j = 0; j < c.cols(); ++j) c(i, j) = gated(rng) ? kInf : u(rng);
    const std::vector<int> a = pdt::solveAssignment(c);
    int pairs = 0;
    std::vector<char> col_used(c.cols(), 0);
    for (int r = 0; r < c.rows(); ++r) {
      if (a[r] < 0) continue;
      ASSERT_TRUE(std::isfinite(c(r, a[r])));
      ASSERT_FALSE(col_used[a[r]]) << "column used twice";
      col_used[a[r]] = 1;
      ++pairs;
    }
    int best_pairs = 0;
    const double best = bruteForce(c, &best_pairs);
    ASSERT_EQ(pairs, best_pairs) << "trial " << trial;
    ASSERT_NEAR(pdt::assignmentCost(c, a), best, 1e-9) << "trial " << trial;
  }
}

}  // namespace

namespace {

TEST(Hungarian, UnassignedCostPrefersLeavingAFarPairOpen) {
  // Without the option both rows are paired (2 + 100); with unassigned cost 5 per side,
  // pairing row 1 (100) is dearer than leaving it and column 0 free (10), so 0->0 alone.
  const Eigen::MatrixXd c = mat(2, 2, {1, 2, 100, kInf});
  EXPECT_EQ(pdt::solveAssignment(c, 5.0), (std::vector<int>{0, -1}));
  // Track 0 with its own detection (1) against a "two pairs" swap through clutter (4 + 4).
  const Eigen::MatrixXd swap = mat(2, 2, {4, 1, kInf, 4});
  EXPECT_EQ(pdt::solveAssignment(swap), (std::vector<int>{0, 1}));
  EXPECT_EQ(pdt::solveAssignment(swap, 3.0), (std::vector<int>{1, -1}));
  EXPECT_EQ(pdt::solveAssignment(Eigen::MatrixXd(0, 2), 1.0).size(), 0u);
  EXPECT_EQ(pdt::solveAssignment(Eigen::MatrixXd(2, 0), 1.0), (std::vector<int>{-1, -1}));
}

}  // namespace
