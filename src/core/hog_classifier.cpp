#include "pdt/core/hog_classifier.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pdt/core/box_average.h"

namespace pdt {

void codeDepth(const cv::Mat& depth_m, const DepthCode& code, cv::Mat& out) {
  CV_Assert(depth_m.type() == CV_32FC1);
  out.create(depth_m.size(), CV_8UC1);
  const float inv_far = 1.0f / code.far;
  const float gain = 255.0f / (1.0f / code.near - inv_far);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* z = depth_m.ptr<float>(v);
    uchar* o = out.ptr<uchar>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      // NaN fails the comparison and reads as no reading.
      const float d = z[u] > code.min_valid ? (1.0f / z[u] - inv_far) * gain : 0.0f;
      o[u] = static_cast<uchar>(std::clamp(d, 0.0f, 255.0f));
    }
  }
}

void loadHogModel(const std::string& path, cv::HOGDescriptor& hog, DepthCode* depth_code) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("HOG model '" + path + "' unreadable: " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error("HOG model '" + path + "' not found");
  const int w = static_cast<int>(fs["window_width"].real());
  const int h = static_cast<int>(fs["window_height"].real());
  cv::Mat detector;
  fs["detector"] >> detector;
  std::string cue = "rgb";  // files written before the depth model have no cue
  if (!fs["cue"].empty()) cue = static_cast<std::string>(fs["cue"]);
  if (cue != (depth_code ? "depth" : "rgb")) {
    throw std::runtime_error("HOG model '" + path + "' is trained on the " + cue +
                             " image; this slot needs a " + (depth_code ? "depth" : "rgb") +
                             " model");
  }
  if (depth_code) {
    const auto read = [&](const char* key, float& value) {
      if (fs[key].empty()) throw std::runtime_error("HOG model '" + path + "' lacks " + key);
      value = static_cast<float>(fs[key].real());
    };
    read("depth_code_near", depth_code->near);
    read("depth_code_far", depth_code->far);
    read("depth_code_min_valid", depth_code->min_valid);
    if (!(depth_code->near > 0.0f && depth_code->far > depth_code->near)) {
      throw std::runtime_error("HOG model '" + path + "' needs 0 < depth_code_near < far");
    }
  }
  if (w <= 0 || h <= 0 || detector.empty()) {
    throw std::runtime_error("HOG model '" + path +
                             "' lacks window_width / window_height / detector");
  }
  // All parameters are the default people detector's, spelled out as in pdt_hog/window.py
  // (the short constructor would turn gamma correction off).
  hog = cv::HOGDescriptor(cv::Size(w, h), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9,
                          1, -1.0, cv::HOGDescriptor::L2Hys, 0.2, true,
                          cv::HOGDescriptor::DEFAULT_NLEVELS, false);
  detector.convertTo(detector, CV_32F);
  detector = detector.reshape(1, 1);
  if (detector.cols != static_cast<int>(hog.getDescriptorSize()) + 1) {
    throw std::runtime_error("HOG model '" + path + "' has " + std::to_string(detector.cols) +
                             " coefficients; a " + std::to_string(w) + "x" +
                             std::to_string(h) + " window needs descriptor size + 1 = " +
                             std::to_string(hog.getDescriptorSize() + 1));
  }
  hog.setSVMDetector(std::vector<float>(detector.begin<float>(), detector.end<float>()));
}

std::optional<WindowGeometry> windowGeometry(const cv::Mat& image, const PersonWindow& w,
                                             float scale, const cv::Size& win_size,
                                             float top_margin, float body_height,
                                             int search_px) {
  const float body_px = (w.v_bottom - w.v_top) * scale;
  // Also rejects absurd windows (a near-degenerate floor projection) before int overflow.
  if (!(body_px > 1.0f) || body_px > 20.0f * image.rows || image.empty() ||
      !std::isfinite(w.u) || !std::isfinite(w.v_top) || std::abs(w.u) > 1e5f ||
      std::abs(w.v_top) > 1e5f) {
    return std::nullopt;
  }
  WindowGeometry g;
  g.k = body_height / body_px;
  g.size = cv::Size(win_size.width + 2 * search_px, win_size.height + 2 * search_px);
  // Vertical centre kept fixed across scales: head and feet estimates err symmetrically.
  const float vc = 0.5f * (w.v_top + w.v_bottom);
  g.origin.x = w.u - (0.5f * win_size.width + search_px) / g.k;
  g.origin.y = vc - (top_margin + 0.5f * body_height + search_px) / g.k;
  return g;
}

