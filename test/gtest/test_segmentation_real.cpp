// Segmentation + blob filter on real Kinect frames (PCL's five_people and a desk scene).
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "pcd_frame.h"
#include "region_oracle.h"
#include "shipped_config.h"
#include "pdt/core/blob_filter.h"

namespace {

const std::vector<Eigen::Vector3f> kFivePeople = {
    {-0.92f, 0.20f, 2.17f}, {-0.60f, 0.22f, 2.42f}, {0.12f, 0.16f, 2.88f},
    {0.47f, 0.20f, 2.64f},  {0.76f, 0.23f, 1.93f}};

bool loadOrSkip(const std::string& name, pdt_test::PcdFrame& frame) {
  return pdt_test::loadPcdFrame(pdt_test::sharedDataDir() + "/real/" + name, frame);
}

void printBlobs(const char* tag, const pdt::BlobFilterResult& res) {
  for (const auto& b : res.accepted) {
    std::printf("[%s] accepted id=%u c=(%.2f %.2f %.2f) w=%.2f h=%.2f top=%.2f area=%.2f bbox=%d,%d %dx%d\n",
                tag, b.id, b.centroid.x(), b.centroid.y(), b.centroid.z(), b.width, b.height,
                b.top_height, b.area, b.bbox.x, b.bbox.y, b.bbox.width, b.bbox.height);
  }
  for (const auto& r : res.rejected) {
    const auto& b = r.blob;
    if (b.area < 0.03f) continue;  // keep the log readable
    std::printf("[%s] rejected (%s) c=(%.2f %.2f %.2f) w=%.2f h=%.2f top=%.2f area=%.2f\n", tag,
                pdt::toString(r.reason), b.centroid.x(), b.centroid.y(), b.centroid.z(), b.width,
                b.height, b.top_height, b.area);
  }
}

// Maximum bipartite matching of expected centres to accepted blobs within `gate` metres.
int matchedCentres(const std::vector<Eigen::Vector3f>& centres, const std::vector<pdt::Blob>& blobs,
                   float gate) {
  std::vector<int> owner(blobs.size(), -1);
  std::function<bool(size_t, std::vector<bool>&)> augment = [&](size_t i, std::vector<bool>& seen) {
    for (size_t j = 0; j < blobs.size(); ++j) {
      if (seen[j] || (blobs[j].centroid - centres[i]).norm() > gate) continue;
      seen[j] = true;
      if (owner[j] < 0 || augment(owner[j], seen)) {
        owner[j] = static_cast<int>(i);
        return true;
      }
    }
    return false;
  };
  int n = 0;
  for (size_t i = 0; i < centres.size(); ++i) {
    std::vector<bool> seen(blobs.size(), false);
    n += augment(i, seen) ? 1 : 0;
  }
  return n;
}

// The shipped segmentation and blob filter (config/*.yaml), with the configured mounting as
// the prior, as the runner has it for a bag without tf. `mode` is the one deviation: both
// modes are measured.
pdt::BlobFilterResult run(const cv::Mat& depth, pdt::SegmentationMode mode,
                          pdt::SegmentationResult& seg) {
  const pdt::PipelineConfig c = pdt_test::shippedConfig();
  pdt::SegmentationParams params = c.detector.segmentation;
  params.mode = mode;
  pdt::segmentDepth(depth, pdt::CameraIntrinsics{}, params, c.camera.mounting(), seg);
  return pdt::filterBlobs(seg, c.detector.filter);
}

void printFloor(const char* tag, const pdt::SegmentationResult& seg) {
  const auto& f = seg.floor;
  std::printf("[%s] floor source=%d n=(%.4f %.4f %.4f) offset=%.3f inliers=%d regions=%d "
              "floor_px=%d wall_px=%d\n", tag, static_cast<int>(f.source), f.plane.normal.x(),
              f.plane.normal.y(), f.plane.normal.z(), f.plane.offset, f.inliers, seg.num_regions,
              seg.floor_pixels, seg.wall_pixels);
}

TEST(SegmentationReal, FivePeopleRobustCoversAllFive) {
  pdt_test::PcdFrame frame;
  if (!loadOrSkip("five_people.pcd", frame)) {
    PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
  }
  if (const char* dump = std::getenv("PDT_DUMP_DEPTH_RAW")) {  // input for the benchmark
    cv::Mat mm;
    frame.depth.convertTo(mm, CV_16UC1, 1000.0);  // NaN converts to 0 = invalid
    std::FILE* f = std::fopen(dump, "wb");
    ASSERT_NE(f, nullptr) << dump;
    std::fwrite(mm.data, 2, mm.total(), f);
    std::fclose(f);
  }
  pdt::SegmentationResult seg;
  const pdt::BlobFilterResult res = run(frame.depth, pdt::SegmentationMode::kRobust, seg);
  printFloor("robust", seg);
  printBlobs("robust", res);
  // PCL's test uses the ground plane (-0.0104, 0.9970, 0.0766, -1.266) (normal down).
  ASSERT_TRUE(seg.floor.valid());
  EXPECT_GT(seg.floor.plane.normal.dot(Eigen::Vector3f(0.0104f, -0.9970f, -0.0766f)), 0.995f);
  EXPECT_NEAR(seg.floor.plane.offset, 1.266f, 0.08f);
  const int matched = matchedCentres(kFivePeople, res.accepted, 0.3f);
  std::printf("[robust] %d of 5 people matched, %zu accepted, %zu extra\n", matched,
              res.accepted.size(), res.accepted.size() - matched);
  EXPECT_EQ(matched, 5);
}

TEST(SegmentationReal, FivePeoplePaperModeReport) {
  pdt_test::PcdFrame frame;
  if (!loadOrSkip("five_people.pcd", frame)) {
    PDT_REQUIRE_SHARED_DATA("five_people.pcd not found");
  }
  pdt::SegmentationResult seg;
  const pdt::BlobFilterResult res = run(frame.depth, pdt::SegmentationMode::kPaper, seg);
  printFloor("paper", seg);
  printBlobs("paper", res);
  const int matched = matchedCentres(kFivePeople, res.accepted, 0.3f);
  std::printf("[paper] %d of 5 people matched, %zu accepted\n", matched, res.accepted.size());
  EXPECT_GT(seg.num_regions, 0);  // report only: the paper mode is not held to the bar
}

TEST(SegmentationReal, DeskSceneFewCandidates) {
  pdt_test::PcdFrame frame;
  if (!loadOrSkip("no_people_desk.pcd", frame)) {
    PDT_REQUIRE_SHARED_DATA("no_people_desk.pcd not found");
  }
  for (const auto mode : {pdt::SegmentationMode::kRobust, pdt::SegmentationMode::kPaper}) {
    pdt::SegmentationResult seg;
    const pdt::BlobFilterResult res = run(frame.depth, mode, seg);
    const char* tag = mode == pdt::SegmentationMode::kRobust ? "desk robust" : "desk paper";
    printFloor(tag, seg);
    printBlobs(tag, res);
    std::printf("[%s] %zu accepted (all false positives)\n", tag, res.accepted.size());
    if (mode == pdt::SegmentationMode::kRobust) {
      EXPECT_LE(res.accepted.size(), 1u);
    }
  }
}

// The run-based region growing gives the labels of plain pixel-by-pixel union-find
// (region_oracle.h) on real frames, with the shipped bridge over pixels without depth,
// without it, and with a wider one.
TEST(SegmentationReal, RegionGrowingMatchesPixelByPixel) {
  const pdt::PipelineConfig c = pdt_test::shippedConfig();
  for (const char* name : {"five_people.pcd", "no_people_desk.pcd", "office_no_people.pcd"}) {
    pdt_test::PcdFrame frame;
    if (!loadOrSkip(name, frame)) PDT_REQUIRE_SHARED_DATA(std::string(name) + " not found");
    for (const int bridge : {c.detector.segmentation.robust.bridge_invalid, 0, 3}) {
      pdt::SegmentationParams params = c.detector.segmentation;
      params.robust.bridge_invalid = bridge;
      pdt::SegmentationResult seg;
      pdt::segmentDepth(frame.depth, pdt::CameraIntrinsics{}, params, c.camera.mounting(), seg);
      const cv::Mat expected = pdt_test::growRegionsPixelByPixel(seg, params);
      ASSERT_GT(seg.num_regions, 2) << name;
      EXPECT_EQ(cv::countNonZero(seg.labels != expected), 0) << name << " bridge " << bridge;
    }
  }
}

}  // namespace
