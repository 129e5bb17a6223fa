// The paper's segmentation (section 3.1, eqs. 1-3), s = t_s(d) (1 - t_o(d)), read as follows
// where the text is vague:
//  - Gray image (footnote 4): valid depth mapped linearly to 0..255 over the frame's own
//    [min, max] valid depth (at the working resolution); invalid pixels take no part.
//  - t_s (eq. 2): 1 where d < T_static (static_threshold); invalid depth gives 0.
//  - "Otsu's method-based multi-level adaptive thresholding that employs entropy search":
//    per tile (tiles_x x tiles_y, "adaptive" = local), the tile's gray histogram is split
//    into up to levels + 1 classes by repeated Otsu splits; the class split next is the one
//    whose histogram has the highest entropy (the "entropy search"), and classes flatter
//    than min_class_entropy bits are not split. Tiles with too few valid pixels use the
//    thresholds of the whole image.
//  - Eq. 3's threshold: (argmin sigma_w^2 + argmax sigma_b^2) / 2 over the class's
//    candidate thresholds, computed separately as written (they coincide up to ties).
//  - t_o: eq. 3 read literally is a single near/far cut, yet the text says the Otsu step
//    "results in extracting the borders of different depth regions" and Fig. 3 (2nd column)
//    shows borders. So t_o = 1 on borders: of two 4-neighbours that fall into different
//    classes of the tile holding the first of them, the farther one is marked. One-pixel
//    borders then separate regions under 4-connectivity.
//  - Regions: 4-connected components of s (cv::connectedComponents), regions smaller than
//    min_region_pixels dropped. No floor removal: the paper does none; the floor estimate is
//    still reported, for the blob statistics.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "pdt/core/segmentation.h"

