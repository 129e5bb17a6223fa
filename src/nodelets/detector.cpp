// pdt/Detector: the classifier layers of the integrated detector (paper section 3.2): HOG
// on the blobs the filter accepted, the Haar upper-body cascade (asynchronous) only when
// HOG found nobody, looking at the blobs HOG turned down and those rejected for touching a
// wall or furniture. Publishes persons in base_link with covariance and the layer that fired.
#include <cv_bridge/cv_bridge.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <nodelet/nodelet.h>
#include <pdt/DepthBlobArray.h>
#include <pdt/DetectedPersonArray.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <opencv2/core.hpp>

#include <exception>
#include <memory>

#include "pdt/ros/camera_context.h"
#include "pdt/ros/param_loading.h"
#include "pdt/core/depth_image.h"
#include "pdt/core/person_detector.h"
#include "pdt/ros/ros_conversions.h"

namespace pdt {

class DetectorNodelet : public nodelet::Nodelet {
  using Policy = message_filters::sync_policies::ApproximateTime<
      sensor_msgs::Image, sensor_msgs::Image, DepthBlobArray, DepthBlobArray>;

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    // cv::setNumThreads is process-wide: it would change OpenCV for every nodelet in the
    // manager, a camera driver's included. So it is only touched when asked for.
    int opencv_threads = -1;
    pnh.param("opencv_threads", opencv_threads, opencv_threads);
    if (opencv_threads >= 0) {
      NODELET_INFO("opencv_threads %d: cv::setNumThreads for the whole manager process",
                   opencv_threads);
      cv::setNumThreads(opencv_threads);
    }
    camera_.init(nh, pnh, getName());
    PersonDetectorParams params;
    try {
      params = loadPersonDetectorParams(NodeHandleParams(pnh));
      resolveModelPath(params.hog.model_path);
      detector_ = std::make_unique<PersonDetector>(params);
    } catch (const std::exception& e) {
      // A missing model or cascade file must not keep the node from running: degrade to
      // what needs no file (OpenCV's built-in HOG model, no Haar layer) and say so.
      NODELET_ERROR("%s; falling back to OpenCV's default HOG people detector without the "
                    "Haar layer", e.what());
      params.hog.model = HogModel::kOpenCvDefault;
      params.use_haar = false;
      detector_ = std::make_unique<PersonDetector>(params);
    }
    pub_ = nh.advertise<DetectedPersonArray>("detections", 5);
    rgb_sub_.subscribe(nh, "rgb", 5);
    depth_sub_.subscribe(nh, "depth", 5);
    accepted_sub_.subscribe(nh, "blobs_accepted", 5);
    rejected_sub_.subscribe(nh, "blobs_rejected", 5);
    sync_ = std::make_unique<message_filters::Synchronizer<Policy>>(
        Policy(10), rgb_sub_, depth_sub_, accepted_sub_, rejected_sub_);
    sync_->registerCallback(&DetectorNodelet::onFrame, this);
  }

  static void resolveModelPath(std::string& path) {
    if (!path.empty() && path.front() != '/') path = ros::package::getPath("pdt") + "/" + path;
  }

  void onFrame(const sensor_msgs::ImageConstPtr& rgb, const sensor_msgs::ImageConstPtr& depth,
               const DepthBlobArrayConstPtr& accepted, const DepthBlobArrayConstPtr& rejected) {
    try {
      process(rgb, depth, accepted, rejected);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "frame on %s skipped: %s", rgb_sub_.getTopic().c_str(), e.what());
    }
  }

  void process(const sensor_msgs::ImageConstPtr& rgb, const sensor_msgs::ImageConstPtr& depth,
               const DepthBlobArrayConstPtr& accepted, const DepthBlobArrayConstPtr& rejected) {
    if (rgb->width != depth->width || rgb->height != depth->height) {
      NODELET_ERROR_THROTTLE(5.0, "rgb %s is %ux%u but depth %s is %ux%u (registered depth "
                             "expected). Frame skipped.", rgb_sub_.getTopic().c_str(), rgb->width,
                             rgb->height, depth_sub_.getTopic().c_str(), depth->width,
                             depth->height);
      return;
    }
    // toBgr8: bgr8 is used in place; rgb8, mono8 and bayer_*8 are converted once. It and
    // depthView throw std::invalid_argument naming the encoding or the malformed field;
    // onFrame logs that (throttled) and the frame is skipped.
    const cv_bridge::CvImageConstPtr bgr = toBgr8(rgb);
    const DepthView raw_depth = depthView(depth);
    toMetricDepth(raw_depth.image->image, raw_depth.encoding, camera_.depthRange(), metric_);

    BlobFilterResult blobs;
    for (const DepthBlob& b : accepted->blobs) blobs.accepted.push_back(blobFromMsg(b));
    for (const DepthBlob& b : rejected->blobs) {
      blobs.rejected.push_back({blobFromMsg(b), static_cast<BlobRejection>(b.rejection)});
    }
    const CameraIntrinsics k = camera_.intrinsics(depth->width, depth->height);
    const PersonDetectionResult result =
        detector_->classify(bgr->image, metric_, k, camera_.mounting(depth->header),
                            floorFromMsg(*accepted),
                            std::move(blobs), ++frame_, depth->header.stamp.toSec());

    auto out = boost::make_shared<DetectedPersonArray>();
    out->header.stamp = depth->header.stamp;
    out->header.frame_id = camera_.baseFrame();
    out->camera_frame_id = depth->header.frame_id;
    const DepthRange& range = camera_.depthRange();
    fieldOfViewToMsg(cameraFieldOfView(result.T_base_camera, k, static_cast<int>(depth->width),
                                       range.min_depth, range.max_depth, FieldOfView{}),
                     *out);
    for (const PersonDetection& d : result.persons) {
      out->detections.push_back(detectionToMsg(d, static_cast<uint32_t>(out->detections.size())));
    }
    pub_.publish(out);
  }

  CameraContext camera_;
  std::unique_ptr<PersonDetector> detector_;
  uint64_t frame_ = 0;
  cv::Mat metric_;
  message_filters::Subscriber<sensor_msgs::Image> rgb_sub_;
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_;
  message_filters::Subscriber<DepthBlobArray> accepted_sub_;
  message_filters::Subscriber<DepthBlobArray> rejected_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  ros::Publisher pub_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::DetectorNodelet, nodelet::Nodelet)
