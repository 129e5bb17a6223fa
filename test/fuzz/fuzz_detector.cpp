// The whole detector (segmentation, blob filter, HOG, Haar fallback, head-and-shoulders)
// with the shipped configuration on arbitrary depth/colour pairs, camera models and
// mountings, two frames in a row.
#include <cmath>
#include <memory>

#include "fuzz_common.h"
#include "pdt/core/depth_image.h"
#include "pdt/core/person_detector.h"

using namespace pdt;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // One detector for all inputs (loading the SVMs and the cascade costs ~50 ms); each input
  // starts at stamp 0, a jump backwards that restarts the floor tracker from its prior, so
  // inputs do not depend on each other.
  static const std::unique_ptr<PersonDetector> detector = [] {
    PersonDetectorParams p = fuzz::shippedConfig().detector;
    p.haar.asynchronous = false;  // deterministic: the cascade runs in this thread
    return std::make_unique<PersonDetector>(p);
  }();
  FuzzedDataProvider in(data, size);
  const int width = in.ConsumeIntegralInRange(1, 160);
  const int height = in.ConsumeIntegralInRange(1, 120);
  const CameraIntrinsics k = fuzz::intrinsics(in, width, height);
  const std::optional<Eigen::Isometry3f> mount = fuzz::mounting(in);
  const bool mm = in.ConsumeBool();
  const cv::Mat raw = fuzz::image(in, width, height, mm ? CV_16UC1 : CV_32FC1);
  const cv::Mat bgr = fuzz::image(in, width, height, CV_8UC3);
  cv::Mat depth;
  toMetricDepth(raw, mm ? DepthEncoding::kMillimeters16 : DepthEncoding::kMeters32,
                fuzz::shippedConfig().depth_range, depth);

  static uint64_t frame_id = 0;  // must increase across inputs (the Haar bookkeeping)
  for (int frame = 0; frame < 2; ++frame) {
    const PersonDetectionResult r =
        detector->detect(bgr, depth, k, mount, frame_id++, frame / 15.0);
    for (const PersonDetection& p : r.persons) {
      PDT_FUZZ_CHECK(p.position_camera.allFinite() && p.position_camera.z() > 0.0f);
      PDT_FUZZ_CHECK(p.position_base.allFinite());
      PDT_FUZZ_CHECK(p.covariance.allFinite());
      PDT_FUZZ_CHECK(p.bbox.width > 0 && p.bbox.height > 0);
    }
    PDT_FUZZ_CHECK(r.hog.size() == r.blobs.accepted.size());
  }
  return 0;
}
