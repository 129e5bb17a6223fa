// Depth segmentation into candidate regions (paper section 3.1). Two modes:
//  - kPaper: the paper's eqs. 1-3 (static threshold times the complement of a local
//    multi-level Otsu border map on the depth-as-gray image); see segmentation_paper.cpp.
//  - kRobust (ours): floor and wall removal plus region growing that stops at depth
//    discontinuities larger than the Kinect's noise; see segmentation.cpp.
// Both work on a stride-subsampled image (`downsample`) and report labels at that working
// resolution; Blob extraction maps them back to full-resolution pixels.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "pdt/core/camera.h"
#include "pdt/core/floor_tracker.h"
#include "pdt/core/plane_fit.h"

namespace pdt {

enum class SegmentationMode { kPaper, kRobust };

struct PaperSegmentationParams {
  float static_threshold = 4.5f;  // m: T_static of eq. 2 (default 4.5; the paper gives none)
  int tiles_x = 8;                // local Otsu tiles across the working image (default 8)
  int tiles_y = 6;                // ... and down (default 6)
  int levels = 3;                 // Otsu thresholds per tile, i.e. levels + 1 depth classes
  float min_class_entropy = 1.5f; // bits: a class with a flatter-than-this histogram is not split
  int min_tile_pixels = 50;       // valid pixels a tile needs to get thresholds of its own
};

struct RobustSegmentationParams {
  float max_depth = 8.0f;      // m: farther pixels are ignored (default 8)
  // Neighbours join one region if |z1 - z2| <= edge_k * sigma_z(z) + edge_c.
  float edge_k = 3.0f;         // no unit (default 3)
  float edge_c = 0.03f;        // m (default 0.03 at downsample 2)
  // Pixels up to this many working pixels apart, with only pixels without a depth reading
  // between them, are neighbours too (same test): a line of dropout across a chin or a belt
  // does not cut a body in two. 0 = off (default 0).
  int bridge_invalid = 0;
  // Pixels lower than floor_margin + floor_sigmas * sigma_z(d) above the floor are floor.
  float floor_margin = 0.05f;  // m (default 0.05)
  float floor_sigmas = 2.0f;   // (default 2)
  WallParams walls;
};

struct SegmentationParams {
  SegmentationMode mode = SegmentationMode::kRobust;
  int downsample = 2;          // stride of the working image (2: 640x480 -> 320x240)
  // > 0: the stride is chosen per image so the working image is about this wide, columns
  // (320: 640x480 -> stride 2, 1280x960 -> 4), and `downsample` is ignored. The working
  // pixel then covers the same angle at any resolution, so the thresholds in working pixels
  // (min_region_pixels, the edge model) mean the same and the cost does not grow with the
  // pixel count. 0: `downsample` as given (default 0).
  int working_width = 0;
  int min_region_pixels = 25;  // working-resolution pixels; smaller regions are dropped
  PaperSegmentationParams paper;
  RobustSegmentationParams robust;
  FloorParams floor;
  FloorTrackerParams floor_tracking;
};

// The stride segmentDepth uses for an image `width` columns wide (see working_width).
int workingStride(const SegmentationParams& params, int width);

// Region growing's per-row arrays (segmentation.cpp growRegions), one working row each.
struct RegionRowScratch {
  std::vector<float> z, z_up;               // this row's and the row above's depth
  std::vector<uint8_t> join_left, join_up;  // 1 where a pixel joins its left / upper neighbour
  std::vector<int> start, start_up;         // first pixel of each kept pixel's run
  void resize(int cols) {
    const size_t n = static_cast<size_t>(cols);
    z.resize(n);
    z_up.resize(n);
    join_left.resize(n);
    join_up.resize(n);
    start.resize(n);
    start_up.resize(n);
  }
};

// Per-frame working images of the robust mode, kept in the result so that a caller that
// segments every frame reuses them. Allocated afresh, each is a working image's worth of
// memory that glibc may return to the kernel and fault in, zeroed, on the next frame:
// whether it does depends on the allocator's state (pdt_offline shows no extra page faults;
// a small benchmark process did), so the buffers do not leave it to chance.
struct SegmentationScratch {
  std::vector<int> union_find;  // region growing's parent per pixel
  RegionRowScratch rows;
  std::vector<std::pair<int, int>> runs;  // region growing's runs: first pixel, length
  std::vector<int> region_pixels;  // pixels per region as region growing numbers them
  cv::Mat keep, wall;           // candidate and wall masks
  WallScratch walls;
};

struct SegmentationResult {
  cv::Mat labels;       // CV_32SC1 at working resolution: 0 = none, 1..num_regions
  int num_regions = 0;
  cv::Mat points;       // CV_32FC3 optical-frame points at working resolution, NaN invalid
  int downsample = 1;
  cv::Size full_size;   // size of the input depth image
  CameraIntrinsics intrinsics;  // of the full-resolution image
  FloorEstimate floor;  // estimated or from the mounting; kNone if neither
  FloorTrackStatus floor_status;  // how `floor` came about (FloorTracker)
  int floor_pixels = 0; // working pixels removed as floor (robust mode)
  int wall_pixels = 0;  // working pixels removed as wall (robust mode)
  SegmentationScratch scratch;  // the robust mode's working buffers, reused by the next frame
};

// `depth`: CV_32FC1 metres, NaN (or <= 0) invalid, as toMetricDepth produces.
// `T_base_camera`: optional mounting (see floorFromMounting), the floor tracker's prior; the
// floor fitted in this image (params.floor.estimate) is fused with it by `tracker`, whose
// state carries over between frames (`stamp`, seconds); `prior_kind` says whether the prior
// is tf or camera.yaml (see FloorTracker). `out` buffers are reused.
// Throws std::invalid_argument on an empty or non-CV_32FC1 image or bad parameters.
void segmentDepth(const cv::Mat& depth, const CameraIntrinsics& intrinsics,
                  const SegmentationParams& params,
                  const std::optional<Eigen::Isometry3f>& T_base_camera, FloorTracker& tracker,
                  double stamp, SegmentationResult& out,
                  PriorKind prior_kind = PriorKind::kConfigured);

// A single frame with no history: as above with a fresh tracker.
void segmentDepth(const cv::Mat& depth, const CameraIntrinsics& intrinsics,
                  const SegmentationParams& params,
                  const std::optional<Eigen::Isometry3f>& T_base_camera, SegmentationResult& out);

// Rebuilds a SegmentationResult from its published parts (the labels image, the metric
// depth it came from and the floor), so that a later stage in another nodelet can run the
// blob filter (which needs the points to split blobs) without segmenting again. The points
// are those of the labelled pixels (label > 0), NaN elsewhere: all that extractBlobs and
// filterBlobs read.
// Throws std::invalid_argument when `labels` (CV_32SC1) does not match depth / downsample.
void restoreSegmentation(const cv::Mat& depth, const cv::Mat& labels,
                         const CameraIntrinsics& intrinsics, int downsample,
                         const FloorEstimate& floor, SegmentationResult& out);

// Paper mode on a prepared result (points, floor filled in): writes labels / num_regions.
void segmentPaper(const SegmentationParams& params, SegmentationResult& out);

// Relabels 1..n by descending size, dropping regions smaller than min_pixels; returns n.
int compactLabels(cv::Mat& labels, int max_label, int min_pixels);
// The same with the pixels of each label 0..max_label already counted (count.size() is
// max_label + 1).
int compactLabels(cv::Mat& labels, const std::vector<int>& count, int min_pixels);

}  // namespace pdt