namespace {

// The image pixels the region of `g` reads, clipped to the image; empty when it misses it.
cv::Rect sourceRect(const cv::Size& image, const WindowGeometry& g) {
  const int sx0 = std::max(0, static_cast<int>(std::floor(g.origin.x)));
  const int sy0 = std::max(0, static_cast<int>(std::floor(g.origin.y)));
  const int sx1 =
      std::min(image.width, static_cast<int>(std::ceil(g.origin.x + g.size.width / g.k)));
  const int sy1 =
      std::min(image.height, static_cast<int>(std::ceil(g.origin.y + g.size.height / g.k)));
  if (sx1 <= sx0 || sy1 <= sy0) return {};
  return {sx0, sy0, sx1 - sx0, sy1 - sy0};
}

// The region of `g` from `src`, the image's pixels in `rect` (sourceRect): anti-aliased
// resize, border replicated; empty when it is degenerate.
cv::Mat resampleRegion(const cv::Mat& src_pixels, const cv::Rect& rect, const WindowGeometry& g) {
  const float k = g.k;
  const cv::Size out_size = g.size;
  const float ox = g.origin.x, oy = g.origin.y;
  const int sx0 = rect.x, sy0 = rect.y, sx1 = rect.br().x, sy1 = rect.br().y;
  const auto to_dst = [k](float src, float o, int hi) {
    return std::clamp(static_cast<int>(std::lround((src - o) * k)), 0, hi);
  };
  const int dx0 = to_dst(sx0, ox, out_size.width), dx1 = to_dst(sx1, ox, out_size.width);
  const int dy0 = to_dst(sy0, oy, out_size.height), dy1 = to_dst(sy1, oy, out_size.height);
  if (dx1 <= dx0 || dy1 <= dy0) return {};
  // Anti-aliasing: an integer-factor box average first (INTER_AREA's integer path, in
  // box_average.h; the generic non-integer one costs ~10x more), then bilinear to the
  // exact size.
  cv::Mat src = src_pixels;
  const int n = std::max(1, static_cast<int>(1.0f / k));
  cv::Mat boxed, resized;
  if (n >= 2 && src.cols >= n && src.rows >= n) {
    boxAverage(src, n, boxed);
    src = boxed;
  }
  cv::resize(src, resized, cv::Size(dx1 - dx0, dy1 - dy0), 0, 0, cv::INTER_LINEAR);
  cv::Mat out;
  cv::copyMakeBorder(resized, out, dy0, out_size.height - dy1, dx0, out_size.width - dx1,
                     cv::BORDER_REPLICATE);
  return out;
}

}  // namespace

cv::Mat extractWindowRegion(const cv::Mat& image, const PersonWindow& w, float scale,
                            const cv::Size& win_size, float top_margin, float body_height,
                            int search_px, cv::Point2f* origin, float* px_per_window_px) {
  const std::optional<WindowGeometry> g =
      windowGeometry(image, w, scale, win_size, top_margin, body_height, search_px);
  if (!g) return {};
  if (origin) *origin = g->origin;
  if (px_per_window_px) *px_per_window_px = 1.0f / g->k;
  const cv::Rect rect = sourceRect(image.size(), *g);
  return rect.empty() ? cv::Mat() : resampleRegion(image(rect), rect, *g);
}

cv::Mat windowThumbnail(const cv::Mat& bgr, const WindowGeometry& g, int block) {
  const int bw = g.size.width / block, bh = g.size.height / block;
  if (bgr.type() != CV_8UC3 || bw < 1 || bh < 1) return {};
  // Nearest full-image pixel per window pixel, clamped to the image (the border replicated,
  // as extractWindowRegion does).
  std::vector<int> col(static_cast<size_t>(bw) * block), row(static_cast<size_t>(bh) * block);
  const auto source = [&](int i, float o, int n) {
    return std::clamp(static_cast<int>(std::floor(o + (i + 0.5f) / g.k)), 0, n - 1);
  };
  for (size_t x = 0; x < col.size(); ++x) {
    col[x] = source(static_cast<int>(x), g.origin.x, bgr.cols);
  }
  for (size_t y = 0; y < row.size(); ++y) {
    row[y] = source(static_cast<int>(y), g.origin.y, bgr.rows);
  }
  cv::Mat sums(bh, bw, CV_32SC3, cv::Scalar::all(0));
  for (int y = 0; y < static_cast<int>(row.size()); ++y) {
    const uchar* src = bgr.ptr<uchar>(row[y]);
    int* s = sums.ptr<int>(y / block);
    const int* c = col.data();
    for (int bx = 0; bx < bw; ++bx, s += 3) {
      for (int j = 0; j < block; ++j, ++c) {
        const uchar* p = src + 3 * *c;
        s[0] += p[0];
        s[1] += p[1];
        s[2] += p[2];
      }
    }
  }
  cv::Mat means;
  sums.convertTo(means, CV_32FC3, 1.0 / (block * block));
  return means;
}

