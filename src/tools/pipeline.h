// One RGB-D frame through the core pipeline as the nodelet graph runs it (depth to metres,
// detector of the chosen variant, detections as pdt/DetectedPersonArray, the tracker
// nodelet's TrackingSession), synchronously and deterministically.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "bag_input.h"
#include "pdt/config/pipeline_config.h"
#include "pdt/core/baseline_detectors.h"
#include "pdt/core/depth_image.h"
#include "pdt/core/person_detector.h"
#include "run_output.h"
#include "pdt/ros/tracking_session.h"

namespace pdt {

enum class Variant { kIntegrated, kSegHog, kHaar, kHogFull };
std::optional<Variant> variantFromString(const std::string& s);
const char* variantName(Variant v);

struct FrameOutput {
  FrameRecord record;
  DetectedPersonArray detections;
  FrameOutcome outcome = FrameOutcome::kStepped;
  bool camera_info_used = false;
  std::string mounting;  // tf | params | none
  int depth_valid_pixels = 0;  // after the depth range: 0 = the camera saw nothing usable
};

class Pipeline {
 public:
  // Throws std::runtime_error when a model or cascade cannot be loaded.
  Pipeline(const PipelineConfig& config, Variant variant, const BagInput& input);

  // nullopt (and `skip` = a counter name) when the frame cannot be used: wrong encoding,
  // size mismatch or a corrupt image.
  std::optional<FrameOutput> process(const RgbdFrame& frame, const OdometryInput& odom,
                                     std::uint64_t index, std::string& skip);

  // The integrated detector's Haar fallback counts (zeros for the other variants).
  HaarStats haarStats() const { return detector_ ? detector_->haarStats() : HaarStats{}; }
  HogReuseStats hogReuseStats() const {
    return detector_ ? detector_->hogReuseStats() : HogReuseStats{};
  }
  const TrackingSession& session() const { return session_; }
  TrackingSession& session() { return session_; }

 private:
  std::optional<Eigen::Isometry3f> mounting(const std::string& frame_id, std::string& source);
  void detectBaseline(const cv::Mat& bgr, const cv::Mat& depth, const CameraIntrinsics& k,
                      const Eigen::Isometry3f& T, FrameOutput& out);

  PipelineConfig config_;
  Variant variant_;
  const BagInput& input_;
  std::unique_ptr<PersonDetector> detector_;
  std::unique_ptr<FullFrameHog> hog_;
  std::unique_ptr<FullFrameHaar> haar_;
  BoxToPersonParams box_params_;
  TrackingSession session_;
  std::map<std::string, std::pair<std::optional<Eigen::Isometry3f>, std::string>> mounts_;
  cv::Mat depth_m_, bgr_;
};

}  // namespace pdt
