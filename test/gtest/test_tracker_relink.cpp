// Which lost person a newly confirmed track is, with the shipped tracker.yaml: colours that
// differ by less than reid_ambiguity_margin are told apart by where the persons were lost,
// and a person whose old track is still coasting (a drifted prediction) takes that id back.
#include <gtest/gtest.h>

#include "pdt/core/tracker.h"
#include "shipped_config.h"
#include "tracker_inputs.h"
#include "tracker_sim.h"

namespace {

using pdt::Detection;
using pdt::OdometryInput;
using pdt::Tracker;

constexpr double kDt = 1.0 / 15.0;

// hueHistogram(1) with `share` of its mass moved to another hue.
cv::Mat nearlyHue1(float share) {
  cv::Mat h = pdt_test::hueHistogram(1) * (1.0f - share);
  h.at<float>(2, 6) += share;
  return h;
}

pdt::Track lostAt(std::uint32_t id, double y, const cv::Mat& colours) {
  pdt::Track t;
  t.id = id;
  t.state = pdt::TrackState::kCoasting;
  t.hits = 100;
  t.last_hit = 10.0;
  t.histogram = colours;
  t.kf.x = Eigen::Vector4d(3.0, y, 0.0, 0.0);
  return t;
}

// Two people in nearly the same clothes were lost 4 m apart; one comes back where the
// second was lost, in colours a shade nearer the first's.
std::uint32_t claimOfComerAtSecond(const pdt::ReidParams& p) {
  pdt::ReidGallery g(p);
  g.remember(lostAt(4, 2.0, pdt_test::hueHistogram(1)));
  g.remember(lostAt(5, -2.0, nearlyHue1(0.01f)));
  pdt::Track comer = lostAt(9, -2.0, pdt_test::hueHistogram(1));
  return g.claim(comer, 14.0).value_or(0);
}

TEST(ReidAmbiguity, ColoursWithinTheMarginAreToldApartByPlace) {
  const pdt::ReidParams shipped = pdt_test::shippedConfig().tracker.reid;
  ASSERT_GT(shipped.ambiguity_margin, 0.0);
  const double d = pdt::appearanceDistance(pdt_test::hueHistogram(1), nearlyHue1(0.01f));
  ASSERT_GT(d, 0.0);
  ASSERT_LT(d, shipped.ambiguity_margin);
  EXPECT_EQ(claimOfComerAtSecond(shipped), 5u);
  pdt::ReidParams colours_only = shipped;
  colours_only.ambiguity_margin = pdt::ReidParams().ambiguity_margin;  // core default 0
  EXPECT_EQ(claimOfComerAtSecond(colours_only), 4u);
}

TEST(ReidAmbiguity, ClearlyBetterColoursStillWin) {
  const pdt::ReidParams shipped = pdt_test::shippedConfig().tracker.reid;
  pdt::ReidGallery g(shipped);
  g.remember(lostAt(4, 2.0, pdt_test::hueHistogram(1)));
  g.remember(lostAt(5, -2.0, nearlyHue1(0.3f)));
  ASSERT_GT(pdt::appearanceDistance(pdt_test::hueHistogram(1), nearlyHue1(0.3f)),
            shipped.ambiguity_margin);
  pdt::Track comer = lostAt(9, -2.0, pdt_test::hueHistogram(1));
  EXPECT_EQ(g.claim(comer, 14.0).value_or(0), 4u);
}

Detection at(double x, double y, const cv::Mat& colours) {
  return pdt_test::detectionAt(x, y, colours);
}

OdometryInput still(double ahead = 0.0) { return pdt_test::stillOdometry(ahead); }

// Seen for 2 s at (3, 0); then nobody there, and from 0.5 s later someone 1.5 m aside (out
// of the coasting track's gate, within the reach), in `colours`; `stays` keeps a person at
// (3, 0) too. Returns the ids alive at the end and the first person's id.
// `odometry_ahead`: how far past the newest odometry message the poses of the steps after
// the first person's last hit are (a slow or late odometry driver).
std::pair<std::vector<std::uint32_t>, std::uint32_t> comeBack(const cv::Mat& colours,
                                                              bool stays,
                                                              double odometry_ahead = 0.0) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  const cv::Mat first = pdt_test::hueHistogram(1);
  double t = 0.0;
  for (int k = 0; k < 30; ++k, t += kDt) tracker.step(t, still(), {at(3.0, 0.0, first)});
  const std::uint32_t id = tracker.tracks().at(0).id;
  for (int k = 0; k < 7; ++k, t += kDt) {
    tracker.step(t, still(odometry_ahead), stays ? std::vector<Detection>{at(3.0, 0.0, first)}
                                                 : std::vector<Detection>{});
  }
  for (int k = 0; k < 10; ++k, t += kDt) {
    std::vector<Detection> dets{at(3.0, 1.5, colours)};
    if (stays) dets.push_back(at(3.0, 0.0, first));
    tracker.step(t, still(odometry_ahead), dets);
  }
  std::vector<std::uint32_t> ids;
  for (const pdt::Track& tr : tracker.tracks()) {
    if (tr.isConfirmed()) ids.push_back(tr.id);
  }
  return {ids, id};
}

TEST(Relink, APersonWhoseTrackStillCoastsTakesItsIdBack) {
  const auto [ids, id] = comeBack(pdt_test::hueHistogram(1), false);
  ASSERT_EQ(ids.size(), 1u);  // the coasting track is retired, not kept beside it
  EXPECT_EQ(ids[0], id);
}

// A pose extrapolated 0.5 s past the newest odometry message: the old track may be off its
// person only until the next message corrects the robot's motion, so it is kept.
TEST(Relink, NotWhileTheRobotsMotionIsUnmeasured) {
  ASSERT_TRUE(pdt_test::shippedConfig().tracker.reid.relink_coasting);
  const auto [ids, id] = comeBack(pdt_test::hueHistogram(1), false, 0.5);
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_EQ(ids[0], id);
  EXPECT_NE(ids[1], id);
}

TEST(Relink, OtherColoursGetANewIdAndTheOldTrackCoastsOn) {
  const auto [ids, id] = comeBack(pdt_test::hueHistogram(6), false);
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_EQ(ids[0], id);
  EXPECT_NE(ids[1], id);
}

// Two people in the same clothes, both seen: one person is never two tracks at once.
TEST(Relink, ATrackMatchedMeanwhileIsAnotherPerson) {
  const auto [ids, id] = comeBack(pdt_test::hueHistogram(1), true);
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_EQ(ids[0], id);
  EXPECT_NE(ids[1], id);
}

}  // namespace
