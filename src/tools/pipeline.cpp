#include "pipeline.h"

#include <cv_bridge/cv_bridge.h>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <stdexcept>

#include "pdt/ros/ros_conversions.h"

namespace pdt {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

std::optional<Variant> variantFromString(const std::string& s) {
  if (s == "integrated") return Variant::kIntegrated;
  if (s == "seg_hog") return Variant::kSegHog;
  if (s == "haar") return Variant::kHaar;
  if (s == "hog_full") return Variant::kHogFull;
  return std::nullopt;
}

const char* variantName(Variant v) {
  switch (v) {
    case Variant::kIntegrated: return "integrated";
    case Variant::kSegHog: return "seg_hog";
    case Variant::kHaar: return "haar";
    default: return "hog_full";
  }
}

Pipeline::Pipeline(const PipelineConfig& config, Variant variant, const BagInput& input)
    : config_(config), variant_(variant), input_(input), session_(config.tracker, config.node) {
  box_params_.noise = config_.detector.noise;
  switch (variant_) {
    case Variant::kIntegrated:
    case Variant::kSegHog: {
      PersonDetectorParams p = config_.detector;
      p.use_haar = variant_ == Variant::kIntegrated && p.use_haar;
      detector_ = std::make_unique<PersonDetector>(p);
      break;
    }
    case Variant::kHaar: {
      HaarParams h = config_.detector.haar;
      h.max_region_side = 640;  // scan the whole frame at full Kinect resolution
      haar_ = std::make_unique<FullFrameHaar>(h);
      // The integrated detector's sanity check on a Haar box's metric width, for fairness.
      box_params_.min_width_m = config_.detector.haar_min_width_m;
      box_params_.max_width_m = config_.detector.haar_max_width_m;
      break;
    }
    case Variant::kHogFull:
      hog_ = std::make_unique<FullFrameHog>();
      break;
  }
}

std::optional<Eigen::Isometry3f> Pipeline::mounting(const std::string& frame_id,
                                                    std::string& source) {
  auto it = mounts_.find(frame_id);
  if (it == mounts_.end()) {  // as CameraContext::mounting, once per frame id (rigid mount)
    std::pair<std::optional<Eigen::Isometry3f>, std::string> m{std::nullopt, "none"};
    const std::string& how = config_.camera.mounting_source;
    if (how != "none") {
      if (how == "tf") m = {input_.staticTransform(config_.camera.base_frame, frame_id), "tf"};
      if (!m.first) m = {config_.camera.mounting(), "params"};
    }
    it = mounts_.emplace(frame_id, m).first;
  }
  source = it->second.second;
  return it->second.first;
}

void Pipeline::detectBaseline(const cv::Mat& bgr, const cv::Mat& depth,
                              const CameraIntrinsics& k, const Eigen::Isometry3f& T,
                              FrameOutput& out) {
  const auto t0 = Clock::now();
  const bool is_haar = variant_ == Variant::kHaar;
  const std::vector<BaselineHit> hits = is_haar ? haar_->detect(bgr) : hog_->detect(bgr);
  (is_haar ? out.record.times.haar : out.record.times.hog) = msSince(t0);
  for (const BaselineHit& h : hits) {
    const auto d = boxToPerson(h.rect, is_haar ? BoxCore::upperBody() : BoxCore::fullBody(),
                               depth, k, T, is_haar ? DetectorLayer::kHaar : DetectorLayer::kHog,
                               h.confidence, box_params_);
    if (!d) continue;
    const auto id = static_cast<uint32_t>(out.detections.detections.size());
    out.detections.detections.push_back(detectionToMsg(*d, id));
  }
  out.record.times.detector = msSince(t0);
}

std::optional<FrameOutput> Pipeline::process(const RgbdFrame& frame, const OdometryInput& odom,
                                             std::uint64_t index, std::string& skip) {
  const auto t_start = Clock::now();
  const sensor_msgs::Image& dm = *frame.depth;
  const sensor_msgs::Image& cm = *frame.rgb;
  const auto encoding = depthEncodingFromString(dm.encoding);
  if (!encoding) {
    skip = "depth encoding '" + dm.encoding + "'";
    return std::nullopt;
  }
  if (cm.encoding != "bgr8" && cm.encoding != "rgb8") {
    skip = "rgb encoding '" + cm.encoding + "'";
    return std::nullopt;
  }
  if (dm.width == 0 || dm.height == 0 || cm.width == 0 || cm.height == 0) {
    skip = "empty image (0 pixels)";
    return std::nullopt;
  }
  if (dm.width != cm.width || dm.height != cm.height) {
    skip = "rgb/depth size mismatch";
    return std::nullopt;
  }
  cv_bridge::CvImageConstPtr raw_depth, raw_rgb;
  DepthStats depth_stats;
  try {  // toCvShare checks step * height against the data size
    raw_depth = cv_bridge::toCvShare(frame.depth);
    raw_rgb = cv_bridge::toCvShare(frame.rgb);
    depth_stats = toMetricDepth(raw_depth->image, *encoding, config_.depth_range, depth_m_);
  } catch (const std::exception&) {
    skip = "corrupt image";
    return std::nullopt;
  }
  if (cm.encoding == "rgb8") {
    cv::cvtColor(raw_rgb->image, bgr_, cv::COLOR_RGB2BGR);
  } else {
    bgr_ = raw_rgb->image;
  }

  FrameOutput out;
  out.depth_valid_pixels = depth_stats.valid_pixels;
  CameraIntrinsics k = config_.camera.fallbackFor(dm.width, dm.height);
  if (frame.info) {
    try {
      k = intrinsicsFromCameraInfo(*frame.info, dm.width, dm.height);
      out.camera_info_used = true;
    } catch (const std::exception&) {
      // unusable K: the fallback, as CameraContext does
    }
  }
  const std::optional<Eigen::Isometry3f> mount = mounting(dm.header.frame_id, out.mounting);

  FrameRecord& rec = out.record;
  rec.frame = index;
  rec.stamp_ns = dm.header.stamp.toNSec();
  rec.odom = odom;
  out.detections.header.stamp = dm.header.stamp;
  out.detections.header.frame_id = config_.node.base_frame;
  out.detections.camera_frame_id = dm.header.frame_id;
  const auto view = [&](const Eigen::Isometry3f& T_base_camera) {
    fieldOfViewToMsg(cameraFieldOfView(T_base_camera, k, static_cast<int>(dm.width),
                                       config_.depth_range.min_depth,
                                       config_.depth_range.max_depth, FieldOfView{}),
                     out.detections);
  };
  if (detector_) {
    const PriorKind prior_kind = out.mounting == "tf" ? PriorKind::kMeasured
                                                      : PriorKind::kConfigured;
    const PersonDetectionResult res =
        detector_->detect(bgr_, depth_m_, k, mount, index, dm.header.stamp.toSec(), prior_kind);
    view(res.T_base_camera);
    rec.n_blobs = static_cast<int>(res.blobs.accepted.size() + res.blobs.rejected.size());
    rec.n_accepted = static_cast<int>(res.blobs.accepted.size());
    rec.haar_requested = res.haar_requested;
    rec.floor = res.floor_status;
    rec.times.segmentation = res.timings.segmentation;
    rec.times.filter = res.timings.filter;
    rec.times.hog = res.timings.hog;
    if (variant_ == Variant::kIntegrated) rec.times.haar = res.timings.haar;
    rec.times.detector = res.timings.total;
    detectionsToMsg(res, out.detections);
  } else {
    // The baselines have no floor estimate of their own: the configured mounting stands in
    // when mounting_source is none.
    const Eigen::Isometry3f T = mount ? *mount : config_.camera.mounting();
    detectBaseline(bgr_, depth_m_, k, T, out);
    view(T);
  }
  const auto t_track = Clock::now();
  out.outcome = session_.process(out.detections, odom);
  rec.tracked = out.outcome == FrameOutcome::kStepped || out.outcome == FrameOutcome::kReset;
  rec.times.tracker = msSince(t_track);
  rec.times.total = msSince(t_start);
  return out;
}

}  // namespace pdt
