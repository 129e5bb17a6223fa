// Head-and-shoulders profile on rendered depth: a close person whose legs are below the
// image is found with and without a floor; furniture and poles of similar size are not.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "pdt/config/param_reader.h"
#include "pdt/config/pipeline_config.h"
#include "pdt/core/head_shoulders.h"
#include "pdt/core/segmentation.h"
#include "shipped_config.h"
#include "synthetic_depth.h"

namespace {

const pdt::CameraIntrinsics kK;

struct Seen {
  pdt::SegmentationResult seg;
  std::vector<pdt::Blob> blobs;
  cv::Mat depth;
};

Seen see(const pdt_test::Scene& scene, const Eigen::Isometry3f& mount, bool with_floor) {
  Seen s;
  s.depth = pdt_test::renderDepth(scene, kK, mount);
  pdt::SegmentationParams params;
  params.floor.estimate = with_floor;
  pdt::segmentDepth(s.depth, kK, params,
                    with_floor ? std::optional<Eigen::Isometry3f>(mount) : std::nullopt, s.seg);
  s.blobs = pdt::extractBlobs(s.seg);
  return s;
}

struct Case {
  const char* what;
  pdt_test::Scene scene;
};

// The blob nearest to the camera.
const pdt::Blob& nearest(const Seen& s) {
  size_t best = 0;
  for (size_t i = 1; i < s.blobs.size(); ++i) {
    if (s.blobs[i].centroid.z() < s.blobs[best].centroid.z()) best = i;
  }
  return s.blobs.at(best);
}

TEST(HeadShoulders, CloseUpperBodyWithAndWithoutAFloor) {
  const Eigen::Isometry3f mount = pdt::mountingTransform(1.5f, 0.0f);
  for (const float x : {0.8f, 1.0f, 1.2f}) {
    pdt_test::Scene scene;
    scene.addPerson(x, 0.0f, 1.75f);
    scene.addWall(4.0f);
    for (const bool floor : {true, false}) {
      const Seen s = see(scene, mount, floor);
      ASSERT_FALSE(s.blobs.empty());
      const pdt::Blob& b = nearest(s);
      const auto hs = pdt::headShoulders(s.depth, kK, s.seg.floor, b, {});
      EXPECT_TRUE(hs.person) << "x " << x << " floor " << floor << ": head " << hs.head_width
                             << " shoulders " << hs.shoulder_width << " top " << hs.top_height;
      // 5-95 % extents of a 0.2 m head and a 0.46 m torso, less the edge pixels.
      EXPECT_NEAR(hs.head_width, 0.19f, 0.04f);
      EXPECT_NEAR(hs.shoulder_width, 0.41f, 0.05f);
      if (floor) {
        EXPECT_NEAR(hs.top_height, 1.75f, 0.1f);
      }
    }
  }
}

TEST(HeadShoulders, FurnitureAndPolesAreNot) {
  // Looking down 15 deg from 1.3 m: the chair's backrest top is in view at 1.0 m.
  const Eigen::Isometry3f mount = pdt::mountingTransform(1.3f, 0.26f);
  std::vector<Case> cases(3);
  cases[0].what = "cabinet 0.5 m wide";
  cases[0].scene.boxes.push_back({{0.9f, -0.25f, 0.0f}, {1.3f, 0.25f, 1.8f}});
  cases[1].what = "pole with a lamp shade";
  cases[1].scene.cylinders.push_back({0.9f, 0.0f, 0.03f, 0.03f, 0.0f, 1.6f});
  cases[1].scene.cylinders.push_back({0.9f, 0.0f, 0.2f, 0.2f, 1.6f, 1.85f});
  cases[2].what = "chair: narrow backrest top, wide seat (top below a seated head)";
  cases[2].scene.boxes.push_back({{1.0f, -0.06f, 0.45f}, {1.05f, 0.06f, 0.95f}});
  cases[2].scene.boxes.push_back({{1.0f, -0.25f, 0.0f}, {1.4f, 0.25f, 0.6f}});
  for (const Case& c : cases) {
    pdt_test::Scene scene = c.scene;
    scene.addWall(4.0f);
    const Seen s = see(scene, mount, true);
    ASSERT_FALSE(s.blobs.empty()) << c.what;
    for (const pdt::Blob& b : s.blobs) {
      const auto hs = pdt::headShoulders(s.depth, kK, s.seg.floor, b, {});
      EXPECT_FALSE(hs.person) << c.what << ": head " << hs.head_width << " shoulders "
                              << hs.shoulder_width << " top " << hs.top_height;
    }
  }
}

TEST(HeadShoulders, AWholeBodyInViewIsLeftToHog) {
  // Feet in view: the whole-body classifiers apply; the profile layer stays out.
  pdt_test::Scene scene;
  scene.addPerson(3.0f, 0.0f, 1.75f);
  const Seen s = see(scene, pdt::mountingTransform(1.1f, 0.17f), true);
  ASSERT_FALSE(s.blobs.empty());
  pdt::HeadShouldersParams p;
  p.max_depth = 4.0f;
  EXPECT_FALSE(pdt::headShoulders(s.depth, kK, s.seg.floor, nearest(s), p).person);
  p.require_cut_bottom = false;
  EXPECT_TRUE(pdt::headShoulders(s.depth, kK, s.seg.floor, nearest(s), p).person);
}

// A couch 0.8 m deep and 2 m wide (seat 0.45 m, back 0.9 m) at 2.1-2.9 m, seen from a
// robot camera at 1.1 m pitched 10 deg; the seated person's thighs, back and arms touch it.
pdt_test::Scene couch() {
  pdt_test::Scene scene;
  scene.boxes.push_back({{2.1f, -1.0f, 0.0f}, {2.9f, 1.0f, 0.45f}});
  scene.boxes.push_back({{2.7f, -1.0f, 0.0f}, {2.9f, 1.0f, 0.9f}});
  scene.addWall(4.0f);
  return scene;
}

// The blob a segmentation makes of a person touching the couch: everything at the couch's
// depths (built here, so that the test is of the profile, not of the segmentation).
pdt::Blob couchBlob() {
  pdt::Blob b;
  b.bbox = cv::Rect(0, 0, 640, 480);  // renderDepth's image
  b.depth_min = 2.1f;
  b.depth_max = 2.9f;
  b.centroid = Eigen::Vector3f(0.0f, 0.0f, 2.5f);
  return b;
}

TEST(HeadShoulders, SeatedPersonMergedWithACouchIsFoundAtItsHead) {
  const pdt::HeadShouldersParams p = pdt_test::shippedConfig().detector.head_shoulders;
  ASSERT_GT(p.peak_window, 0.0f) << "the shipped config measures peaks";
  const Eigen::Isometry3f mount = pdt::mountingTransform(1.1f, 0.17f);
  for (const float y : {-0.5f, 0.0f, 0.4f}) {
    pdt_test::Scene scene = couch();
    scene.addPerson(2.45f, y, 0.8f, 0.13f, 0.21f, 0.45f);  // head top 1.25 m
    const Seen s = see(scene, mount, true);
    const pdt::Blob b = couchBlob();
    const auto whole = pdt::headShoulders(s.depth, kK, s.seg.floor, b, p);
    EXPECT_FALSE(whole.person) << "y " << y << ": the couch's back is in the shoulder band";
    const auto peaks = pdt::headShouldersPeaks(s.depth, kK, s.seg.floor, b, p);
    ASSERT_EQ(peaks.size(), 1u) << "y " << y;
    const Eigen::Vector3f at = mount * peaks[0].centroid;
    EXPECT_NEAR(at.y(), y, 0.1f);
    EXPECT_NEAR(at.x(), 2.45f, 0.25f);
    EXPECT_NEAR(peaks[0].profile.top_height, 1.25f, 0.06f);
  }
}

TEST(HeadShoulders, FlatTopsHaveNoPeakPerson) {
  const pdt::HeadShouldersParams p = pdt_test::shippedConfig().detector.head_shoulders;
  const Eigen::Isometry3f mount = pdt::mountingTransform(1.1f, 0.17f);
  std::vector<Case> cases(4);
  cases[0].what = "the couch alone";
  cases[0].scene = couch();
  cases[1].what = "a cabinet 1.2 m high beside the couch";
  cases[1].scene = couch();
  cases[1].scene.boxes.push_back({{2.4f, 1.0f, 0.0f}, {2.9f, 1.6f, 1.2f}});
  cases[2].what = "a box 0.5 m wide on the couch (wider than any head)";
  cases[2].scene = couch();
  cases[2].scene.boxes.push_back({{2.5f, -0.25f, 0.45f}, {2.7f, 0.25f, 1.25f}});
  cases[3].what = "a person standing at the couch, the head above the image";
  cases[3].scene = couch();
  cases[3].scene.addPerson(2.3f, 0.0f, 2.6f);  // 2.6 m: the head is out of view
  for (const Case& c : cases) {
    const Seen s = see(c.scene, mount, true);
    const auto peaks = pdt::headShouldersPeaks(s.depth, kK, s.seg.floor, couchBlob(), p);
    EXPECT_TRUE(peaks.empty()) << c.what << ": " << peaks.size() << " peaks, head "
                               << peaks.front().profile.head_width << " top "
                               << peaks.front().profile.top_height;
  }
}

TEST(HeadShoulders, ZeroContourBinIsAConfigurationError) {
  const std::string path = ::testing::TempDir() + "pdt_peak_bin.yaml";
  std::ofstream(path) << "head_shoulders:\n  peak_window: 0.4\n  peak_bin: 0.0\n";
  EXPECT_THROW(pdt::loadPersonDetectorParams(pdt::YamlParams({path})), std::invalid_argument);
  std::remove(path.c_str());
}

}  // namespace
