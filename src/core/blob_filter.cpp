#include "pdt/core/blob_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pdt {

const char* toString(BlobRejection reason) {
  switch (reason) {
    case BlobRejection::kNone: return "accepted";
    case BlobRejection::kTooFar: return "too far";
    case BlobRejection::kTooSmall: return "too small";
    case BlobRejection::kTooShort: return "too short";
    case BlobRejection::kTooNarrow: return "too narrow";
    case BlobRejection::kTopTooLow: return "top too low";
    case BlobRejection::kTopTooHigh: return "top too high";
    case BlobRejection::kTooTall: return "too tall";
    case BlobRejection::kTooWide: return "too wide";
    case BlobRejection::kTooFlat: return "too flat";
  }
  return "unknown";
}

BlobRejection checkBlob(const Blob& b, const BlobFilterParams& p) {
  if (b.centroid.z() > p.max_distance) return BlobRejection::kTooFar;
  if (b.area < p.min_area) return BlobRejection::kTooSmall;
  if (b.height < p.min_height) return BlobRejection::kTooShort;
  if (b.width < p.min_width) return BlobRejection::kTooNarrow;
  if (!std::isnan(b.top_height)) {
    if (b.top_height < p.min_top_height) return BlobRejection::kTopTooLow;
    if (b.top_height > p.max_top_height) return BlobRejection::kTopTooHigh;
  }
  if (b.height > p.max_height) return BlobRejection::kTooTall;
  if (b.width > p.max_width) return BlobRejection::kTooWide;
  if (b.height < p.min_aspect * b.width) return BlobRejection::kTooFlat;
  return BlobRejection::kNone;
}

