// Both segmentation modes on ray-cast synthetic depth scenes, and input validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "pdt/core/blob_filter.h"
#include "shipped_config.h"
#include "region_oracle.h"
#include "synthetic_depth.h"

namespace {

const pdt::CameraIntrinsics kK;

struct SegRun {
  pdt::SegmentationResult seg;
  pdt::BlobFilterResult res;
};

SegRun segment(const cv::Mat& depth, pdt::SegmentationMode mode,
            const std::optional<Eigen::Isometry3f>& mount = std::nullopt) {
  pdt::SegmentationParams params;
  params.mode = mode;
  SegRun r;
  pdt::segmentDepth(depth, kK, params, mount, r.seg);
  r.res = pdt::filterBlobs(r.seg, pdt::BlobFilterParams{});
  return r;
}

// Accepted blobs whose centroid lies within 0.2 m (laterally and in depth) of the visible
// front of a person at base (x, y): optical x = -y, z ~ x - rx.
void dump(const SegRun& r) {
  std::printf("  floor src=%d n=(%.3f %.3f %.3f) off=%.3f inl=%d regions=%d\n",
              static_cast<int>(r.seg.floor.source), r.seg.floor.plane.normal.x(),
              r.seg.floor.plane.normal.y(), r.seg.floor.plane.normal.z(), r.seg.floor.plane.offset,
              r.seg.floor.inliers, r.seg.num_regions);
  for (const auto& j : r.res.rejected) {
    const auto& b = j.blob;
    if (b.area > 0.05f) {
      std::printf("  rejected (%s) c=(%.2f %.2f %.2f) w=%.2f h=%.2f top=%.2f area=%.2f\n",
                  pdt::toString(j.reason), b.centroid.x(), b.centroid.y(), b.centroid.z(), b.width,
                  b.height, b.top_height, b.area);
    }
  }
}

int acceptedNear(const SegRun& r, float x, float y) {
  int n = 0;
  for (const auto& b : r.res.accepted) {
    if (std::abs(b.centroid.x() + y) < 0.2f && std::abs(b.centroid.z() - (x - 0.1f)) < 0.2f &&
        b.width < 0.6f) {
      ++n;
    }
  }
  return n;
}

const char* modeName(pdt::SegmentationMode m) {
  return m == pdt::SegmentationMode::kRobust ? "robust" : "paper";
}

TEST(SegmentationSynthetic, PersonInFrontOfWallAtGaps) {
  const Eigen::Isometry3f mount = pdt::mountingTransform(1.1f, 0.0f);
  for (const float gap : {0.0f, 0.1f, 0.25f, 0.5f}) {
    pdt_test::Scene scene;
    scene.addPerson(2.5f, 0.0f, 1.75f);
    scene.addWall(2.5f + 0.13f + gap);
    const cv::Mat depth = pdt_test::renderDepth(scene, kK, mount);
    for (const auto mode : {pdt::SegmentationMode::kRobust, pdt::SegmentationMode::kPaper}) {
      // The floor shows only as a 0.2 m strip here: the robot's known mounting is given.
      const SegRun r = segment(depth, mode, mount);
      const int n = acceptedNear(r, 2.5f, 0.0f);
      std::printf("[%s] wall gap %.2f m: %d person blob(s), %zu accepted, wall px %d\n",
                  modeName(mode), gap, n, r.res.accepted.size(), r.seg.wall_pixels);
      if (n != 1) dump(r);
      if (mode == pdt::SegmentationMode::kRobust) {
        EXPECT_EQ(n, 1) << "robust, gap " << gap;
        EXPECT_EQ(r.res.accepted.size(), 1u) << "robust, gap " << gap;
      }  // paper mode: reported only (its regions keep the floor, see segmentation_paper.cpp)
    }
  }
}

// A corridor wall seen at a grazing angle runs continuously in depth into the person leaning
// on it: only the plane removal can cut them apart.
TEST(SegmentationSynthetic, PersonTouchingSideWall) {
  const Eigen::Isometry3f mount = pdt::mountingTransform(1.1f, 0.0f);
  pdt_test::Scene scene;
  scene.boxes.push_back({{0.5f, 0.8f, 0.0f}, {8.0f, 0.9f, 2.6f}});  // wall on the left
  scene.addPerson(3.0f, 0.8f - 0.23f, 1.75f);
  const cv::Mat depth = pdt_test::renderDepth(scene, kK, mount);
  const SegRun r = segment(depth, pdt::SegmentationMode::kRobust, mount);
  const int n = acceptedNear(r, 3.0f, 0.57f);
  std::printf("[robust] side wall: %d person blob(s), %zu accepted, wall px %d\n", n,
              r.res.accepted.size(), r.seg.wall_pixels);
  if (n != 1) dump(r);
  EXPECT_EQ(n, 1);
  EXPECT_GT(r.seg.wall_pixels, 5000);
}

TEST(SegmentationSynthetic, SideBySidePeople25cmApartInDepth) {
  pdt_test::Scene scene;
  scene.addPerson(2.5f, 0.2f, 1.8f);
  scene.addPerson(2.75f, -0.2f, 1.7f);  // overlaps the first in the image
  const cv::Mat depth = pdt_test::renderDepth(scene, kK, pdt::mountingTransform(1.0f, 0.0f));
  for (const auto mode : {pdt::SegmentationMode::kRobust, pdt::SegmentationMode::kPaper}) {
    const SegRun r = segment(depth, mode);
    const int a = acceptedNear(r, 2.5f, 0.2f), b = acceptedNear(r, 2.75f, -0.2f);
    std::printf("[%s] side by side: near %d far %d, %zu accepted\n", modeName(mode), a, b,
                r.res.accepted.size());
    if (a != 1 || b != 1) dump(r);
    if (mode == pdt::SegmentationMode::kRobust) {
      EXPECT_EQ(a, 1);
      EXPECT_EQ(b, 1);
      EXPECT_EQ(r.res.accepted.size(), 2u);
    }
  }
}

// The sensor returns no reading on a line across the body (a dark belt, dropout under the
// chin, as in SYNTHETIC dim_light where a standing person's head was its own blob): with the
// shipped segmentation.yaml the two sides are one region; without the bridge they are two.
TEST(SegmentationSynthetic, ALineWithoutDepthDoesNotCutABodyInTwo) {
  const Eigen::Isometry3f mount = pdt::mountingTransform(1.1f, 0.0f);
  pdt_test::Scene scene;
  scene.addPerson(3.0f, 0.0f, 1.75f);
  cv::Mat depth = pdt_test::renderDepth(scene, kK, mount);
  // The image row at 1.2 m height on the person (two rows: either parity of the stride).
  const int v = static_cast<int>(kK.cy + kK.fy * (1.1f - 1.2f) / 2.9f);
  depth.rowRange(v, v + 2).setTo(std::numeric_limits<float>::quiet_NaN());
  pdt::SegmentationParams params = pdt_test::shippedConfig().detector.segmentation;
  ASSERT_GE(params.robust.bridge_invalid, 1);
  for (const int bridge : {params.robust.bridge_invalid, 0}) {
    params.robust.bridge_invalid = bridge;
    pdt::SegmentationResult seg;
    pdt::segmentDepth(depth, kK, params, mount, seg);
    const pdt::BlobFilterResult res =
        pdt::filterBlobs(seg, pdt_test::shippedConfig().detector.filter);
    int near = 0;
    for (const pdt::Blob& b : pdt::extractBlobs(seg)) {
      near += std::abs(b.centroid.x()) < 0.3f && std::abs(b.centroid.z() - 2.9f) < 0.3f;
    }
    if (bridge > 0) {
      EXPECT_EQ(near, 1) << "bridge " << bridge;
      ASSERT_EQ(res.accepted.size(), 1u);
      EXPECT_NEAR(res.accepted[0].top_height, 1.75f, 0.05f);
    } else {
      EXPECT_EQ(near, 2) << "no bridge: head and legs apart";
    }
  }
}

// A shadow (no reading) between a person and a cabinet 0.5 m behind them, too small to be
// removed as a wall: the depths on its two sides differ, so the bridge does not join them.
TEST(SegmentationSynthetic, AShadowAtADepthEdgeStillSeparates) {
  const Eigen::Isometry3f mount = pdt::mountingTransform(1.1f, 0.0f);
  pdt_test::Scene scene;
  scene.addPerson(2.5f, 0.0f, 1.75f);
  scene.boxes.push_back({{3.13f, -0.1f, 0.0f}, {3.5f, 0.7f, 1.5f}});  // left of and behind
  cv::Mat depth = pdt_test::renderDepth(scene, kK, mount);
  // The shadow: the column left of the person's left edge, on every row.
  for (int v = 0; v < depth.rows; ++v) {
    float* row = depth.ptr<float>(v);
    for (int u = 1; u < depth.cols; ++u) {
      if (row[u] < 2.8f && row[u - 1] > 2.8f) {
        row[u - 1] = std::numeric_limits<float>::quiet_NaN();
        if (u >= 2) row[u - 2] = std::numeric_limits<float>::quiet_NaN();
        break;
      }
    }
  }
  pdt::SegmentationParams params = pdt_test::shippedConfig().detector.segmentation;
  pdt::SegmentationResult seg;
  pdt::segmentDepth(depth, kK, params, mount, seg);
  const pdt::BlobFilterResult res =
      pdt::filterBlobs(seg, pdt_test::shippedConfig().detector.filter);
  EXPECT_EQ(seg.wall_pixels, 0);  // the cabinet stays in the image
  int person = 0;
  for (const pdt::Blob& b : res.accepted) {
    person += std::abs(b.centroid.z() - 2.45f) < 0.15f && b.width < 0.6f;
  }
  EXPECT_EQ(person, 1);
}

TEST(SegmentationSynthetic, FloorRemovedFromTiltedCameraWithoutMounting) {
  const float h = 1.2f, tilt = 15.0f * 3.14159265f / 180.0f;
  const Eigen::Isometry3f mount = pdt::mountingTransform(h, tilt);
  pdt_test::Scene scene;
  scene.addPerson(4.0f, 0.3f, 1.75f);  // whole body in view below the 9.6 deg upper edge
  const cv::Mat depth = pdt_test::renderDepth(scene, kK, mount);
  const pdt::FloorPlane truth = pdt::floorFromMounting(mount);
  const SegRun r = segment(depth, pdt::SegmentationMode::kRobust);
  ASSERT_EQ(r.seg.floor.source, pdt::FloorSource::kEstimated);
  EXPECT_GT(r.seg.floor.plane.normal.dot(truth.normal), std::cos(1.0f * 3.14159265f / 180.0f));
  EXPECT_NEAR(r.seg.floor.plane.offset, h, 0.02f);
  EXPECT_GT(r.seg.floor_pixels, 10000);
  ASSERT_EQ(r.res.accepted.size(), 1u);
  const pdt::Blob& b = r.res.accepted[0];
  EXPECT_NEAR(b.top_height, 1.75f, 0.05f);
  EXPECT_LT(b.bottom_height, 0.2f);  // the floor cut only takes the feet
  EXPECT_LT(b.width, 0.6f);          // no floor strip attached
  // With the mounting given, the estimate refines it.
  const SegRun m = segment(depth, pdt::SegmentationMode::kRobust, mount);
  EXPECT_EQ(m.seg.floor.source, pdt::FloorSource::kMountingRefined);
  EXPECT_NEAR(m.seg.floor.plane.offset, h, 0.02f);
  EXPECT_EQ(m.res.accepted.size(), 1u);
}

TEST(SegmentationSynthetic, MountingUsedWhenFloorNotVisible) {
  pdt_test::Scene scene;
  scene.floor = false;
  scene.addPerson(3.0f, 0.0f, 1.75f);
  pdt::SegmentationParams params;
  pdt::SegmentationResult seg;
  const Eigen::Isometry3f mount = pdt::mountingTransform(1.0f, 0.0f);
  pdt::segmentDepth(pdt_test::renderDepth(scene, kK, mount), kK, params, mount, seg);
  EXPECT_EQ(seg.floor.source, pdt::FloorSource::kMounting);
  EXPECT_NEAR(seg.floor.plane.offset, 1.0f, 1e-5f);
}

TEST(SegmentationInput, InvalidDepthGivesNoBlobs) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const float v : {nan, 0.0f}) {
    const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(v));
    for (const auto mode : {pdt::SegmentationMode::kRobust, pdt::SegmentationMode::kPaper}) {
      const SegRun r = segment(depth, mode);
      EXPECT_EQ(r.seg.num_regions, 0);
      EXPECT_FALSE(r.seg.floor.valid());
      EXPECT_TRUE(r.res.accepted.empty());
      EXPECT_TRUE(r.res.rejected.empty());
    }
  }
}