HogClassifier::HogClassifier(const HogParams& params) : params_(params) {
  if (params_.scales.empty()) throw std::invalid_argument("HogParams.scales is empty");
  if (params_.search_strides < 0) throw std::invalid_argument("HogParams.search_strides < 0");
  if (params_.model != HogModel::kOpenCvDefault) {
    loadHogModel(params_.model_path, hogs_.emplace_back());
  }
  if (params_.model != HogModel::kFile) {
    hogs_.emplace_back().setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  }
  if (hogs_.front().winSize != hogs_.back().winSize) {
    throw std::runtime_error("HOG model '" + params_.model_path +
                             "' must have the default detector's 64x128 window for kBoth");
  }
  if (!params_.seated_model_path.empty()) {
    if (params_.search_strides != 0) {
      throw std::invalid_argument("HOG seated model needs search_strides 0");
    }
    cv::HOGDescriptor seated;
    loadHogModel(params_.seated_model_path, seated);
    if (seated.winSize != hogs_.front().winSize) {
      throw std::runtime_error("HOG seated model '" + params_.seated_model_path +
                               "' must have the person models' window size");
    }
    seated_ = seated.svmDetector;
  }
  if (!params_.depth_model_path.empty()) {
    cv::HOGDescriptor depth;
    loadHogModel(params_.depth_model_path, depth, &depth_code_);
    if (depth.winSize != hogs_.front().winSize) {
      throw std::runtime_error("HOG depth model '" + params_.depth_model_path +
                               "' must have the person models' window size");
    }
    depth_svm_ = depth.svmDetector;
  }
}

namespace {

// A window's body region in the image: from its top-left corner `tl` (full-image px), a
// window `win` wide and body_height window px tall at `px` image px per window px, clipped.
cv::Rect bodyRect(const cv::Point2f& tl, float px, const cv::Size& win, float body_height,
                  const cv::Size& image) {
  return cv::Rect(cv::Point(static_cast<int>(tl.x), static_cast<int>(tl.y)),
                  cv::Size(static_cast<int>(win.width * px), static_cast<int>(body_height * px))) &
         cv::Rect(cv::Point(0, 0), image);
}

double margin(const std::vector<float>& svm, const std::vector<float>& descriptor) {
  const size_t n = descriptor.size();
  double s = svm.size() > n ? svm[n] : 0.0;  // the bias, as detect() reads it
  for (size_t i = 0; i < n; ++i) s += static_cast<double>(svm[i]) * descriptor[i];
  return s;
}

}  // namespace

double HogClassifier::scoreOneWindow(const cv::Mat& window, bool seated, bool* by_seated,
                                     bool* own_model_only) const {
  std::vector<float> descriptor;
  hogs_.front().compute(window, descriptor);
  double best = -std::numeric_limits<double>::infinity();
  // hogs_ holds our model first, then OpenCV's default (kBoth); either alone otherwise.
  double default_margin = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < hogs_.size(); ++i) {
    const double m = margin(hogs_[i].svmDetector, descriptor);
    best = std::max(best, m);
    const bool is_default = params_.model != HogModel::kFile && i + 1 == hogs_.size();
    if (is_default) default_margin = m;
  }
  *own_model_only = params_.model != HogModel::kOpenCvDefault &&
                    best > params_.hit_threshold && default_margin <= params_.hit_threshold;
  *by_seated = false;
  if (seated && !seated_.empty()) {
    const double s =
        margin(seated_, descriptor) - params_.seated_hit_threshold + params_.hit_threshold;
    // Only the seated model makes it a person: the caller checks such hits further.
    *by_seated = s > best && best <= params_.hit_threshold;
    best = std::max(best, s);
  }
  return best;
}

