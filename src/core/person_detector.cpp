#include "pdt/core/person_detector.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pdt/core/track_matching.h"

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

// Fractions of a patch's pixels at the body's depth (within `band` of z) and behind it
// (farther than z + band, or no depth: the sensor's range ends in the room behind).
struct PatchDepths {
  float body = 0.0f;
  float behind = 0.0f;
};
PatchDepths patchDepths(const cv::Mat& depth, cv::Rect r, float z, float band) {
  r &= cv::Rect(0, 0, depth.cols, depth.rows);
  PatchDepths out;
  if (r.area() == 0) return out;
  int body = 0, behind = 0;
  for (int v = r.y; v < r.y + r.height; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = r.x; u < r.x + r.width; ++u) {
      const float d = row[u];
      if (!(d > 0.0f) || d > z + band) {
        ++behind;
      } else if (d >= z - band) {
        ++body;
      }
    }
  }
  out.body = static_cast<float>(body) / r.area();
  out.behind = static_cast<float>(behind) / r.area();
  return out;
}

}  // namespace

bool upperBodySilhouette(const cv::Mat& depth, const cv::Rect& box, float z,
                         const PersonDetectorParams& p) {
  const int w = box.width, h = box.height;
  const int corner_w = w / 5, top_h = h * 3 / 10;
  const PatchDepths head =
      patchDepths(depth, cv::Rect(box.x + w * 2 / 5, box.y + h / 20, w / 5, top_h), z,
                  p.haar_silhouette_band);
  const PatchDepths left =
      patchDepths(depth, cv::Rect(box.x, box.y, corner_w, top_h), z, p.haar_silhouette_band);
  const PatchDepths right = patchDepths(
      depth, cv::Rect(box.x + w - corner_w, box.y, corner_w, top_h), z, p.haar_silhouette_band);
  return head.body >= p.haar_min_head_fraction &&
         0.5f * (left.behind + right.behind) >= p.haar_min_background_fraction;
}

bool PersonDetector::headTooBroad(const cv::Mat& depth, const CameraIntrinsics& k,
                                  const cv::Rect& upper_body, float z) const {
  if (!params_.upper_body_head_breadth) return false;
  const float breadth = headBreadth(depth, k, upper_body, z, params_.haar_silhouette_band,
                                    params_.head_shoulders.head_band);
  return breadth > params_.head_shoulders.max_head_width;
}

bool PersonDetector::ownModelHitHasHead(const cv::Mat& depth, const CameraIntrinsics& k,
                                        const HogHit& hit, const Blob& b) const {
  const float z = b.centroid.z();
  // The head's run ends at a depth edge as region growing draws it (segmentation.yaml
  // robust/edge_k, edge_c): a person against a wall keeps the wall out of the breadth.
  const RobustSegmentationParams& rp = params_.segmentation.robust;
  const float max_step = rp.edge_k * depthSigma(z) + rp.edge_c;
  if (headBreadth(depth, k, hit.rect, z, params_.haar_silhouette_band,
                  params_.head_shoulders.head_band, max_step) <=
      params_.head_shoulders.max_head_width) {
    return true;
  }
  // Dark hair returns no depth: the blob then ends at the forehead or the neck, and what
  // headBreadth measured is the shoulders. Right above such a top (the 5 cm above it, in the
  // window's middle fifth) most pixels have no reading; above an object's top, the room
  // behind it reads.
  constexpr float kAboveTop = 0.05f;  // m
  const int rows = std::max(2, static_cast<int>(kAboveTop * k.fy / z));
  const cv::Rect above(hit.rect.x + hit.rect.width * 2 / 5, b.bbox.y - rows,
                       std::max(1, hit.rect.width / 5), rows);
  const cv::Rect r = above & cv::Rect(0, 0, depth.cols, depth.rows);
  if (r.area() == 0) return false;
  int missing = 0;
  for (int v = r.y; v < r.br().y; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = r.x; u < r.br().x; ++u) missing += !(row[u] > 0.0f);  // NaN counts too
  }
  return 2 * missing >= r.area();
}

