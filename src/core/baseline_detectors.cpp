#include "pdt/core/baseline_detectors.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace pdt {

std::optional<PersonDetection> boxToPerson(const cv::Rect& box, const BoxCore& core,
                                           const cv::Mat& depth, const CameraIntrinsics& k,
                                           const Eigen::Isometry3f& T_base_camera,
                                           DetectorLayer layer, double confidence,
                                           const BoxToPersonParams& params) {
  if (depth.type() != CV_32FC1 || box.width <= 0 || box.height <= 0) return std::nullopt;
  const int u0 = box.x + static_cast<int>(std::floor(core.x0 * box.width));
  const int u1 = box.x + static_cast<int>(std::ceil(core.x1 * box.width));
  const int v0 = box.y + static_cast<int>(std::floor(core.y0 * box.height));
  const int v1 = box.y + static_cast<int>(std::ceil(core.y1 * box.height));
  const cv::Rect region = cv::Rect(u0, v0, u1 - u0, v1 - v0) & cv::Rect(0, 0, depth.cols, depth.rows);
  std::vector<float> z;
  for (int v = region.y; v < region.y + region.height; v += 2) {
    const float* row = depth.ptr<float>(v);
    for (int u = region.x; u < region.x + region.width; u += 2) {
      if (std::isfinite(row[u]) && row[u] > 0.0f) z.push_back(row[u]);
    }
  }
  if (static_cast<int>(z.size()) < std::max(1, params.min_valid_pixels)) return std::nullopt;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  const float depth_m = z[z.size() / 2];
  const float width_m = box.width * depth_m / k.fx;
  if (width_m < params.min_width_m || width_m > params.max_width_m) return std::nullopt;

  // The core's centre, not the box's: the box centre of a full-body box is at the hips,
  // where the depth may come from between the legs; the core is where z was measured.
  const float u = box.x + 0.5f * (core.x0 + core.x1) * box.width;
  const float v = box.y + 0.5f * (core.y0 + core.y1) * box.height;
  PersonDetection d;
  d.layer = layer;
  d.confidence = confidence;
  d.position_camera = k.backProject(u, v, depth_m);
  const FloorPlane floor = floorFromMounting(T_base_camera);
  const Eigen::Vector3f ground =
      d.position_camera - floor.height(d.position_camera) * floor.normal;
  d.position_base = T_base_camera * ground;
  d.position_base.z() = 0.0f;
  const Eigen::Vector3f axis = T_base_camera.linear().col(2);
  const CameraMount2D mount{T_base_camera.translation().x(), T_base_camera.translation().y(),
                            std::atan2(axis.y(), axis.x())};
  d.covariance.topLeftCorner<2, 2>() =
      measurementCovariance(d.position_base.head<2>().cast<double>(), mount, params.noise);
  d.covariance(2, 2) = 1e4;  // height is not measured (msg: unset > 9999)
  d.bbox = box;
  d.blob = -1;
  return d;
}

FullFrameHog::FullFrameHog(const FullFrameHogParams& params) : params_(params) {
  hog_.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
}

std::vector<BaselineHit> FullFrameHog::detect(const cv::Mat& bgr) const {
  cv::Mat img = bgr;
  const double s = params_.image_scale > 0.0 && params_.image_scale < 1.0 ? params_.image_scale : 1.0;
  if (s < 1.0) cv::resize(bgr, img, cv::Size(), s, s, cv::INTER_AREA);
  std::vector<cv::Rect> rects;
  std::vector<double> weights;
  hog_.detectMultiScale(img, rects, weights, params_.hit_threshold, cv::Size(8, 8),
                        cv::Size(params_.padding, params_.padding),
                        params_.pyramid_scale, params_.group_threshold);
  std::vector<BaselineHit> out;
  const cv::Rect bounds(0, 0, bgr.cols, bgr.rows);
  for (size_t i = 0; i < rects.size(); ++i) {
    cv::Rect2d r(rects[i].x / s, rects[i].y / s, rects[i].width / s, rects[i].height / s);
    if (params_.tighten) {
      r = cv::Rect2d(r.x + 0.1 * r.width, r.y + 0.07 * r.height, 0.8 * r.width, 0.8 * r.height);
    }
    const cv::Rect clipped = cv::Rect(cvRound(r.x), cvRound(r.y), cvRound(r.width),
                                      cvRound(r.height)) & bounds;
    if (clipped.empty()) continue;
    out.push_back({clipped, i < weights.size() ? weights[i] : 0.0});
  }
  return out;
}

namespace {
// The peer is the plain cascade on every frame, not pdt's reuse of unchanged regions.
HaarParams everyFrame(HaarParams p) {
  p.reuse_max_grey_step = 0.0;
  return p;
}
}  // namespace

FullFrameHaar::FullFrameHaar(const HaarParams& params) : cascade_(everyFrame(params)) {}

std::vector<BaselineHit> FullFrameHaar::detect(const cv::Mat& bgr) {
  std::vector<BaselineHit> out;
  for (const HaarDetection& d :
       cascade_.detect(makeHaarRequest(0, bgr, {cv::Rect(0, 0, bgr.cols, bgr.rows)}))) {
    out.push_back({d.rect, static_cast<double>(d.neighbours)});
  }
  return out;
}

}  // namespace pdt
