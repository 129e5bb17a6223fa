// Re-identification after a long absence, with the shipped tracker.yaml: the lost person's
// colours and reach decide, for up to its reid_memory.
#include <gtest/gtest.h>

#include "shipped_config.h"
#include "tracker_sim.h"

namespace {

using pdt_test::Sim;

constexpr double kDt = 1.0 / 15.0;

// Walks left out of the view from (3, 0) at 1 m/s, stays away `wait` s, and someone (the
// same person, or another with `return_hue`) walks back in at `return_y`.
std::pair<std::uint32_t, std::uint32_t> idsBeforeAndAfter(double wait, int return_hue,
                                                          double return_y = 2.5) {
  Sim sim;
  sim.params = pdt_test::shippedConfig().tracker;
  const double back = 2.5 + wait;
  pdt_test::SimPerson leaver = pdt_test::person([=](double t) -> Eigen::Vector2d {
    return t < 2.5 ? Eigen::Vector2d(3.0, t) : Eigen::Vector2d(NAN, NAN);
  });
  leaver.histogram = pdt_test::hueHistogram(2);
  pdt_test::SimPerson comer = pdt_test::person([=](double t) -> Eigen::Vector2d {
    return t < back ? Eigen::Vector2d(NAN, NAN) : Eigen::Vector2d(3.0, return_y - (t - back));
  });
  comer.histogram = pdt_test::hueHistogram(return_hue);
  sim.people = {leaver, comer};
  pdt::Tracker tracker(sim.params);
  const auto recs = sim.run(tracker, 0.0, back + 3.0, kDt);
  return {recs[15].id_of_person[0], recs.back().id_of_person[1]};
}

TEST(Reid, SamePersonBackAfterTenSecondsOutOfViewKeepsTheId) {
  const auto [before, after] = idsBeforeAndAfter(10.0, 2);
  EXPECT_NE(before, 0u);
  EXPECT_EQ(after, before);
}

TEST(Reid, AnotherPersonWhereTheFirstLeftGetsANewId) {
  const auto [before, after] = idsBeforeAndAfter(10.0, 6);
  EXPECT_NE(after, 0u);
  EXPECT_NE(after, before);
}

TEST(Reid, SamePersonBackAfterFortySecondsInTheNextRoomKeepsTheId) {
  ASSERT_GE(pdt_test::shippedConfig().tracker.reid.memory, 45.0);
  const auto [before, after] = idsBeforeAndAfter(40.0, 2);
  EXPECT_NE(before, 0u);
  EXPECT_EQ(after, before);
}

TEST(Reid, ForgottenAfterTheMemory) {
  const double memory = pdt_test::shippedConfig().tracker.reid.memory;
  const auto [before, after] = idsBeforeAndAfter(memory + 5.0, 2);
  EXPECT_NE(after, 0u);
  EXPECT_NE(after, before);
}

TEST(ReidGallery, NoAppearanceModelNothingRemembered) {
  pdt::ReidGallery g;
  pdt::Track t;
  t.id = 4;
  t.state = pdt::TrackState::kCoasting;
  t.hits = 100;
  g.remember(t);  // no histogram
  EXPECT_TRUE(g.lost().empty());
  t.histogram = pdt_test::hueHistogram(1);
  t.hits = 5;  // too few frames for a colour model
  g.remember(t);
  EXPECT_TRUE(g.lost().empty());
  t.hits = 100;
  g.remember(t);
  ASSERT_EQ(g.lost().size(), 1u);
  pdt::Track other = t;
  other.id = 9;
  EXPECT_EQ(g.claim(other, 1.0).value_or(0), 4u);
  EXPECT_TRUE(g.lost().empty());  // claimed once only
}

// Where the person could have walked since the last hit bounds the claim.
TEST(ReidGallery, SameColoursOutOfReachNotClaimed) {
  pdt::ReidGallery g;  // reach 1.0 m + 1.5 m/s
  pdt::Track lost;
  lost.id = 4;
  lost.state = pdt::TrackState::kCoasting;
  lost.hits = 100;
  lost.last_hit = 10.0;
  lost.histogram = pdt_test::hueHistogram(1);
  lost.kf.x = Eigen::Vector4d(3.0, 2.0, 0.0, 0.0);
  g.remember(lost);
  pdt::Track comer = lost;
  comer.id = 9;
  comer.kf.x = Eigen::Vector4d(3.0, 2.0 - 5.0, 0.0, 0.0);  // 5 m away, 2 s later: 4 m reach
  EXPECT_FALSE(g.claim(comer, 12.0).has_value());
  EXPECT_EQ(g.claim(comer, 13.0).value_or(0), 4u);  // 3 s later: 5.5 m reach
}

}  // namespace