TEST(SegmentationInput, ConstantDepthDoesNotCrash) {
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.0f));
  for (const auto mode : {pdt::SegmentationMode::kRobust, pdt::SegmentationMode::kPaper}) {
    EXPECT_NO_THROW(segment(depth, mode));
  }
}

TEST(SegmentationInput, BadInputsThrow) {
  pdt::SegmentationParams params;
  pdt::SegmentationResult seg;
  EXPECT_THROW(pdt::segmentDepth(cv::Mat(), kK, params, std::nullopt, seg), std::invalid_argument);
  EXPECT_THROW(pdt::segmentDepth(cv::Mat(480, 640, CV_16UC1, cv::Scalar(1000)), kK, params,
                                 std::nullopt, seg),
               std::invalid_argument);
  EXPECT_THROW(pdt::segmentDepth(cv::Mat(480, 640, CV_32FC3), kK, params, std::nullopt, seg),
               std::invalid_argument);
  params.downsample = 0;
  EXPECT_THROW(pdt::segmentDepth(cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0f)), kK, params,
                                 std::nullopt, seg),
               std::invalid_argument);
}

}  // namespace

namespace {

// working_width picks the stride per image so the working image is ~320 columns wide
// whatever the camera's resolution; 0 keeps the fixed downsample.
TEST(WorkingStride, FollowsTheImageWidth) {
  pdt::SegmentationParams p;
  p.downsample = 3;
  EXPECT_EQ(pdt::workingStride(p, 640), 3);
  p.working_width = 320;
  EXPECT_EQ(pdt::workingStride(p, 320), 1);
  EXPECT_EQ(pdt::workingStride(p, 640), 2);
  EXPECT_EQ(pdt::workingStride(p, 1280), 4);
  EXPECT_EQ(pdt::workingStride(p, 100), 1);     // never below 1
  EXPECT_EQ(pdt::workingStride(p, 20000), 16);  // nor above segmentDepth's limit
}

// The run-based region growing gives the labels of plain pixel-by-pixel union-find
// (region_oracle.h) where runs and bridges are many: people, a wall and a box, with depth
// noise and one pixel in eight without a reading, for bridges of 0 to 3 pixels.
TEST(SegmentationSynthetic, RegionGrowingMatchesPixelByPixel) {
  const Eigen::Isometry3f mount = pdt::mountingTransform(1.1f, 0.1f);
  pdt_test::Scene scene;
  scene.addWall(5.0f);
  scene.addPerson(2.5f, 0.4f, 1.75f);
  scene.addPerson(3.2f, -0.5f, 1.6f);
  scene.addPerson(4.7f, 1.0f, 1.8f);
  scene.boxes.push_back({{3.0f, 0.8f, 0.0f}, {3.6f, 1.6f, 0.8f}});
  cv::Mat depth = pdt_test::renderDepth(scene, kK, mount);
  cv::RNG rng(7);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      float& d = depth.at<float>(r, c);
      if (rng.uniform(0, 8) == 0) {
        d = std::numeric_limits<float>::quiet_NaN();
      } else if (d > 0.0f) {
        d += static_cast<float>(rng.gaussian(pdt::depthSigma(d)));
      }
    }
  }
  for (const int bridge : {0, 1, 2, 3}) {
    pdt::SegmentationParams params = pdt_test::shippedConfig().detector.segmentation;
    params.robust.bridge_invalid = bridge;
    pdt::SegmentationResult seg;
    pdt::segmentDepth(depth, kK, params, mount, seg);
    ASSERT_GT(seg.num_regions, 3) << "bridge " << bridge;
    const cv::Mat expected = pdt_test::growRegionsPixelByPixel(seg, params);
    EXPECT_EQ(cv::countNonZero(seg.labels != expected), 0) << "bridge " << bridge;
  }
}

