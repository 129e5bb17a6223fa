#include "pdt/ros/ros_conversions.h"

#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace pdt {

DepthBlob blobToMsg(const Blob& blob, BlobRejection rejection) {
  DepthBlob m;
  m.id = blob.id;
  m.label = blob.label;
  m.rejection = static_cast<uint8_t>(rejection);
  m.bbox_x = static_cast<uint32_t>(blob.bbox.x);
  m.bbox_y = static_cast<uint32_t>(blob.bbox.y);
  m.bbox_width = static_cast<uint32_t>(blob.bbox.width);
  m.bbox_height = static_cast<uint32_t>(blob.bbox.height);
  m.centroid.x = blob.centroid.x();
  m.centroid.y = blob.centroid.y();
  m.centroid.z = blob.centroid.z();
  m.width = blob.width;
  m.height = blob.height;
  m.top_height = blob.top_height;
  m.bottom_height = blob.bottom_height;
  m.depth_min = blob.depth_min;
  m.depth_max = blob.depth_max;
  m.point_count = blob.point_count;
  m.area = blob.area;
  return m;
}

Blob blobFromMsg(const DepthBlob& m) {
  Blob b;
  b.id = m.id;
  b.label = m.label;
  b.bbox = cv::Rect(static_cast<int>(m.bbox_x), static_cast<int>(m.bbox_y),
                    static_cast<int>(m.bbox_width), static_cast<int>(m.bbox_height));
  b.centroid = Eigen::Vector3f(m.centroid.x, m.centroid.y, m.centroid.z);
  b.width = m.width;
  b.height = m.height;
  b.top_height = m.top_height;
  b.bottom_height = m.bottom_height;
  b.depth_min = m.depth_min;
  b.depth_max = m.depth_max;
  b.point_count = m.point_count;
  b.area = m.area;
  return b;
}

void floorToMsg(const FloorEstimate& floor, DepthBlobArray& msg) {
  msg.floor_source = static_cast<uint8_t>(floor.source);
  msg.floor_plane = {floor.plane.normal.x(), floor.plane.normal.y(), floor.plane.normal.z(),
                     floor.plane.offset};
}

FloorEstimate floorFromMsg(const DepthBlobArray& msg) {
  FloorEstimate floor;
  if (msg.floor_source > static_cast<uint8_t>(FloorSource::kMountingRefined)) return floor;
  floor.source = static_cast<FloorSource>(msg.floor_source);
  floor.plane.normal = Eigen::Vector3f(msg.floor_plane[0], msg.floor_plane[1], msg.floor_plane[2]);
  floor.plane.offset = msg.floor_plane[3];
  if (!floor.plane.normal.allFinite() || floor.plane.normal.norm() < 0.5f) {
    floor.source = FloorSource::kNone;
  }
  return floor;
}

DetectedPerson detectionToMsg(const PersonDetection& d, uint32_t detection_id) {
  DetectedPerson m;
  m.detection_id = detection_id;
  m.confidence = static_cast<float>(d.confidence);
  m.detector = static_cast<uint8_t>(d.layer);
  m.position.x = d.position_base.x();
  m.position.y = d.position_base.y();
  m.position.z = d.position_base.z();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.position_covariance[r * 3 + c] = d.covariance(r, c);
  m.position_camera.x = d.position_camera.x();
  m.position_camera.y = d.position_camera.y();
  m.position_camera.z = d.position_camera.z();
  m.bbox_x = static_cast<uint32_t>(std::max(0, d.bbox.x));
  m.bbox_y = static_cast<uint32_t>(std::max(0, d.bbox.y));
  m.bbox_width = static_cast<uint32_t>(std::max(0, d.bbox.width));
  m.bbox_height = static_cast<uint32_t>(std::max(0, d.bbox.height));
  m.extent = static_cast<uint8_t>(d.extent);
  m.body_width = static_cast<float>(d.size.width);
  m.body_height = static_cast<float>(d.size.height);
  if (!d.appearance.empty() && d.appearance.type() == CV_32F && d.appearance.isContinuous()) {
    const float* h = d.appearance.ptr<float>();
    m.appearance.assign(h, h + d.appearance.total());
  }
  return m;
}

void detectionsToMsg(const PersonDetectionResult& result, DetectedPersonArray& msg) {
  for (const auto* list : {&result.persons, &result.unverified}) {
    for (const PersonDetection& d : *list) {
      msg.detections.push_back(detectionToMsg(d, static_cast<uint32_t>(msg.detections.size())));
    }
  }
}

void fieldOfViewToMsg(const FieldOfView& fov, DetectedPersonArray& msg) {
  msg.camera_pose.x = fov.mount.x;
  msg.camera_pose.y = fov.mount.y;
  msg.camera_pose.theta = fov.mount.yaw;
  msg.fov_half_angle = static_cast<float>(fov.half_angle_deg * M_PI / 180.0);
  msg.fov_min_range = static_cast<float>(fov.min_range);
  msg.fov_max_range = static_cast<float>(fov.max_range);
}

