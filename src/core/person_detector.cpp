#include "pdt/core/person_detector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace pdt {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

float project(const CameraIntrinsics& k, const Eigen::Vector3f& p) {
  return k.fy * p.y() / p.z() + k.cy;
}

bool mayHidePerson(BlobRejection r) {
  return r == BlobRejection::kTooWide || r == BlobRejection::kTooTall ||
         r == BlobRejection::kTopTooHigh || r == BlobRejection::kTooFlat;
}

cv::Rect padded(const cv::Rect& r, float pad) {
  const int dx = static_cast<int>(r.width * pad), dy = static_cast<int>(r.height * pad);
  return {r.x - dx, r.y - dy, r.width + 2 * dx, r.height + 2 * dy};
}

// Median of the valid depths in the middle of an upper-body box (avoids the background
// showing beside the shoulders and above the head).
std::optional<float> upperBodyDepth(const cv::Mat& depth, const cv::Rect& r) {
  const cv::Rect core =
      cv::Rect(r.x + r.width / 4, r.y + r.height / 3, r.width / 2, r.height / 2) &
      cv::Rect(0, 0, depth.cols, depth.rows);
  std::vector<float> z;
  for (int v = core.y; v < core.y + core.height; v += 2) {
    const float* row = depth.ptr<float>(v);
    for (int u = core.x; u < core.x + core.width; u += 2) {
      if (std::isfinite(row[u]) && row[u] > 0.0f) z.push_back(row[u]);
    }
  }
  if (z.size() < 10) return std::nullopt;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

}  // namespace

Eigen::Isometry3f mountingFromFloor(const FloorPlane& floor) {
  const Eigen::Vector3f n = floor.normal.normalized();
  // mountingTransform's "up" in the optical frame is (0, -cos t, -sin t).
  return mountingTransform(floor.offset, std::atan2(-n.z(), -n.y()));
}

PersonWindow personWindow(const Blob& blob, const FloorEstimate& floor,
                          const CameraIntrinsics& k, const PersonDetectorParams& params) {
  const Eigen::Vector3f& c = blob.centroid;
  PersonWindow w;
  w.u = k.fx * c.x() / c.z() + k.cx;
  // A top at the image border is the border, not the head (train_hog_svm.py: same rule).
  const bool top_cut = blob.bbox.y <= 2;
  if (!floor.valid()) {
    w.v_top = static_cast<float>(blob.bbox.y);
    w.v_bottom = w.v_top + k.fy * params.default_person_height / c.z();
    return w;
  }
  const Eigen::Vector3f& n = floor.plane.normal;
  const Eigen::Vector3f ground = c - floor.plane.height(c) * n;
  w.v_bottom = project(k, ground);
  float h = std::isfinite(blob.top_height) ? blob.top_height : params.default_person_height;
  if (top_cut) h = std::max(h, params.default_person_height);
  h = std::min(h, params.max_person_height);
  w.v_top = top_cut ? project(k, ground + h * n) : static_cast<float>(blob.bbox.y);
  return w;
}

PersonDetector::PersonDetector(const PersonDetectorParams& params, HaarDetectFn haar)
    : params_(params), hog_(params.hog) {
  if (params_.use_haar) {
    haar_ = haar ? std::make_unique<HaarFallback>(params_.haar, std::move(haar))
                 : std::make_unique<HaarFallback>(params_.haar);
  }
}

