// Body extent end to end: the detector's metric size and extent survive the message, and the
// shipped tracker (config/tracker.yaml) lets a Haar upper body update the track HOG started.
#include <gtest/gtest.h>

#include <cmath>

#include "pdt/ros/ros_conversions.h"
#include "pdt/ros/tracker_msgs.h"
#include "shipped_config.h"

namespace {

pdt::PersonDetection detection(pdt::BodyExtent extent, double width, double height) {
  pdt::PersonDetection d;
  d.layer = extent == pdt::BodyExtent::kUpperBody ? pdt::DetectorLayer::kHaar
                                                   : pdt::DetectorLayer::kHog;
  d.position_camera = Eigen::Vector3f(0.0f, 0.0f, 2.5f);
  d.position_base = Eigen::Vector3f(2.5f, 0.0f, 0.0f);
  d.covariance = Eigen::Matrix3d::Identity() * 0.01;
  d.bbox = cv::Rect(300, 100, 60, 150);  // pixel box: not what the tracker must use
  d.extent = extent;
  d.size = pdt::BodySize{width, height};
  return d;
}

pdt::Detection viaMessage(const pdt::PersonDetection& d) {
  return pdt::tracker_msgs::toDetection(pdt::detectionToMsg(d, 0));
}

TEST(BodyExtent, MetricSizeAndExtentSurviveTheMessage) {
  const pdt::Detection d = viaMessage(detection(pdt::BodyExtent::kUpperBody, 0.55, 0.62));
  EXPECT_EQ(d.extent, pdt::BodyExtent::kUpperBody);
  EXPECT_NEAR(d.width, 0.55, 1e-6);
  EXPECT_NEAR(d.height, 0.62, 1e-6);
}

// The pixel box is no size: turning it into metres would need the camera's focal length,
// which the tracker has no business keeping a copy of (camera_info is the one source).
TEST(BodyExtent, WithoutMetricSizeTheDetectionHasNoSize) {
  const pdt::Detection d = viaMessage(detection(pdt::BodyExtent::kFullBody, NAN, NAN));
  EXPECT_TRUE(std::isnan(d.width));
  EXPECT_TRUE(std::isnan(d.height));
}

// 8 HOG frames start and confirm a track of a 1.75 m body; then HOG fails and Haar sees the
// same person's upper body (0.6 m tall) for 20 frames at 15 Hz. The shipped tracker, in its
// shipped (global) or the paper's association mode.
std::vector<pdt::Track> hogThenHaar(pdt::BodyExtent haar_extent, pdt::AssociationMode mode,
                                    std::uint32_t* first_id) {
  pdt::TrackerParams params = pdt_test::shippedConfig().tracker;
  params.association.mode = mode;
  pdt::Tracker tracker(params);
  double t = 0.0;
  for (int i = 0; i < 8; ++i, t += 1.0 / 15) {
    tracker.step(t, {}, {viaMessage(detection(pdt::BodyExtent::kFullBody, 0.5, 1.75))});
  }
  EXPECT_EQ(tracker.tracks().size(), 1u);
  *first_id = tracker.tracks().front().id;
  for (int i = 0; i < 20; ++i, t += 1.0 / 15) {
    tracker.step(t, {}, {viaMessage(detection(haar_extent, 0.55, 0.6))});
  }
  return tracker.tracks();
}

class BodyExtentModes : public ::testing::TestWithParam<pdt::AssociationMode> {};

TEST_P(BodyExtentModes, HaarUpperBodyUpdatesTheTrackHogStarted) {
  std::uint32_t id = 0;
  const auto tracks = hogThenHaar(pdt::BodyExtent::kUpperBody, GetParam(), &id);
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks.front().id, id);
  EXPECT_EQ(tracks.front().state, pdt::TrackState::kConfirmed);
  EXPECT_TRUE(tracks.front().matched);
  EXPECT_NEAR(tracks.front().size(pdt::BodyExtent::kFullBody).height, 1.75, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Shipped, BodyExtentModes,
                         ::testing::Values(pdt::AssociationMode::kGlobal,
                                           pdt::AssociationMode::kPaper));

// The control: the same upper bodies taken for full bodies fail the paper mode's size gate
// (paper_size_gate 0.5; the shipped global mode has a size cost but no hard size gate).
TEST(BodyExtent, UpperBodyTakenForAFullBodyFailsThePaperSizeGate) {
  std::uint32_t id = 0;
  const auto tracks = hogThenHaar(pdt::BodyExtent::kFullBody, pdt::AssociationMode::kPaper, &id);
  bool hog_track_matched = false;
  for (const pdt::Track& t : tracks) hog_track_matched |= t.id == id && t.matched;
  EXPECT_FALSE(hog_track_matched);
}

}  // namespace