// The working points are the depth back-projected through the camera at the working stride,
// NaN where the depth is not a positive finite number: the vectorised path of the shipped
// stride gives the same floats as the per-pixel formula, at the row's tail and for an odd
// image width too.
TEST(SegmentationInput, WorkingPointsAreTheBackProjectedDepth) {
  const pdt::SegmentationParams shipped = pdt_test::shippedConfig().detector.segmentation;
  cv::RNG rng(3);
  for (const int width : {640, 641, 645}) {
    cv::Mat depth(480, width, CV_32FC1);
    const float specials[] = {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity()};
    for (int r = 0; r < depth.rows; ++r) {
      for (int c = 0; c < depth.cols; ++c) {
        depth.at<float>(r, c) =
            rng.uniform(0, 10) == 0 ? specials[rng.uniform(0, 4)] : rng.uniform(0.3f, 9.0f);
      }
    }
    pdt::SegmentationResult seg;
    pdt::segmentDepth(depth, kK, shipped, std::nullopt, seg);
    const int s = seg.downsample;
    ASSERT_EQ(s, 2);
    int mismatches = 0;
    for (int r = 0; r < seg.points.rows; ++r) {
      for (int c = 0; c < seg.points.cols; ++c) {
        const float z = depth.at<float>(r * s, c * s);
        const cv::Vec3f p = seg.points.at<cv::Vec3f>(r, c);
        if (!(z > 0.0f && std::isfinite(z))) {
          mismatches += !(std::isnan(p[0]) && std::isnan(p[1]) && std::isnan(p[2]));
          continue;
        }
        const float x = (c * s - kK.cx) / kK.fx * z, y = (r * s - kK.cy) / kK.fy * z;
        mismatches += !(p[0] == x && p[1] == y && p[2] == z);
      }
    }
    EXPECT_EQ(mismatches, 0) << "width " << width;
  }
}

}  // namespace
