#include "pdt/ros/tracker_msgs.h"

#include <cmath>

namespace pdt {
namespace tracker_msgs {

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Quaternion quaternionOfYaw(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

Detection toDetection(const DetectedPerson& m) {
  Detection d;
  d.position = Eigen::Vector2d(m.position.x, m.position.y);
  const auto& c = m.position_covariance;
  Eigen::Matrix2d C;
  C << c[0], c[1], c[3], c[4];
  if (C.allFinite() && C(0, 0) > 0.0 && C(1, 1) > 0.0 && C(0, 0) < 9999.0 && C(1, 1) < 9999.0) {
    d.covariance = C;  // an unset dimension (> 9999) falls back to the sensor model
  }
  if (m.extent < kBodyExtents) d.extent = static_cast<BodyExtent>(m.extent);
  d.verified = m.detector != DetectedPerson::DETECTOR_DEPTH;
  const auto metric = [](float v) { return std::isfinite(v) && v > 0.0f; };
  if (metric(m.body_width)) d.width = m.body_width;
  if (metric(m.body_height)) d.height = m.body_height;
  // 8x8 hue-saturation, as the detector computes it; anything else means "no cue".
  if (m.appearance.size() == 64) {
    d.histogram = cv::Mat(8, 8, CV_32F, const_cast<float*>(m.appearance.data())).clone();
  }
  return d;
}

void fillTrackedPerson(TrackedPerson& out, const Track& t, const Eigen::Vector4d& x,
                       const Eigen::Matrix4d& P, double now) {
  out.track_id = t.id;
  out.state = static_cast<uint8_t>(t.state);
  out.position.x = x(0);
  out.position.y = x(1);
  out.velocity.x = x(2);
  out.velocity.y = x(3);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.covariance[r * 4 + c] = P(r, c);
  out.age = t.age(now);
  out.hits = t.hits;
  out.misses = t.misses;
  out.matched = t.matched;
  out.reported = t.reported;
}

}  // namespace tracker_msgs
}  // namespace pdt
