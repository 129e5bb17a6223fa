// Message conversions of the pdt/Tracker nodelet (ROS side only; the core stays ROS-free).
#pragma once

#include <boost/make_shared.hpp>
#include <geometry_msgs/Quaternion.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pdt/DetectedPerson.h"
#include "pdt/TrackedPerson.h"
#include "pdt/core/tracker.h"

namespace pdt {
// Own namespace: other nodelets of the same library may have helpers of the same names.
namespace tracker_msgs {

inline double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

inline geometry_msgs::Quaternion quaternionOfYaw(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

inline Detection toDetection(const DetectedPerson& m, double camera_fx) {
  Detection d;
  d.position = Eigen::Vector2d(m.position.x, m.position.y);
  const auto& c = m.position_covariance;
  Eigen::Matrix2d C;
  C << c[0], c[1], c[3], c[4];
  if (C.allFinite() && C(0, 0) > 0.0 && C(1, 1) > 0.0 && C(0, 0) < 9999.0 && C(1, 1) < 9999.0) {
    d.covariance = C;  // an unset dimension (> 9999) falls back to the sensor model
  }
  if (m.extent < kBodyExtents) d.extent = static_cast<BodyExtent>(m.extent);
  const auto metric = [](float v) { return std::isfinite(v) && v > 0.0f; };
  const double z = m.position_camera.z;
  if (metric(m.body_width) || metric(m.body_height)) {
    if (metric(m.body_width)) d.width = m.body_width;
    if (metric(m.body_height)) d.height = m.body_height;
  } else if (std::isfinite(z) && z > 0.0 && camera_fx > 0.0) {
    // A detector that sent no metric size: the box at the body's depth.
    if (m.bbox_width > 0) d.width = m.bbox_width * z / camera_fx;
    if (m.bbox_height > 0) d.height = m.bbox_height * z / camera_fx;
  }
  // 8x8 hue-saturation, as the detector computes it; anything else means "no cue".
  if (m.appearance.size() == 64) {
    d.histogram = cv::Mat(8, 8, CV_32F, const_cast<float*>(m.appearance.data())).clone();
  }
  return d;
}

inline void fillTrackedPerson(TrackedPerson& out, const Track& t, const Eigen::Vector4d& x,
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
}

// DELETEALL first, then per track (ns, id = track id): body cylinder, id label, velocity
// arrow and the 2-sigma position covariance ellipse; colour by state.
inline visualization_msgs::MarkerArrayPtr trackMarkers(const std_msgs::Header& header,
                                                     const std::vector<Track>& tracks) {
  auto out = boost::make_shared<visualization_msgs::MarkerArray>();
  visualization_msgs::Marker clear;
  clear.header = header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out->markers.push_back(clear);
  for (const Track& t : tracks) {
    visualization_msgs::Marker m;
    m.header = header;
    m.id = static_cast<int>(t.id);
    m.action = visualization_msgs::Marker::ADD;
    m.pose.position.x = t.kf.x(0);
    m.pose.position.y = t.kf.x(1);
    m.pose.orientation.w = 1.0;
    // Green confirmed, grey coasting, yellow tentative.
    m.color.a = 0.8f;
    m.color.r = t.state == TrackState::kConfirmed ? 0.1f : t.state == TrackState::kCoasting ? 0.6f : 1.0f;
    m.color.g = t.state == TrackState::kCoasting ? 0.6f : 0.9f;
    m.color.b = t.state == TrackState::kCoasting ? 0.6f : 0.1f;
    visualization_msgs::Marker body = m;
    body.ns = "person";
    body.type = visualization_msgs::Marker::CYLINDER;
    body.pose.position.z = 0.85;
    body.scale.x = body.scale.y = 0.4;
    body.scale.z = 1.7;
    visualization_msgs::Marker label = m;
    label.ns = "id";
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.pose.position.z = 1.95;
    label.scale.z = 0.25;
    label.color.r = label.color.g = label.color.b = label.color.a = 1.0f;
    label.text = std::to_string(t.id);
    visualization_msgs::Marker arrow = m;
    arrow.ns = "velocity";
    arrow.type = visualization_msgs::Marker::ARROW;
    arrow.pose.position.z = 1.0;
    arrow.pose.orientation = quaternionOfYaw(std::atan2(t.kf.x(3), t.kf.x(2)));
    arrow.scale.x = std::max(t.kf.velocity().norm(), 0.01);  // length = speed in m/s
    arrow.scale.y = arrow.scale.z = 0.05;
    // 2-sigma ellipse of the position covariance: a flat cylinder along the eigenvectors.
    visualization_msgs::Marker ellipse = m;
    ellipse.ns = "covariance";
    ellipse.type = visualization_msgs::Marker::CYLINDER;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(t.kf.P.topLeftCorner<2, 2>());
    const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(1e-8);
    ellipse.scale.x = 4.0 * std::sqrt(ev(1));
    ellipse.scale.y = 4.0 * std::sqrt(ev(0));
    ellipse.scale.z = 0.02;
    ellipse.pose.orientation =
        quaternionOfYaw(std::atan2(es.eigenvectors()(1, 1), es.eigenvectors()(0, 1)));
    ellipse.color.a = 0.4f;
    out->markers.insert(out->markers.end(), {body, label, arrow, ellipse});
  }
  return out;
}

}  // namespace tracker_msgs
}  // namespace pdt
