// pdt/DepthMetric: the pipeline's depth entry point. Accepts 16UC1 / MONO16 (mm) or
// 32FC1 (m) depth and republishes it as 32FC1 metres with every invalid or out-of-range
// pixel set to NaN, so later stages never see 0, inf or readings outside the sensor range.
#include <cv_bridge/cv_bridge.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>

#include "pdt/core/depth_image.h"
#include "pdt/ros/image_input.h"
#include "pdt/ros/lazy_subscription.h"
#include "pdt/config/pipeline_config.h"
#include "pdt/ros/param_reader.h"
#include "pdt/ros/ros_conversions.h"
#include "pdt/ros/stage_diagnostics.h"

namespace pdt {

class DepthMetricNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      range_ = loadDepthRange(NodeHandleParams(pnh));
    } catch (const std::exception& e) {
      NODELET_ERROR("%s; using the default depth range", e.what());
      range_ = DepthRange{};
    }
    if (!(range_.min_depth > 0.0f && range_.max_depth > range_.min_depth)) {
      NODELET_ERROR("invalid depth range [%f, %f] m; using [%f, %f]", range_.min_depth,
                    range_.max_depth, DepthRange{}.min_depth, DepthRange{}.max_depth);
      range_ = DepthRange{};
    }
    diag_.init(nh, pnh, getName(), "depth_metric",
               [this](diagnostic_updater::DiagnosticStatusWrapper& d) {
                 d.add("min_depth_m", range_.min_depth);
                 d.add("max_depth_m", range_.max_depth);
                 d.add("frames_without_valid_depth", empty_frames_.load());
               });
    bool always_on = false;
    pnh.param("always_on", always_on, always_on);
    it_ = std::make_unique<image_transport::ImageTransport>(nh);
    lazy_.init(
        always_on,
        [this, &pnh] {
          sub_ = subscribeImage(*it_, "depth", pnh, &DepthMetricNodelet::onDepth, this);
        },
        [this] { sub_.shutdown(); });
    pub_ = nh.advertise<sensor_msgs::Image>("depth_metric", 5, lazy_.statusCallback(),
                                            lazy_.statusCallback());
    lazy_.watch({&pub_});
  }

  void onDepth(const sensor_msgs::ImageConstPtr& msg) {
    try {
      diag_.frame("unusable depth image", [&] { convertAndPublish(msg); });
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "depth frame on %s skipped: %s", sub_.getTopic().c_str(),
                             e.what());
    }
  }

  void convertAndPublish(const sensor_msgs::ImageConstPtr& msg) {
    // Throws std::invalid_argument naming the encoding (not 16UC1 / mono16 / 32FC1) or the
    // malformed field (step, size, byte order); onDepth logs it and the frame is skipped.
    const DepthView raw = depthView(msg);
    // Convert straight into the outgoing message's buffer: one pass, no extra copy, and the
    // message goes out as a shared pointer that the manager hands on without copying.
    auto out = boost::make_shared<sensor_msgs::Image>();
    out->header = msg->header;
    out->encoding = sensor_msgs::image_encodings::TYPE_32FC1;
    out->height = msg->height;
    out->width = msg->width;
    out->is_bigendian = 0;
    out->step = msg->width * sizeof(float);
    out->data.resize(static_cast<size_t>(out->step) * out->height);
    cv::Mat metric(out->height, out->width, CV_32FC1, out->data.data(), out->step);
    const DepthStats stats = toMetricDepth(raw.image->image, raw.encoding, range_, metric);
    if (stats.valid_pixels == 0) {
      ++empty_frames_;
      NODELET_WARN_THROTTLE(10.0, "depth frame on %s has no valid pixel in [%.2f, %.2f] m",
                            sub_.getTopic().c_str(), range_.min_depth, range_.max_depth);
    }
    pub_.publish(out);
  }

  DepthRange range_;
  StageDiagnostics diag_;
  std::atomic<uint64_t> empty_frames_{0};
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::Subscriber sub_;
  LazySubscription lazy_;
  ros::Publisher pub_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::DepthMetricNodelet, nodelet::Nodelet)
