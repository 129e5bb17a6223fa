// Conversions between the core library's plain structs and pdt's ROS messages. Kept in
// one place so every nodelet (and the offline runner) converts the same way.
#pragma once

#include <pdt/DepthBlob.h>
#include <pdt/DepthBlobArray.h>
#include <pdt/DetectedPerson.h>
#include <sensor_msgs/CameraInfo.h>

#include "pdt/core/blob_filter.h"
#include "pdt/core/camera.h"
#include "pdt/core/person_detector.h"
#include "pdt/core/plane_fit.h"

namespace pdt {

DepthBlob blobToMsg(const Blob& blob, BlobRejection rejection);
Blob blobFromMsg(const DepthBlob& msg);

void floorToMsg(const FloorEstimate& floor, DepthBlobArray& msg);
FloorEstimate floorFromMsg(const DepthBlobArray& msg);

// A detection as published (position in base_link, covariance row-major, bbox in pixels).
DetectedPerson detectionToMsg(const PersonDetection& detection, uint32_t detection_id);

// Intrinsics of an image of `width` x `height` from its CameraInfo (K, scaled when the
// info was calibrated at another resolution). Throws std::invalid_argument when K is
// unusable (zero or non-finite focal length).
CameraIntrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info, uint32_t width,
                                          uint32_t height);

}  // namespace pdt