namespace pdt {

namespace {

using Histogram = std::array<double, 256>;

double entropyBits(const Histogram& h, int lo, int hi) {
  double n = 0.0, e = 0.0;
  for (int i = lo; i <= hi; ++i) n += h[i];
  if (n <= 0.0) return 0.0;
  for (int i = lo; i <= hi; ++i) {
    if (h[i] > 0.0) e -= h[i] / n * std::log2(h[i] / n);
  }
  return e;
}

// Eq. 3 on the bins [lo, hi]: the mean of the within-class-variance minimiser and the
// between-class-variance maximiser. Returns -1 if the class cannot be split.
int otsuSplit(const Histogram& h, int lo, int hi) {
  double n = 0.0, s1 = 0.0, s2 = 0.0;
  for (int i = lo; i <= hi; ++i) {
    n += h[i];
    s1 += i * h[i];
    s2 += static_cast<double>(i) * i * h[i];
  }
  double w0 = 0.0, m0 = 0.0, q0 = 0.0, best_w = 1e300, best_b = -1.0;
  int t_w = -1, t_b = -1;
  for (int t = lo; t < hi; ++t) {
    w0 += h[t];
    m0 += t * h[t];
    q0 += static_cast<double>(t) * t * h[t];
    const double w1 = n - w0;
    if (w0 <= 0.0 || w1 <= 0.0) continue;
    const double mu0 = m0 / w0, mu1 = (s1 - m0) / w1;
    const double var0 = q0 / w0 - mu0 * mu0, var1 = (s2 - q0) / w1 - mu1 * mu1;
    const double sigma_w = (w0 * var0 + w1 * var1) / n;
    const double sigma_b = w0 * w1 * (mu0 - mu1) * (mu0 - mu1) / (n * n);
    if (sigma_w < best_w) { best_w = sigma_w; t_w = t; }
    if (sigma_b > best_b) { best_b = sigma_b; t_b = t; }
  }
  if (t_w < 0 || t_b < 0) return -1;
  return (t_w + t_b) / 2;
}

// Sorted thresholds: gray g belongs to class #{t : g > t}.
std::vector<int> multiLevelOtsu(const Histogram& h, const PaperSegmentationParams& p) {
  std::vector<std::pair<int, int>> classes{{0, 255}};
  std::vector<int> thresholds;
  for (int level = 0; level < p.levels; ++level) {
    int pick = -1;
    double best = p.min_class_entropy;
    for (size_t k = 0; k < classes.size(); ++k) {
      const double e = entropyBits(h, classes[k].first, classes[k].second);
      if (e >= best) { best = e; pick = static_cast<int>(k); }
    }
    if (pick < 0) break;
    const auto [lo, hi] = classes[pick];
    const int t = otsuSplit(h, lo, hi);
    if (t < 0) break;
    thresholds.push_back(t);
    classes[pick] = {lo, t};
    classes.push_back({t + 1, hi});
  }
  std::sort(thresholds.begin(), thresholds.end());
  return thresholds;
}

bool separated(const std::vector<int>& t, int a, int b) {
  if (a > b) std::swap(a, b);
  // Some threshold t with a <= t < b puts them in different classes.
  auto it = std::lower_bound(t.begin(), t.end(), a);
  return it != t.end() && *it < b;
}

}  // namespace

void segmentPaper(const SegmentationParams& params, SegmentationResult& out) {
  const PaperSegmentationParams& pp = params.paper;
  const cv::Mat& pts = out.points;
  const int rows = pts.rows, cols = pts.cols;
  float zmin = 1e9f, zmax = -1e9f;
  for (int r = 0; r < rows; ++r) {
    const cv::Vec3f* row = pts.ptr<cv::Vec3f>(r);
    for (int c = 0; c < cols; ++c) {
      if (row[c][2] > 0.0f) { zmin = std::min(zmin, row[c][2]); zmax = std::max(zmax, row[c][2]); }
    }
  }
  out.labels.create(pts.size(), CV_32SC1);
  out.labels.setTo(0);
  out.num_regions = 0;
  if (zmax < zmin) return;  // no valid pixel
  const float scale = zmax > zmin ? 255.0f / (zmax - zmin) : 0.0f;
  cv::Mat gray(pts.size(), CV_16SC1);  // -1 = invalid
  for (int r = 0; r < rows; ++r) {
    const cv::Vec3f* row = pts.ptr<cv::Vec3f>(r);
    short* g = gray.ptr<short>(r);
    for (int c = 0; c < cols; ++c) {
      g[c] = row[c][2] > 0.0f ? static_cast<short>(std::lround((row[c][2] - zmin) * scale)) : -1;
    }
  }
  const int tx = std::max(1, pp.tiles_x), ty = std::max(1, pp.tiles_y);
  std::vector<Histogram> hist(static_cast<size_t>(tx) * ty);
  std::vector<int> tile_count(hist.size(), 0);
  Histogram global{};
  for (auto& h : hist) h.fill(0.0);
  const auto tileOf = [&](int r, int c) { return (r * ty / rows) * tx + c * tx / cols; };
  for (int r = 0; r < rows; ++r) {
    const short* g = gray.ptr<short>(r);
    for (int c = 0; c < cols; ++c) {
      if (g[c] < 0) continue;
      const int t = tileOf(r, c);
      hist[t][g[c]] += 1.0;
      ++tile_count[t];
      global[g[c]] += 1.0;
    }
  }
  const std::vector<int> global_t = multiLevelOtsu(global, pp);
  std::vector<std::vector<int>> tile_t(hist.size());
  for (size_t t = 0; t < hist.size(); ++t) {
    tile_t[t] = tile_count[t] >= pp.min_tile_pixels ? multiLevelOtsu(hist[t], pp) : global_t;
  }
  cv::Mat s(pts.size(), CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    const cv::Vec3f* row = pts.ptr<cv::Vec3f>(r);
    uchar* o = s.ptr<uchar>(r);
    for (int c = 0; c < cols; ++c) o[c] = row[c][2] > 0.0f && row[c][2] < pp.static_threshold;
  }
  for (int r = 0; r < rows; ++r) {
    const short* g = gray.ptr<short>(r);
    const short* below = r + 1 < rows ? gray.ptr<short>(r + 1) : nullptr;
    for (int c = 0; c < cols; ++c) {
      if (g[c] < 0) continue;
      const std::vector<int>& th = tile_t[tileOf(r, c)];
      if (c + 1 < cols && g[c + 1] >= 0 && separated(th, g[c], g[c + 1])) {
        s.at<uchar>(r, g[c] > g[c + 1] ? c : c + 1) = 0;
      }
      if (below && below[c] >= 0 && separated(th, g[c], below[c])) {
        s.at<uchar>(g[c] > below[c] ? r : r + 1, c) = 0;
      }
    }
  }
  const int n = cv::connectedComponents(s, out.labels, 4, CV_32S);
  out.num_regions = compactLabels(out.labels, n - 1, params.min_region_pixels);
}

}  // namespace pdt
