#include "pdt/core/head_shoulders.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pdt {

namespace {

float quantileOf(std::vector<float>& v, float q) {
  const size_t k = static_cast<size_t>(q * static_cast<float>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

struct Band {
  std::vector<float> across;
  int umin = 1 << 30, umax = -1, vmin = 1 << 30, vmax = -1;
  void add(float a, int u, int v) {
    across.push_back(a);
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
};

// The blob's sampled points: height along the up axis, position across, pixel.
struct Samples {
  std::vector<float> up, across;
  std::vector<cv::Point> px;
};

Samples sampleBlob(const cv::Mat& depth, const CameraIntrinsics& k, const BlobAxes& ax,
                   const Blob& blob, int s) {
  Samples out;
  const cv::Rect box = blob.bbox & cv::Rect(0, 0, depth.cols, depth.rows);
  const float zlo = blob.depth_min - 0.05f, zhi = blob.depth_max + 0.05f;
  const size_t at_most = static_cast<size_t>((box.width + s - 1) / s) * ((box.height + s - 1) / s);
  out.up.reserve(at_most);
  out.across.reserve(at_most);
  out.px.reserve(at_most);
  for (int v = box.y; v < box.y + box.height; v += s) {
    const float* row = depth.ptr<float>(v);
    for (int u = box.x; u < box.x + box.width; u += s) {
      const float z = row[u];
      if (!(z >= zlo && z <= zhi)) continue;  // NaN fails too
      const Eigen::Vector3f q = k.backProject(static_cast<float>(u), static_cast<float>(v), z);
      out.up.push_back(ax.up.dot(q));
      out.across.push_back(ax.across.dot(q));
      out.px.emplace_back(u, v);
    }
  }
  return out;
}

// The profile below `top` of the samples within `half_window` across of `centre` (all of
// them when half_window is infinite).
HeadShouldersResult profile(const Samples& sm, float top, float centre, float half_window,
                            const BlobAxes& ax, const HeadShouldersParams& p, int s) {
  HeadShouldersResult out;
  out.top_height = ax.has_floor ? top + ax.offset : std::nanf("");
  Band head, shoulders;
  for (size_t i = 0; i < sm.up.size(); ++i) {
    if (std::abs(sm.across[i] - centre) > half_window) continue;
    const float below = top - sm.up[i];
    if (below >= 0.0f && below <= p.head_band) head.add(sm.across[i], sm.px[i].x, sm.px[i].y);
    if (below >= p.shoulder_begin && below <= p.shoulder_end) {
      shoulders.add(sm.across[i], sm.px[i].x, sm.px[i].y);
    }
  }
  if (static_cast<int>(head.across.size()) < p.min_band_pixels ||
      static_cast<int>(shoulders.across.size()) < p.min_band_pixels) {
    return out;
  }
  const float head_lo = quantileOf(head.across, 0.05f), head_hi = quantileOf(head.across, 0.95f);
  const float head_mid = quantileOf(head.across, 0.5f);
  const float sh_lo = quantileOf(shoulders.across, 0.05f);
  const float sh_hi = quantileOf(shoulders.across, 0.95f);
  const float sh_mid = quantileOf(shoulders.across, 0.5f);
  out.head_width = head_hi - head_lo;
  out.shoulder_width = sh_hi - sh_lo;
  out.ratio = out.head_width > 0.0f ? out.shoulder_width / out.head_width : 0.0f;
  out.head_offset = std::abs(head_mid - sh_mid);
  out.head_box = cv::Rect(head.umin, head.vmin, head.umax - head.umin + s,
                          head.vmax - head.vmin + s);
  out.person = out.head_width >= p.min_head_width && out.head_width <= p.max_head_width &&
               out.shoulder_width >= p.min_shoulder_width &&
               out.shoulder_width <= p.max_shoulder_width && out.ratio >= p.min_ratio &&
               out.head_offset <= p.max_head_offset &&
               !(out.top_height < p.min_top_height);  // NaN (no floor) passes
  return out;
}

}  // namespace

HeadShouldersResult headShoulders(const cv::Mat& depth, const CameraIntrinsics& k,
                                  const FloorEstimate& floor, const Blob& blob,
                                  const HeadShouldersParams& p) {
  HeadShouldersResult out;
  if (!p.enabled || !(blob.centroid.z() > 0.0f) || blob.centroid.z() > p.max_depth) return out;
  if (p.require_cut_bottom) {
    const BorderContact edge = borderContact(depth, blob.bbox);
    if (!edge.bottom || edge.top) return out;
  }
  const BlobAxes ax = blobAxes(floor);
  const int s = std::max(1, p.stride);
  const Samples sm = sampleBlob(depth, k, ax, blob, s);
  if (sm.up.size() < static_cast<size_t>(2 * p.min_band_pixels)) return out;
  std::vector<float> sorted_up = sm.up;
  const float top = quantileOf(sorted_up, 0.995f);  // robust to a few flying pixels
  return profile(sm, top, 0.0f, std::numeric_limits<float>::infinity(), ax, p, s);
}

std::vector<HeadShouldersPeak> headShouldersPeaks(const cv::Mat& depth,
                                                  const CameraIntrinsics& k,
                                                  const FloorEstimate& floor, const Blob& blob,
                                                  const HeadShouldersParams& p) {
  std::vector<HeadShouldersPeak> out;
  if (!p.enabled || !(p.peak_window > 0.0f) || !(p.peak_bin > 0.0f) ||
      !(blob.centroid.z() > 0.0f) || blob.centroid.z() > p.max_depth) {
    return out;
  }
  const BlobAxes ax = blobAxes(floor);
  const int s = std::max(1, p.stride);
  const Samples sm = sampleBlob(depth, k, ax, blob, s);
  if (sm.up.size() < static_cast<size_t>(2 * p.min_band_pixels)) return out;
  // The top contour across the blob, in bins; the second-highest sample of a bin, so that
  // one flying pixel does not make a peak.
  const auto [lo_it, hi_it] = std::minmax_element(sm.across.begin(), sm.across.end());
  const float lo = *lo_it, bin = p.peak_bin;
  const int bins = static_cast<int>((*hi_it - lo) / bin) + 1;
  if (bins > 4096) return out;  // a blob many metres wide: no person-sized structure left
  std::vector<float> first(bins, -INFINITY), second(bins, -INFINITY);
  for (size_t i = 0; i < sm.up.size(); ++i) {
    const int b = static_cast<int>((sm.across[i] - lo) / bin);
    if (sm.up[i] > first[b]) {
      second[b] = first[b];
      first[b] = sm.up[i];
    } else if (sm.up[i] > second[b]) {
      second[b] = sm.up[i];
    }
  }
  std::vector<int> order(bins);
  for (int b = 0; b < bins; ++b) order[b] = b;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return second[a] > second[b]; });
  const int window_bins = static_cast<int>(p.peak_window / bin);
  const int head_bins = static_cast<int>(0.5f * p.max_head_width / bin) + 1;
  std::vector<int> peaks;
  for (const int b : order) {
    if (!std::isfinite(second[b]) || static_cast<int>(peaks.size()) == p.max_peaks) break;
    if (std::any_of(peaks.begin(), peaks.end(),
                    [&](int q) { return std::abs(q - b) <= window_bins; })) {
      continue;
    }
    // A head rises above what is beside it within the window (the shoulders, a couch's
    // back): a flat top (a shelf, a table, a wall) has no peak.
    float beside = -INFINITY;
    for (int d = head_bins; d <= window_bins; ++d) {
      if (b - d >= 0) beside = std::max(beside, second[b - d]);
      if (b + d < bins) beside = std::max(beside, second[b + d]);
    }
    if (!(second[b] - beside >= p.min_head_rise)) continue;
    peaks.push_back(b);
    const float centre = lo + (static_cast<float>(b) + 0.5f) * bin;
    HeadShouldersPeak peak;
    peak.profile = profile(sm, second[b], centre, p.peak_window, ax, p, s);
    // A top cut by the image's edge is the edge, not a head.
    if (!peak.profile.person || borderContact(depth, peak.profile.head_box).top) continue;
    // The upper body's points: the position of the person, not of what the blob merged.
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    int n = 0, umin = depth.cols, umax = -1, vmin = depth.rows, vmax = -1;
    for (size_t i = 0; i < sm.up.size(); ++i) {
      if (std::abs(sm.across[i] - centre) > p.peak_window) continue;
      if (second[b] - sm.up[i] > p.shoulder_end) continue;
      const cv::Point& q = sm.px[i];
      sum += k.backProject(static_cast<float>(q.x), static_cast<float>(q.y),
                           depth.at<float>(q.y, q.x));
      ++n;
      umin = std::min(umin, sm.px[i].x);
      umax = std::max(umax, sm.px[i].x);
      vmin = std::min(vmin, sm.px[i].y);
      vmax = std::max(vmax, sm.px[i].y);
    }
    if (n == 0) continue;
    peak.centroid = sum / static_cast<float>(n);
    peak.box = cv::Rect(umin, vmin, umax - umin + s, vmax - vmin + s);
    out.push_back(peak);
  }
  return out;
}

float headBreadth(const cv::Mat& depth, const CameraIntrinsics& k, const cv::Rect& box, float z,
                  float band, float head_band, float max_step) {
  const cv::Rect r = box & cv::Rect(0, 0, depth.cols, depth.rows);
  if (r.area() == 0 || !(z > 0.0f)) return 0.0f;
  const auto body = [&](const float* row, int u) {
    return row[u] > 0.0f && std::abs(row[u] - z) <= band;
  };
  // The head's columns: the box's middle fifth.
  const int c0 = std::max(r.x, box.x + box.width * 2 / 5);
  const int c1 = std::min(r.x + r.width, box.x + box.width * 3 / 5);
  const int centre = box.x + box.width / 2;
  std::vector<float> widths;
  int top = -1;
  const int band_rows = static_cast<int>(head_band * k.fy / z);
  for (int v = r.y; v < r.y + r.height; ++v) {
    if (top >= 0 && v > top + band_rows) break;
    const float* row = depth.ptr<float>(v);
    int seed = -1;  // the body pixel of the head band nearest the box's centre column
    for (int u = c0; u < c1; ++u) {
      if (body(row, u) && (seed < 0 || std::abs(u - centre) < std::abs(seed - centre))) seed = u;
    }
    if (seed < 0) continue;
    if (top < 0) top = v;
    int lo = seed, hi = seed;
    const auto joined = [&](int a, int b) {
      return body(row, b) && std::abs(row[b] - row[a]) <= max_step;
    };
    while (lo > r.x && joined(lo, lo - 1)) --lo;
    while (hi < r.x + r.width - 1 && joined(hi, hi + 1)) ++hi;
    widths.push_back(static_cast<float>(hi - lo + 1) * z / k.fx);
  }
  if (widths.empty()) return 0.0f;
  // Breadth is the head's widest extent; the 90th percentile of the rows, so that one row
  // bridged to something beside the head does not make it.
  const size_t q = (widths.size() - 1) * 9 / 10;
  std::nth_element(widths.begin(), widths.begin() + static_cast<long>(q), widths.end());
  return widths[q];
}

}  // namespace pdt
