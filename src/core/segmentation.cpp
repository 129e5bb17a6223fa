// Robust (our) depth segmentation, and the steps both modes share.
//
// Robust mode, in order, on the stride-subsampled cloud:
//  1. Floor: a RANSAC plane on the lower image rows whose normal is near camera -y and which
//     lies 0.2-2.5 m below the camera (fitFloor), fused over time with the mounting prior by
//     the FloorTracker. Pixels within floor_margin + 2 sigma_z(d) of it are cut, which also
//     detaches the feet of people from the floor.
//  2. Walls: up to four vertical RANSAC planes; only connected inlier pieces larger than
//     any group of people (area / width / height limits in WallParams) are cut. A person
//     touching a wall keeps everything more than ~3 cm + 2 sigma_z in front of it, i.e.
//     the body, since a torso is 20-30 cm deep.
//  3. Region growing (union-find over 4-neighbours): two neighbours join only if their depth
//     difference is within edge_k * sigma_z(d) + edge_c. People side by side 20-30 cm apart
//     in depth differ by far more than that (3 sigma = 4 cm at 3 m) and split there.
#include "pdt/core/segmentation.h"

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "pdt/core/union_find.h"

namespace pdt {

namespace {

void validate(const cv::Mat& depth, const SegmentationParams& p) {
  if (depth.empty()) throw std::invalid_argument("segmentDepth: empty depth image");
  if (depth.type() != CV_32FC1) {
    throw std::invalid_argument("segmentDepth: depth must be CV_32FC1 metres");
  }
  if (p.downsample < 1 || p.downsample > 16) {
    throw std::invalid_argument("segmentDepth: downsample must be in [1, 16]");
  }
}

// `only_labelled` (CV_32SC1 at the working size, or null): points only where it is > 0,
// NaN elsewhere.
void buildPoints(const cv::Mat& depth, const CameraIntrinsics& K, int s, cv::Mat& points,
                 const cv::Mat* only_labelled = nullptr) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  points.create((depth.rows + s - 1) / s, (depth.cols + s - 1) / s, CV_32FC3);
  // x / z per column, once per image instead of a division per pixel (same value).
  std::vector<float> x_per_z(static_cast<size_t>(points.cols));
  for (int c = 0; c < points.cols; ++c) x_per_z[c] = (c * s - K.cx) / K.fx;
  const float inf = std::numeric_limits<float>::infinity();
  const int cols = points.cols;
  const float* xz = x_per_z.data();
  for (int r = 0; r < points.rows; ++r) {
    const float* d = depth.ptr<float>(r * s);
    float* o = points.ptr<float>(r);
    const float y_per_z = (r * s - K.cy) / K.fy;
    const int* l = only_labelled ? only_labelled->ptr<int>(r) : nullptr;
    // The label test is hoisted out of the plain case's loop. (GCC does not vectorise put()'s
    // loop, even written with selects; the stride-2 path below does it by hand.)
    const auto put = [&](int c, float z) {
      const bool valid = (z > 0.0f) & (z < inf);  // std::isfinite(z) && z > 0
      const float x = xz[c] * z, y = y_per_z * z;
      o[3 * c] = valid ? x : nan;
      o[3 * c + 1] = valid ? y : nan;
      o[3 * c + 2] = valid ? z : nan;
    };
    if (l) {
      for (int c = 0; c < cols; ++c) put(c, l[c] <= 0 ? nan : d[c * s]);
      continue;
    }
    int c = 0;
#if CV_SIMD128
    if (s == 2) {
      // Four points at a time (the shipped stride): every other depth pixel by a
      // deinterleaving load, the same products as put(), NaN where put() writes it.
      const cv::v_float32x4 zero = cv::v_setzero_f32(), vinf = cv::v_setall_f32(inf),
                            vnan = cv::v_setall_f32(nan), yz = cv::v_setall_f32(y_per_z);
      const int full_pairs = (depth.cols / 2);  // columns c with d[2c + 1] inside the row
      for (; c + 4 <= cols && c + 4 <= full_pairs; c += 4) {
        cv::v_float32x4 z, skipped;
        cv::v_load_deinterleave(d + 2 * c, z, skipped);
        const cv::v_float32x4 valid = (z > zero) & (z < vinf);
        const cv::v_float32x4 x = cv::v_load(xz + c) * z, y = yz * z;
        cv::v_store_interleave(o + 3 * c, cv::v_select(valid, x, vnan),
                               cv::v_select(valid, y, vnan), cv::v_select(valid, z, vnan));
      }
    }
#endif
    for (; c < cols; ++c) put(c, d[c * s]);
  }
}

// The new number of each label 0..count.size()-1 (count[k] pixels): 1..regions by
// decreasing size, ties in label order; 0 for label 0 and for regions under min_pixels.
std::vector<int> regionsBySize(const std::vector<int>& count, int min_pixels, int& regions) {
  const int max_label = static_cast<int>(count.size()) - 1;
  std::vector<int> big;
  for (int k = 1; k <= max_label; ++k) {
    if (count[k] >= min_pixels) big.push_back(k);
  }
  std::stable_sort(big.begin(), big.end(), [&](int a, int b) { return count[a] > count[b]; });
  std::vector<int> remap(count.size(), 0);
  for (size_t i = 0; i < big.size(); ++i) remap[big[i]] = static_cast<int>(i) + 1;
  regions = static_cast<int>(big.size());
  return remap;
}

// Region growing: union-find over 4-neighbours, where two kept neighbours join if their
// depths are within edge_k * sigma_z + edge_c (and across up to bridge_invalid pixels
// without depth). The row's depth tests run first, without branches so that they vectorise;
// a run of left-joined pixels then is one set whose parent is its first pixel, and a run
// unites with each run above it once, not once per pixel. The sets are those of joining
// pixel by pixel, and every parent is at or before its pixel, so each set's root is its
// first pixel in scan order, as segmentRobust's numbering needs. `parent` is written for
// kept pixels only; `runs` gets each run's first pixel and length, in scan order. A run's
// first pixel's parent is the first pixel of a run too (unite links roots, and findRoot
// shortens paths to ancestors).
void growRegions(const cv::Mat& pts, const cv::Mat& keep, const RobustSegmentationParams& rp,
                 RegionRowScratch& rs, std::vector<int>& parent,
                 std::vector<std::pair<int, int>>& runs) {
  const int rows = pts.rows, cols = pts.cols;
  parent.resize(static_cast<size_t>(rows) * cols);
  runs.clear();
  rs.resize(cols);
  const float edge_k = rp.edge_k, edge_c = rp.edge_c;
  const auto close = [edge_k, edge_c](float za, float zb) {
    const float zm = 0.5f * (za + zb);
    return std::abs(za - zb) <= edge_k * depthSigma(zm) + edge_c;
  };
  const auto invalid = [&](int r, int c) { return !(pts.ptr<cv::Vec3f>(r)[c][2] > 0.0f); };
  // The nearest kept pixel left of / above (r, c) across at most bridge_invalid pixels that
  // have no depth reading; -1 when there is none.
  const int gap = std::max(0, rp.bridge_invalid);
  const auto bridgeLeft = [&](int r, int c) {
    for (int g = 1; g <= gap && c - g - 1 >= 0 && invalid(r, c - g); ++g) {
      if (keep.ptr<uchar>(r)[c - g - 1]) return c - g - 1;
    }
    return -1;
  };
  const auto bridgeUp = [&](int r, int c) {
    for (int g = 1; g <= gap && r - g - 1 >= 0 && invalid(r - g, c); ++g) {
      if (keep.ptr<uchar>(r - g - 1)[c]) return r - g - 1;
    }
    return -1;
  };
  float* z = rs.z.data();
  float* z_up = rs.z_up.data();
  uchar* join_left = rs.join_left.data();
  uchar* join_up = rs.join_up.data();
  int* start_of = rs.start.data();        // this row: the first pixel of each kept pixel's run
  int* start_up = rs.start_up.data();     // the same for the row above
  for (int r = 0; r < rows; ++r) {
    const cv::Vec3f* row = pts.ptr<cv::Vec3f>(r);
    const uchar* k = keep.ptr<uchar>(r);
    const uchar* ka = r > 0 ? keep.ptr<uchar>(r - 1) : nullptr;
    for (int c = 0; c < cols; ++c) z[c] = row[c][2];
    // keep is 0 / 1, so & is the logical and; NaN depths (not kept) compare false anyway.
    join_left[0] = 0;
    for (int c = 1; c < cols; ++c) {
      join_left[c] = static_cast<uchar>(k[c] & k[c - 1] & close(z[c], z[c - 1]));
    }
    if (ka) {
      for (int c = 0; c < cols; ++c) {
        join_up[c] = static_cast<uchar>(k[c] & ka[c] & close(z[c], z_up[c]));
      }
    }
    int start = -1, united_up = -1;  // this run's first pixel; the run above last united
    for (int c = 0; c < cols; ++c) {
      if (!k[c]) continue;
      const int i = r * cols + c;
      if (c > 0 && k[c - 1]) {
        if (join_left[c]) {
          parent[i] = start;
          ++runs.back().second;
        } else {
          start = parent[i] = i;
          runs.emplace_back(i, 1);
          united_up = -1;
        }
      } else {
        start = parent[i] = i;
        runs.emplace_back(i, 1);
        united_up = -1;
        if (gap > 0) {
          const int cl = bridgeLeft(r, c);
          if (cl >= 0 && close(z[c], z[cl])) parent[i] = findRoot(parent, r * cols + cl);
        }
      }
      start_of[c] = start;
      if (ka && ka[c]) {
        if (join_up[c] && start_up[c] != united_up) {
          unite(parent, start, start_up[c]);
          united_up = start_up[c];
        }
      } else if (gap > 0) {
        const int ru = bridgeUp(r, c);
        if (ru >= 0 && close(z[c], pts.ptr<cv::Vec3f>(ru)[c][2])) {
          unite(parent, start, ru * cols + c);
        }
      }
    }
    std::swap(z, z_up);
    std::swap(start_of, start_up);
  }
}

void segmentRobust(const SegmentationParams& params, SegmentationResult& out) {
  const RobustSegmentationParams& rp = params.robust;
  const cv::Mat& pts = out.points;
  cv::Mat& keep = out.scratch.keep;
  keep.create(pts.size(), CV_8UC1);  // every pixel is written
  const bool has_floor = out.floor.valid();
  const Eigen::Vector3f n = out.floor.plane.normal;
  const float offset = out.floor.plane.offset;
  int floor_pixels = 0;
  // Locals, as the byte stores to `keep` could otherwise alias them and the loop could not
  // be vectorised.
  const int cols = pts.cols;
  const float max_depth = rp.max_depth, margin = rp.floor_margin, sigmas = rp.floor_sigmas;
  for (int r = 0; r < pts.rows; ++r) {
    const float* p = pts.ptr<float>(r);
    uchar* k = keep.ptr<uchar>(r);
    // Without branches, so that the compiler vectorises it; the height is FloorPlane::height
    // with Eigen's order of the dot product (x + (y + z)), so the cut is the same.
    for (int c = 0; c < cols; ++c) {
      const float x = p[3 * c], y = p[3 * c + 1], z = p[3 * c + 2];
      const int in_range = (z > 0.0f) & (z < max_depth);
      const float h = n.x() * x + (n.y() * y + n.z() * z) + offset;
      const int on_floor = in_range & has_floor & (h < margin + sigmas * depthSigma(z));
      floor_pixels += on_floor;
      k[c] = static_cast<uchar>(in_range & ~on_floor);
    }
  }
  out.floor_pixels = floor_pixels;
  const Eigen::Vector3f up = has_floor ? n : Eigen::Vector3f(0.0f, -1.0f, 0.0f);
  const float s = static_cast<float>(out.downsample);
  cv::Mat& wall = out.scratch.wall;
  out.wall_pixels = findWalls(pts, keep, up, s * s / (out.intrinsics.fx * out.intrinsics.fy),
                              rp.walls, wall, out.scratch.walls);
  keep.setTo(0, wall);

  std::vector<int>& parent = out.scratch.union_find;
  std::vector<std::pair<int, int>>& runs = out.scratch.runs;
  growRegions(pts, keep, rp, out.scratch.rows, parent, runs);
  if (!out.labels.isContinuous()) out.labels.release();  // a view handed in: not reused
  out.labels.create(pts.size(), CV_32SC1);  // continuous: pixel i is labels[i]
  int* labels = out.labels.ptr<int>(0);
  // Roots are the smallest index of their set, so a region's root is its first pixel in
  // scan order: numbering the roots as they come numbers the regions in root order. A run's
  // first pixel's parent is the first pixel of an earlier run of its set (or itself), so it
  // is numbered already: the run takes its number, kept at the run's first pixel until the
  // regions are renumbered by size. The pixels per region are counted on the way.
  std::vector<int>& count = out.scratch.region_pixels;
  count.assign(1, 0);
  const int* const par = parent.data();
  for (const auto& [first, length] : runs) {
    if (par[first] == first) {
      labels[first] = static_cast<int>(count.size());
      count.push_back(0);
    } else {
      labels[first] = labels[par[first]];
    }
    count[labels[first]] += length;
  }
  int regions = 0;
  const std::vector<int> remap = regionsBySize(count, params.min_region_pixels, regions);
  int next = 0;  // the first pixel not labelled yet
  for (const auto& [first, length] : runs) {
    std::fill(labels + next, labels + first, 0);
    std::fill(labels + first, labels + first + length, remap[labels[first]]);
    next = first + length;
  }
  std::fill(labels + next, labels + static_cast<ptrdiff_t>(pts.rows) * pts.cols, 0);
  out.num_regions = regions;
}

}  // namespace