bool PersonDetector::sideCutBody(const cv::Mat& depth, const RejectedBlob& r) const {
  if (r.reason != BlobRejection::kTooNarrow) return false;
  // The image's side cuts the body: its measured width is a lower bound, so only the width
  // test may fail; every other limit of a person must hold.
  BlobFilterParams any_width = params_.filter;
  any_width.min_width = 0.0f;
  if (checkBlob(r.blob, any_width) != BlobRejection::kNone) return false;
  const BorderContact c = borderContact(depth, r.blob.bbox);
  return c.left || c.right;
}

PersonWindow personWindow(const Blob& blob, const FloorEstimate& floor,
                          const CameraIntrinsics& k, const PersonDetectorParams& params) {
  return personWindow(blob, floor, k, params, blob.bbox.y <= 2);
}

PersonWindow personWindow(const Blob& blob, const FloorEstimate& floor,
                          const CameraIntrinsics& k, const PersonDetectorParams& params,
                          bool top_cut) {
  const Eigen::Vector3f& c = blob.centroid;
  PersonWindow w;
  w.u = k.fx * c.x() / c.z() + k.cx;
  // A cut top is the border, not the head: the head comes from the assumed height
  // (train_hog_svm.py crops its windows by the same rule).
  if (!floor.valid()) {
    w.v_top = static_cast<float>(blob.bbox.y);
    w.v_bottom = w.v_top + k.fy * params.default_person_height / c.z();
    return w;
  }
  const Eigen::Vector3f& n = floor.plane.normal;
  const Eigen::Vector3f ground = c - floor.plane.height(c) * n;
  if (!(ground.z() > 0.3f)) {  // floor point behind or at the camera: implausible floor
    return personWindow(blob, FloorEstimate{}, k, params, top_cut);
  }
  w.v_bottom = project(k, ground);
  float h = std::isfinite(blob.top_height) ? blob.top_height : params.default_person_height;
  if (top_cut) h = std::max(h, params.default_person_height);
  h = std::min(h, params.max_person_height);
  w.v_top = top_cut ? project(k, ground + h * n) : static_cast<float>(blob.bbox.y);
  return w;
}

std::vector<double> hogDecisionThresholds(const PersonDetectorParams& p) {
  const double t = p.hog.hit_threshold;
  return {t, t + p.head_dropout_margin, t + p.unverified_floor_margin,
          p.head_shoulders.min_hog_margin_uncut};
}

PersonDetector::PersonDetector(const PersonDetectorParams& params, HaarDetectFn haar)
    : params_(params),
      hog_(params.hog),
      hog_reuse_(params.hog_reuse, hogDecisionThresholds(params)),
      floor_tracker_(params.segmentation.floor_tracking) {
  if (params_.use_haar) {
    haar_ = haar ? std::make_unique<HaarFallback>(params_.haar, std::move(haar))
                 : std::make_unique<HaarFallback>(params_.haar);
  }
}

HaarStats PersonDetector::haarStats() const { return haar_ ? haar_->stats() : HaarStats{}; }

std::string PersonDetector::haarWorkerPriorityError() const {
  return haar_ ? haar_->workerPriorityError() : std::string();
}

PersonDetection PersonDetector::makeDetection(DetectorLayer layer, double confidence,
                                              const Eigen::Vector3f& p_cam, const cv::Rect& bbox,
                                              int blob) const {
  PersonDetection d;
  d.layer = layer;
  d.confidence = confidence;
  d.position_camera = p_cam;
  const FloorEstimate& floor = floor_;
  // The camera sees the body's front: the centre is about half a body depth farther along
  // the ray than the visible surface's centroid.
  const Eigen::Vector3f centre = p_cam + params_.body_half_depth * p_cam.normalized();
  const Eigen::Vector3f ground =
      floor.valid() ? Eigen::Vector3f(centre - floor.plane.height(centre) * floor.plane.normal)
                    : centre;
  d.position_base = T_base_camera_ * ground;
  d.position_base.z() = 0.0f;
  d.covariance.topLeftCorner<2, 2>() =
      measurementCovariance(d.position_base.head<2>().cast<double>(), mount_, params_.noise);
  d.covariance(2, 2) = 1e4;  // height is not measured (msg: unset > 9999)
  d.bbox = bbox;
  d.blob = blob;
  return d;
}

