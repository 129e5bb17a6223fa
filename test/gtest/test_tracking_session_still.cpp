// A person who stands still for 30 s keeps one confirmed track in the shipped tracker
// (config/tracker.yaml): nothing treats a motionless person as static clutter, even with
// every third detection missing.
#include <gtest/gtest.h>

#include <cmath>

#include "shipped_config.h"
#include "tracker_sim.h"

namespace {

TEST(StandingStill, ThirtySecondsOneConfirmedTrack) {
  constexpr double kDt = 1.0 / 15.0;
  pdt_test::Sim sim;
  sim.params = pdt_test::shippedConfig().tracker;
  pdt_test::SimPerson still = pdt_test::person([](double t) -> Eigen::Vector2d {
    const long frame = std::lround(t * 15.0);
    return frame % 3 == 2 ? Eigen::Vector2d(NAN, NAN) : Eigen::Vector2d(2.8, 0.4);
  });
  still.histogram = pdt_test::hueHistogram(3);
  sim.people = {still};
  pdt::Tracker tracker(sim.params);
  const auto recs = sim.run(tracker, 0.0, 30.0, kDt);
  ASSERT_GT(recs.size(), 400u);
  const std::uint32_t id = recs[15].id_of_person[0];
  EXPECT_NE(id, 0u);
  int confirmed_frames = 0;
  for (size_t k = 15; k < recs.size(); ++k) {
    confirmed_frames += recs[k].confirmed >= 1;
    if (std::lround(recs[k].time * 15.0) % 3 == 2) continue;  // no GT position to match there
    EXPECT_EQ(recs[k].id_of_person[0], id) << "at t=" << recs[k].time;
  }
  EXPECT_EQ(confirmed_frames, static_cast<int>(recs.size()) - 15);
}

}  // namespace