int compactLabels(cv::Mat& labels, int max_label, int min_pixels) {
  std::vector<int> count(static_cast<size_t>(max_label) + 1, 0);
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    for (int c = 0; c < labels.cols; ++c) ++count[l[c]];
  }
  return compactLabels(labels, count, min_pixels);
}

int compactLabels(cv::Mat& labels, const std::vector<int>& count, int min_pixels) {
  int regions = 0;
  const std::vector<int> remap = regionsBySize(count, min_pixels, regions);
  for (int r = 0; r < labels.rows; ++r) {
    int* l = labels.ptr<int>(r);
    for (int c = 0; c < labels.cols; ++c) l[c] = remap[l[c]];
  }
  return regions;
}

int workingStride(const SegmentationParams& params, int width) {
  if (params.working_width <= 0) return params.downsample;
  const int s = static_cast<int>(std::lround(static_cast<double>(width) / params.working_width));
  return std::clamp(s, 1, 16);
}

void segmentDepth(const cv::Mat& depth, const CameraIntrinsics& intrinsics,
                  const SegmentationParams& given,
                  const std::optional<Eigen::Isometry3f>& T_base_camera, FloorTracker& tracker,
                  double stamp, SegmentationResult& out, PriorKind prior_kind) {
  SegmentationParams params = given;
  params.downsample = workingStride(given, depth.cols);
  validate(depth, params);
  out.downsample = params.downsample;
  out.full_size = depth.size();
  out.intrinsics = intrinsics;
  buildPoints(depth, intrinsics, params.downsample, out.points);
  std::optional<FloorPlane> prior, fit;
  if (T_base_camera) prior = floorFromMounting(*T_base_camera);
  int inliers = 0;
  if (params.floor.estimate) {
    if (const auto f = fitFloor(out.points, params.floor)) {
      fit = f->plane;
      inliers = f->inliers;
    }
  }
  out.floor_status = tracker.update(stamp, prior, fit, prior_kind);
  out.floor = floorEstimateFrom(out.floor_status, inliers);
  out.floor_pixels = 0;
  out.wall_pixels = 0;
  if (params.mode == SegmentationMode::kPaper) {
    segmentPaper(params, out);
  } else {
    segmentRobust(params, out);
  }
}

