// Tracker under robot motion, varying time steps and bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "tracker_sim.h"

namespace {

using pdt_test::Sim;

constexpr double kDeg = M_PI / 180.0;
constexpr double kDt = 1.0 / 30.0;

// Error of the person's FIRST confirmed track (followed by id, wherever it drifts) against
// the truth at the end of the run; infinity if that track no longer exists.
double finalErrorOfFirstTrack(Sim& sim, pdt::Tracker& tracker, double t1, double occlude_from) {
  std::uint32_t id = 0;
  double t = 0.0;
  for (; t < t1; t += kDt) {
    std::vector<pdt::Detection> dets = t < occlude_from ? sim.detect(t) : std::vector<pdt::Detection>{};
    tracker.step(t, pdt::OdometryInput{sim.robot(t), true}, dets);
    const pdt_test::FrameRecord rec = sim.record(tracker, t);
    if (id == 0) id = rec.id_of_person[0];
  }
  const double last = tracker.lastTime();
  const Eigen::Vector2d truth = pdt_test::toRobot(sim.robot(last), sim.people[0].position(last));
  for (const pdt::Track& tr : tracker.tracks()) {
    if (tr.id == id) return (tr.kf.position() - truth).norm();
  }
  return INFINITY;
}

double turnOnSpotError(bool compensate) {
  Sim sim;
  sim.params.ego_motion = compensate;
  sim.people.push_back(pdt_test::person(pdt_test::standing(2.0, 0.0)));
  sim.robot = [](double t) { return pdt::Pose2D{0.0, 0.0, 45.0 * kDeg * t}; };  // 180 deg in 4 s
  pdt::Tracker tracker(sim.params);
  return finalErrorOfFirstTrack(sim, tracker, 4.0, 1e9);  // out of view after ~0.6 s
}

TEST(TrackerEgoMotion, TurnOnTheSpotKeepsAStandingPersonPut) {
  EXPECT_LT(turnOnSpotError(true), 0.1);
  EXPECT_GT(turnOnSpotError(false), 0.5);  // the same run without compensation
}

// The robot drives at 1 m/s towards a person standing 7 m ahead, who is occluded (no
// detection, but in view) for the last 1.5 s.
double translateError(bool compensate) {
  Sim sim;
  sim.params.ego_motion = compensate;
  sim.people.push_back(pdt_test::person(pdt_test::standing(7.0, 0.3)));
  sim.robot = [](double t) { return pdt::Pose2D{1.0 * t, 0.0, 0.0}; };
  pdt::Tracker tracker(sim.params);
  return finalErrorOfFirstTrack(sim, tracker, 3.5, 2.0);
}

TEST(TrackerEgoMotion, DrivingRobotKeepsAnOccludedPersonPut) {
  EXPECT_LT(translateError(true), 0.1);
  EXPECT_GT(translateError(false), 0.5);
}

TEST(TrackerMotion, ConstantVelocityWalkerVelocityConvergesWhileRobotTurns) {
  Sim sim;
  const Eigen::Vector2d v_world(-0.5, 0.6);
  sim.people.push_back(pdt_test::person(pdt_test::walking({5.0, -1.2}, v_world)));
  sim.robot = [](double t) { return pdt::Pose2D{0.0, 0.0, 5.0 * kDeg * t}; };
  pdt::Tracker tracker(sim.params);
  // Converged = from 2 s on, the estimate is unbiased to 0.1 m/s (mean error over the last
  // second) and its frame-to-frame noise stays bounded (RMS < 0.3 m/s: the sensor model's
  // ~7 cm lateral noise at 30 Hz leaves ~0.2 m/s RMS with the default sigma_a = 0.7).
  Eigen::Vector2d mean_error = Eigen::Vector2d::Zero();
  double sq = 0.0;
  int checked = 0;
  for (double t = 0.0; t < 3.0; t += kDt) {
    const pdt::Pose2D r = sim.robot(t);
    tracker.step(t, pdt::OdometryInput{r, true}, sim.detect(t));
    ASSERT_EQ(tracker.tracks().size(), 1u) << "t = " << t;
    if (t < 2.0) continue;
    // The state holds the ground velocity in base_link axes: R(-yaw) v_world.
    const Eigen::Vector2d v_base = Eigen::Rotation2Dd(-r.yaw) * v_world;
    const Eigen::Vector2d e = tracker.tracks()[0].kf.velocity() - v_base;
    mean_error += e;
    sq += e.squaredNorm();
    ++checked;
  }
  ASSERT_GT(checked, 25);
  EXPECT_LT((mean_error / checked).norm(), 0.1);
  EXPECT_LT(std::sqrt(sq / checked), 0.3);
}

TEST(TrackerMotion, VaryingDtAndADroppedSecondKeepTheTrack) {
  Sim sim;
  sim.people.push_back(pdt_test::person(pdt_test::walking({4.0, -1.0}, {0.0, 0.5})));
  pdt::Tracker tracker(sim.params);
  const std::vector<pdt_test::FrameRecord> a = sim.run(tracker, 0.0, 1.5, kDt, 0.015);
  const std::vector<pdt_test::FrameRecord> b = sim.run(tracker, 2.5, 4.0, kDt, 0.015);
  const std::uint32_t id = a.back().id_of_person[0];
  ASSERT_NE(id, 0u);
  EXPECT_EQ(b.front().id_of_person[0], id) << "lost across the 1 s gap";
  EXPECT_EQ(b.back().id_of_person[0], id);
  EXPECT_LT(b.back().error_of_person[0], 0.15);
  for (const pdt::Track& t : tracker.tracks()) {
    EXPECT_TRUE(t.kf.x.allFinite() && t.kf.P.allFinite());
  }
}

TEST(TrackerMotion, NonIncreasingTimeIsRefused) {
  Sim sim;
  sim.people.push_back(pdt_test::person(pdt_test::standing(3.0, 0.0)));
  pdt::Tracker tracker(sim.params);
  sim.run(tracker, 0.0, 0.5, kDt);
  const Eigen::Vector4d x = tracker.tracks().at(0).kf.x;
  tracker.step(tracker.lastTime(), pdt::OdometryInput{}, sim.detect(0.0));
  EXPECT_FALSE(tracker.status().accepted);
  tracker.step(tracker.lastTime() - 1.0, pdt::OdometryInput{}, sim.detect(0.0));
  EXPECT_FALSE(tracker.status().accepted);
  EXPECT_EQ(tracker.tracks().at(0).kf.x, x);
}

TEST(TrackerMotion, NaNDetectionSkippedOthersStillUsed) {
  Sim sim;
  sim.people.push_back(pdt_test::person(pdt_test::standing(3.0, 0.0)));
  pdt::Tracker tracker(sim.params);
  sim.run(tracker, 0.0, 0.5, kDt);
  const std::uint32_t id = tracker.tracks().at(0).id;
  std::vector<pdt::Detection> dets = sim.detect(0.5);
  pdt::Detection nan_pos;
  nan_pos.position = Eigen::Vector2d(NAN, 1.0);
  pdt::Detection nan_cov;
  nan_cov.position = Eigen::Vector2d(3.0, 0.0);
  nan_cov.covariance = Eigen::Matrix2d::Constant(NAN);
  pdt::Detection not_pd;
  not_pd.position = Eigen::Vector2d(2.0, 1.0);
  not_pd.covariance = -Eigen::Matrix2d::Identity();
  dets.insert(dets.begin(), {nan_pos, nan_cov, not_pd});
  tracker.step(0.5, pdt::OdometryInput{sim.robot(0.5), true}, dets);
  EXPECT_EQ(tracker.status().detections_rejected, 3);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].id, id);
  EXPECT_TRUE(tracker.tracks()[0].matched);
  EXPECT_TRUE(tracker.tracks()[0].kf.x.allFinite() && tracker.tracks()[0].kf.P.allFinite());
}

