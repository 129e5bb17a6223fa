// The plane fits' shortcuts give what the plain computation gives: RANSAC's early-stopping
// score, findWalls with reused buffers and with walls in many pieces, and the robust mode's
// region numbering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pdt/core/plane_fit.h"
#include "pdt/core/segmentation.h"
#include "shipped_config.h"
#include "synthetic_depth.h"

namespace {

const pdt::CameraIntrinsics kK;

// A noisy wall 3 m ahead, a floor 1.2 m below and uniform clutter, in the optical frame.
std::vector<Eigen::Vector3f> cloud(std::mt19937& rng, int n) {
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < n; ++i) {
    const int kind = i % 3;
    if (kind == 0) pts.emplace_back(u(rng), u(rng), 3.0f + noise(rng));
    if (kind == 1) pts.emplace_back(u(rng), 1.2f + noise(rng), 3.0f + u(rng));
    if (kind == 2) pts.emplace_back(u(rng), u(rng), 3.0f + u(rng));
  }
  return pts;
}

pdt::FloorPlane randomPlane(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<float> off(0.0f, 4.0f);
  pdt::FloorPlane pl;
  pl.normal = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
  pl.offset = off(rng);
  return pl;
}

// scoreExceeds against the full score, on random planes, the wall and the floor, for
// thresholds on both sides of each plane's score.
void expectFullScoresVerdicts(const std::vector<Eigen::Vector3f>& pts, std::mt19937& rng) {
  for (const float below_weight : {0.0f, 2.0f}) {
    pdt::PlaneRansacParams rp;
    rp.below_weight = below_weight;
    std::vector<pdt::FloorPlane> planes;
    for (int i = 0; i < 300; ++i) planes.push_back(randomPlane(rng));
    planes.push_back({Eigen::Vector3f(0.0f, 0.0f, -1.0f), 3.0f});  // the wall
    planes.push_back({Eigen::Vector3f(0.0f, -1.0f, 0.0f), 1.2f});  // the floor
    int exceeded = 0;
    for (const pdt::FloorPlane& pl : planes) {
      const float full = pdt::scorePlane(pts, pl, rp).value(rp);
      for (const float to_beat : {-50.0f, 0.0f, 20.0f, 100.0f, 130.0f, full - 1.0f, full}) {
        float value = -1e9f;
        const bool exceeds = pdt::scoreExceeds(pts, pl, rp, to_beat, &value);
        ASSERT_EQ(exceeds, full > to_beat) << "to_beat " << to_beat << " full " << full;
        if (exceeds) {
          EXPECT_EQ(value, full);
          ++exceeded;
        }
      }
    }
    EXPECT_GT(exceeded, 0);
  }
}

TEST(PlaneScore, EarlyStoppingGivesTheFullScoresVerdict) {
  std::mt19937 rng(3);
  const std::vector<Eigen::Vector3f> mixed = cloud(rng, 400);
  expectFullScoresVerdicts(mixed, rng);
  // The same points with the wall's last: a bound that undercounts the points still to come
  // stops too early on exactly this order.
  std::vector<Eigen::Vector3f> wall_last = mixed;
  std::stable_partition(wall_last.begin(), wall_last.end(),
                        [](const Eigen::Vector3f& p) { return std::abs(p.z() - 3.0f) > 0.1f; });
  expectFullScoresVerdicts(wall_last, rng);
}

cv::Mat corridor(float wall_distance, float person_x) {
  pdt_test::Scene s;
  s.boxes.push_back({{0.5f, 1.6f, 0.0f}, {12.0f, 1.7f, 2.6f}});
  s.boxes.push_back({{0.5f, -1.7f, 0.0f}, {12.0f, -1.6f, 2.6f}});
  s.addWall(wall_distance);
  s.addPerson(person_x, 0.3f, 1.75f);
  return pdt_test::renderDepth(s, kK, pdt::mountingTransform(1.2f, 0.1f), {640, 480}, 8.0f);
}

