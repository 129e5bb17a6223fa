// The tracker under input no camera produces (issue 12's fuzz findings and their kin), with
// the shipped tracker.yaml: nothing it is given may make a track's state non-finite, and a
// bad frame leaves the other tracks alone.
#include <gtest/gtest.h>

#include <cmath>

#include "pdt/core/tracker.h"
#include "shipped_config.h"
#include "tracker_inputs.h"

namespace {

using pdt::Detection;
using pdt::OdometryInput;
using pdt::Tracker;

Detection at(double x, double y) { return pdt_test::detectionAt(x, y); }

OdometryInput odom(double x, double y, double yaw) {
  OdometryInput o;
  o.pose = {x, y, yaw};
  o.valid = true;
  return o;
}

void expectFinite(const Tracker& t) {
  for (const pdt::Track& tr : t.tracks()) {
    EXPECT_TRUE(tr.kf.x.allFinite()) << "track " << tr.id;
    EXPECT_TRUE(tr.kf.P.allFinite()) << "track " << tr.id;
  }
}

// A confirmed track on a person standing at (2, 0), after 10 frames at 15 Hz.
Tracker withOneTrack(double& t) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  for (int k = 0; k < 10; ++k, t += 1.0 / 15.0) tracker.step(t, odom(0, 0, 0), {at(2.0, 0.0)});
  EXPECT_EQ(tracker.tracks().size(), 1u);
  EXPECT_TRUE(tracker.tracks()[0].isConfirmed());
  return tracker;
}

// test/fuzz/regressions/tracker/huge_position_nan_covariance: a detection 2.7e154 m away
// made a track whose sensor-model covariance (distance^4) overflowed to NaN.
TEST(TrackerBadInput, FarBeyondAnySensorIsRejected) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  tracker.step(0.5, OdometryInput(), {at(2.68222e154, 3.2e-322)});
  EXPECT_EQ(tracker.status().detections_rejected, 1);
  EXPECT_TRUE(tracker.tracks().empty());
  EXPECT_TRUE(pdt::isValidDetection(at(pdt::kMaxDetectionRange - 1.0, 0.0)));
  EXPECT_FALSE(pdt::isValidDetection(at(pdt::kMaxDetectionRange + 1.0, 0.0)));
}

TEST(TrackerBadInput, HugeCovarianceIsRejected) {
  Detection d = at(2.0, 0.0);
  d.covariance = Eigen::Matrix2d::Identity() * 1e300;
  EXPECT_FALSE(pdt::isValidDetection(d));
  d.covariance = Eigen::Matrix2d::Identity() * 0.01;
  EXPECT_TRUE(pdt::isValidDetection(d));
}

TEST(TrackerBadInput, OneBadDetectionLeavesTheTrackAlone) {
  double t = 0.0;
  Tracker tracker = withOneTrack(t);
  const std::uint32_t id = tracker.tracks()[0].id;
  Detection nan_cov = at(2.0, 0.0);
  nan_cov.covariance = Eigen::Matrix2d::Constant(NAN);
  tracker.step(t, odom(0, 0, 0), {at(2.0, 0.0), nan_cov, at(NAN, 1.0), at(1e200, 0.0)});
  EXPECT_EQ(tracker.status().detections_rejected, 3);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].id, id);
  EXPECT_TRUE(tracker.tracks()[0].matched);
  expectFinite(tracker);
}

TEST(TrackerBadInput, OdometryJumpIsNotApplied) {
  double t = 0.0;
  Tracker tracker = withOneTrack(t);
  // A relocalisation moves the odometry frame by 50 m: the person has not moved.
  tracker.step(t, odom(50.0, 0.0, 0.0), {at(2.0, 0.0)});
  EXPECT_TRUE(tracker.status().odometry_jump);
  EXPECT_FALSE(tracker.status().ego_motion_applied);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_NEAR(tracker.tracks()[0].kf.x(0), 2.0, 0.1);
  EXPECT_TRUE(tracker.tracks()[0].matched);
  // The next increment is measured from the pose after the jump: 0.1 m forward.
  t += 1.0 / 15.0;
  tracker.step(t, odom(50.1, 0.0, 0.0), {at(1.9, 0.0)});
  EXPECT_TRUE(tracker.status().ego_motion_applied);
  EXPECT_FALSE(tracker.status().odometry_jump);
  EXPECT_NEAR(tracker.tracks()[0].kf.x(0), 1.9, 0.1);
}

// After 4 s without odometry the robot has driven 3 m: the late increment is motion (0.75
// m/s), not a jump, and compensates the tracks when odometry returns.
TEST(TrackerBadInput, LateIncrementAfterAnOutageIsApplied) {
  double t = 0.0;
  Tracker tracker = withOneTrack(t);
  for (int k = 0; k < 60; ++k, t += 1.0 / 15.0) tracker.step(t, OdometryInput(), {});
  tracker.step(t, odom(3.0, 0.0, 0.0), {});
  EXPECT_TRUE(tracker.status().ego_motion_applied);
  EXPECT_FALSE(tracker.status().odometry_jump);
}

TEST(TrackerBadInput, NonFiniteOdometryCountsAsMissing) {
  double t = 0.0;
  Tracker tracker = withOneTrack(t);
  tracker.step(t, odom(NAN, 0.0, INFINITY), {at(2.0, 0.0)});
  EXPECT_TRUE(tracker.status().odometry_missing);
  expectFinite(tracker);
  t += 1.0 / 15.0;
  tracker.step(t, odom(0.0, 0.0, 0.0), {at(2.0, 0.0)});  // back: increment from the last good
  EXPECT_TRUE(tracker.status().ego_motion_applied);
  EXPECT_NEAR(tracker.tracks()[0].kf.x(0), 2.0, 0.1);
}

TEST(TrackerBadInput, TimeGapRestartsTrackingWithNewIds) {
  double t = 0.0;
  Tracker tracker = withOneTrack(t);
  const std::uint32_t id = tracker.tracks()[0].id;
  const double gap = pdt_test::shippedConfig().tracker.max_time_gap;
  tracker.step(t + gap + 1.0, odom(0, 0, 0), {at(2.0, 0.0)});
  EXPECT_TRUE(tracker.status().time_gap);
  EXPECT_EQ(tracker.status().deleted, 1);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_GT(tracker.tracks()[0].id, id);
  expectFinite(tracker);
  // 1e300 s later: no prediction across it, nothing overflows.
  tracker.step(1e300, odom(0, 0, 0), {at(2.0, 0.0)});
  EXPECT_TRUE(tracker.status().time_gap);
  expectFinite(tracker);
}

}  // namespace
