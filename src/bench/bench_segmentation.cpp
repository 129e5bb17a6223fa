// Segmentation benchmark: median / p90 ms per 640x480 frame for the paper mode, the robust
// mode, robust + blob filter, and as the peer in the same run plain OpenCV full-frame
// connected components on the statically thresholded depth.
//
// Usage: pdt_bench_segmentation [depth.raw [width height]] [--frames N]
//   depth.raw: raw little-endian uint16 depth in millimetres, row-major (the PCD frames can
//   be dumped to this format by the real-frame gtest: PDT_DUMP_DEPTH_RAW=/tmp/five.raw
//   pdt_test_segmentation_real). Without a file, a synthetic corridor with five people is
//   ray-cast (test/gtest/synthetic_depth.h). The bench links pdt_core only.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "../../test/gtest/synthetic_depth.h"
#include "pdt/core/blob_filter.h"
#include "pdt/core/depth_image.h"

namespace {

bool loadRaw(const std::string& path, int w, int h, cv::Mat& depth) {
  std::ifstream f(path, std::ios::binary);
  cv::Mat raw(h, w, CV_16UC1);
  if (!f.read(reinterpret_cast<char*>(raw.data), static_cast<std::streamsize>(raw.total() * 2))) {
    return false;
  }
  pdt::toMetricDepth(raw, pdt::DepthEncoding::kMillimeters16, pdt::DepthRange{}, depth);
  return true;
}

cv::Mat syntheticCorridor() {
  pdt_test::Scene s;
  s.boxes.push_back({{0.5f, 1.6f, 0.0f}, {12.0f, 1.7f, 2.6f}});    // left wall
  s.boxes.push_back({{0.5f, -1.7f, 0.0f}, {12.0f, -1.6f, 2.6f}});  // right wall
  s.addWall(9.0f);
  s.addPerson(2.2f, 0.9f, 1.75f);
  s.addPerson(2.5f, 0.6f, 1.70f);
  s.addPerson(2.9f, -0.1f, 1.80f);
  s.addPerson(2.65f, -0.45f, 1.72f);
  s.addPerson(2.0f, -0.75f, 1.78f);
  return pdt_test::renderDepth(s, pdt::CameraIntrinsics{}, pdt::mountingTransform(1.27f, 0.0f),
                               {640, 480}, 8.0f);
}

void report(const char* name, std::vector<double> ms, const std::function<std::string()>& extra) {
  std::sort(ms.begin(), ms.end());
  std::printf("%-34s median %7.3f ms  p90 %7.3f ms  %s\n", name, ms[ms.size() / 2],
              ms[std::min(ms.size() - 1, ms.size() * 9 / 10)], extra().c_str());
}

std::vector<double> timeIt(int frames, const std::function<void()>& f) {
  std::vector<double> ms;
  f();  // warm-up: first-call allocations
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count());
  }
  return ms;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int w = 640, h = 480, frames = 200;
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) {
      frames = std::max(1, std::atoi(argv[++i]));
    } else {
      pos.emplace_back(argv[i]);
    }
  }
  if (!pos.empty()) path = pos[0];
  if (pos.size() >= 3) { w = std::atoi(pos[1].c_str()); h = std::atoi(pos[2].c_str()); }
  cv::Mat depth;
  if (!path.empty() && !loadRaw(path, w, h, depth)) {
    std::fprintf(stderr, "cannot read %dx%d uint16 depth from %s\n", w, h, path.c_str());
    return 1;
  }
  if (path.empty()) depth = syntheticCorridor();
  std::printf("input: %s (%dx%d), %d frames each\n",
              path.empty() ? "synthetic five-person corridor" : path.c_str(), depth.cols,
              depth.rows, frames);
  const pdt::CameraIntrinsics K;
  pdt::SegmentationResult seg;
  pdt::SegmentationParams paper, robust;
  paper.mode = pdt::SegmentationMode::kPaper;
  const pdt::BlobFilterParams fp;
  size_t accepted = 0;
  report("paper segmentation", timeIt(frames, [&] {
    pdt::segmentDepth(depth, K, paper, std::nullopt, seg);
  }), [&] { return "regions " + std::to_string(seg.num_regions); });
  report("paper segmentation + blob filter", timeIt(frames, [&] {
    pdt::segmentDepth(depth, K, paper, std::nullopt, seg);
    accepted = pdt::filterBlobs(seg, fp).accepted.size();
  }), [&] { return "accepted " + std::to_string(accepted); });
  report("robust segmentation", timeIt(frames, [&] {
    pdt::segmentDepth(depth, K, robust, std::nullopt, seg);
  }), [&] { return "regions " + std::to_string(seg.num_regions); });
  report("robust segmentation + blob filter", timeIt(frames, [&] {
    pdt::segmentDepth(depth, K, robust, std::nullopt, seg);
    accepted = pdt::filterBlobs(seg, fp).accepted.size();
  }), [&] { return "accepted " + std::to_string(accepted); });
  // Peer: what plain OpenCV costs at full resolution (threshold + 8-connected components).
  cv::Mat mask, labels, stats, centroids;
  int n = 0;
  report("peer: cv threshold + CCwithStats", timeIt(frames, [&] {
    cv::inRange(depth, cv::Scalar(0.5), cv::Scalar(paper.paper.static_threshold), mask);
    n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  }), [&] { return "components " + std::to_string(n - 1); });
  return 0;
}