void PersonDetector::setBlobSize(PersonDetection& d, const Blob& b) const {
  // With a floor, the top's height is the stature (feet hidden by furniture do not shrink
  // it); without one, the blob's vertical extent is all there is.
  const bool top_known = std::isfinite(b.top_height);
  d.extent = top_known && b.top_height < params_.seated_max_top ? BodyExtent::kSeated
                                                                 : BodyExtent::kFullBody;
  d.size = BodySize{b.width, top_known ? b.top_height : b.height};
}

std::vector<cv::Rect> PersonDetector::haarRegions(const PersonDetectionResult& res) const {
  std::vector<std::pair<float, cv::Rect>> cands;  // (depth, region): nearest first
  for (size_t i = 0; i < res.blobs.accepted.size(); ++i) {
    const Blob& b = res.blobs.accepted[i];
    if (!res.hog[i].person) cands.emplace_back(b.centroid.z(), b.bbox);
  }
  for (const RejectedBlob& r : res.blobs.rejected) {
    if (mayHidePerson(r.reason)) cands.emplace_back(r.blob.centroid.z(), r.blob.bbox);
  }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<cv::Rect> regions;
  for (const auto& [z, bbox] : cands) {
    if (z > params_.haar_max_depth) break;
    if (static_cast<int>(regions.size()) == params_.haar_max_regions) break;
    regions.push_back(padded(bbox, params_.haar_region_pad));
  }
  return regions;
}

void PersonDetector::haarLayer(const cv::Mat& bgr, const cv::Mat& depth,
                               const CameraIntrinsics& k, uint64_t frame_id, double stamp,
                               std::vector<PersonDetection>& found, PersonDetectionResult& out) {
  // Under kFrame a frame where HOG found somebody neither asks for nor uses a cascade run.
  const bool skip = params_.haar_gate == HaarGate::kFrame && !found.empty();
  if (!skip) {
    const std::vector<cv::Rect> regions = haarRegions(out);
    if (!regions.empty()) {
      haar_->submit(makeHaarRequest(frame_id, bgr, regions, stamp));
      out.haar_requested = true;
    }
  }
  // Polled every frame so that a stale result never outlives the frame it was for.
  const auto res = haar_->pollFresh(frame_id, stamp);
  if (!res || skip) return;
  out.haar_frame = res->frame_id;
  for (const HaarDetection& d : res->detections) {
    const auto z = upperBodyDepth(depth, d.rect);
    if (!z) continue;
    const float width_m = d.rect.width * *z / k.fx;
    if (width_m < params_.haar_min_width_m || width_m > params_.haar_max_width_m) continue;
    if (params_.haar_silhouette && !upperBodySilhouette(depth, d.rect, *z, params_)) continue;
    if (headTooBroad(depth, k, d.rect, *z)) continue;
    const Eigen::Vector3f p =
        k.backProject(d.rect.x + 0.5f * d.rect.width, d.rect.y + 0.5f * d.rect.height, *z);
    PersonDetection haar = makeDetection(DetectorLayer::kHaar, d.neighbours, p, d.rect, -1);
    // Under kBlob `found` holds HOG's persons: a hit on one is that person. (suppress()
    // would rank the two by confidence, and neighbour counts are not SVM margins.)
    if (samePersonAsAny(haar, found)) continue;
    found.push_back(std::move(haar));
    found.back().extent = BodyExtent::kUpperBody;
    found.back().size = BodySize{width_m, d.rect.height * *z / k.fy};
  }
}

