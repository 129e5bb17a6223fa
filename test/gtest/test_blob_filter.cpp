// Blob statistics and the human-statistics blob filter on synthetic scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "pdt/core/blob_filter.h"
#include "shipped_config.h"
#include "synthetic_depth.h"

namespace {

const pdt::CameraIntrinsics kK;
const Eigen::Isometry3f kMount = pdt::mountingTransform(1.0f, 0.0f);

pdt::BlobFilterResult filterScene(const pdt_test::Scene& scene, bool walls = true,
                                  const pdt::BlobFilterParams& filter = {}) {
  pdt::SegmentationParams params;
  params.robust.walls.enabled = walls;
  pdt::SegmentationResult seg;
  pdt::segmentDepth(pdt_test::renderDepth(scene, kK, kMount), kK, params, kMount, seg);
  return pdt::filterBlobs(seg, filter);
}

// The reason the largest blob got, kNone if it was accepted (largest by visible area).
pdt::BlobRejection largestVerdict(const pdt::BlobFilterResult& res) {
  float best = -1.0f;
  pdt::BlobRejection why = pdt::BlobRejection::kNone;
  for (const auto& b : res.accepted) {
    if (b.area > best) { best = b.area; why = pdt::BlobRejection::kNone; }
  }
  for (const auto& r : res.rejected) {
    if (r.blob.area > best) { best = r.blob.area; why = r.reason; }
  }
  return why;
}

TEST(BlobStatistics, BoxOfKnownSize) {
  pdt_test::Scene scene;
  scene.floor = false;
  // Front face 0.5 m wide, 1.0 m tall at 3 m, centred on the optical axis (camera at 1 m).
  scene.boxes.push_back({{3.0f, -0.25f, 0.5f}, {3.3f, 0.25f, 1.5f}});
  pdt::SegmentationParams params;
  pdt::SegmentationResult seg;
  pdt::segmentDepth(pdt_test::renderDepth(scene, kK, kMount), kK, params, kMount, seg);
  const std::vector<pdt::Blob> blobs = pdt::extractBlobs(seg);
  ASSERT_EQ(blobs.size(), 1u);
  const pdt::Blob& b = blobs[0];
  EXPECT_NEAR(b.width, 0.5f, 0.02f);
  EXPECT_NEAR(b.height, 1.0f, 0.02f);
  EXPECT_NEAR(b.centroid.x(), 0.0f, 0.02f);
  EXPECT_NEAR(b.centroid.y(), 0.0f, 0.02f);
  EXPECT_NEAR(b.centroid.z(), 3.0f, 0.02f);
  EXPECT_NEAR(b.top_height, 1.5f, 0.02f);
  EXPECT_NEAR(b.depth_min, 3.0f, 0.01f);
  EXPECT_NEAR(b.area, 0.5f, 0.03f);
  // bbox: 0.5 m at 3 m is 87.5 px wide, 1.0 m is 175 px tall, around the principal point.
  EXPECT_NEAR(b.bbox.width, 87.5, 3.0);
  EXPECT_NEAR(b.bbox.height, 175.0, 3.0);
  EXPECT_NEAR(b.bbox.x + 0.5 * b.bbox.width, 319.5, 2.0);
}

TEST(BlobFilter, AcceptsStandingPerson) {
  pdt_test::Scene scene;
  scene.addPerson(3.0f, 0.0f, 1.75f);
  const auto res = filterScene(scene);
  ASSERT_EQ(res.accepted.size(), 1u);
  EXPECT_NEAR(res.accepted[0].top_height, 1.75f, 0.05f);
}

TEST(BlobFilter, AcceptsTorsoOnlyBehindACounter) {
  pdt_test::Scene scene;
  scene.addPerson(3.5f, 0.0f, 1.8f);
  scene.boxes.push_back({{2.4f, -1.0f, 0.0f}, {2.8f, 1.0f, 1.1f}});  // counter hides the legs
  const auto res = filterScene(scene);
  ASSERT_EQ(res.accepted.size(), 1u);
  EXPECT_LT(res.accepted[0].height, 0.8f);
  EXPECT_GT(res.accepted[0].bottom_height, 1.0f);
}

TEST(BlobFilter, AcceptsSeatedPerson) {
  pdt_test::Scene scene;
  scene.addPerson(3.0f, 0.0f, 0.85f, 0.15f, 0.23f, 0.45f);     // trunk + head, top 1.30 m
  scene.boxes.push_back({{2.55f, -0.25f, 0.0f}, {2.85f, 0.25f, 0.45f}});  // shins and seat
  const auto res = filterScene(scene);
  ASSERT_GE(res.accepted.size(), 1u);
  EXPECT_NEAR(res.accepted[0].top_height, 1.30f, 0.05f);
}

TEST(BlobFilter, RejectsWallCouchTableClutter) {
  pdt_test::Scene wall;
  wall.addWall(3.0f, -1.5f, 1.5f);
  EXPECT_NE(largestVerdict(filterScene(wall, false)), pdt::BlobRejection::kNone);
  EXPECT_TRUE(filterScene(wall, true).accepted.empty());

  pdt_test::Scene couch;  // seat 0.45 m, backrest to 0.85 m, 2 m wide
  couch.boxes.push_back({{3.0f, -1.0f, 0.0f}, {3.9f, 1.0f, 0.45f}});
  couch.boxes.push_back({{3.7f, -1.0f, 0.0f}, {3.9f, 1.0f, 0.85f}});
  const auto couch_res = filterScene(couch);
  EXPECT_TRUE(couch_res.accepted.empty());
  std::printf("couch: %s\n", pdt::toString(largestVerdict(couch_res)));

  pdt_test::Scene table;
  table.boxes.push_back({{2.5f, -0.6f, 0.72f}, {3.3f, 0.6f, 0.76f}});
  table.boxes.push_back({{2.55f, -0.55f, 0.0f}, {2.6f, -0.5f, 0.72f}});  // a leg
  EXPECT_TRUE(filterScene(table).accepted.empty());

  pdt_test::Scene clutter;
  clutter.boxes.push_back({{2.0f, -0.2f, 0.0f}, {2.3f, 0.1f, 0.3f}});
  clutter.boxes.push_back({{2.5f, 0.4f, 0.0f}, {2.7f, 0.6f, 0.6f}});
  EXPECT_TRUE(filterScene(clutter).accepted.empty());
}

TEST(BlobFilter, SplitsTwoPeopleShoulderToShoulder) {
  pdt_test::Scene scene;
  scene.addPerson(3.0f, 0.22f, 1.78f);
  scene.addPerson(3.0f, -0.22f, 1.70f);  // same depth, touching: one region
  pdt::SegmentationParams params;
  pdt::SegmentationResult seg;
  pdt::segmentDepth(pdt_test::renderDepth(scene, kK, kMount), kK, params, kMount, seg);
  const std::vector<pdt::Blob> whole = pdt::extractBlobs(seg);
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_GT(whole[0].width, 0.8f);
  const auto res = pdt::filterBlobs(seg, pdt::BlobFilterParams{});
  EXPECT_EQ(res.split_blobs, 1);
  ASSERT_EQ(res.accepted.size(), 2u);
  // Optical x = -base y: one blob near each person.
  const float x0 = res.accepted[0].centroid.x(), x1 = res.accepted[1].centroid.x();
  EXPECT_NEAR(std::min(x0, x1), -0.22f, 0.06f);
  EXPECT_NEAR(std::max(x0, x1), 0.22f, 0.06f);
}

TEST(BlobFilter, OnePersonIsNotSplit) {
  pdt_test::Scene scene;
  scene.addPerson(3.0f, 0.0f, 1.75f, 0.13f, 0.32f);  // broad, 0.64 m: wider than split_width
  const auto res = filterScene(scene);
  EXPECT_EQ(res.split_blobs, 0);
  EXPECT_EQ(res.accepted.size(), 1u);
}

// The shipped filter (config/blob_filter.yaml, shelf cut on) on a scene, walls on or off.
pdt::BlobFilterResult filterShipped(const pdt_test::Scene& scene, bool walls) {
  return filterScene(scene, walls, pdt_test::shippedConfig().detector.filter);
}

// A person standing against a sideboard, its front in line with them, joins it in depth: one
// blob 1.8 m wide (too small a plane for a wall). The shelf cut gives the person back as a
// blob of a person's width; the sideboard alone is rejected. Walls are off: the sideboard's
// front and the person's share one vertical plane, wide enough for the wall finder to take
// both, and this test is about the filter's cut.
TEST(BlobFilter, ShelfCutSeparatesAPersonFromTheSideboardTheyStandAgainst) {
  pdt_test::Scene scene;
  scene.addPerson(3.0f, 0.0f, 1.75f);
  scene.boxes.push_back({{2.95f, 0.2f, 0.0f}, {3.5f, 1.6f, 0.85f}});  // sideboard, touching
  pdt::BlobFilterParams off = pdt_test::shippedConfig().detector.filter;
  ASSERT_GT(off.split_shelf_width, 0.0f) << "the shipped config has the shelf cut off";
  off.split_shelf_width = 0.0f;
  const auto whole = filterScene(scene, false, off);
  ASSERT_EQ(whole.accepted.size(), 1u);
  EXPECT_GT(whole.accepted[0].width, 1.5f);  // the test's premise: person and sideboard are one
  EXPECT_EQ(whole.split_blobs, 0);

  const auto cut = filterShipped(scene, false);
  EXPECT_EQ(cut.split_blobs, 1);
  ASSERT_EQ(cut.accepted.size(), 1u);
  const float reach = pdt_test::shippedConfig().detector.filter.split_shelf_reach;
  EXPECT_LT(cut.accepted[0].width, 2.0f * reach + 0.05f);
  // The 0.12 m of sideboard within split_shelf_reach of the head stays with the person.
  EXPECT_NEAR(cut.accepted[0].centroid.x(), 0.0f, 0.1f);
  EXPECT_NEAR(cut.accepted[0].top_height, 1.75f, 0.05f);
  const bool shelf_rejected =
      std::any_of(cut.rejected.begin(), cut.rejected.end(), [](const auto& r) {
        return r.reason == pdt::BlobRejection::kTopTooLow && r.blob.width > 0.8f;
      });
  EXPECT_TRUE(shelf_rejected);
}

// A person seated side-on: the thighs reach ~0.6 m from the back at seat height, lower than
// any head, but not as far as split_shelf_width beyond split_shelf_reach. Nothing is cut.
TEST(BlobFilter, ShelfCutKeepsTheLegsOfAPersonSeatedSideOn) {
  pdt_test::Scene scene;
  scene.addPerson(3.0f, 0.0f, 0.85f, 0.15f, 0.15f, 0.45f);               // trunk + head, top 1.30
  scene.boxes.push_back({{2.9f, -0.65f, 0.42f}, {3.1f, 0.0f, 0.58f}});  // thighs, sideways
  scene.boxes.push_back({{2.9f, -0.65f, 0.0f}, {3.1f, -0.55f, 0.42f}});  // shins
  const auto res = filterShipped(scene, true);
  EXPECT_EQ(res.split_blobs, 0);
  ASSERT_EQ(res.accepted.size(), 1u);
  EXPECT_GT(res.accepted[0].width, 0.7f);
}

// After a split only the split blob and its parts are measured again: every blob the filter
// returns equals the one a full extractBlobs gives on the relabelled segmentation.
TEST(BlobFilter, SplitBlobsAreMeasuredAsAFullExtractWould) {
  pdt_test::Scene scene;
  scene.addPerson(3.0f, 0.22f, 1.78f);
  scene.addPerson(3.0f, -0.22f, 1.70f);  // split by the filter
  scene.addPerson(4.5f, 1.2f, 1.65f);    // kept whole
  scene.boxes.push_back({{2.5f, -1.6f, 0.0f}, {2.9f, -1.0f, 0.8f}});  // rejected
  pdt::SegmentationParams params;
  pdt::SegmentationResult seg;
  pdt::segmentDepth(pdt_test::renderDepth(scene, kK, kMount), kK, params, kMount, seg);
  const auto res = pdt::filterBlobs(seg, pdt::BlobFilterParams{});
  ASSERT_EQ(res.split_blobs, 1);
  const std::vector<pdt::Blob> full = pdt::extractBlobs(seg);
  ASSERT_EQ(res.accepted.size() + res.rejected.size(), full.size());
  std::vector<pdt::Blob> got(res.accepted.begin(), res.accepted.end());
  for (const auto& r : res.rejected) got.push_back(r.blob);
  for (const pdt::Blob& b : full) {
    const auto same = std::find_if(got.begin(), got.end(),
                                   [&](const pdt::Blob& g) { return g.label == b.label; });
    ASSERT_NE(same, got.end()) << "label " << b.label;
    EXPECT_EQ(same->bbox, b.bbox);
    EXPECT_EQ(same->centroid, b.centroid);
    EXPECT_EQ(same->width, b.width);
    EXPECT_EQ(same->height, b.height);
    EXPECT_EQ(same->point_count, b.point_count);
    EXPECT_EQ(same->area, b.area);
  }
}

// Blobs measured upstream (the segmentation stage's message) give the filter's own result;
// a list that does not match the labels is refused.
TEST(BlobFilter, MeasuredBlobsGiveTheSameResult) {
  pdt_test::Scene scene;
  scene.addPerson(3.0f, 0.22f, 1.78f);
  scene.addPerson(3.0f, -0.22f, 1.70f);
  scene.addPerson(4.5f, 1.2f, 1.65f);
  pdt::SegmentationParams params;
  pdt::SegmentationResult seg, again;
  pdt::segmentDepth(pdt_test::renderDepth(scene, kK, kMount), kK, params, kMount, seg);
  again = seg;
  again.labels = seg.labels.clone();
  const std::vector<pdt::Blob> measured = pdt::extractBlobs(seg);
  const auto own = pdt::filterBlobs(seg, pdt::BlobFilterParams{});
  const auto given = pdt::filterBlobs(again, pdt::BlobFilterParams{}, measured);
  ASSERT_EQ(given.accepted.size(), own.accepted.size());
  ASSERT_EQ(given.rejected.size(), own.rejected.size());
  EXPECT_EQ(given.split_blobs, own.split_blobs);
  for (size_t i = 0; i < own.accepted.size(); ++i) {
    EXPECT_EQ(given.accepted[i].bbox, own.accepted[i].bbox);
    EXPECT_EQ(given.accepted[i].width, own.accepted[i].width);
  }
  std::vector<pdt::Blob> short_list(measured.begin(), measured.end() - 1);
  EXPECT_THROW(pdt::filterBlobs(again, pdt::BlobFilterParams{}, short_list),
               std::invalid_argument);
}

}  // namespace
