// Depth conversion, segmentation (both modes) and the blob filter on arbitrary bytes, sizes
// and encodings, with the shipped segmentation and blob-filter configuration.
#include <stdexcept>

#include "fuzz_common.h"
#include "pdt/core/blob_filter.h"
#include "pdt/core/depth_image.h"
#include "pdt/core/floor_tracker.h"
#include "pdt/core/segmentation.h"

using namespace pdt;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  const PipelineConfig& cfg = fuzz::shippedConfig();
  const int width = in.ConsumeIntegralInRange(1, 160);
  const int height = in.ConsumeIntegralInRange(1, 120);
  const DepthEncoding encoding =
      in.ConsumeBool() ? DepthEncoding::kMillimeters16 : DepthEncoding::kMeters32;
  // Sometimes the Mat's type disagrees with the encoding: a documented invalid_argument.
  const bool mismatched = in.ConsumeIntegralInRange(0, 15) == 0;
  const bool as_mm = (encoding == DepthEncoding::kMillimeters16) != mismatched;
  SegmentationParams seg = cfg.detector.segmentation;
  seg.mode = in.ConsumeBool() ? SegmentationMode::kPaper : SegmentationMode::kRobust;
  const CameraIntrinsics k = fuzz::intrinsics(in, width, height);
  const std::optional<Eigen::Isometry3f> mount = fuzz::mounting(in);
  const cv::Mat raw = fuzz::image(in, width, height, as_mm ? CV_16UC1 : CV_32FC1);

  cv::Mat metric;
  try {
    const DepthStats st = toMetricDepth(raw, encoding, cfg.depth_range, metric);
    PDT_FUZZ_CHECK(!mismatched);
    PDT_FUZZ_CHECK(st.valid_pixels + st.invalid_pixels == width * height);
  } catch (const std::invalid_argument&) {
    PDT_FUZZ_CHECK(mismatched);
    return 0;
  }
  for (int v = 0; v < metric.rows; ++v) {
    for (int u = 0; u < metric.cols; ++u) {
      const float z = metric.at<float>(v, u);
      PDT_FUZZ_CHECK(std::isnan(z) ||
                     (z >= cfg.depth_range.min_depth && z <= cfg.depth_range.max_depth));
    }
  }

  FloorTracker tracker(seg.floor_tracking);
  SegmentationResult out;
  for (int frame = 0; frame < 2; ++frame) {  // the floor tracker's state carries over
    segmentDepth(metric, k, seg, mount, tracker, frame / 15.0, out);
    PDT_FUZZ_CHECK(out.num_regions >= 0);
    PDT_FUZZ_CHECK(out.labels.type() == CV_32SC1);
    double lo = 0, hi = 0;
    if (!out.labels.empty()) cv::minMaxLoc(out.labels, &lo, &hi);
    PDT_FUZZ_CHECK(lo >= 0 && hi <= out.num_regions);
    const BlobFilterResult blobs = filterBlobs(out, cfg.detector.filter);
    for (const Blob& b : blobs.accepted) {
      PDT_FUZZ_CHECK(b.centroid.allFinite());
      PDT_FUZZ_CHECK(b.bbox.x >= 0 && b.bbox.y >= 0 && b.bbox.x + b.bbox.width <= width &&
                     b.bbox.y + b.bbox.height <= height);
    }
  }
  return 0;
}