std::optional<HogHit> HogClassifier::classifyDepth(const cv::Mat& depth_m,
                                                   const PersonWindow& w) const {
  if (depth_svm_.empty() || depth_m.type() != CV_32FC1) return std::nullopt;
  const cv::Size win = hogs_.front().winSize;
  const std::optional<WindowGeometry> g = windowGeometry(
      depth_m, w, params_.scales.front(), win, params_.top_margin, params_.body_height, 0);
  if (!g) return std::nullopt;
  const cv::Rect rect = sourceRect(depth_m.size(), *g);
  if (rect.empty()) return std::nullopt;
  // Only the pixels this window reads are coded: a frame's few windows, not its 300k pixels.
  cv::Mat code;
  codeDepth(depth_m(rect), depth_code_, code);
  const cv::Mat window = resampleRegion(code, rect, *g);
  if (window.empty()) return std::nullopt;
  std::vector<float> descriptor;
  hogs_.front().compute(window, descriptor);
  HogHit hit;
  hit.score = margin(depth_svm_, descriptor) - params_.depth_hit_threshold + params_.hit_threshold;
  hit.person = hit.score > params_.hit_threshold;
  hit.by_depth = true;
  const float px = 1.0f / g->k;
  hit.rect = bodyRect({g->origin.x, g->origin.y + params_.top_margin * px}, px, win,
                      params_.body_height, depth_m.size());
  return hit;
}

cv::Mat HogClassifier::expectedThumbnail(const cv::Mat& bgr, const PersonWindow& w) const {
  const cv::Size win = hogs_.front().winSize;
  const std::optional<WindowGeometry> g =
      windowGeometry(bgr, w, params_.scales.front(), win, params_.top_margin,
                     params_.body_height, params_.search_strides * hogs_.front().blockStride.width);
  return g ? windowThumbnail(bgr, *g, hogs_.front().cellSize.width) : cv::Mat();
}

std::optional<HogHit> HogClassifier::classify(const cv::Mat& bgr, const PersonWindow& w,
                                              bool seated) const {
  const cv::Size win = hogs_.front().winSize;
  const cv::Size stride = hogs_.front().blockStride;
  const int search_px = params_.search_strides * stride.width;
  std::optional<HogHit> best;
  std::vector<cv::Point> locations;
  std::vector<double> weights;
  for (const float scale : params_.scales) {
    cv::Point2f origin;
    float px = 1.0f;
    const cv::Mat region = extractWindowRegion(bgr, w, scale, win, params_.top_margin,
                                               params_.body_height, search_px, &origin, &px);
    if (region.empty()) continue;
    if (search_px == 0) {
      // One window: its descriptor is computed once and scored by each model's SVM, instead
      // of detect() recomputing gradients and histograms per model (kBoth).
      bool by_seated = false, own_only = false;
      const double score = scoreOneWindow(region, seated, &by_seated, &own_only);
      if (!best || score > best->score) {
        HogHit hit;
        hit.score = score;
        hit.seated = by_seated;
        hit.own_model_only = own_only;
        hit.rect = bodyRect({origin.x, origin.y + params_.top_margin * px}, px, win,
                            params_.body_height, bgr.size());
        best = hit;
      }
      if (params_.stop_at_first_hit && best->score > params_.hit_threshold) break;
      if (scale == params_.scales.front() && best->score < params_.other_scales_min_score) break;
      continue;
    }
    for (const cv::HOGDescriptor& hog : hogs_) {
      // All windows scored (threshold below any margin) so the caller sees the best one.
      hog.detect(region, locations, weights, -std::numeric_limits<double>::max(), stride,
                 cv::Size(0, 0));
      for (size_t i = 0; i < locations.size() && i < weights.size(); ++i) {
        if (best && weights[i] <= best->score) continue;
        const cv::Point2f tl(origin.x + locations[i].x * px,
                             origin.y + (locations[i].y + params_.top_margin) * px);
        HogHit hit;
        hit.score = weights[i];
        hit.rect = bodyRect(tl, px, win, params_.body_height, bgr.size());
        best = hit;
      }
    }
    // Scales are tried in order (expected size first): once one window is a person, the
    // other scales would only refine the score, and HOG is the detector's largest cost.
    if (params_.stop_at_first_hit && best && best->score > params_.hit_threshold) break;
    if (scale == params_.scales.front() && best && best->score < params_.other_scales_min_score) {
      break;
    }
  }
  if (best) best->person = best->score > params_.hit_threshold;
  return best;
}

}  // namespace pdt