void PersonDetector::headShouldersLayer(const cv::Mat& depth, const CameraIntrinsics& k,
                                        std::vector<PersonDetection>& found,
                                        const PersonDetectionResult& out) const {
  const HeadShouldersParams& p = params_.head_shoulders;
  if (!p.enabled) return;
  const auto look = [&](const Blob& b, int index) {
    const HeadShouldersResult hs = headShoulders(depth, k, out.floor, b, p);
    if (hs.person && !headTooBroad(depth, k, hs.head_box, b.centroid.z())) {
      found.push_back(
          makeDetection(DetectorLayer::kHeadShoulders, hs.ratio, b.centroid, b.bbox, index));
      // Head and shoulders of a close person: the legs (and the height) are out of view.
      found.back().extent = BodyExtent::kUpperBody;
      found.back().size = BodySize{b.width, NAN};
    }
  };
  // The profile backed by a HOG margin short of the threshold, on a body whose legs are in
  // view (min_hog_margin_uncut): a wrong floor prior or an unusual pose costs HOG its margin,
  // not the depth profile.
  HeadShouldersParams uncut = p;
  uncut.require_cut_bottom = false;
  const auto lookUncut = [&](const Blob& b, int index, double hog_score) {
    if (!(hog_score > p.min_hog_margin_uncut)) return;  // NaN: off
    const HeadShouldersResult hs = headShoulders(depth, k, out.floor, b, uncut);
    if (!hs.person || headTooBroad(depth, k, hs.head_box, b.centroid.z())) return;
    found.push_back(makeDetection(DetectorLayer::kHeadShoulders, hs.ratio, b.centroid, b.bbox,
                                  index));
    setBlobSize(found.back(), b);
  };
  for (size_t i = 0; i < out.blobs.accepted.size(); ++i) {
    if (out.hog[i].person) continue;
    const Blob& b = out.blobs.accepted[i];
    const size_t before = found.size();
    look(b, static_cast<int>(i));
    if (found.size() == before) lookUncut(b, static_cast<int>(i), out.hog[i].score);
  }
  // A close upper body breaks the filter's whole-body limits (too short, top unknown).
  for (const RejectedBlob& r : out.blobs.rejected) {
    if (r.reason != BlobRejection::kTooFar) look(r.blob, -1);
  }
  // A person merged with what they sit on or lean against: a head at a peak of the blob.
  const auto lookPeaks = [&](const Blob& b, int index) {
    for (const HeadShouldersPeak& hp : headShouldersPeaks(depth, k, out.floor, b, p)) {
      if (headTooBroad(depth, k, hp.profile.head_box, hp.centroid.z())) continue;
      found.push_back(makeDetection(DetectorLayer::kHeadShoulders, hp.profile.ratio,
                                    hp.centroid, hp.box, index));
      found.back().extent = BodyExtent::kUpperBody;
      found.back().size = BodySize{hp.profile.shoulder_width, NAN};  // not the furniture's
    }
  };
  for (size_t i = 0; i < out.blobs.accepted.size(); ++i) {
    if (!out.hog[i].person) lookPeaks(out.blobs.accepted[i], static_cast<int>(i));
  }
  for (const RejectedBlob& r : out.blobs.rejected) {
    if (mayHidePerson(r.reason)) lookPeaks(r.blob, -1);
  }
}

