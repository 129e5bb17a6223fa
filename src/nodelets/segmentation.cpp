// pdt/Segmentation: depth -> candidate 3D blobs (paper section 3.1, `paper` or `robust`
// mode). Publishes every region's statistics and the working-resolution label image the
// blob filter needs to split blobs; no colour is used, so lighting cannot affect it.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nodelet/nodelet.h>
#include <pdt/DepthBlobArray.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <cv_bridge/cv_bridge.h>

#include <exception>

#include "pdt/ros/camera_context.h"
#include "pdt/ros/param_loading.h"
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
    diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
    blobs_pub_ = nh.advertise<DepthBlobArray>("blobs", 5);
    labels_pub_ = nh.advertise<sensor_msgs::Image>("labels", 5);
    depth_sub_ = nh.subscribe("depth", 5, &SegmentationNodelet::onDepth, this);
  }

  void onDepth(const sensor_msgs::ImageConstPtr& msg) {
    try {
      process(msg);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "depth frame on %s skipped: %s", depth_sub_.getTopic().c_str(),
                             e.what());
    }
  }

  void process(const sensor_msgs::ImageConstPtr& msg) {
    // depthView throws std::invalid_argument naming a wrong encoding or a malformed image;
    // onDepth logs it (throttled) and the frame is skipped.
    const DepthView raw = depthView(msg);
    toMetricDepth(raw.image->image, raw.encoding, camera_.depthRange(), metric_);
    const CameraIntrinsics k = camera_.intrinsics(msg->width, msg->height);
    segmentDepth(metric_, k, params_, camera_.mounting(msg->header), tracker_,
                 msg->header.stamp.toSec(), seg_);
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
  // overrules it, and the numbers on /diagnostics (1 Hz) for rqt / the robot monitor.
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
    if ((header.stamp - last_diagnostics_).toSec() < 1.0 && header.stamp >= last_diagnostics_) {
      return;
    }
    last_diagnostics_ = header.stamp;
    auto arr = boost::make_shared<diagnostic_msgs::DiagnosticArray>();
    arr->header.stamp = header.stamp;
    diagnostic_msgs::DiagnosticStatus d;
    d.name = getName() + ": camera mounting";
    d.hardware_id = header.frame_id;
    d.level = st.prior_disagrees ? diagnostic_msgs::DiagnosticStatus::WARN
                                 : diagnostic_msgs::DiagnosticStatus::OK;
    d.message = st.prior_disagrees ? "floor disagrees with the mounting prior: " +
                                         describeFloorVsPrior(st)
                                   : "floor consistent with the mounting prior";
    if (!st.has_prior) d.message = "no mounting prior: floor from the depth image";
    const char* sources[] = {"none", "prior", "fitted", "held"};
    const auto kv = [&d](const std::string& k, double v) {
      diagnostic_msgs::KeyValue e;
      e.key = k;
      e.value = std::to_string(v);
      d.values.push_back(e);
    };
    diagnostic_msgs::KeyValue src;
    src.key = "source";
    src.value = sources[static_cast<int>(st.source)];
    d.values.push_back(src);
    constexpr double kDeg = 180.0 / 3.14159265358979;
    kv("camera_height_m", st.pose.height);
    kv("pitch_deg", st.pose.pitch * kDeg);
    kv("roll_deg", st.pose.roll * kDeg);
    kv("sigma_height_m", st.sigma.x());
    kv("sigma_pitch_deg", st.sigma.y() * kDeg);
    kv("sigma_roll_deg", st.sigma.z() * kDeg);
    if (st.has_prior) {
      kv("prior_error_height_m", st.prior_error.height);
      kv("prior_error_pitch_deg", st.prior_error.pitch * kDeg);
      kv("prior_error_roll_deg", st.prior_error.roll * kDeg);
    }
    kv("fits", st.fits);
    arr->status.push_back(d);
    diagnostics_pub_.publish(arr);
  }

  SegmentationParams params_;
  CameraContext camera_;
  FloorTracker tracker_;
  ros::Time last_diagnostics_;
  ros::Publisher diagnostics_pub_;
  cv::Mat metric_;          // reused per frame
  SegmentationResult seg_;  // reused per frame
  ros::Subscriber depth_sub_;
  ros::Publisher blobs_pub_;
  ros::Publisher labels_pub_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::SegmentationNodelet, nodelet::Nodelet)
