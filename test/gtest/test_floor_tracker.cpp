// FloorTracker: a wrong prior is overruled by the floor the camera sees, outliers (a table
// top) do not move the estimate, a lost floor falls back to the prior after hold_time.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pdt/core/floor_tracker.h"
#include "pdt/core/segmentation.h"
#include "synthetic_depth.h"

namespace {

constexpr float kDeg = 3.14159265f / 180.0f;

pdt::FloorPlane plane(float h, float pitch_deg, float roll_deg = 0.0f) {
  return pdt::planeFromFloorPose({h, pitch_deg * kDeg, roll_deg * kDeg});
}

TEST(FloorPose, RoundTripsThroughThePlane) {
  for (const float roll : {-5.0f, 0.0f, 3.0f}) {
    const pdt::FloorPose p = pdt::floorPoseFromPlane(plane(1.3f, 12.0f, roll));
    EXPECT_NEAR(p.height, 1.3f, 1e-6f);
    EXPECT_NEAR(p.pitch, 12.0f * kDeg, 1e-5f);
    EXPECT_NEAR(p.roll, roll * kDeg, 1e-5f);
  }
  // mountingTransform's floor has the same pitch.
  const pdt::FloorPose m =
      pdt::floorPoseFromPlane(pdt::floorFromMounting(pdt::mountingTransform(1.1f, 10 * kDeg)));
  EXPECT_NEAR(m.pitch, 10.0f * kDeg, 1e-5f);
  EXPECT_NEAR(m.roll, 0.0f, 1e-5f);
}

TEST(FloorTracker, WrongPriorIsOverruledOnTheFirstFit) {
  pdt::FloorTracker t;
  const auto& st = t.update(0.0, plane(1.10f, 10.0f), plane(1.27f, 4.4f));
  EXPECT_EQ(st.source, pdt::FloorTrackSource::kFitted);
  EXPECT_NEAR(st.pose.height, 1.27f, 1e-4f);
  EXPECT_NEAR(st.pose.pitch, 4.4f * kDeg, 1e-4f);
  EXPECT_TRUE(st.prior_disagrees);
  EXPECT_NEAR(st.prior_error.height, 0.17f, 1e-3f);
  EXPECT_EQ(pdt::floorEstimateFrom(st, 500).source, pdt::FloorSource::kEstimated);
  EXPECT_NE(pdt::describeFloorVsPrior(st).find("prior 1.10, +0.17"), std::string::npos)
      << pdt::describeFloorVsPrior(st);
}

// SYNTHETIC robot_following once had this: the floor out of view behind a close person,
// one RANSAC fit on a far sloped surface (2.47 m, 22.7 deg against the robot's right tf of
// 1.45 m, 2 deg) and no fit after it. Holding that fit for hold_time lost the person for 10 s.
TEST(FloorTracker, OneStrayFitIsNotHeldOverAMeasuredPrior) {
  pdt::FloorTracker t;
  const pdt::FloorPlane tf = plane(1.45f, 2.0f);
  const auto measured = pdt::PriorKind::kMeasured;
  auto st = t.update(0.0, tf, std::nullopt, measured);
  EXPECT_EQ(st.source, pdt::FloorTrackSource::kPrior);
  st = t.update(0.5, tf, plane(2.47f, 22.7f), measured);
  EXPECT_EQ(st.source, pdt::FloorTrackSource::kFitted);  // this frame's own fit
  for (int i = 1; i <= 20; ++i) {
    st = t.update(0.5 + i / 15.0, tf, std::nullopt, measured);
    EXPECT_EQ(st.source, pdt::FloorTrackSource::kPrior) << i;
    EXPECT_NEAR(st.pose.height, 1.45f, 1e-4f) << i;
  }
}

// The same lone fit against camera.yaml's mounting (no tf: a generic guess, often another
// robot's) is held: there it is usually the right floor (rostest graph_faults runs 5 s
// without tf on a robot whose camera is not camera.yaml's).
TEST(FloorTracker, OneFitOverAConfiguredPriorIsHeld) {
  pdt::FloorTracker t;
  const pdt::FloorPlane guess = plane(1.10f, 10.0f);
  t.update(0.0, guess, plane(1.45f, 2.0f), pdt::PriorKind::kConfigured);
  for (int i = 1; i <= 20; ++i) {
    const auto& st = t.update(i / 15.0, guess, std::nullopt, pdt::PriorKind::kConfigured);
    EXPECT_EQ(st.source, pdt::FloorTrackSource::kHeld) << i;
    EXPECT_NEAR(st.pose.height, 1.45f, 1e-4f) << i;
  }
}

// A measured prior that is wrong (a stale tf) still loses to the floor once two fits agree.
TEST(FloorTracker, AWrongMeasuredPriorOverruledByAgreeingFitsIsHeld) {
  pdt::FloorTracker t;
  const pdt::FloorPlane tf = plane(1.10f, 10.0f);
  const auto measured = pdt::PriorKind::kMeasured;
  t.update(0.0, tf, plane(1.27f, 4.4f), measured);
  t.update(1 / 15.0, tf, plane(1.275f, 4.5f), measured);
  for (int i = 2; i < 30; ++i) {
    const auto& st = t.update(i / 15.0, tf, std::nullopt, measured);
    EXPECT_EQ(st.source, pdt::FloorTrackSource::kHeld) << i;
    EXPECT_NEAR(st.pose.height, 1.27f, 0.01f) << i;
  }
}

TEST(FloorTracker, AgreeingFitsRefineThePriorAndShrinkTheUncertainty) {
  pdt::FloorTracker t;
  std::mt19937 rng(3);
  std::normal_distribution<float> nh(0.0f, 0.02f), na(0.0f, 1.0f);
  float sigma0 = 0.0f;
  for (int i = 0; i < 60; ++i) {
    const auto& st = t.update(i / 15.0, plane(1.10f, 10.0f), plane(1.12f + nh(rng), 10.5f + na(rng)));
    if (i == 0) sigma0 = st.sigma.x();
    EXPECT_FALSE(st.prior_disagrees) << i;
  }
  const auto& st = t.status();
  EXPECT_EQ(pdt::floorEstimateFrom(st, 500).source, pdt::FloorSource::kMountingRefined);
  EXPECT_NEAR(st.pose.height, 1.12f, 0.015f);
  EXPECT_NEAR(st.pose.pitch, 10.5f * kDeg, 0.6f * kDeg);
  EXPECT_LT(st.sigma.x(), 0.5f * sigma0);
}

TEST(FloorTracker, ATableTopDoesNotMoveTheFloorButAPersistentChangeDoes) {
  pdt::FloorTracker t;
  double time = 0.0;
  for (int i = 0; i < 30; ++i, time += 0.1) t.update(time, std::nullopt, plane(1.2f, 8.0f));
  // One frame sees a table 0.45 m below the camera instead: gated out.
  auto st = t.update(time, std::nullopt, plane(0.45f, 8.0f));
  time += 0.1;
  EXPECT_TRUE(st.fit_rejected);
  EXPECT_NEAR(st.pose.height, 1.2f, 1e-3f);
  // The head tilts for good (10 deg more): after reinit_after frames the estimate follows.
  for (int i = 0; i < 3; ++i, time += 0.1) st = t.update(time, std::nullopt, plane(1.2f, 18.0f));
  EXPECT_EQ(st.source, pdt::FloorTrackSource::kFitted);
  EXPECT_NEAR(st.pose.pitch, 18.0f * kDeg, 1e-3f);
}

TEST(FloorTracker, NoFloorHoldsTheLastEstimateThenFallsBackToThePrior) {
  pdt::FloorTrackerParams p;
  p.hold_time = 2.0;
  pdt::FloorTracker t(p);
  t.update(0.0, plane(1.1f, 10.0f), plane(1.4f, 15.0f));
  auto st = t.update(1.5, plane(1.1f, 10.0f), std::nullopt);
  EXPECT_EQ(st.source, pdt::FloorTrackSource::kHeld);
  EXPECT_NEAR(st.pose.height, 1.4f, 1e-4f);
  EXPECT_GT(st.sigma.x(), 0.02f);  // grew while unobserved
  st = t.update(2.5, plane(1.1f, 10.0f), std::nullopt);
  EXPECT_EQ(st.source, pdt::FloorTrackSource::kPrior);
  EXPECT_NEAR(st.pose.height, 1.1f, 1e-4f);
  EXPECT_EQ(pdt::floorEstimateFrom(st, 0).source, pdt::FloorSource::kMounting);
}

TEST(FloorTracker, NothingKnownMeansNoFloorAndTimeJumpsRestart) {
  pdt::FloorTracker t;
  EXPECT_EQ(t.update(0.0, std::nullopt, std::nullopt).source, pdt::FloorTrackSource::kNone);
  t.update(5.0, std::nullopt, plane(1.3f, 5.0f));
  // Time runs backwards (a bag restarted): the old estimate must not survive.
  const auto& st = t.update(1.0, plane(1.0f, 0.0f), std::nullopt);
  EXPECT_EQ(st.source, pdt::FloorTrackSource::kPrior);
  EXPECT_NEAR(st.pose.height, 1.0f, 1e-4f);
}

TEST(MountingOnFloor, KeepsThePriorsPositionAndYawTakesTheFloorsTilt) {
  Eigen::Isometry3f prior = pdt::mountingTransform(1.1f, 10 * kDeg);
  prior.translation().x() = 0.2f;
  prior.prerotate(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitZ()));  // camera yawed 0.3 rad
  prior.translation() = Eigen::Vector3f(0.2f, 0.05f, 1.1f);
  const pdt::FloorPlane floor = plane(1.3f, 4.0f, 2.0f);
  const Eigen::Isometry3f T = pdt::mountingOnFloor(prior, floor);
  const pdt::FloorPlane back = pdt::floorFromMounting(T);
  EXPECT_GT(back.normal.dot(floor.normal), 0.99999f);
  EXPECT_NEAR(back.offset, 1.3f, 1e-5f);
  EXPECT_NEAR(T.translation().x(), 0.2f, 1e-6f);
  EXPECT_NEAR(T.translation().y(), 0.05f, 1e-6f);
  const Eigen::Vector3f axis = T.linear().col(2);  // optical axis in base_link
  EXPECT_NEAR(std::atan2(axis.y(), axis.x()), 0.3f, 0.02f);
}