HogHit PersonDetector::classifyBlob(const cv::Mat& bgr, const cv::Mat& depth,
                                   const CameraIntrinsics& k, const FloorEstimate& floor,
                                   const Blob& b) {
  const bool top_cut = borderContact(depth, b.bbox).top;
  const bool seated = hog_.hasSeatedModel() && floor.valid() && !top_cut &&
                      b.top_height < params_.hog.seated_max_top;
  HogHit hit = hog_reuse_.classify(hog_, bgr, personWindow(b, floor, k, params_, top_cut), seated)
                   .value_or(HogHit{-std::numeric_limits<double>::infinity(), {}, false});
  // A second try doubles the chances of a false hit: it must clear a higher bar.
  const auto retry = [&](const PersonWindow& w, float margin) {
    const auto second = hog_reuse_.classify(hog_, bgr, w, false);
    if (second && second->score > hit.score) {
      hit = *second;
      hit.person = hit.score > params_.hog.hit_threshold + margin;
    }
  };
  // Dark hair often returns no depth: a standing person's blob then ends at the forehead
  // or the neck. Try the window of a head at the assumed height too.
  if (!hit.person && !top_cut && floor.valid() && b.top_height < params_.head_dropout_height &&
      b.top_height >= params_.head_dropout_min_top) {
    retry(personWindow(b, floor, k, params_, true), params_.head_dropout_margin);
  }
  if (!hit.person && params_.unverified_floor_retry && floor.source == FloorSource::kMounting) {
    retry(personWindow(b, FloorEstimate{}, k, params_, top_cut), params_.unverified_floor_margin);
  }
  // Where the colour image shows no person (dim light, clothes like the wall behind, a
  // texture unlike the training renders) the body's outline in depth still may.
  if (!hit.person && hog_.hasDepthModel()) {
    const auto by_depth = hog_.classifyDepth(depth, personWindow(b, floor, k, params_, top_cut));
    if (by_depth && by_depth->person) hit = *by_depth;
  }
  // Only on a floor the depth confirmed: under a prior alone (kMounting) a blob's top can be
  // off by the prior's error, and the unverified-floor retry above treats it so too.
  const bool floor_seen = floor.valid() && floor.source != FloorSource::kMounting;
  if (hit.person && floor_seen && !top_cut && b.top_height < params_.min_head_top) {
    hit.person = false;
  }
  // The seated model scores blobs of a seated height, where robots and lamps with a head on
  // top stand too: its hits need a head of a person's size, as the upper-body layers do.
  if (hit.person && hit.seated && headTooBroad(depth, k, hit.rect, b.centroid.z())) {
    hit.person = false;
  }
  if (hit.person && hit.own_model_only && params_.own_model_head_breadth && !top_cut &&
      b.top_height >= params_.hog.seated_max_top && !ownModelHitHasHead(depth, k, hit, b)) {
    hit.person = false;
  }
  return hit;
}

bool PersonDetector::samePersonAsAny(const PersonDetection& d,
                                     const std::vector<PersonDetection>& others) const {
  return std::any_of(others.begin(), others.end(), [&](const PersonDetection& e) {
    return (d.position_base - e.position_base).head<2>().norm() < params_.nms_ground_distance;
  });
}

std::vector<PersonDetection> PersonDetector::suppress(std::vector<PersonDetection> found) const {
  // Classifier layers before depth-only ones, then by confidence; a detection closer than
  // nms_ground_distance on the floor to a kept one is the same person.
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    const bool ca = a.layer != DetectorLayer::kDepth, cb = b.layer != DetectorLayer::kDepth;
    return ca != cb ? ca : a.confidence > b.confidence;
  });
  std::vector<PersonDetection> kept;
  for (const PersonDetection& d : found) {
    if (!samePersonAsAny(d, kept)) kept.push_back(d);
  }
  return kept;
}

PersonDetectionResult PersonDetector::detect(
    const cv::Mat& bgr, const cv::Mat& depth, const CameraIntrinsics& k,
    const std::optional<Eigen::Isometry3f>& T_base_camera, uint64_t frame_id, double stamp,
    PriorKind prior_kind) {
  checkImages(bgr, depth);
  const auto t_start = Clock::now();
  segmentDepth(depth, k, params_.segmentation, T_base_camera, floor_tracker_, stamp, seg_,
               prior_kind);
  const double t_seg = msSince(t_start);
  const auto t0 = Clock::now();
  BlobFilterResult blobs = filterBlobs(seg_, params_.filter);
  const double t_filter = msSince(t0);
  PersonDetectionResult out =
      classify(bgr, depth, k, T_base_camera, seg_.floor, std::move(blobs), frame_id, stamp);
  out.floor_status = seg_.floor_status;
  out.timings.segmentation = t_seg;
  out.timings.filter = t_filter;
  out.timings.total = msSince(t_start);
  return out;
}