void segmentDepth(const cv::Mat& depth, const CameraIntrinsics& intrinsics,
                  const SegmentationParams& params,
                  const std::optional<Eigen::Isometry3f>& T_base_camera, SegmentationResult& out) {
  FloorTracker single_frame(params.floor_tracking);
  segmentDepth(depth, intrinsics, params, T_base_camera, single_frame, 0.0, out);
}

void restoreSegmentation(const cv::Mat& depth, const cv::Mat& labels,
                         const CameraIntrinsics& intrinsics, int downsample,
                         const FloorEstimate& floor, SegmentationResult& out) {
  SegmentationParams params;
  params.downsample = downsample;
  validate(depth, params);
  const cv::Size working((depth.cols + downsample - 1) / downsample,
                         (depth.rows + downsample - 1) / downsample);
  if (labels.type() != CV_32SC1 || labels.size() != working) {
    throw std::invalid_argument("restoreSegmentation: labels are not CV_32SC1 at the working size");
  }
  out.downsample = downsample;
  out.full_size = depth.size();
  out.intrinsics = intrinsics;
  // The blob statistics and the filter read the points of labelled pixels only.
  buildPoints(depth, intrinsics, downsample, out.points, &labels);
  labels.copyTo(out.labels);
  double max_label = 0.0;
  cv::minMaxLoc(labels, nullptr, &max_label);
  out.num_regions = static_cast<int>(max_label);
  out.floor = floor;
  out.floor_pixels = 0;
  out.wall_pixels = 0;
}

}  // namespace pdt