namespace {

// A low shelf beside the people: a couch back, a desk or a chair seat a person stands
// against, joined to them in depth. Beyond the outermost head, the part of the profile that
// is lower than any head (min_top_height) up to the blob's edge is cut off when it is wider
// than split_shelf_width: the filter would reject it alone as "top too low", and wider than
// the legs of a person seated side-on, the one low part of a body that reaches that far.
// Nothing within split_shelf_reach of the head is cut: the shoulders and the arms hang lower
// than a head and stay with it.
void addShelfCuts(const std::vector<float>& prof, int first_peak, int last_peak,
                  const BlobFilterParams& p, std::vector<int>& cuts) {
  const int nb = static_cast<int>(prof.size());
  const int min_bins = static_cast<int>(std::ceil(p.split_shelf_width / p.split_bin));
  const int reach = static_cast<int>(std::ceil(p.split_shelf_reach / p.split_bin));
  const auto low = [&](int b) { return !(prof[b] >= p.min_top_height); };
  if (!low(first_peak)) {
    int b = 0;
    while (b < first_peak && low(b)) ++b;
    b = std::min(b, first_peak - reach);  // bins 0..b-1 are the shelf
    if (b >= min_bins) cuts.push_back(b - 1);
  }
  if (!low(last_peak)) {
    int b = nb - 1;
    while (b > last_peak && low(b)) --b;
    b = std::max(b, last_peak + reach);  // bins b+1..nb-1 are the shelf
    if (nb - 1 - b >= min_bins) cuts.push_back(b);
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
}

}  // namespace

int splitBlob(SegmentationResult& seg, const Blob& blob, const BlobFilterParams& p) {
  const BlobAxes ax = blobAxes(seg.floor);
  const int s = seg.downsample;
  const cv::Rect roi(blob.bbox.x / s, blob.bbox.y / s, (blob.bbox.width + s - 1) / s,
                     (blob.bbox.height + s - 1) / s);
  const cv::Rect inside = roi & cv::Rect(0, 0, seg.labels.cols, seg.labels.rows);
  float amin = std::numeric_limits<float>::max(), amax = -amin;
  for (int r = inside.y; r < inside.br().y; ++r) {
    const int* l = seg.labels.ptr<int>(r);
    const cv::Vec3f* row = seg.points.ptr<cv::Vec3f>(r);
    for (int c = inside.x; c < inside.br().x; ++c) {
      if (l[c] != blob.label) continue;
      const float a = ax.across.dot(Eigen::Vector3f(row[c][0], row[c][1], row[c][2]));
      amin = std::min(amin, a);
      amax = std::max(amax, a);
    }
  }
  if (!(amax > amin)) return 1;
  const int nb = static_cast<int>((amax - amin) / p.split_bin) + 1;
  const float none = -std::numeric_limits<float>::infinity();
  std::vector<float> top(nb, none);
  const auto binOf = [&](float a) { return std::min(nb - 1, static_cast<int>((a - amin) / p.split_bin)); };
  for (int r = inside.y; r < inside.br().y; ++r) {
    const int* l = seg.labels.ptr<int>(r);
    const cv::Vec3f* row = seg.points.ptr<cv::Vec3f>(r);
    for (int c = inside.x; c < inside.br().x; ++c) {
      if (l[c] != blob.label) continue;
      const Eigen::Vector3f q(row[c][0], row[c][1], row[c][2]);
      float& t = top[binOf(ax.across.dot(q))];
      t = std::max(t, ax.up.dot(q) + ax.offset);
    }
  }
  // 3-tap median: one stray pixel must not make a head.
  std::vector<float> prof(top);
  for (int b = 1; b + 1 < nb; ++b) {
    float v[3] = {top[b - 1], top[b], top[b + 1]};
    std::sort(v, v + 3);
    prof[b] = v[1];
  }
  const int half = std::max(1, static_cast<int>(0.5f * p.split_min_separation / p.split_bin));
  std::vector<int> peaks;
  for (int b = 0; b < nb; ++b) {
    if (prof[b] == none) continue;
    bool is_max = true;
    for (int k = std::max(0, b - half); k <= std::min(nb - 1, b + half) && is_max; ++k) {
      is_max = prof[k] < prof[b] || (prof[k] == prof[b] && k >= b);
    }
    if (is_max) peaks.push_back(b);
  }
  std::vector<int> cuts;
  for (bool changed = true; changed && peaks.size() >= 2;) {
    changed = false;
    cuts.clear();
    for (size_t i = 0; i + 1 < peaks.size(); ++i) {
      const auto lo = std::min_element(prof.begin() + peaks[i], prof.begin() + peaks[i + 1] + 1);
      const float valley = *lo;
      if (std::min(prof[peaks[i]], prof[peaks[i + 1]]) - valley < p.split_min_prominence) {
        peaks.erase(peaks.begin() + (prof[peaks[i]] < prof[peaks[i + 1]] ? i : i + 1));
        changed = true;
        break;
      }
      cuts.push_back(static_cast<int>(lo - prof.begin()));
    }
  }
  if (peaks.size() < 2) cuts.clear();
  if (ax.has_floor && p.split_shelf_width > 0.0f && !peaks.empty()) {
    addShelfCuts(prof, peaks.front(), peaks.back(), p, cuts);
  }
  if (cuts.empty()) return 1;
  const int first_new = seg.num_regions + 1;
  for (int r = inside.y; r < inside.br().y; ++r) {
    int* l = seg.labels.ptr<int>(r);
    const cv::Vec3f* row = seg.points.ptr<cv::Vec3f>(r);
    for (int c = inside.x; c < inside.br().x; ++c) {
      if (l[c] != blob.label) continue;
      const int b = binOf(ax.across.dot(Eigen::Vector3f(row[c][0], row[c][1], row[c][2])));
      const int part = static_cast<int>(std::lower_bound(cuts.begin(), cuts.end(), b) - cuts.begin());
      if (part > 0) l[c] = first_new + part - 1;
    }
  }
  seg.num_regions += static_cast<int>(cuts.size());
  return static_cast<int>(cuts.size()) + 1;
}

bool measuredBlobsFit(const SegmentationResult& seg, const std::vector<Blob>& measured) {
  if (static_cast<int>(measured.size()) != seg.num_regions) return false;
  for (size_t i = 0; i < measured.size(); ++i) {
    if (measured[i].label != static_cast<int>(i) + 1) return false;
  }
  return true;
}

BlobFilterResult filterBlobs(SegmentationResult& seg, const BlobFilterParams& params) {
  return filterBlobs(seg, params, extractBlobs(seg));
}

BlobFilterResult filterBlobs(SegmentationResult& seg, const BlobFilterParams& params,
                             std::vector<Blob> blobs) {
  if (!measuredBlobsFit(seg, blobs)) {
    throw std::invalid_argument("filterBlobs: " + std::to_string(blobs.size()) +
                                " measured blobs do not match the " +
                                std::to_string(seg.num_regions) + " labels of the segmentation");
  }
  BlobFilterResult res;
  const int unsplit_regions = seg.num_regions;
  std::vector<uint8_t> changed(static_cast<size_t>(unsplit_regions) + 1, 0);
  for (const Blob& b : blobs) {
    const BlobRejection why = checkBlob(b, params);
    const bool may_split = why == BlobRejection::kNone || why == BlobRejection::kTooWide;
    if (may_split && b.width > params.split_width && b.width <= params.max_group_width &&
        splitBlob(seg, b, params) > 1) {
      ++res.split_blobs;
      changed[b.label] = 1;
    }
  }
  if (res.split_blobs > 0) {
    // Only the split blobs and their new parts are measured again; the rest keep their
    // statistics, in label order as extractBlobs gives them.
    changed.resize(static_cast<size_t>(seg.num_regions) + 1, 1);
    std::vector<Blob> remeasured = extractBlobs(seg, changed);
    std::vector<Blob> merged;
    merged.reserve(blobs.size() + remeasured.size());
    for (const Blob& b : blobs) {
      if (!changed[b.label]) merged.push_back(b);
    }
    merged.insert(merged.end(), remeasured.begin(), remeasured.end());
    std::stable_sort(merged.begin(), merged.end(),
                     [](const Blob& a, const Blob& b) { return a.label < b.label; });
    for (size_t i = 0; i < merged.size(); ++i) merged[i].id = static_cast<uint32_t>(i);
    blobs = std::move(merged);
  }
  for (Blob& b : blobs) {
    const BlobRejection why = checkBlob(b, params);
    if (why == BlobRejection::kNone) {
      res.accepted.push_back(b);
    } else {
      res.rejected.push_back({b, why});
    }
  }
  uint32_t id = 0;
  for (Blob& b : res.accepted) b.id = id++;
  for (RejectedBlob& r : res.rejected) r.blob.id = id++;
  return res;
}

}  // namespace pdt
