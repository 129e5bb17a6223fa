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

#include <exception>

#include "camera_context.h"
#include "param_loading.h"
#include "pdt/core/blob.h"
#include "pdt/core/depth_image.h"
#include "pdt/core/segmentation.h"
#include "ros_conversions.h"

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
    const auto encoding = depthEncodingFromString(msg->encoding);
    if (!encoding) {
      NODELET_ERROR_THROTTLE(5.0, "depth topic %s has encoding '%s'; expected 16UC1, mono16 or "
                             "32FC1. Frame skipped.", depth_sub_.getTopic().c_str(),
                             msg->encoding.c_str());
      return;
    }
    cv_bridge::CvImageConstPtr raw = cv_bridge::toCvShare(msg);
    toMetricDepth(raw->image, *encoding, DepthRange{}, metric_);
    const CameraIntrinsics k = camera_.intrinsics(msg->width, msg->height);
    segmentDepth(metric_, k, params_, camera_.mounting(msg->header), seg_);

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

  SegmentationParams params_;
  CameraContext camera_;
  cv::Mat metric_;          // reused per frame
  SegmentationResult seg_;  // reused per frame
  ros::Subscriber depth_sub_;
  ros::Publisher blobs_pub_;
  ros::Publisher labels_pub_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::SegmentationNodelet, nodelet::Nodelet)
