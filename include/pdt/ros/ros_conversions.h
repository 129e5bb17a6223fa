// Conversions between the core library's plain structs and pdt's ROS messages. Kept in
// one place so every nodelet (and the offline runner) converts the same way.
#pragma once

#include <pdt/DepthBlob.h>
#include <pdt/DepthBlobArray.h>
#include <pdt/DetectedPerson.h>
#include <pdt/DetectedPersonArray.h>
#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <optional>
#include <string>

#include "pdt/core/blob_filter.h"
#include "pdt/core/camera.h"
#include "pdt/core/depth_image.h"
#include "pdt/core/person_detector.h"
#include "pdt/core/plane_fit.h"
#include "pdt/core/sensor_model.h"

namespace pdt {

DepthBlob blobToMsg(const Blob& blob, BlobRejection rejection);
Blob blobFromMsg(const DepthBlob& msg);

void floorToMsg(const FloorEstimate& floor, DepthBlobArray& msg);
FloorEstimate floorFromMsg(const DepthBlobArray& msg);

// A detection as published (position in base_link, covariance row-major, bbox in pixels).
DetectedPerson detectionToMsg(const PersonDetection& detection, uint32_t detection_id);
// Appends the result's people, then its unverified blobs (DETECTOR_DEPTH), to msg.detections,
// numbering them on from the entries already there.
void detectionsToMsg(const PersonDetectionResult& result, DetectedPersonArray& msg);

// The camera's view on the ground (DetectedPersonArray's camera_pose and fov_* fields).
// fieldOfViewFromMsg: nullopt when the message carries none (fov_half_angle not > 0) or a
// non-finite value; margins come from `margins`.
void fieldOfViewToMsg(const FieldOfView& fov, DetectedPersonArray& msg);
std::optional<FieldOfView> fieldOfViewFromMsg(const DetectedPersonArray& msg,
                                              const FieldOfView& margins);

// Intrinsics of an image of `width` x `height` from its CameraInfo (K, scaled when the
// info was calibrated at another resolution). Throws std::invalid_argument when K is
// unusable (zero or non-finite focal length).
CameraIntrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info, uint32_t width,
                                          uint32_t height);

// --- Images -----------------------------------------------------------------------------
// What the pipeline takes from a camera driver: colour as rgb8, bgr8, mono8 or 8-bit Bayer
// (bayer_rggb8, bayer_bggr8, bayer_gbrg8, bayer_grbg8), converted to BGR; depth as 16UC1 /
// mono16 (mm) or 32FC1 (m). The functions below throw std::invalid_argument with a message
// naming the encoding or the inconsistent field, so that every caller can skip the frame and
// say why.

// True for the colour encodings toBgr8 accepts.
bool isSupportedColourEncoding(const std::string& encoding);

// Checks width/height/step/data size/endianness of a message against its encoding's pixel
// size. Throws std::invalid_argument naming the problem.
void checkImageLayout(const sensor_msgs::Image& msg);

// The image as CV_8UC3 BGR: bgr8 shares the message's data, the others are converted once
// (cv::cvtColor via cv_bridge; Bayer is demosaiced). Throws std::invalid_argument for any
// other encoding or a malformed message.
cv_bridge::CvImageConstPtr toBgr8(const sensor_msgs::ImageConstPtr& msg);

// The depth image as it is (CV_16UC1 mm or CV_32FC1 m, sharing the data) and its encoding.
// Throws std::invalid_argument for other encodings or a malformed message.
struct DepthView {
  cv_bridge::CvImageConstPtr image;
  DepthEncoding encoding;
};
DepthView depthView(const sensor_msgs::ImageConstPtr& msg);

// The frame's depth in metres for the core. When `already_metric` says the input is
// pdt/DepthMetric's output (32FC1, the depth range applied, every invalid pixel NaN) and it
// is 32FC1, the message's own pixels, valid while `view` lives: a second pass over them
// would change nothing. Else toMetricDepth into `buffer`, which the result then shares.
cv::Mat metricDepth(const DepthView& view, const DepthRange& range, bool already_metric,
                    cv::Mat& buffer);

}  // namespace pdt