PersonDetectionResult PersonDetector::classify(
    const cv::Mat& bgr, const cv::Mat& depth, const CameraIntrinsics& k,
    const std::optional<Eigen::Isometry3f>& T_base_camera, const FloorEstimate& floor,
    BlobFilterResult blobs, uint64_t frame_id, double stamp) {
  checkImages(bgr, depth);
  const auto t_start = Clock::now();
  PersonDetectionResult out;
  out.floor = floor;
  out.blobs = std::move(blobs);
  floor_ = floor;
  hog_reuse_.beginFrame(stamp);
  // The floor, not the prior, decides height, pitch and roll: heights and ground points must
  // agree with the floor the blobs were measured against.
  T_base_camera_ = floor.valid() ? mountingOnFloor(T_base_camera, floor.plane)
                                 : T_base_camera.value_or(mountingTransform(0.0f, 0.0f));
  const Eigen::Vector3f axis = T_base_camera_.linear().col(2);
  mount_ = CameraMount2D{T_base_camera_.translation().x(), T_base_camera_.translation().y(),
                         std::atan2(axis.y(), axis.x())};
  out.T_base_camera = T_base_camera_;

  auto t0 = Clock::now();
  std::vector<PersonDetection> found;
  for (size_t i = 0; i < out.blobs.accepted.size(); ++i) {
    const Blob& b = out.blobs.accepted[i];
    const HogHit hit = classifyBlob(bgr, depth, k, floor, b);
    out.hog.push_back(hit);
    if (out.hog.back().person) {
      found.push_back(makeDetection(DetectorLayer::kHog, out.hog.back().score, b.centroid, b.bbox,
                                    static_cast<int>(i)));
      setBlobSize(found.back(), b);
    }
  }
  out.timings.hog = msSince(t0);

  t0 = Clock::now();
  if (haar_) haarLayer(bgr, depth, k, frame_id, stamp, found, out);
  out.timings.haar = msSince(t0);
  headShouldersLayer(depth, k, found, out);

  if (params_.emit_depth_only) {
    for (size_t i = 0; i < out.blobs.accepted.size(); ++i) {
      if (out.hog[i].person) continue;
      const Blob& b = out.blobs.accepted[i];
      found.push_back(makeDetection(DetectorLayer::kDepth, out.hog[i].score, b.centroid, b.bbox,
                                    static_cast<int>(i)));
      setBlobSize(found.back(), b);
    }
    for (const RejectedBlob& r : out.blobs.rejected) {
      if (!sideCutBody(depth, r)) continue;
      found.push_back(makeDetection(DetectorLayer::kDepth, 0.0, r.blob.centroid, r.blob.bbox, -1));
      setBlobSize(found.back(), r.blob);
    }
  }
  out.persons = suppress(std::move(found));
  const auto depth_only = std::stable_partition(
      out.persons.begin(), out.persons.end(),
      [](const PersonDetection& d) { return d.layer != DetectorLayer::kDepth; });
  out.unverified.assign(depth_only, out.persons.end());
  out.persons.erase(depth_only, out.persons.end());
  if (params_.appearance) {
    for (PersonDetection& d : out.persons) addAppearance(bgr, depth, d);
    for (PersonDetection& d : out.unverified) addAppearance(bgr, depth, d);
  }
  out.timings.total = msSince(t_start);
  return out;
}

void PersonDetector::addAppearance(const cv::Mat& bgr, const cv::Mat& depth,
                                   PersonDetection& d) {
  // HOG and blob boxes span head to feet (or the visible part); Haar boxes head and
  // shoulders. The middle band is clothing in both; the box edges are background.
  const cv::Rect& b = d.bbox;
  const bool upper_body = d.layer == DetectorLayer::kHaar;
  const cv::Rect torso(b.x + b.width / 4, b.y + b.height * (upper_body ? 5 : 2) / 10,
                       b.width / 2, b.height * (upper_body ? 4 : 3) / 10);
  const cv::Rect r = torso & cv::Rect(0, 0, depth.cols, depth.rows);
  if (r.area() == 0) return;
  appearance_mask_.create(depth.size(), CV_8UC1);
  const float z = d.position_camera.z();
  // NaN depth fails both bounds and is masked out.
  cv::inRange(depth(r), z - params_.appearance_depth_band, z + params_.appearance_depth_band,
              appearance_mask_(r));
  d.appearance = torsoHistogram(bgr, r, appearance_mask_);
}

void PersonDetector::checkImages(const cv::Mat& bgr, const cv::Mat& depth) {
  if (bgr.type() != CV_8UC3 || bgr.size() != depth.size() || depth.type() != CV_32FC1) {
    throw std::invalid_argument("PersonDetector needs a CV_8UC3 image and a CV_32FC1 depth "
                                "image of the same size (registered RGB-D)");
  }
}

}  // namespace pdt
