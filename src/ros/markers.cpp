#include "pdt/ros/markers.h"

#include <boost/make_shared.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "pdt/ros/tracker_msgs.h"

namespace pdt {
namespace tracker_msgs {

visualization_msgs::MarkerArrayPtr trackMarkers(const std_msgs::Header& header,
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