// End to end on rendered depth: a person in a room seen from 1.35 m at 14 deg, with the
// configured mounting 0.25 m and 10 deg off: the floor (and the person's height) come out
// right.
TEST(FloorTracker, SegmentationWithAWrongMountingFindsTheTrueFloor) {
  const pdt::CameraIntrinsics k;
  const Eigen::Isometry3f truth = pdt::mountingTransform(1.35f, 14 * kDeg);
  pdt_test::Scene scene;
  scene.addPerson(3.5f, 0.2f, 1.75f);
  const cv::Mat depth = pdt_test::renderDepth(scene, k, truth);
  for (const float dh : {-0.25f, 0.25f}) {
    for (const float dp : {-10.0f, 10.0f}) {
      const Eigen::Isometry3f wrong = pdt::mountingTransform(1.35f + dh, (14 + dp) * kDeg);
      pdt::SegmentationParams params;
      pdt::SegmentationResult seg;
      pdt::segmentDepth(depth, k, params, wrong, seg);
      ASSERT_TRUE(seg.floor.valid());
      EXPECT_EQ(seg.floor.source, pdt::FloorSource::kEstimated);
      EXPECT_TRUE(seg.floor_status.prior_disagrees);
      EXPECT_NEAR(seg.floor.plane.offset, 1.35f, 0.03f) << dh << " " << dp;
      EXPECT_NEAR(pdt::floorPoseFromPlane(seg.floor.plane).pitch, 14 * kDeg, 1.0f * kDeg);
    }
  }
}

}  // namespace
