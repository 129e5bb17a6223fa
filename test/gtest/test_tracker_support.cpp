// Unverified depth blobs (DETECTOR_DEPTH) and the tracker, with the shipped tracker.yaml: they
// keep a confirmed track of reid_min_hits hits measured for unverified_support_time after its
// last classifier hit, when their colours would re-identify the person, and nothing else: no new track, no
// tentative track confirmed, no size or colour learnt.
#include <gtest/gtest.h>

#include "pdt/core/tracker.h"
#include "shipped_config.h"
#include "tracker_inputs.h"

namespace {

using pdt::Detection;
using pdt::OdometryInput;
using pdt::Tracker;

constexpr double kDt = 1.0 / 15.0;

// An 8x8 hue-saturation histogram with all its mass in one bin (the detector's format).
cv::Mat colours(int bin) {
  cv::Mat h = cv::Mat::zeros(8, 8, CV_32F);
  h.at<float>(bin / 8, bin % 8) = 1.0f;
  return h;
}

Detection at(double x, double y, bool verified = true, int colour_bin = 10) {
  return pdt_test::detectionAt(x, y, colours(colour_bin), verified);
}

OdometryInput still() { return pdt_test::stillOdometry(); }

double supportTime() { return pdt_test::shippedConfig().tracker.lifecycle.unverified_support_time; }

TEST(TrackerSupport, ShippedConfigTurnsItOn) { EXPECT_GT(supportTime(), 0.0); }

TEST(TrackerSupport, UnverifiedBlobsNeverStartATrack) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  double t = 0.0;
  for (int k = 0; k < 30; ++k, t += kDt) tracker.step(t, still(), {at(2.0, 0.0, false)});
  EXPECT_TRUE(tracker.tracks().empty());
  EXPECT_EQ(tracker.status().created, 0);
}

TEST(TrackerSupport, UnverifiedBlobsDoNotConfirmATentativeTrack) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  double t = 0.0;
  tracker.step(t, still(), {at(2.0, 0.0)});
  for (int k = 0; k < 5; ++k) tracker.step(t += kDt, still(), {at(2.0, 0.0, false)});
  for (const pdt::Track& tr : tracker.tracks()) EXPECT_FALSE(tr.isConfirmed());
}

// A person seen by HOG for a second, then only as a blob (half out of the image, say): the
// track stays confirmed and matched for the support time after the last HOG hit, then coasts.
TEST(TrackerSupport, ABlobKeepsAConfirmedTrackMatchedForTheSupportTimeOnly) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  double t = 0.0;
  for (int k = 0; k < 15; ++k, t += kDt) tracker.step(t, still(), {at(2.0, 0.0)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const uint32_t id = tracker.tracks()[0].id;
  const double last_hog = t - kDt;
  int matched_within = 0, steps_within = 0, matched_after = 0;
  for (int k = 0; k < 30; ++k, t += kDt) {  // 2 s: 1 s supported, then coasting
    tracker.step(t, still(), {at(2.0, 0.05, false)});
    ASSERT_EQ(tracker.tracks().size(), 1u);
    const pdt::Track& tr = tracker.tracks()[0];
    EXPECT_EQ(tr.id, id);
    if (t - last_hog <= supportTime() - 1e-6) {
      ++steps_within;
      matched_within += tr.matched && tr.state == pdt::TrackState::kConfirmed;
    } else if (t - last_hog > supportTime() + 1e-6) {
      matched_after += tr.matched;
    }
  }
  EXPECT_GT(steps_within, 5);
  EXPECT_EQ(matched_within, steps_within);
  EXPECT_EQ(matched_after, 0);
  EXPECT_EQ(tracker.tracks()[0].state, pdt::TrackState::kCoasting);
}

// Another person's colours, or a couch's, where the track predicts its person: no support.
TEST(TrackerSupport, ABlobOfOtherColoursGivesNoSupport) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  double t = 0.0;
  for (int k = 0; k < 15; ++k, t += kDt) tracker.step(t, still(), {at(2.0, 0.0)});
  tracker.step(t, still(), {at(2.0, 0.05, false, 50)});
  EXPECT_FALSE(tracker.tracks()[0].matched);
  Detection grey = at(2.0, 0.05, false);
  grey.histogram.release();  // no colours: no identity either
  tracker.step(t + kDt, still(), {grey});
  EXPECT_FALSE(tracker.tracks()[0].matched);
  tracker.step(t + 2 * kDt, still(), {at(2.0, 0.05, false)});
  EXPECT_TRUE(tracker.tracks()[0].matched);
}

// A track HOG started a few frames ago (perhaps on an object) has no trusted colour model yet.
TEST(TrackerSupport, AYoungTrackGetsNoSupport) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  const int min_hits = pdt_test::shippedConfig().tracker.reid.min_hits;
  ASSERT_GT(min_hits, 5);
  double t = 0.0;
  for (int k = 0; k < 5; ++k, t += kDt) tracker.step(t, still(), {at(2.0, 0.0)});
  ASSERT_TRUE(tracker.tracks()[0].isConfirmed());
  tracker.step(t, still(), {at(2.0, 0.05, false)});
  EXPECT_FALSE(tracker.tracks()[0].matched);
}

TEST(TrackerSupport, ABlobTeachesNoSize) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  double t = 0.0;
  for (int k = 0; k < 15; ++k, t += kDt) tracker.step(t, still(), {at(2.0, 0.0)});
  const double width = tracker.tracks()[0].size(pdt::BodyExtent::kFullBody).width;
  Detection narrow = at(2.0, 0.0, false);
  narrow.width = 0.2;  // half a body at the image's edge
  for (int k = 0; k < 5; ++k, t += kDt) tracker.step(t, still(), {narrow});
  EXPECT_TRUE(tracker.tracks()[0].matched);
  EXPECT_DOUBLE_EQ(tracker.tracks()[0].size(pdt::BodyExtent::kFullBody).width, width);
}

// A classifier detection wins the track over a blob in the same gate; the blob, unmatched,
// starts nothing.
TEST(TrackerSupport, AVerifiedDetectionIsAssignedFirst) {
  Tracker tracker(pdt_test::shippedConfig().tracker);
  double t = 0.0;
  for (int k = 0; k < 10; ++k, t += kDt) tracker.step(t, still(), {at(2.0, 0.0)});
  tracker.step(t, still(), {at(2.0, 0.02, false), at(2.1, 0.1)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_NEAR(tracker.tracks()[0].last_verified, t, 1e-9);
}

}  // namespace