TEST(TrackerMotion, MissingOdometryReportedAndCompensatedLate) {
  Sim sim;
  sim.people.push_back(pdt_test::person(pdt_test::standing(3.0, 0.2)));
  sim.robot = [](double t) { return pdt::Pose2D{0.0, 0.0, 20.0 * kDeg * t}; };
  pdt::Tracker tracker(sim.params);
  std::uint32_t id = 0;
  for (int k = 0; k < 45; ++k) {
    const double t = k * kDt;
    const bool valid = k < 15 || k >= 25;  // a third of a second without odometry
    tracker.step(t, pdt::OdometryInput{sim.robot(t), valid}, sim.detect(t));
    if (k == 14) id = sim.record(tracker, t).id_of_person[0];
    if (k > 15 && k < 25) {
      EXPECT_TRUE(tracker.status().odometry_missing);
    }
    if (k >= 26) {
      EXPECT_TRUE(tracker.status().ego_motion_applied);
    }
  }
  const pdt_test::FrameRecord rec = sim.record(tracker, 44 * kDt);
  ASSERT_NE(id, 0u);
  EXPECT_EQ(rec.id_of_person[0], id);
  EXPECT_LT(rec.error_of_person[0], 0.15);
}

TEST(TrackerMotion, TracksInOdomStayFixedForAStandingPerson) {
  Sim sim;
  sim.people.push_back(pdt_test::person(pdt_test::standing(3.0, 1.0)));
  sim.robot = [](double t) { return pdt::Pose2D{0.3 * t, 0.1 * t, 10.0 * kDeg * t}; };
  pdt::Tracker tracker(sim.params);
  sim.run(tracker, 0.0, 2.0, kDt);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const pdt::TrackInFrame o = pdt::toFixedFrame(tracker.tracks()[0], sim.robot(tracker.lastTime()));
  EXPECT_LT((o.x.head<2>() - Eigen::Vector2d(3.0, 1.0)).norm(), 0.1);
  EXPECT_LT(o.x.tail<2>().norm(), 0.3);  // ~0.2 m/s RMS velocity noise at sigma_a = 0.7
}

}  // namespace
