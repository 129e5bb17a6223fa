// pdt/BlobFilter: keeps the blobs whose metric size and height fit a person (standing,
// seated or partly hidden), splits side-by-side groups, and publishes the rejected blobs
// with their reason so the detector's Haar fallback can revisit them.
#include <message_filters/subscriber.h>
#include <message_filters/synchronizer.h>
#include <message_filters/sync_policies/exact_time.h>
#include <nodelet/nodelet.h>
#include <pdt/DepthBlobArray.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <cv_bridge/cv_bridge.h>

#include <atomic>
#include <cstddef>
#include <exception>
#include <memory>
#include <utility>
#include <vector>

#include "pdt/ros/camera_context.h"
#include "pdt/ros/lazy_subscription.h"
#include "pdt/config/pipeline_config.h"
#include "pdt/ros/param_reader.h"
#include "pdt/core/blob_filter.h"
#include "pdt/core/depth_image.h"
#include "pdt/ros/ros_conversions.h"
#include "pdt/ros/stage_diagnostics.h"

namespace pdt {

class BlobFilterNodelet : public nodelet::Nodelet {
  using Policy = message_filters::sync_policies::ExactTime<sensor_msgs::Image, sensor_msgs::Image,
                                                           DepthBlobArray>;

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      params_ = loadBlobFilterParams(NodeHandleParams(pnh));
    } catch (const std::exception& e) {
      NODELET_ERROR("%s; using the default filter limits", e.what());
      params_ = BlobFilterParams{};
    }
    camera_.init(nh, pnh, getName());
    diag_.init(nh, pnh, getName(), "blob_filter",
               [this](diagnostic_updater::DiagnosticStatusWrapper& d) {
                 camera_.addStatus(d);
                 d.add("blobs_in_last_frame", blobs_in_.load());
                 d.add("accepted_in_last_frame", accepted_.load());
               });
    sync_ = std::make_unique<message_filters::Synchronizer<Policy>>(Policy(10), depth_sub_,
                                                                    labels_sub_, blobs_sub_);
    sync_->registerCallback(&BlobFilterNodelet::onFrame, this);
    bool always_on = false;
    pnh.param("always_on", always_on, always_on);
    lazy_.init(
        always_on,
        [this, &nh] {
          depth_sub_.subscribe(nh, "depth", 5);
          labels_sub_.subscribe(nh, "labels", 5);
          blobs_sub_.subscribe(nh, "blobs", 5);
        },
        [this] {
          depth_sub_.unsubscribe();
          labels_sub_.unsubscribe();
          blobs_sub_.unsubscribe();
        });
    accepted_pub_ = nh.advertise<DepthBlobArray>("blobs_accepted", 5, lazy_.statusCallback(),
                                                 lazy_.statusCallback());
    rejected_pub_ = nh.advertise<DepthBlobArray>("blobs_rejected", 5, lazy_.statusCallback(),
                                                 lazy_.statusCallback());
    lazy_.watch({&accepted_pub_, &rejected_pub_});
  }

  void onFrame(const sensor_msgs::ImageConstPtr& depth, const sensor_msgs::ImageConstPtr& labels,
               const DepthBlobArrayConstPtr& blobs) {
    try {
      diag_.frame("unusable depth, labels or blobs", [&] { process(depth, labels, blobs); });
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "frame on %s skipped: %s", blobs_sub_.getTopic().c_str(),
                             e.what());
    }
  }

  void process(const sensor_msgs::ImageConstPtr& depth, const sensor_msgs::ImageConstPtr& labels,
               const DepthBlobArrayConstPtr& blobs) {
    const auto encoding = depthEncodingFromString(depth->encoding);
    if (!encoding || labels->encoding != "32SC1") {
      NODELET_ERROR_THROTTLE(5.0, "encodings depth '%s' (%s) / labels '%s' (%s): expected a depth "
                             "encoding and 32SC1. Frame skipped.", depth->encoding.c_str(),
                             depth_sub_.getTopic().c_str(), labels->encoding.c_str(),
                             labels_sub_.getTopic().c_str());
      diag_.skipped("wrong encoding");
      return;
    }
    // depthView throws std::invalid_argument on a malformed image; onFrame logs it.
    const DepthView raw = depthView(depth);
    restoreSegmentation(camera_.metricDepth(raw, metric_), cv_bridge::toCvShare(labels)->image,
                        camera_.intrinsics(depth->width, depth->height),
                        static_cast<int>(blobs->downsample), floorFromMsg(*blobs), seg_);
    // The segmentation stage measured every region already; its message is used when it
    // matches the labels (one blob per label, in order), else they are measured again.
    std::vector<Blob> measured;
    measured.reserve(blobs->blobs.size());
    for (const DepthBlob& b : blobs->blobs) measured.push_back(blobFromMsg(b));
    if (!measuredBlobsFit(seg_, measured)) {
      NODELET_WARN_THROTTLE(5.0, "%zu blobs on %s do not match the %d labels of %s: measured "
                            "again", measured.size(), blobs_sub_.getTopic().c_str(),
                            seg_.num_regions, labels_sub_.getTopic().c_str());
      measured = extractBlobs(seg_);
    }
    const BlobFilterResult result = filterBlobs(seg_, params_, std::move(measured));

    auto accepted = boost::make_shared<DepthBlobArray>();
    auto rejected = boost::make_shared<DepthBlobArray>();
    for (auto* out : {accepted.get(), rejected.get()}) {
      out->header = blobs->header;
      out->downsample = blobs->downsample;
      out->floor_source = blobs->floor_source;
      out->floor_plane = blobs->floor_plane;
    }
    for (const Blob& b : result.accepted) accepted->blobs.push_back(blobToMsg(b, BlobRejection::kNone));
    for (const RejectedBlob& r : result.rejected) rejected->blobs.push_back(blobToMsg(r.blob, r.reason));
    blobs_in_ = result.accepted.size() + result.rejected.size();
    accepted_ = result.accepted.size();
    accepted_pub_.publish(accepted);
    rejected_pub_.publish(rejected);
  }

  BlobFilterParams params_;
  StageDiagnostics diag_;
  std::atomic<size_t> blobs_in_{0}, accepted_{0};
  CameraContext camera_;
  cv::Mat metric_;
  SegmentationResult seg_;
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_;
  message_filters::Subscriber<sensor_msgs::Image> labels_sub_;
  message_filters::Subscriber<DepthBlobArray> blobs_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  LazySubscription lazy_;  // before the publishers whose callbacks use it
  ros::Publisher accepted_pub_;
  ros::Publisher rejected_pub_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::BlobFilterNodelet, nodelet::Nodelet)
