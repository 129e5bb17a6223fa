// Track::reported with the shipped tracker.yaml: a confirmed track is reported as a person
// while matched and for report_coast_time after its last hit, never while tentative.
#include <gtest/gtest.h>

#include "pdt/core/tracker.h"
#include "shipped_config.h"
#include "tracker_inputs.h"

namespace {

using pdt::Detection;
using pdt::OdometryInput;
using pdt::Tracker;

constexpr double kDt = 1.0 / 15.0;

Detection at(double x, double y) { return pdt_test::detectionAt(x, y); }

OdometryInput still() { return pdt_test::stillOdometry(); }

double reportTime() { return pdt_test::shippedConfig().tracker.lifecycle.report_coast_time; }

TEST(TrackerReported, ShippedConfigBridgesShortGapsWithinTheDeletionTimeout) {
  const pdt::LifecycleParams& l = pdt_test::shippedConfig().tracker.lifecycle;
  EXPECT_GT(l.report_coast_time, 0.0);
  // A track is never reported past the point where an in-view track would be deleted.
  EXPECT_LT(l.report_coast_time, l.confirmed_timeout);
}

TEST(TrackerReported, TentativeTracksAreNotReported) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  tracker.step(0.0, still(), {at(2.0, 0.0)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_FALSE(tracker.tracks()[0].isConfirmed());
  EXPECT_FALSE(tracker.tracks()[0].reported);
}

// A person hidden after a second in view: reported while coasting for report_coast_time
// after the last hit, then no more (the track itself lives on until confirmed_timeout).
TEST(TrackerReported, ACoastingTrackIsReportedForTheReportTimeOnly) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  double t = 0.0;
  for (int k = 0; k < 15; ++k, t += kDt) {
    tracker.step(t, still(), {at(2.0, 0.0)});
    const pdt::Track& tr = tracker.tracks()[0];
    EXPECT_EQ(tr.reported, tr.isConfirmed()) << "k=" << k;
  }
  ASSERT_TRUE(tracker.tracks()[0].reported);
  const double last_hit = t - kDt;
  int reported_within = 0, steps_within = 0, reported_after = 0, steps_after = 0;
  for (; t - last_hit < pdt_test::shippedConfig().tracker.lifecycle.confirmed_timeout - kDt;
       t += kDt) {
    tracker.step(t, still(), {});
    ASSERT_EQ(tracker.tracks().size(), 1u);
    const pdt::Track& tr = tracker.tracks()[0];
    EXPECT_EQ(tr.state, pdt::TrackState::kCoasting);
    if (t - last_hit <= reportTime() - 1e-6) {
      ++steps_within;
      reported_within += tr.reported;
    } else if (t - last_hit > reportTime() + 1e-6) {
      ++steps_after;
      reported_after += tr.reported;
    }
  }
  EXPECT_GT(steps_within, 5);
  EXPECT_EQ(reported_within, steps_within);
  EXPECT_GT(steps_after, 0);
  EXPECT_EQ(reported_after, 0);
  // Seen again: reported at once.
  tracker.step(t, still(), {at(2.0, 0.0)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_TRUE(tracker.tracks()[0].matched);
  EXPECT_TRUE(tracker.tracks()[0].reported);
}

TEST(TrackerReported, CoreDefaultReportsOnlyMatchedTracks) {
  pdt::TrackerParams p = pdt_test::shippedConfig().tracker;
  p.lifecycle.report_coast_time = pdt::LifecycleParams().report_coast_time;
  EXPECT_EQ(p.lifecycle.report_coast_time, 0.0);
  Tracker tracker(p);
  double t = 0.0;
  for (int k = 0; k < 10; ++k, t += kDt) tracker.step(t, still(), {at(2.0, 0.0)});
  ASSERT_TRUE(tracker.tracks()[0].reported);
  tracker.step(t, still(), {});
  EXPECT_FALSE(tracker.tracks()[0].reported);
}

}  // namespace