PersonDetectionResult PersonDetector::detect(
    const cv::Mat& bgr, const cv::Mat& depth, const CameraIntrinsics& k,
    const std::optional<Eigen::Isometry3f>& T_base_camera, uint64_t frame_id) {
  const auto t_start = Clock::now();
  PersonDetectionResult out;
  segmentDepth(depth, k, params_.segmentation, T_base_camera, seg_);
  out.timings.segmentation = msSince(t_start);
  out.floor = seg_.floor;

  auto t0 = Clock::now();
  out.blobs = filterBlobs(seg_, params_.filter);
  out.timings.filter = msSince(t0);

  const Eigen::Isometry3f T =
      T_base_camera ? *T_base_camera
                    : (seg_.floor.valid() ? mountingFromFloor(seg_.floor.plane)
                                          : mountingTransform(0.0f, 0.0f));
  const Eigen::Vector3f axis = T.linear().col(2);
  const CameraMount2D mount{T.translation().x(), T.translation().y(),
                            std::atan2(axis.y(), axis.x())};
  const auto make = [&](DetectorLayer layer, double conf, const Eigen::Vector3f& p_cam,
                        const cv::Rect& bbox, int blob) {
    PersonDetection d;
    d.layer = layer;
    d.confidence = conf;
    d.position_camera = p_cam;
    const Eigen::Vector3f ground =
        seg_.floor.valid() ? Eigen::Vector3f(p_cam - seg_.floor.plane.height(p_cam) *
                                                         seg_.floor.plane.normal)
                           : p_cam;
    d.position_base = T * ground;
    d.position_base.z() = 0.0f;
    d.covariance.setZero();
    d.covariance.topLeftCorner<2, 2>() = measurementCovariance(
        d.position_base.head<2>().cast<double>(), mount, params_.noise);
    d.covariance(2, 2) = 1e4;  // height is not measured (msg: unset > 9999)
    d.bbox = bbox;
    d.blob = blob;
    return d;
  };

  t0 = Clock::now();
  std::vector<PersonDetection> found;
  std::vector<cv::Rect> haar_regions;
  for (size_t i = 0; i < out.blobs.accepted.size(); ++i) {
    const Blob& b = out.blobs.accepted[i];
    const auto hit = hog_.classify(bgr, personWindow(b, seg_.floor, k, params_));
    HogHit h = hit.value_or(HogHit{-std::numeric_limits<double>::infinity(), {}, false});
    out.hog.push_back(h);
    if (h.person) {
      found.push_back(make(DetectorLayer::kHog, h.score, b.centroid, b.bbox, static_cast<int>(i)));
    } else if (b.centroid.z() <= params_.haar_max_depth) {
      haar_regions.push_back(padded(b.bbox, params_.haar_region_pad));
    }
  }
  out.timings.hog = msSince(t0);

  t0 = Clock::now();
  if (haar_) {
    const bool hog_found = !found.empty();
    if (!hog_found) {
      std::vector<const RejectedBlob*> cands;
      for (const RejectedBlob& r : out.blobs.rejected) {
        if (mayHidePerson(r.reason) && r.blob.centroid.z() <= params_.haar_max_depth) {
          cands.push_back(&r);
        }
      }
      std::sort(cands.begin(), cands.end(), [](const RejectedBlob* a, const RejectedBlob* b) {
        return a->blob.centroid.z() < b->blob.centroid.z();
      });
      for (const RejectedBlob* r : cands) haar_regions.push_back(padded(r->blob.bbox, params_.haar_region_pad));
      if (static_cast<int>(haar_regions.size()) > params_.haar_max_regions) {
        haar_regions.resize(params_.haar_max_regions);
      }
      if (!haar_regions.empty()) {
        haar_->submit(makeHaarRequest(frame_id, bgr, haar_regions));
        out.haar_requested = true;
      }
    }
    // Polled every frame so that a stale result never outlives the frame it was for.
    const auto res = haar_->pollFresh(frame_id);
    if (res && !hog_found) {
      out.haar_frame = res->frame_id;
      for (const HaarDetection& d : res->detections) {
        const auto z = upperBodyDepth(depth, d.rect);
        if (!z) continue;
        const float width_m = d.rect.width * *z / k.fx;
        if (width_m < params_.haar_min_width_m || width_m > params_.haar_max_width_m) continue;
        const Eigen::Vector3f p = k.backProject(d.rect.x + 0.5f * d.rect.width,
                                                d.rect.y + 0.5f * d.rect.height, *z);
        found.push_back(make(DetectorLayer::kHaar, d.neighbours, p, d.rect, -1));
      }
    }
  }
  out.timings.haar = msSince(t0);

  if (params_.emit_depth_only) {
    for (size_t i = 0; i < out.blobs.accepted.size(); ++i) {
      if (out.hog[i].person) continue;
      const Blob& b = out.blobs.accepted[i];
      found.push_back(make(DetectorLayer::kDepth, out.hog[i].score, b.centroid, b.bbox,
                           static_cast<int>(i)));
    }
  }

  // NMS on the floor: classifier layers before depth-only, then by confidence within one.
  std::stable_sort(found.begin(), found.end(), [](const PersonDetection& a, const PersonDetection& b) {
    const bool ca = a.layer != DetectorLayer::kDepth, cb = b.layer != DetectorLayer::kDepth;
    return ca != cb ? ca : a.confidence > b.confidence;
  });
  for (const PersonDetection& d : found) {
    const bool dup = std::any_of(out.persons.begin(), out.persons.end(), [&](const PersonDetection& e) {
      return (d.position_base - e.position_base).head<2>().norm() < params_.nms_ground_distance;
    });
    if (!dup) out.persons.push_back(d);
  }
  out.timings.total = msSince(t_start);
  return out;
}

}  // namespace pdt
