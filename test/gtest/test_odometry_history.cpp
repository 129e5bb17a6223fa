// Robot pose at a frame stamp from odometry messages: the interpolation the tracker
// nodelet and the offline runner share (pdt/core/odometry_history.h).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pdt/core/odometry_history.h"

namespace {

TEST(OdometryHistory, InterpolatesPositionAndYawAcrossPi) {
  pdt::OdometryHistory h;
  ASSERT_TRUE(h.add(1.0, pdt::Pose2D{0.0, 0.0, M_PI - 0.1}));
  ASSERT_TRUE(h.add(2.0, pdt::Pose2D{1.0, 2.0, -M_PI + 0.1}));  // +0.2 rad through pi
  const pdt::OdometryInput o = h.at(1.25);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.pose.x, 0.25, 1e-12);
  EXPECT_NEAR(o.pose.y, 0.5, 1e-12);
  EXPECT_NEAR(pdt::wrapAngle(o.pose.yaw - (M_PI - 0.05)), 0.0, 1e-12);
  EXPECT_NEAR(h.at(1.0).pose.x, 0.0, 1e-12);  // exactly on a message
}

TEST(OdometryHistory, HeldWhileFreshThenInvalid) {
  pdt::OdometryHistory h(pdt::OdometryHistoryParams{0.5, 1.0, 5.0});
  h.add(1.0, pdt::Pose2D{0.0, 0.0, 0.0});
  h.add(2.0, pdt::Pose2D{1.0, 0.0, 0.0});
  EXPECT_TRUE(h.at(2.4).valid);
  EXPECT_DOUBLE_EQ(h.at(2.4).pose.x, 1.0);
  EXPECT_NEAR(h.at(2.4).ahead, 0.4, 1e-12);  // held: how far past the newest message
  EXPECT_DOUBLE_EQ(h.at(1.5).ahead, 0.0);    // interpolated: measured
  EXPECT_FALSE(h.at(2.6).valid);   // stale
  EXPECT_FALSE(h.at(0.9).valid);   // before the first message
  EXPECT_FALSE(pdt::OdometryHistory().at(1.0).valid);
}

TEST(OdometryHistory, DuplicatesIgnoredRestartClears) {
  pdt::OdometryHistory h(pdt::OdometryHistoryParams{0.5, 1.0, 5.0});
  h.add(10.0, pdt::Pose2D{1.0, 0.0, 0.0});
  EXPECT_FALSE(h.add(10.0, pdt::Pose2D{5.0, 0.0, 0.0}));
  EXPECT_FALSE(h.add(9.5, pdt::Pose2D{5.0, 0.0, 0.0}));  // small step back: dropped
  EXPECT_TRUE(h.add(2.0, pdt::Pose2D{7.0, 0.0, 0.0}));   // bag restart
  EXPECT_EQ(h.size(), 1u);
  EXPECT_DOUBLE_EQ(h.at(2.0).pose.x, 7.0);
}

TEST(OdometryHistory, NonFinitePoseIsDroppedNotStored) {
  pdt::OdometryHistory h;
  ASSERT_TRUE(h.add(1.0, pdt::Pose2D{1.0, 0.0, 0.0}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(h.add(1.5, pdt::Pose2D{nan, 0.0, 0.0}));
  EXPECT_FALSE(h.add(1.6, pdt::Pose2D{0.0, 0.0, std::numeric_limits<double>::infinity()}));
  EXPECT_FALSE(h.add(nan, pdt::Pose2D{0.0, 0.0, 0.0}));
  ASSERT_TRUE(h.add(2.0, pdt::Pose2D{2.0, 0.0, 0.0}));
  const pdt::OdometryInput o = h.at(1.5);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.pose.x, 1.5, 1e-12);  // interpolated between the two good poses
}

TEST(OdometryHistory, KeepWindowDropsOldPoses) {
  pdt::OdometryHistory h(pdt::OdometryHistoryParams{0.5, 1.0, 5.0});
  for (int i = 0; i <= 100; ++i) h.add(0.1 * i, pdt::Pose2D{0.1 * i, 0.0, 0.0});
  EXPECT_FALSE(h.at(1.0).valid);  // older than 5 s before the newest (10 s)
  EXPECT_TRUE(h.at(6.0).valid);
}

// 1 Hz odometry of a robot driving a circle (0.5 m/s, 0.5 rad/s): between messages the
// pose is extrapolated along the arc with the newest twist, which holding it would miss.
TEST(OdometryHistory, ExtrapolatesAlongTheArcWithTheTwist) {
  const double v = 0.5, w = 0.5, r = v / w;
  const auto on_circle = [&](double t) {
    return pdt::Pose2D{r * std::sin(w * t), r * (1.0 - std::cos(w * t)), w * t};
  };
  pdt::OdometryHistory h(pdt::OdometryHistoryParams{0.5, 1.0, 5.0, 1.5});
  ASSERT_TRUE(h.add(0.0, on_circle(0.0), pdt::Twist2D{v, 0.0, w}));
  ASSERT_TRUE(h.add(1.0, on_circle(1.0), pdt::Twist2D{v, 0.0, w}));
  for (double t : {1.2, 1.5, 1.9, 2.4}) {
    const pdt::OdometryInput o = h.at(t);
    ASSERT_TRUE(o.valid) << t;
    EXPECT_NEAR(o.pose.x, on_circle(t).x, 1e-9) << t;
    EXPECT_NEAR(o.pose.y, on_circle(t).y, 1e-9) << t;
    EXPECT_NEAR(o.pose.yaw, on_circle(t).yaw, 1e-9) << t;
  }
  EXPECT_FALSE(h.at(2.6).valid);  // past extrapolate_time: missing
}

TEST(OdometryHistory, WithoutTwistOrExtrapolationThePoseIsHeld) {
  pdt::OdometryHistory held(pdt::OdometryHistoryParams{0.5, 1.0, 5.0, 0.0});
  ASSERT_TRUE(held.add(1.0, pdt::Pose2D{1.0, 0.0, 0.0}, pdt::Twist2D{1.0, 0.0, 0.0}));
  EXPECT_NEAR(held.at(1.4).pose.x, 1.0, 1e-12);
  EXPECT_FALSE(held.at(1.6).valid);
  pdt::OdometryHistory no_twist(pdt::OdometryHistoryParams{0.5, 1.0, 5.0, 1.5});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(no_twist.add(1.0, pdt::Pose2D{1.0, 0.0, 0.0}, pdt::Twist2D{nan, 0.0, 0.0}));
  EXPECT_NEAR(no_twist.at(1.4).pose.x, 1.0, 1e-12);  // a NaN twist is no twist
  EXPECT_FALSE(no_twist.at(1.6).valid);
}

}  // namespace