TEST(FindWalls, ReusedScratchGivesAFreshCallsMask) {
  pdt::WallScratch scratch;
  const pdt::SegmentationParams shipped = pdt_test::shippedConfig().detector.segmentation;
  const pdt::WallParams& params = shipped.robust.walls;
  const float pixel_area = 4.0f / (kK.fx * kK.fy);
  for (const float wall : {9.0f, 4.0f, 6.5f}) {  // walls and inlier boxes change frame to frame
    pdt::SegmentationResult seg;
    pdt::segmentDepth(corridor(wall, 2.5f), kK, shipped, std::nullopt, seg);
    const cv::Mat candidates(seg.points.size(), CV_8UC1, cv::Scalar(1));
    cv::Mat fresh, reused;
    const Eigen::Vector3f up(0.0f, -1.0f, 0.0f);
    const int n_fresh = pdt::findWalls(seg.points, candidates, up, pixel_area, params, fresh);
    const int n_reused =
        pdt::findWalls(seg.points, candidates, up, pixel_area, params, reused, scratch);
    EXPECT_GT(n_fresh, 1000) << "wall at " << wall << " m";
    EXPECT_EQ(n_reused, n_fresh);
    EXPECT_EQ(cv::countNonZero(fresh != reused), 0);
  }
}

// A wall cut by gaps in the candidates into a few pieces or into many: both ways of masking
// the pieces (one comparison per piece, a lookup table for many) mask the same wall, and the
// count returned is the mask's.
TEST(FindWalls, AWallInFewOrManyPiecesIsMaskedWhole) {
  const pdt::SegmentationParams shipped = pdt_test::shippedConfig().detector.segmentation;
  const pdt::WallParams& params = shipped.robust.walls;
  const float pixel_area = 4.0f / (kK.fx * kK.fy);
  const Eigen::Vector3f up(0.0f, -1.0f, 0.0f);
  pdt::SegmentationResult seg;
  pdt::segmentDepth(corridor(4.0f, 2.5f), kK, shipped, std::nullopt, seg);
  // The end wall: pixels at its depth, between the corridor's side walls.
  cv::Mat on_wall(seg.points.size(), CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < seg.points.rows; ++r) {
    for (int c = 0; c < seg.points.cols; ++c) {
      const cv::Vec3f p = seg.points.at<cv::Vec3f>(r, c);
      on_wall.at<uchar>(r, c) = std::abs(p[2] - 4.0f) < 0.05f && std::abs(p[0]) < 1.5f;
    }
  }
  ASSERT_GT(cv::countNonZero(on_wall), 5000);
  for (const int pieces : {1, 3, 12}) {
    cv::Mat candidates(seg.points.size(), CV_8UC1, cv::Scalar(1));
    const int period = seg.points.cols / pieces;
    for (int c = period; c < seg.points.cols && pieces > 1; c += period) {
      candidates.colRange(c - 1, c + 1).setTo(0);  // a 2-pixel gap between pieces
    }
    cv::Mat mask;
    const int n = pdt::findWalls(seg.points, candidates, up, pixel_area, params, mask);
    EXPECT_EQ(n, cv::countNonZero(mask)) << pieces << " pieces";
    EXPECT_EQ(cv::countNonZero(mask & (candidates == 0)), 0) << pieces << " pieces";
    const int covered = cv::countNonZero(mask & on_wall & (candidates != 0));
    EXPECT_GT(covered, 0.95 * cv::countNonZero(on_wall & (candidates != 0)))
        << pieces << " pieces";
  }
}

TEST(SegmentationLabels, RegionsNumberedBySizeThenFirstPixelAcrossReusedResults) {
  pdt::SegmentationResult seg;  // reused, as the nodelet and the runner reuse theirs
  const pdt::SegmentationParams shipped = pdt_test::shippedConfig().detector.segmentation;
  for (const float x : {2.0f, 3.0f, 2.5f}) {
    pdt::segmentDepth(corridor(9.0f, x), kK, shipped, std::nullopt, seg);
    ASSERT_GT(seg.num_regions, 0);
    std::vector<int> count(seg.num_regions + 1, 0), first(seg.num_regions + 1, -1);
    for (int r = 0; r < seg.labels.rows; ++r) {
      for (int c = 0; c < seg.labels.cols; ++c) {
        const int l = seg.labels.at<int>(r, c);
        ASSERT_GE(l, 0);
        ASSERT_LE(l, seg.num_regions);
        ++count[l];
        if (first[l] < 0) first[l] = r * seg.labels.cols + c;
      }
    }
    for (int l = 1; l <= seg.num_regions; ++l) {
      EXPECT_GE(count[l], shipped.min_region_pixels);
      if (l > 1) {
        EXPECT_TRUE(count[l - 1] > count[l] ||
                    (count[l - 1] == count[l] && first[l - 1] < first[l]))
            << "labels " << l - 1 << " and " << l;
      }
    }
  }
}

}  // namespace