std::optional<FieldOfView> fieldOfViewFromMsg(const DetectedPersonArray& msg,
                                              const FieldOfView& margins) {
  const bool finite = std::isfinite(msg.camera_pose.x) && std::isfinite(msg.camera_pose.y) &&
                      std::isfinite(msg.camera_pose.theta) && std::isfinite(msg.fov_min_range) &&
                      std::isfinite(msg.fov_max_range);
  if (!(msg.fov_half_angle > 0.0f && msg.fov_half_angle < M_PI / 2) || !finite ||
      !(msg.fov_max_range > msg.fov_min_range)) {
    return std::nullopt;
  }
  FieldOfView f = margins;
  f.mount = CameraMount2D{msg.camera_pose.x, msg.camera_pose.y, msg.camera_pose.theta};
  f.half_angle_deg = msg.fov_half_angle * 180.0 / M_PI;
  f.min_range = msg.fov_min_range;
  f.max_range = msg.fov_max_range;
  return f;
}

CameraIntrinsics intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info, uint32_t width,
                                          uint32_t height) {
  CameraIntrinsics k;
  k.fx = static_cast<float>(info.K[0]);
  k.fy = static_cast<float>(info.K[4]);
  k.cx = static_cast<float>(info.K[2]);
  k.cy = static_cast<float>(info.K[5]);
  if (!(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0.0f && k.fy > 0.0f)) {
    throw std::invalid_argument("camera_info has no usable focal length in K");
  }
  if (info.width > 0 && info.height > 0 && (info.width != width || info.height != height)) {
    const float sx = static_cast<float>(width) / static_cast<float>(info.width);
    const float sy = static_cast<float>(height) / static_cast<float>(info.height);
    k.fx *= sx;
    k.cx = (k.cx + 0.5f) * sx - 0.5f;
    k.fy *= sy;
    k.cy = (k.cy + 0.5f) * sy - 0.5f;
  }
  return k;
}

namespace {

namespace enc = sensor_msgs::image_encodings;

const std::string* const kColourEncodings[] = {&enc::BGR8,        &enc::RGB8,
                                               &enc::MONO8,       &enc::BAYER_RGGB8,
                                               &enc::BAYER_BGGR8, &enc::BAYER_GBRG8,
                                               &enc::BAYER_GRBG8};

std::string describe(const sensor_msgs::Image& m) {
  return std::to_string(m.width) + "x" + std::to_string(m.height) + " " + m.encoding +
         " image (step " + std::to_string(m.step) + ", " + std::to_string(m.data.size()) +
         " bytes)";
}

bool hostIsBigEndian() {
  const uint16_t one = 1;
  return *reinterpret_cast<const uint8_t*>(&one) == 0;
}

}  // namespace

bool isSupportedColourEncoding(const std::string& encoding) {
  return std::any_of(std::begin(kColourEncodings), std::end(kColourEncodings),
                     [&](const std::string* e) { return encoding == *e; });
}

void checkImageLayout(const sensor_msgs::Image& m) {
  int channels = 0, bits = 0;
  try {
    channels = enc::numChannels(m.encoding);
    bits = enc::bitDepth(m.encoding);
  } catch (const std::exception&) {
    throw std::invalid_argument("unknown image encoding '" + m.encoding + "'");
  }
  if (m.width == 0 || m.height == 0) throw std::invalid_argument("empty " + describe(m));
  const uint64_t row = static_cast<uint64_t>(m.width) * static_cast<uint64_t>(channels) *
                       static_cast<uint64_t>(bits / 8);
  if (m.step < row) {
    throw std::invalid_argument("malformed " + describe(m) + ": step < width * " +
                                std::to_string(row / m.width) + " bytes per pixel");
  }
  if (static_cast<uint64_t>(m.step) * m.height != m.data.size()) {
    throw std::invalid_argument("malformed " + describe(m) + ": step * height != data size");
  }
  if (bits > 8 && (m.is_bigendian != 0) != hostIsBigEndian()) {
    throw std::invalid_argument(describe(m) + " has foreign byte order (is_bigendian " +
                                std::to_string(m.is_bigendian) + "), not supported");
  }
}

cv_bridge::CvImageConstPtr toBgr8(const sensor_msgs::ImageConstPtr& msg) {
  if (!isSupportedColourEncoding(msg->encoding)) {
    throw std::invalid_argument("colour image encoding '" + msg->encoding +
                                "' not supported (rgb8, bgr8, mono8, bayer_rggb8, "
                                "bayer_bggr8, bayer_gbrg8, bayer_grbg8)");
  }
  checkImageLayout(*msg);
  try {  // bgr8 is shared, the rest converted (cv_bridge demosaics Bayer with cv::cvtColor)
    return cv_bridge::toCvShare(msg, enc::BGR8);
  } catch (const cv_bridge::Exception& e) {
    throw std::invalid_argument("cannot convert " + describe(*msg) + " to bgr8: " + e.what());
  }
}

DepthView depthView(const sensor_msgs::ImageConstPtr& msg) {
  const auto encoding = depthEncodingFromString(msg->encoding);
  if (!encoding) {
    throw std::invalid_argument("depth image encoding '" + msg->encoding +
                                "' not supported (16UC1 or mono16 in mm, 32FC1 in m)");
  }
  checkImageLayout(*msg);
  try {
    return {cv_bridge::toCvShare(msg), *encoding};
  } catch (const cv_bridge::Exception& e) {
    throw std::invalid_argument("cannot read " + describe(*msg) + ": " + e.what());
  }
}

cv::Mat metricDepth(const DepthView& view, const DepthRange& range, bool already_metric,
                    cv::Mat& buffer) {
  if (already_metric && view.encoding == DepthEncoding::kMeters32 &&
      view.image->image.type() == CV_32FC1) {
    return view.image->image;
  }
  toMetricDepth(view.image->image, view.encoding, range, buffer);
  return buffer;
}

}  // namespace pdt
