// pdt/Detector: the classifier layers of the integrated detector (paper section 3.2): HOG
// on the blobs the filter accepted, the Haar upper-body cascade (asynchronous) only when
// HOG found nobody, looking at the blobs HOG turned down and those rejected for touching a
// wall or furniture. Publishes persons in base_link with covariance and the layer that fired.
#include <cv_bridge/cv_bridge.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <nodelet/nodelet.h>
#include <pdt/DepthBlobArray.h>
#include <pdt/DetectedPersonArray.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <opencv2/core.hpp>

#include <atomic>
#include <cstddef>
#include <exception>
#include <memory>

#include "pdt/ros/camera_context.h"
#include "pdt/config/pipeline_config.h"
#include "pdt/ros/param_reader.h"
#include "pdt/core/depth_image.h"
#include "pdt/core/person_detector.h"
#include "pdt/ros/image_input.h"
#include "pdt/ros/lazy_subscription.h"
#include "pdt/ros/ros_conversions.h"
#include "pdt/ros/stage_diagnostics.h"
#include "pdt/ros/stamp_pairing.h"

namespace pdt {

class DetectorNodelet : public nodelet::Nodelet {
  // pdt's own topics carry the depth image's stamp: paired exactly. The driver's colour
  // image is paired by nearest stamp (StampPairer).
  using Policy = message_filters::sync_policies::ExactTime<sensor_msgs::Image, DepthBlobArray,
                                                           DepthBlobArray>;
  struct DepthFrame {
    sensor_msgs::ImageConstPtr depth;
    DepthBlobArrayConstPtr accepted, rejected;
  };
  using Pairer = StampPairer<DepthFrame, sensor_msgs::ImageConstPtr>;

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
      resolveModelPath(params.hog.seated_model_path);
      resolveModelPath(params.hog.depth_model_path);
      detector_ = std::make_unique<PersonDetector>(params);
    } catch (const std::exception& e) {
      // A missing model or cascade file must not keep the node from running: degrade to
      // what needs no file (OpenCV's built-in HOG model, no Haar layer) and say so.
      NODELET_ERROR("%s; falling back to OpenCV's default HOG people detector without the "
                    "Haar layer", e.what());
      params.hog.model = HogModel::kOpenCvDefault;
      params.hog.seated_model_path.clear();
      params.hog.depth_model_path.clear();
      params.use_haar = false;
      detector_ = std::make_unique<PersonDetector>(params);
    }
    const std::string priority_error = detector_->haarWorkerPriorityError();
    if (!priority_error.empty()) {
      NODELET_WARN("Haar worker left at normal priority (%s): on a shared core the "
                   "cascade competes with the frame's stages", priority_error.c_str());
    }
    double max_offset = 0.05;
    pnh.param("rgb_max_offset", max_offset, max_offset);
    pairer_ = std::make_unique<Pairer>(
        [](const DepthFrame& f) { return f.depth->header.stamp; },
        [](const sensor_msgs::ImageConstPtr& c) { return c->header.stamp; }, max_offset);
    diag_.init(nh, pnh, getName(), "detector",
               [this](diagnostic_updater::DiagnosticStatusWrapper& d) {
                 camera_.addStatus(d);
                 d.add("persons_in_last_frame", persons_.load());
                 d.add("haar_layer", haar_enabled_ ? "on" : "off");
                 const HaarStats hs = detector_->haarStats();
                 d.add("haar_requests_replaced", hs.replaced);
                 d.add("haar_cascade_runs", hs.completed);
                 d.add("haar_last_cascade_ms", hs.last_cascade_ms);
                 d.add("haar_results_too_old", hs.stale);
                 d.add("haar_regions_scanned", hs.regions_run);
                 d.add("haar_regions_reused_unchanged", hs.regions_reused);
                 const HogReuseStats hr = detector_->hogReuseStats();
                 d.add("hog_windows_scored", hr.windows_scored);
                 d.add("hog_windows_reused_unchanged", hr.windows_reused);
                 const std::string why = detector_->haarWorkerPriorityError();
                 d.add("haar_worker_priority", why.empty() ? "as configured" : why);
                 // At idle priority a saturated core starves the cascade: its results come
                 // back older than haar/max_latency and the fallback is lost.
                 const uint64_t stale = hs.stale - haar_reported_.stale;
                 const uint64_t runs = hs.completed - haar_reported_.completed;
                 haar_reported_ = hs;
                 if (stale > 0 && 2 * stale >= runs) {
                   d.mergeSummaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                                   "%lu of %lu Haar results since the last report too old to "
                                   "use (core saturated?)",
                                   static_cast<unsigned long>(stale),
                                   static_cast<unsigned long>(runs));
                 }
                 d.add("rgb_max_offset_s", pairer_->maxOffset());
               });
    haar_enabled_ = params.use_haar;
    sync_ = std::make_unique<message_filters::Synchronizer<Policy>>(
        Policy(10), depth_sub_, accepted_sub_, rejected_sub_);
    sync_->registerCallback(&DetectorNodelet::onDepthFrame, this);
    it_ = std::make_unique<image_transport::ImageTransport>(nh);
    bool always_on = false;
    pnh.param("always_on", always_on, always_on);
    lazy_.init(
        always_on,
        [this, &nh, &pnh] {
          rgb_sub_ = subscribeImage(*it_, "rgb", pnh, &DetectorNodelet::onColour, this);
          depth_sub_.subscribe(nh, "depth", 5);
          accepted_sub_.subscribe(nh, "blobs_accepted", 5);
          rejected_sub_.subscribe(nh, "blobs_rejected", 5);
        },
        [this] {
          rgb_sub_.shutdown();
          depth_sub_.unsubscribe();
          accepted_sub_.unsubscribe();
          rejected_sub_.unsubscribe();
        });
    pub_ = nh.advertise<DetectedPersonArray>("detections", 5, lazy_.statusCallback(),
                                             lazy_.statusCallback());
    lazy_.watch({&pub_});
  }

  // Both callbacks run on this nodelet's single-threaded queue: the pairer needs no lock.
  void onDepthFrame(const sensor_msgs::ImageConstPtr& depth,
                    const DepthBlobArrayConstPtr& accepted,
                    const DepthBlobArrayConstPtr& rejected) {
    pairer_->addFrame({depth, accepted, rejected}, pairedCallback(), droppedCallback());
  }

  void onColour(const sensor_msgs::ImageConstPtr& rgb) {
    pairer_->addColour(rgb, pairedCallback(), droppedCallback());
  }

  Pairer::OnPair pairedCallback() {
    return [this](const DepthFrame& f, const sensor_msgs::ImageConstPtr& rgb) {
      onFrame(rgb, f.depth, f.accepted, f.rejected);
    };
  }

  Pairer::OnDrop droppedCallback() {
    return [this](const DepthFrame& f, Pairer::Drop why) {
      const char* reason = why == Pairer::Drop::kNoColourInTime
                               ? "no colour image within rgb_max_offset"
                               : "colour image late or missing";
      diag_.frameIn();
      diag_.skipped(reason);
      NODELET_WARN_THROTTLE(5.0, "depth frame at %.3f dropped: %s (%s)",
                            f.depth->header.stamp.toSec(), reason, rgb_sub_.getTopic().c_str());
    };
  }

  static void resolveModelPath(std::string& path) {
    if (!path.empty() && path.front() != '/') path = ros::package::getPath("pdt") + "/" + path;
  }

  void onFrame(const sensor_msgs::ImageConstPtr& rgb, const sensor_msgs::ImageConstPtr& depth,
               const DepthBlobArrayConstPtr& accepted, const DepthBlobArrayConstPtr& rejected) {
    try {
      diag_.frame("unusable colour or depth image", [&] { process(rgb, depth, accepted, rejected); });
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
      diag_.skipped("colour and depth sizes differ");
      return;
    }
    // toBgr8: bgr8 is used in place; rgb8, mono8 and bayer_*8 are converted once. It and
    // depthView throw std::invalid_argument naming the encoding or the malformed field;
    // onFrame logs that (throttled) and the frame is skipped.
    const cv_bridge::CvImageConstPtr bgr = toBgr8(rgb);
    const DepthView raw_depth = depthView(depth);
    const cv::Mat metric = camera_.metricDepth(raw_depth, metric_);

    BlobFilterResult blobs;
    for (const DepthBlob& b : accepted->blobs) blobs.accepted.push_back(blobFromMsg(b));
    for (const DepthBlob& b : rejected->blobs) {
      blobs.rejected.push_back({blobFromMsg(b), static_cast<BlobRejection>(b.rejection)});
    }
    const CameraIntrinsics k = camera_.intrinsics(depth->width, depth->height);
    const PersonDetectionResult result =
        detector_->classify(bgr->image, metric, k, camera_.mounting(depth->header),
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
    detectionsToMsg(result, *out);
    persons_ = result.persons.size();
    pub_.publish(out);
  }

  CameraContext camera_;
  std::unique_ptr<PersonDetector> detector_;
  uint64_t frame_ = 0;
  cv::Mat metric_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::Subscriber rgb_sub_;
  LazySubscription lazy_;
  std::unique_ptr<Pairer> pairer_;
  StageDiagnostics diag_;
  std::atomic<size_t> persons_{0};
  bool haar_enabled_ = false;
  HaarStats haar_reported_;  // at the last diagnostics report (the updater's thread only)
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_;
  message_filters::Subscriber<DepthBlobArray> accepted_sub_;
  message_filters::Subscriber<DepthBlobArray> rejected_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  ros::Publisher pub_;
};

}  // namespace pdt

PLUGINLIB_EXPORT_CLASS(pdt::DetectorNodelet, nodelet::Nodelet)
