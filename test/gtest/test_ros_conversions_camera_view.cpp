// One source of truth for the camera (issue 10): the tracker's field of view and sensor
// position come with each detection message, computed from the mounting and intrinsics the
// detector used, instead of a copy in tracker.yaml. Shipped config/tracker.yaml throughout.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "pdt/core/camera.h"
#include "pdt/core/sensor_model.h"
#include "pdt/ros/ros_conversions.h"
#include "pdt/ros/tracking_session.h"
#include "shipped_config.h"

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// A Kinect v1 (fx 525 at 640 px) 1.1 m up and 0.2 m forward, pitched 10 deg down, turned
// `yaw` (rad) to the left about base_link's z.
Eigen::Isometry3f mounting(float yaw) {
  Eigen::Isometry3f T = pdt::mountingTransform(1.1f, static_cast<float>(10.0 * M_PI / 180.0));
  T.translation().x() = 0.2f;
  return Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()) * T;
}

pdt::FieldOfView viewOf(float yaw) {
  return pdt::cameraFieldOfView(mounting(yaw), pdt::CameraIntrinsics{525.0f, 525.0f, 319.5f, 239.5f},
                                640, 0.5, 6.0, pdt::FieldOfView{});
}

TEST(CameraView, FromMountingAndIntrinsics) {
  const pdt::FieldOfView f = viewOf(0.0f);
  EXPECT_NEAR(f.mount.x, 0.2, 1e-5);
  EXPECT_NEAR(f.mount.y, 0.0, 1e-5);
  EXPECT_NEAR(f.mount.yaw, 0.0, 1e-5);  // the pitch does not turn the heading
  EXPECT_NEAR(f.half_angle_deg, std::atan2(320.5, 525.0) * kRadToDeg, 1e-4);  // ~31.4 deg
  EXPECT_DOUBLE_EQ(f.min_range, 0.5);
  EXPECT_DOUBLE_EQ(f.max_range, 6.0);
  const pdt::FieldOfView left = viewOf(static_cast<float>(M_PI / 2));
  EXPECT_NEAR(left.mount.yaw, M_PI / 2, 1e-5);
  EXPECT_NEAR(left.mount.y, 0.2, 1e-5);
}

TEST(CameraView, SurvivesTheMessageAndAbsentOrBrokenIsNone) {
  pdt::DetectedPersonArray msg;
  const pdt::FieldOfView margins = pdt_test::shippedConfig().tracker.fov;
  EXPECT_FALSE(pdt::fieldOfViewFromMsg(msg, margins));  // another detector sent none
  pdt::fieldOfViewToMsg(viewOf(0.5f), msg);
  const auto back = pdt::fieldOfViewFromMsg(msg, margins);
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->mount.yaw, 0.5, 1e-5);
  EXPECT_NEAR(back->half_angle_deg, viewOf(0.5f).half_angle_deg, 1e-4);
  EXPECT_DOUBLE_EQ(back->margin_deg, margins.margin_deg);
  msg.camera_pose.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(pdt::fieldOfViewFromMsg(msg, margins));
  pdt::fieldOfViewToMsg(viewOf(0.5f), msg);
  msg.fov_max_range = msg.fov_min_range;
  EXPECT_FALSE(pdt::fieldOfViewFromMsg(msg, margins));
}

// A camera turned 90 deg to the left sees a person 3 m to the robot's left. The shipped
// tracker takes that view from the messages: the track is in view. Without the view in
// the message it keeps the core's forward-looking default, and the same track is not.
TEST(CameraView, TheTrackerUsesTheMessagesView) {
  const pdt::PipelineConfig shipped = pdt_test::shippedConfig();
  pdt::TrackingSession with_view(shipped.tracker, shipped.node);
  pdt::TrackingSession without_view(shipped.tracker, shipped.node);
  for (int i = 1; i <= 10; ++i) {
    pdt::DetectedPersonArray msg;
    msg.header.stamp.fromSec(i / 15.0);
    msg.header.frame_id = shipped.node.base_frame;
    pdt::DetectedPerson d;
    d.position.x = 0.0;
    d.position.y = 3.0;
    d.body_width = 0.5f;
    d.body_height = 1.7f;
    msg.detections.push_back(d);
    ASSERT_EQ(without_view.process(msg, {}), pdt::FrameOutcome::kStepped);
    pdt::fieldOfViewToMsg(viewOf(static_cast<float>(M_PI / 2)), msg);
    ASSERT_EQ(with_view.process(msg, {}), pdt::FrameOutcome::kStepped);
  }
  EXPECT_TRUE(with_view.cameraViewGiven());
  EXPECT_FALSE(without_view.cameraViewGiven());
  ASSERT_EQ(with_view.tracker().tracks().size(), 1u);
  ASSERT_EQ(without_view.tracker().tracks().size(), 1u);
  EXPECT_TRUE(with_view.tracker().tracks().front().in_view);
  EXPECT_FALSE(without_view.tracker().tracks().front().in_view);
}

}  // namespace
