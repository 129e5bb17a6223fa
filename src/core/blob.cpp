#include "pdt/core/blob.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "pdt/core/label_runs.h"
#include "pdt/core/tail_ranks.h"

namespace pdt {

namespace {

// The q-th quantiles (0..1, ascending); `v` may be reordered.
template <size_t N>
std::array<float, N> quantiles(std::vector<float>& v, const std::array<float, N>& q,
                               std::vector<float>& lo, std::vector<float>& hi) {
  std::array<size_t, N> ranks{};
  for (size_t i = 0; i < N; ++i) ranks[i] = quantileRank(v.size(), q[i]);
  std::array<float, N> out{};
  selectRanks(v, ranks.data(), N, out.data(), lo, hi);
  return out;
}

struct Accumulator {
  int umin = std::numeric_limits<int>::max(), umax = -1, vmin = std::numeric_limits<int>::max(),
      vmax = -1;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double area = 0.0;
  float zmin = std::numeric_limits<float>::max(), zmax = 0.0f;
  std::vector<float> up, across;
};

// Fraction of valid depth over rows [r0, r1) and the box's columns, sampled every 2 px.
float validFraction(const cv::Mat& depth, int r0, int r1, int c0, int c1) {
  int valid = 0, total = 0;
  for (int r = r0; r < r1; r += 2) {
    const float* row = depth.ptr<float>(r);
    for (int c = c0; c < c1; c += 2) {
      valid += std::isfinite(row[c]) && row[c] > 0.0f;
      ++total;
    }
  }
  return total ? static_cast<float>(valid) / static_cast<float>(total) : 0.0f;
}

}  // namespace

BlobAxes blobAxes(const FloorEstimate& floor) {
  BlobAxes a;
  if (!floor.valid()) return a;
  a.has_floor = true;
  a.up = floor.plane.normal;
  a.offset = floor.plane.offset;
  const Eigen::Vector3f x(1.0f, 0.0f, 0.0f);
  a.across = (x - x.dot(a.up) * a.up).normalized();
  return a;
}

BorderContact borderContact(const cv::Mat& depth, const cv::Rect& bbox) {
  // Up to 3 % valid: flying pixels and speckle inside an invalid band.
  constexpr float kMaxValid = 0.03f;
  // Registration bands are at most ~35 px of 480; a wider gap above a head is a far or dark
  // background that returns no depth, not the edge.
  const int band = static_cast<int>(0.085f * static_cast<float>(depth.rows));
  const cv::Rect b = bbox & cv::Rect(0, 0, depth.cols, depth.rows);
  BorderContact out;
  if (b.empty()) return out;
  const int c0 = b.x, c1 = b.x + b.width;
  out.top = b.y <= 2 || (b.y <= band && validFraction(depth, 0, b.y, c0, c1) <= kMaxValid);
  const int bottom = b.y + b.height;
  out.bottom = bottom >= depth.rows - 2 ||
               (bottom >= depth.rows - band &&
                validFraction(depth, bottom, depth.rows, c0, c1) <= kMaxValid);
  const int side = static_cast<int>(0.085f * static_cast<float>(depth.cols));
  const int r0 = b.y, r1 = b.y + b.height, right = b.x + b.width;
  out.left = b.x <= 2 || (b.x <= side && validFraction(depth, r0, r1, 0, b.x) <= kMaxValid);
  out.right = right >= depth.cols - 2 ||
              (right >= depth.cols - side &&
               validFraction(depth, r0, r1, right, depth.cols) <= kMaxValid);
  return out;
}

std::vector<Blob> extractBlobs(const SegmentationResult& seg) {
  return extractBlobs(seg, std::vector<uint8_t>(static_cast<size_t>(seg.num_regions) + 1, 1));
}

std::vector<Blob> extractBlobs(const SegmentationResult& seg, const std::vector<uint8_t>& wanted) {
  const int n = std::min(seg.num_regions, static_cast<int>(wanted.size()) - 1);
  std::vector<Accumulator> acc(static_cast<size_t>(std::max(n, 0)) + 1);
  const BlobAxes ax = blobAxes(seg.floor);
  const int s = seg.downsample;
  const double px_area = static_cast<double>(s) * s / (seg.intrinsics.fx * seg.intrinsics.fy);
  const int cols = seg.labels.cols;
  for (int r = 0; r < seg.labels.rows; ++r) {
    const int* l = seg.labels.ptr<int>(r);
    const cv::Vec3f* row = seg.points.ptr<cv::Vec3f>(r);
    // By runs of one label along the row: the box grows once per run, and the sums are
    // kept in locals over the run (added in the same order as pixel by pixel).
    for (int c = 0, end = 0; c < cols; c = end) {
      const int k = l[c];
      end = runEnd(l, c + 1, cols, k);
      if (k <= 0 || k > n || !wanted[k]) continue;
      Accumulator& a = acc[k];
      a.umin = std::min(a.umin, c);
      a.umax = std::max(a.umax, end - 1);
      a.vmin = std::min(a.vmin, r);
      a.vmax = std::max(a.vmax, r);
      Eigen::Vector3d sum = a.sum;
      double area = a.area;
      float zmin = a.zmin, zmax = a.zmax;
      for (int j = c; j < end; ++j) {
        const Eigen::Vector3f p(row[j][0], row[j][1], row[j][2]);
        sum += p.cast<double>();
        area += px_area * p.z() * p.z();
        zmin = std::min(zmin, p.z());
        zmax = std::max(zmax, p.z());
      }
      // Grown once per run, and written apart from the sums' chain of additions.
      const size_t base = a.up.size(), len = static_cast<size_t>(end - c);
      a.up.resize(base + len);
      a.across.resize(base + len);
      float* up = a.up.data() + base;
      float* across = a.across.data() + base;
      for (int j = c; j < end; ++j, ++up, ++across) {
        const Eigen::Vector3f p(row[j][0], row[j][1], row[j][2]);
        *up = ax.up.dot(p) + ax.offset;
        *across = ax.across.dot(p);
      }
      a.sum = sum;
      a.area = area;
      a.zmin = zmin;
      a.zmax = zmax;
    }
  }
  std::vector<Blob> blobs;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> tail_lo, tail_hi;  // selection scratch, shared by the blobs
  for (int k = 1; k <= n; ++k) {
    Accumulator& a = acc[k];
    if (a.up.empty()) continue;
    Blob b;
    b.id = static_cast<uint32_t>(blobs.size());
    b.label = k;
    const int x0 = a.umin * s, y0 = a.vmin * s;
    const int x1 = std::min(seg.full_size.width, (a.umax + 1) * s);
    const int y1 = std::min(seg.full_size.height, (a.vmax + 1) * s);
    b.bbox = cv::Rect(x0, y0, x1 - x0, y1 - y0);
    b.centroid = (a.sum / static_cast<double>(a.up.size())).cast<float>();
    // 1 % trimmed on each side: robust to the few flying pixels the region growing lets
    // through, and within 2 % of the true extent of a uniformly covered surface.
    const std::array<float, 2> across =
        quantiles<2>(a.across, {0.01f, 0.99f}, tail_lo, tail_hi);
    b.width = across[1] - across[0];
    // The head is a small share of a body's pixels: trim the top less.
    const std::array<float, 3> up =
        quantiles<3>(a.up, {0.01f, 0.99f, 0.998f}, tail_lo, tail_hi);
    const float lo = up[0];
    b.height = up[1] - lo;
    b.top_height = ax.has_floor ? up[2] : nan;
    b.bottom_height = ax.has_floor ? lo : nan;
    b.depth_min = a.zmin;
    b.depth_max = a.zmax;
    b.point_count = static_cast<uint32_t>(a.up.size() * s * s);
    b.area = static_cast<float>(a.area);
    blobs.push_back(b);
  }
  return blobs;
}

}  // namespace pdt
