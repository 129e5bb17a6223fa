#include "pdt/core/head_shoulders.h"

#include <algorithm>
#include <cmath>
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
  const cv::Rect box = blob.bbox & cv::Rect(0, 0, depth.cols, depth.rows);
  const float zlo = blob.depth_min - 0.05f, zhi = blob.depth_max + 0.05f;
  const int s = std::max(1, p.stride);
  std::vector<float> up, across;
  std::vector<cv::Point> px;
  for (int v = box.y; v < box.y + box.height; v += s) {
    const float* row = depth.ptr<float>(v);
    for (int u = box.x; u < box.x + box.width; u += s) {
      const float z = row[u];
      if (!(z >= zlo && z <= zhi)) continue;  // NaN fails too
      const Eigen::Vector3f q = k.backProject(static_cast<float>(u), static_cast<float>(v), z);
      up.push_back(ax.up.dot(q));
      across.push_back(ax.across.dot(q));
      px.emplace_back(u, v);
    }
  }
  if (up.size() < static_cast<size_t>(2 * p.min_band_pixels)) return out;
  std::vector<float> sorted_up = up;
  const float top = quantileOf(sorted_up, 0.995f);  // robust to a few flying pixels
  out.top_height = ax.has_floor ? top + ax.offset : std::nanf("");
  Band head, shoulders;
  for (size_t i = 0; i < up.size(); ++i) {
    const float below = top - up[i];
    if (below >= 0.0f && below <= p.head_band) head.add(across[i], px[i].x, px[i].y);
    if (below >= p.shoulder_begin && below <= p.shoulder_end) {
      shoulders.add(across[i], px[i].x, px[i].y);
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

}  // namespace pdt
