// pdt/Segmentation: depth -> candidate 3D blobs (paper section 3.1, `paper` or `robust`
// mode). Publishes every region's statistics and the working-resolution label image the
// blob filter needs to split blobs; no colour is used, so lighting cannot affect it.
#include <nodelet/nodelet.h>
#include <pdt/DepthBlobArray.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <cv_bridge/cv_bridge.h>

#include <cmath>
#include <exception>
#include <mutex>
#include <string>

#include "pdt/ros/camera_context.h"
#include "pdt/ros/lazy_subscription.h"
#include "pdt/config/pipeline_config.h"
#include "pdt/ros/param_reader.h"
#include "pdt/ros/stage_diagnostics.h"
#include "pdt/core/blob.h"
#include "pdt/core/depth_image.h"
#include "pdt/core/segmentation.h"
#include "pdt/ros/ros_conversions.h"

namespace pdt {

class SegmentationNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      params_ = loadSegmentationParams(NodeHandleParams(pnh));
    } catch (const std::exception& e) {
      NODELET_ERROR("%s; using the robust defaults", e.what());
      params_ = SegmentationParams{};
    }
    camera_.init(nh, pnh, getName());
    tracker_ = FloorTracker(params_.floor_tracking);
    diag_.init(nh, pnh, getName(), "segmentation",
               [this](diagnostic_updater::DiagnosticStatusWrapper& d) {
                 camera_.addStatus(d);
                 addFloor(d);
               });
    bool always_on = false;
    pnh.param("always_on", always_on, always_on);
    lazy_.init(
        always_on,
        [this, &nh] { depth_sub_ = nh.subscribe("depth", 5, &SegmentationNodelet::onDepth, this); },
        [this] { depth_sub_.shutdown(); });
    blobs_pub_ = nh.advertise<DepthBlobArray>("blobs", 5, lazy_.statusCallback(),
                                              lazy_.statusCallback());
    labels_pub_ = nh.advertise<sensor_msgs::Image>("labels", 5, lazy_.statusCallback(),
                                                   lazy_.statusCallback());
    lazy_.watch({&blobs_pub_, &labels_pub_});
  }

  void onDepth(const sensor_msgs::ImageConstPtr& msg) {
    try {
      diag_.frame("unusable depth image", [&] { process(msg); });
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "depth frame on %s skipped: %s", depth_sub_.getTopic().c_str(),
                             e.what());
    }
  }

  void process(const sensor_msgs::ImageConstPtr& msg) {
    // depthView throws std::invalid_argument naming a wrong encoding or a malformed image;
    // onDepth logs it (throttled) and the frame is skipped.
    const DepthView raw = depthView(msg);
    const cv::Mat metric = camera_.metricDepth(raw, metric_);
    const CameraIntrinsics k = camera_.intrinsics(msg->width, msg->height);
    PriorKind prior_kind{};
    const std::optional<Eigen::Isometry3f> prior = camera_.mounting(msg->header, &prior_kind);
    segmentDepth(metric, k, params_, prior, tracker_, msg->header.stamp.toSec(), seg_,
                 prior_kind);
    reportFloor(msg->header);

    auto blobs = boost::make_shared<DepthBlobArray>();
    blobs->header = msg->header;
    blobs->downsample = static_cast<uint32_t>(seg_.downsample);
    floorToMsg(seg_.floor, *blobs);
    for (const Blob& b : extractBlobs(seg_)) blobs->blobs.push_back(blobToMsg(b, BlobRejection::kNone));

    auto labels = boost::make_shared<sensor_msgs::Image>();
    labels->header = msg->header;
    labels->encoding = sensor_msgs::image_encodings::TYPE_32SC1;
    labels->height = static_cast<uint32_t>(seg_.labels.rows);
    labels->width = static_cast<uint32_t>(seg_.labels.cols);
    labels->step = labels->width * sizeof(int32_t);
    labels->data.resize(static_cast<size_t>(labels->step) * labels->height);
    cv::Mat view(seg_.labels.rows, seg_.labels.cols, CV_32SC1, labels->data.data(), labels->step);
    seg_.labels.copyTo(view);

    labels_pub_.publish(labels);
    blobs_pub_.publish(blobs);
  }

  // The floor tracker's verdict on the mounting prior: a throttled warning when the fit
  // overrules it; the numbers go into this stage's /diagnostics status (addFloor).
  void reportFloor(const std_msgs::Header& header) {
    const FloorTrackStatus& st = seg_.floor_status;
    if (st.prior_disagrees) {
      NODELET_WARN_THROTTLE(10.0, "the floor seen in the depth image disagrees with the "
                            "mounting prior (tf or camera.yaml) beyond the noise; using the "
                            "floor: %s", describeFloorVsPrior(st).c_str());
    }
    if (st.source == FloorTrackSource::kPrior && st.fits > 0) {
      NODELET_WARN_THROTTLE(30.0, "no floor in view for %.0f s: back to the mounting prior",
                            params_.floor_tracking.hold_time);
    }
    std::lock_guard<std::mutex> lock(floor_mutex_);
    floor_ = st;
    floor_frame_ = header.frame_id;
  }

  // The mounting / floor part of this stage's status (the updater's thread).
  void addFloor(diagnostic_updater::DiagnosticStatusWrapper& d) {
    std::lock_guard<std::mutex> lock(floor_mutex_);
    const FloorTrackStatus& st = floor_;
    if (st.prior_disagrees) {
      d.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN,
                     "floor disagrees with the mounting prior: " + describeFloorVsPrior(st));
    }
    d.add("mounting", !st.has_prior        ? "no mounting prior: floor from the depth image"
                      : st.prior_disagrees ? "floor disagrees with the prior"
                                           : "floor consistent with the prior");
    d.add("camera_frame", floor_frame_);
    const char* sources[] = {"none", "prior", "fitted", "held"};
    d.add("floor_source", sources[static_cast<int>(st.source)]);
    constexpr double kDeg = 180.0 / M_PI;
    d.add("camera_height_m", st.pose.height);
    d.add("pitch_deg", st.pose.pitch * kDeg);
    d.add("roll_deg", st.pose.roll * kDeg);
    d.add("sigma_height_m", st.sigma.x());
    d.add("sigma_pitch_deg", st.sigma.y() * kDeg);
    d.add("sigma_roll_deg", st.sigma.z() * kDeg);
    if (st.has_prior) {
      d.add("prior_error_height_m", st.prior_error.height);
      d.add("prior_error_pitch_deg", st.prior_error.pitch * kDeg);
      d.add("prior_error_roll_deg", st.prior_error.roll * kDeg);
    }
    d.add("floor_fits", st.fits);
  }

  SegmentationParams params_;
  CameraContext camera_;
  FloorTracker tracker_;
  StageDiagnostics diag_;
  std::mutex floor_mutex_;
  FloorTrackStatus floor_;  // of the latest frame, for the diagnostics
  std::string floor_frame_;
  cv::Mat metric_;          // reused per frame when the input needs converting
  SegmentationResult seg_;  // reused per frame
  ros::Subscriber depth_sub_;
  LazySubscription lazy_;  // before the publishers whose callbacks use it
  ros::Publisher blobs_pub_;
  ros::Publisher labels_pub_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::SegmentationNodelet, nodelet::Nodelet)
