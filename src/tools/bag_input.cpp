#include "bag_input.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/view.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <utility>
#include <vector>

#include "../nodelets/tracker_msgs.h"

namespace pdt {

namespace {

void insertByStamp(std::deque<sensor_msgs::ImageConstPtr>& q, sensor_msgs::ImageConstPtr m) {
  auto it = std::upper_bound(q.begin(), q.end(), m->header.stamp,
                             [](const ros::Time& t, const sensor_msgs::ImageConstPtr& e) {
                               return t < e->header.stamp;
                             });
  q.insert(it, std::move(m));
}

// A depth frame waits at most this many newer depth frames for its RGB partner.
constexpr std::size_t kMaxPending = 30;

}  // namespace

BagInput::BagInput(const std::string& path, const BagTopics& topics, double pair_tolerance)
    : topics_(topics), tolerance_(pair_tolerance), tf_(ros::Duration(1e6)) {
  try {
    bag_.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot open bag " + path + ": " + e.what());
  }
  counts_.depth = rosbag::View(bag_, rosbag::TopicQuery(topics_.depth)).size();
  counts_.rgb = rosbag::View(bag_, rosbag::TopicQuery(topics_.rgb)).size();
}

void BagInput::loadOdometry(OdometryHistory& history) {
  std::vector<std::pair<double, Pose2D>> poses;
  for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(topics_.odom))) {
    const auto odom = m.instantiate<nav_msgs::Odometry>();
    if (!odom) continue;
    const auto& p = odom->pose.pose;
    poses.emplace_back(odom->header.stamp.toSec(),
                       Pose2D{p.position.x, p.position.y, tracker_msgs::yawOf(p.orientation)});
  }
  std::stable_sort(poses.begin(), poses.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [t, pose] : poses) counts_.odometry += history.add(t, pose) ? 1 : 0;
}

void BagInput::loadStaticTransforms() {
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag_, rosbag::TopicQuery(topics_.tf_static))) {
    const auto tf = m.instantiate<tf2_msgs::TFMessage>();
    if (!tf) continue;
    for (const geometry_msgs::TransformStamped& t : tf->transforms) {
      if (tf_.setTransform(t, "bag", true)) ++counts_.static_transforms;
    }
  }
}

std::optional<Eigen::Isometry3f> BagInput::staticTransform(const std::string& target,
                                                           const std::string& source) const {
  try {
    return tf2::transformToEigen(tf_.lookupTransform(target, source, ros::Time(0))).cast<float>();
  } catch (const tf2::TransformException&) {
    return std::nullopt;
  }
}

void BagInput::forEachFrame(const std::function<bool(const RgbdFrame&)>& fn) {
  std::deque<sensor_msgs::ImageConstPtr> depth_q, rgb_q;
  sensor_msgs::CameraInfoConstPtr info;
  const ros::Duration tol(tolerance_);
  // Decides the oldest pending depth frames once no better RGB partner can come: an RGB
  // later than stamp + tolerance arrived (streams are ordered), or `end`, or too many wait.
  auto drain = [&](bool end) {
    while (!depth_q.empty()) {
      const ros::Time td = depth_q.front()->header.stamp;
      const bool decided = end || depth_q.size() > kMaxPending ||
                           (!rgb_q.empty() && rgb_q.back()->header.stamp > td + tol);
      if (!decided) return true;
      std::size_t best = rgb_q.size();
      double best_dt = tolerance_;
      for (std::size_t i = 0; i < rgb_q.size(); ++i) {
        const double dt = std::abs((rgb_q[i]->header.stamp - td).toSec());
        if (dt <= best_dt) {
          best_dt = dt;
          best = i;
        }
      }
      RgbdFrame frame{depth_q.front(), nullptr, info};
      depth_q.pop_front();
      if (best == rgb_q.size()) {
        ++counts_.unpaired_depth;
      } else {
        frame.rgb = rgb_q[best];
        counts_.unpaired_rgb += best;  // older RGB images nobody took
        rgb_q.erase(rgb_q.begin(), rgb_q.begin() + static_cast<long>(best) + 1);
      }
      // RGB older than this depth minus the tolerance cannot pair with a later depth.
      while (!rgb_q.empty() && rgb_q.front()->header.stamp + tol < td) {
        rgb_q.pop_front();
        ++counts_.unpaired_rgb;
      }
      if (frame.rgb && !fn(frame)) return false;
    }
    return true;
  };
  const std::vector<std::string> topics{topics_.depth, topics_.rgb, topics_.camera_info};
  for (const rosbag::MessageInstance& m : rosbag::View(bag_, rosbag::TopicQuery(topics))) {
    if (m.getTopic() == topics_.camera_info) {
      if (auto ci = m.instantiate<sensor_msgs::CameraInfo>()) info = ci;
      continue;
    }
    auto img = m.instantiate<sensor_msgs::Image>();
    if (!img) continue;
    insertByStamp(m.getTopic() == topics_.depth ? depth_q : rgb_q, img);
    if (rgb_q.size() > 4 * kMaxPending) {
      rgb_q.pop_front();
      ++counts_.unpaired_rgb;
    }
    if (!drain(false)) return;
  }
  if (!drain(true)) return;
  counts_.unpaired_rgb += rgb_q.size();
}

}  // namespace pdt
